// 3D still-water tank (DBC walls on all four sides and the bed): after settling, interior
// pressure is hydrostatic within 2 % of rho0 g H, the free surface (elevation gauges >= 2h from
// the walls) is flat and at the still-water level within dp/2, no particle crosses a wall and
// mass is conserved. The 3D counterpart of test_still_water.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sph/gauges.hpp"
#include "sph/geometry.hpp"
#include "sph/simulation.hpp"

namespace kelp::sph {
namespace {

TEST(SphStillWater3d, VerletWendlandHydrostaticAndFlat) {
  constexpr Real dp = 0.01, side = 0.14, depth = 0.14, g = 9.81;
  constexpr Real t_settle = 0.3;  // [s] ~ 4 acoustic crossings of the depth and 1 sloshing period
  FluidOptions<3> opt;
  opt.dp = dp;
  opt.h_swl = depth;
  opt.scheme = TimeScheme::Verlet;
  ParticleSet<3> p;
  add_box<3>(p, ParticleKind::Fluid, {Vec<3>(0, 0, 0), Vec<3>(side, side, depth)}, dp, opt.rho0);
  add_tank<3>(p, {Vec<3>(0, 0, 0), Vec<3>(side, side, depth + 4 * dp)}, dp, opt.rho0, 3);
  const FluidModel<3> m = make_fluid_model(opt);
  set_hydrostatic_density<3>(p, ParticleKind::Fluid, depth, opt.rho0, opt.gamma, m.c0, g);
  set_hydrostatic_density<3>(p, ParticleKind::FixedBoundary, depth, opt.rho0, opt.gamma, m.c0, g);
  Domain<3> dom;
  dom.lo = Vec<3>(-4 * dp, -4 * dp, -4 * dp);
  dom.hi = Vec<3>(side + 4 * dp, side + 4 * dp, 2 * depth);
  Simulation<3> sim(std::move(p), opt, dom);
  const std::size_t n_fluid = sim.particles().count(ParticleKind::Fluid);
  const Real mass0 = sim.total_mass();
  sim.advance_to(t_settle);

  const auto& q = sim.particles();
  const auto press = sim.pressures();
  const Real h = sim.model().h, rho0 = opt.rho0;
  Real max_err = 0, max_speed = 0;
  std::size_t interior = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (!is_fluid(q.kind[i]))
      continue;
    const Vec<3>& x = q.pos[i];
    for (int k = 0; k < 2; ++k) {  // no particle through a side wall or the bed
      EXPECT_GT(x[k], 0.0);
      EXPECT_LT(x[k], side);
    }
    EXPECT_GT(x[2], 0.0);
    max_speed = std::max(max_speed, q.vel[i].norm());
    const bool inside = x[0] > 2 * h && x[0] < side - 2 * h && x[1] > 2 * h &&
                        x[1] < side - 2 * h && x[2] > 2 * h && x[2] < depth - 2 * h;
    if (!inside)
      continue;
    max_err =
        std::max(max_err, std::abs(press[i] - rho0 * g * (depth - x[2])) / (rho0 * g * depth));
    ++interior;
  }
  GaugeSampler<3> gauge(sim.model(), sim.domain());
  gauge.bind(q);
  Real surface_min = 1e9, surface_max = -1e9;
  for (Real gx : {2 * h, 0.5 * side, side - 2 * h}) {
    for (Real gy : {2 * h, 0.5 * side, side - 2 * h}) {
      const Real zs = gauge.elevation(Vec<3>(gx, gy, 0));
      surface_min = std::min(surface_min, zs);
      surface_max = std::max(surface_max, zs);
    }
  }
  std::printf(
      "3D still water t=%.2f s steps=%ld: interior %zu, max|p-p_hyd|/(rho0 g H) = %.4f, "
      "max|v| = %.4f m/s, surface %.5f..%.5f m (still-water level %.3f m)\n",
      sim.time(), sim.steps(), interior, max_err, max_speed, surface_min, surface_max, depth);
  EXPECT_GT(interior, 100u);
  EXPECT_LT(max_err, 0.02);
  EXPECT_LT(max_speed, 0.01);
  EXPECT_LT(std::abs(surface_min - depth), 0.5 * dp);
  EXPECT_LT(std::abs(surface_max - depth), 0.5 * dp);
  EXPECT_EQ(sim.particles().count(ParticleKind::Fluid), n_fluid);
  EXPECT_DOUBLE_EQ(sim.total_mass(), mass0);
}

}  // namespace
}  // namespace kelp::sph
