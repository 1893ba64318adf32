// Two-level variable resolution (sph/refinement.hpp): a 2D still-water tank with a fine box
// across its middle stays hydrostatic and at rest with no net exchange of fluid, and a uniform
// current through the box passes with its velocity and density while the fine level spawns
// what it erases.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "refinement_checks.hpp"

namespace kelp::sph {
namespace {

// The two levels against the formula p = rho0 g (H - z) (error over rho0 g H, as
// tests/sph/test_still_water.cpp: the 1 %) and against the uniform run of each level
// (the refinement's own error). A uniform tank reads +0.8 % of rho0 g H at mid-depth at these
// resolutions (the kernel sum's discrete pressure gradient); the two-level pair settles to one
// level, the coarse one's (test_refinement_validation.cpp: the same in 3D over 5 s).
TEST(Refinement, StillWaterTwoLevelsStaysHydrostaticAtRest) {
  RefinementBox<2> box;
  box.lo = Vec<2>(0.26, 0);  // the bed
  box.hi = Vec<2>(0.54, 1);
  box.interface = {true, false};
  box.band = 0.04;           // >= 2 h_fine = 0.028 m, a whole number of coarse dp
  box.coarse_margin = 0.06;  // >= 2 h_coarse = 0.057 m
  test::still_water_two_levels<2>(Vec<2>(0.8, 0), 0.3, box, 0.02, 0.01, 1.0,
                                  {{0.12, 0.1},
                                   {0.12, 0.2},
                                   {0.26, 0.1},
                                   {0.26, 0.2},
                                   {0.4, 0.1},
                                   {0.4, 0.2},
                                   {0.68, 0.1},
                                   {0.68, 0.2}});
}

// A fully periodic 2D channel (no gravity, no walls; positions jittered by 0.1 dp) carrying U along
// x through a fine box across its whole height: after the current has carried 0.4 m of fluid
// through the 0.48 m fine extent, the active fine particles still move at U with the reference
// density (a uniform current is an exact steady state of WCSPH whatever the particles' positions,
// so any change is the interface's), the fine level holds as many particles as at the start, and
// its inflow is the current's mass flux rho0 U H t (the spawned mass; the erased mass likewise).
TEST(Refinement, UniformCurrentCrossesTheBoxWithItsVelocityAndMassFlux) {
  const Real length = 0.8, height = 0.2, dpc = 0.02, dpf = 0.01, u = 0.2, t_end = 2.0;
  FluidOptions<2> opt;
  opt.dp = dpc;
  opt.gravity = Vec<2>::Zero();
  opt.c0 = 10.0;  // [m/s] 50 U
  auto make = [&](Real dp, Real x0, Real x1, Real dom_lo, Real dom_hi, bool periodic_x) {
    FluidOptions<2> o = opt;
    o.dp = dp;
    ParticleSet<2> p;
    add_box<2>(p, ParticleKind::Fluid, {Vec<2>(x0, 0), Vec<2>(x1, height)}, dp, o.rho0);
    std::mt19937 rng(7);
    std::uniform_real_distribution<Real> jitter(-0.1 * dp, 0.1 * dp);
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.vel[i] = Vec<2>(u, 0);
      p.pos[i] += Vec<2>(jitter(rng), jitter(rng));
    }
    Domain<2> dom;
    dom.lo = Vec<2>(dom_lo, 0);
    dom.hi = Vec<2>(dom_hi, height);
    dom.periodic = {periodic_x, true};
    return Simulation<2>(std::move(p), o, dom);
  };
  RefinementBox<2> box;
  box.lo = Vec<2>(0.2, 0);
  box.hi = Vec<2>(0.6, height);  // the whole periodic height
  box.interface = {true, false};
  box.band = 0.04;
  box.coarse_margin = 0.06;
  const Real f0 = box.lo[0] - box.band, f1 = box.hi[0] + box.band;
  TwoLevelFluid<2> two(make(dpc, 0, length, 0, length, true),
                       make(dpf, f0, f1, f0 - 0.06, f1 + 0.06, false), box);
  const std::size_t fine0 = two.fine().particles().count(ParticleKind::Fluid);
  const Real fine_mass0 = two.fine().total_mass();
  two.advance_to(t_end);

  const auto& p = two.fine().particles();
  Real max_dv = 0, max_drho = 0;
  std::size_t active = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!two.in_box(p.pos[i]))
      continue;
    ++active;
    max_dv = std::max(max_dv, (p.vel[i] - Vec<2>(u, 0)).norm());
    max_drho = std::max(max_drho, std::abs(p.rho[i] / opt.rho0 - 1));
  }
  const auto& c = two.counts();
  const Real flux_mass = opt.rho0 * u * height * t_end;  // [kg/m]
  const std::size_t fine = p.count(ParticleKind::Fluid);
  std::printf(
      "t = %.3f s: %zu active fine particles, max |v - U| = %.2e m/s (%.2f %% of U), "
      "max |rho/rho0 - 1| = %.2e; fine fluid %zu -> %zu; spawned %ld (%.3f kg/m), erased "
      "%ld (%.3f kg/m), current's flux %.3f kg/m\n",
      two.time(), active, max_dv, 100 * max_dv / u, max_drho, fine0, fine, c.spawned,
      c.spawned_mass, c.erased, c.erased_mass, flux_mass);
  EXPECT_GT(active, 700u);
  EXPECT_LT(max_dv, 0.02 * u);
  EXPECT_LT(max_drho, 2e-3);
  // Particles are erased half a fine dp beyond the band: up to one row across the channel
  // (height / dp fine) is on its way out at any time.
  const double row = height / dpf;
  EXPECT_NEAR(static_cast<double>(fine), static_cast<double>(fine0), row);
  EXPECT_NEAR(c.spawned_mass, flux_mass, 1e-9 * flux_mass);
  EXPECT_NEAR(c.erased_mass, flux_mass, row * two.fine().particles().mass[0]);
  EXPECT_EQ(c.filled, 0);  // the conveyor alone carries a rigid translation
  EXPECT_NEAR(two.fine().total_mass(), fine_mass0 + c.spawned_mass - c.erased_mass,
              1e-12 * fine_mass0);
}

}  // namespace
}  // namespace kelp::sph
