// Scenes for the two-level tests and benchmark (test_refinement*.cpp, bench/refinement.cpp): an
// open still-water tank in 2D and 3D (its fine level: sph::make_fine_level).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "sph/geometry.hpp"
#include "sph/refinement.hpp"

namespace kelp::sph::test {

constexpr Real kG = 9.81;  // [m/s^2]

// An open tank: water `depth` deep over [0, extent] on the horizontal axes, 3 wall layers,
// hydrostatic density.
template <int D>
Simulation<D> open_tank(const Vec<D>& extent, Real depth, FluidOptions<D> opt) {
  opt.h_swl = depth;
  Vec<D> top = extent;
  top[D - 1] = depth;
  ParticleSet<D> p;
  add_box<D>(p, ParticleKind::Fluid, {Vec<D>::Zero(), top}, opt.dp, opt.rho0);
  Vec<D> wall_top = extent;
  wall_top[D - 1] = depth + 4 * opt.dp;
  add_tank<D>(p, {Vec<D>::Zero(), wall_top}, opt.dp, opt.rho0, 3);
  const FluidModel<D> m = make_fluid_model(opt);
  set_hydrostatic_density<D>(p, ParticleKind::Fluid, depth, opt.rho0, opt.gamma, m.c0, kG);
  set_hydrostatic_density<D>(p, ParticleKind::FixedBoundary, depth, opt.rho0, opt.gamma, m.c0, kG);
  Domain<D> dom;
  dom.lo = Vec<D>::Constant(-4 * opt.dp);
  dom.hi = extent + Vec<D>::Constant(4 * opt.dp);
  dom.hi[D - 1] = 2 * depth;
  return Simulation<D>(std::move(p), opt, dom);
}

}  // namespace kelp::sph::test
