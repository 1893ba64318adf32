// Shared test scenes for tests/sph: 2D still-water tank and 2D dam break, built with the API.
#pragma once

#include <random>

#include "sph/geometry.hpp"
#include "sph/mdbc.hpp"
#include "sph/simulation.hpp"

namespace kelp::sph::test {

// Disturbs a lattice state reproducibly (std::mt19937 with `seed`): positions by up to 0.2 dp,
// velocities up to 0.5 m/s per component, densities by up to 1 %.
template <int D>
void disturb(ParticleSet<D>& p, Real dp, Real rho0, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<Real> u(-1.0, 1.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (int k = 0; k < D; ++k) {
      p.pos[i][k] += 0.2 * dp * u(rng);
      p.vel[i][k] = 0.5 * u(rng);
    }
    p.rho[i] = rho0 * (1.0 + 0.01 * u(rng));
  }
}

// 2D open tank [0, length] x [0, ...], water depth `depth`, 3 boundary layers, hydrostatic
// initial density for fluid and walls; mDBC ghost offsets of the walls when opt.boundary is
// Mdbc.
inline Simulation<2> still_tank(Real dp, Real length, Real depth, FluidOptions<2> opt) {
  opt.dp = dp;
  opt.h_swl = depth;
  ParticleSet<2> p;
  add_box<2>(p, ParticleKind::Fluid, {Vec<2>(0, 0), Vec<2>(length, depth)}, dp, opt.rho0);
  const LatticeBox<2> inner{Vec<2>(0, 0), Vec<2>(length, depth + 4 * dp)};
  add_tank<2>(p, inner, dp, opt.rho0, 3);
  if (opt.boundary == BoundaryMethod::Mdbc)
    assign_ghost_offsets<2>(p, tank_walls<2>(inner), dp);
  const FluidModel<2> m = make_fluid_model(opt);
  set_hydrostatic_density<2>(p, ParticleKind::Fluid, depth, opt.rho0, opt.gamma, m.c0, 9.81);
  set_hydrostatic_density<2>(p, ParticleKind::FixedBoundary, depth, opt.rho0, opt.gamma, m.c0,
                             9.81);
  Domain<2> dom;
  dom.lo = Vec<2>(-4 * dp, -4 * dp);
  dom.hi = Vec<2>(length + 4 * dp, 2 * depth);
  return Simulation<2>(std::move(p), opt, dom);
}

// 2D dam break (Martin & Moyce n^2 = 2 / Koshizuka & Oka): column width L, height 2L at the
// left wall of a tank 5L long; walls 2.5L high; mDBC ghost offsets when opt.boundary is Mdbc.
inline Simulation<2> dam_break(Real width, Real dp, FluidOptions<2> opt) {
  opt.dp = dp;
  opt.h_swl = 2 * width;
  ParticleSet<2> p;
  add_box<2>(p, ParticleKind::Fluid, {Vec<2>(0, 0), Vec<2>(width, 2 * width)}, dp, opt.rho0);
  const LatticeBox<2> inner{Vec<2>(0, 0), Vec<2>(5 * width, 2.5 * width)};
  add_tank<2>(p, inner, dp, opt.rho0, 3);
  if (opt.boundary == BoundaryMethod::Mdbc)
    assign_ghost_offsets<2>(p, tank_walls<2>(inner), dp);
  Domain<2> dom;
  dom.lo = Vec<2>(-4 * dp, -4 * dp);
  dom.hi = Vec<2>(5 * width + 4 * dp, 4 * width);
  return Simulation<2>(std::move(p), opt, dom);
}

}  // namespace kelp::sph::test
