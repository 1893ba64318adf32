// 2D still-water tank (DBC walls): after settling, interior pressure is hydrostatic within 2 %
// of rho0 g H, no particle crosses a wall, mass is conserved; symplectic and Verlet.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "cases.hpp"

namespace kelp::sph {
namespace {

struct StillWaterResult {
  Real max_err = 0;   // max |p - rho0 g (H - z)| / (rho0 g H) over interior fluid
  Real mean_err = 0;  // mean of the same (signed)
  Real max_speed = 0;
  std::size_t interior = 0;
};

StillWaterResult run_still_water(FluidOptions<2> opt, Real t_end) {
  const Real dp = 0.01, length = 0.4, depth = 0.2, g = 9.81;
  auto sim = test::still_tank(dp, length, depth, opt);
  const std::size_t n_fluid = sim.particles().count(ParticleKind::Fluid);
  const Real mass0 = sim.total_mass();
  sim.advance_to(t_end);
  const auto& p = sim.particles();
  const auto press = sim.pressures();
  const Real h = sim.model().h, rho0 = sim.model().eos.rho0;
  StillWaterResult r;
  Real sum = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!is_fluid(p.kind[i]))
      continue;
    const Real x = p.pos[i][0], z = p.pos[i][1];
    // No particle through a wall (walls at x = 0, x = length, z = 0).
    EXPECT_GT(x, 0.0);
    EXPECT_LT(x, length);
    EXPECT_GT(z, 0.0);
    r.max_speed = std::max(r.max_speed, p.vel[i].norm());
    // Interior: 2h from side walls and bottom, 2h below the free surface.
    if (x < 2 * h || x > length - 2 * h || z < 2 * h || z > depth - 2 * h)
      continue;
    const Real err = (press[i] - rho0 * g * (depth - z)) / (rho0 * g * depth);
    r.max_err = std::max(r.max_err, std::abs(err));
    sum += err;
    ++r.interior;
  }
  r.mean_err = sum / static_cast<Real>(r.interior);
  EXPECT_EQ(sim.particles().count(ParticleKind::Fluid), n_fluid);
  EXPECT_DOUBLE_EQ(sim.total_mass(), mass0);
  std::printf(
      "%s/%s/%s/%s t=%.2f s steps=%ld: interior %zu, max|p-p_hyd|/(rho0 g H) = %.4f, mean = %+.4f, "
      "max|v| = %.4f m/s\n",
      kelp::word_of(opt.scheme), kelp::word_of(opt.kernel), kelp::word_of(opt.diffusion),
      kelp::word_of(opt.viscosity), sim.time(), sim.steps(), r.interior, r.max_err, r.mean_err,
      r.max_speed);
  return r;
}

TEST(SphStillWater, SymplecticWendlandHydrostatic) {
  const auto r = run_still_water(FluidOptions<2>{}, 0.6);
  EXPECT_GT(r.interior, 400u);
  EXPECT_LT(r.max_err, 0.02);
  EXPECT_LT(r.max_speed, 0.01);
}

TEST(SphStillWater, VerletWendlandHydrostatic) {
  FluidOptions<2> opt;
  opt.scheme = TimeScheme::Verlet;
  const auto r = run_still_water(opt, 0.5);
  EXPECT_LT(r.max_err, 0.02);
  EXPECT_LT(r.max_speed, 0.01);
}

// The cubic spline needs coefh = 1.2 in 2D (support 3.4 dp): at coefh = 1.0 (2.8 dp) the tank
// develops spurious currents of ~0.08 m/s and 3-4 % pressure errors by t = 0.3 s. Even at 1.2
// a pair of symmetric eddies (up to 0.07 m/s at t = 0.4 s) forms in the bottom corners, so
// the speed bound is looser than for Wendland; the interior pressure stays within 2 %.
TEST(SphStillWater, VerletCubicHydrostatic) {
  FluidOptions<2> opt;
  opt.scheme = TimeScheme::Verlet;
  opt.kernel = Kernel::CubicSpline;
  opt.coefh = 1.2;
  const auto r = run_still_water(opt, 0.4);
  EXPECT_LT(r.max_err, 0.02);
  EXPECT_LT(r.max_speed, 0.1);
}

TEST(SphStillWater, MolteniLaminarHydrostatic) {
  FluidOptions<2> opt;
  opt.diffusion = DensityDiffusion::Molteni;
  opt.viscosity = Viscosity::Laminar;
  const auto r = run_still_water(opt, 0.4);
  EXPECT_LT(r.max_err, 0.02);
  EXPECT_LT(r.max_speed, 0.01);
}

}  // namespace
}  // namespace kelp::sph
