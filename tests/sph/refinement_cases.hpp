// Scenes for the two-level tests and benchmark (test_refinement*.cpp, bench/refinement.cpp): an
// open still-water tank and the fine level of a full-depth box in it, in 2D and 3D.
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

// The fine level of a full-depth box (its horizontal faces interfaces) and its band: fluid on
// the fine lattice, a bed of 3 layers reaching 2 h past the band, hydrostatic density.
template <int D>
Simulation<D> fine_column(const RefinementBox<D>& box, Real depth, FluidOptions<D> opt) {
  opt.h_swl = depth;
  const Real reach = 2.0 * smoothing_length<D>(opt.coefh, opt.dp) + box.band;
  Vec<D> lo = box.lo - Vec<D>::Constant(box.band), hi = box.hi + Vec<D>::Constant(box.band);
  Vec<D> bed_lo, bed_hi;
  for (int k = 0; k < D - 1; ++k) {
    bed_lo[k] = std::floor((box.lo[k] - reach) / opt.dp) * opt.dp;
    bed_hi[k] = std::ceil((box.hi[k] + reach) / opt.dp) * opt.dp;
  }
  lo[D - 1] = 0;
  hi[D - 1] = depth;
  bed_lo[D - 1] = -3 * opt.dp;
  bed_hi[D - 1] = 0;
  ParticleSet<D> p;
  add_box<D>(p, ParticleKind::Fluid, {lo, hi}, opt.dp, opt.rho0);
  add_box<D>(p, ParticleKind::FixedBoundary, {bed_lo, bed_hi}, opt.dp, opt.rho0);
  const FluidModel<D> m = make_fluid_model(opt);
  set_hydrostatic_density<D>(p, ParticleKind::Fluid, depth, opt.rho0, opt.gamma, m.c0, kG);
  set_hydrostatic_density<D>(p, ParticleKind::FixedBoundary, depth, opt.rho0, opt.gamma, m.c0, kG);
  Domain<D> dom;
  dom.lo = bed_lo - Vec<D>::Constant(2 * opt.dp);
  dom.hi = bed_hi + Vec<D>::Constant(2 * opt.dp);
  dom.lo[D - 1] = -4 * opt.dp;
  dom.hi[D - 1] = 2 * depth;
  return Simulation<D>(std::move(p), opt, dom);
}

}  // namespace kelp::sph::test
