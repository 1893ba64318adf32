// Time loop properties: results independent of the thread count, imposed boundary motion,
// periodic wrapping, Verlet/symplectic agreement on a short dam break.
#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>

#include "cases.hpp"

namespace kelp::sph {
namespace {

ParticleSet<2> run_dam(int threads, TimeScheme scheme, int steps, bool deterministic) {
  const int before = omp_get_max_threads();
  omp_set_num_threads(threads);
  FluidOptions<2> opt;
  opt.scheme = scheme;
  opt.deterministic = deterministic;
  auto sim = test::dam_break(0.1, 0.005, opt);
  for (int k = 0; k < steps; ++k)
    sim.step();
  omp_set_num_threads(before);
  return sim.particles();
}

// Largest position and density differences between two runs of the same particles.
std::pair<Real, Real> max_difference(const ParticleSet<2>& a, const ParticleSet<2>& b) {
  EXPECT_EQ(a.size(), b.size());
  Real dx = 0, drho = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::size_t j = b.slot_of(a.id[i]);
    EXPECT_LT(j, b.size());
    dx = std::max(dx, (a.pos[i] - b.pos[j]).norm());
    drho = std::max(drho, std::abs(a.rho[i] - b.rho[j]));
  }
  return {dx, drho};
}

TEST(SphSchemes, DeterministicModeIsBitwiseIndependentOfThreadCount) {
  for (TimeScheme s : {TimeScheme::Symplectic, TimeScheme::Verlet}) {
    const auto a = run_dam(1, s, 60, true);
    const auto b = run_dam(2, s, 60, true);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i)
      ASSERT_EQ(a.id[i], b.id[i]);
    const auto [dx, drho] = max_difference(a, b);
    EXPECT_EQ(dx, 0.0) << kelp::word_of(s);  // fixed summation order: bitwise equal
    EXPECT_EQ(drho, 0.0) << kelp::word_of(s);
  }
}

// The default (pair-once) pass sums per thread: 1 and 2 threads agree to round-off. Over 60
// steps of a dam break, round-off differences (~1e-16 relative per evaluation) stay far below
// 1e-10 dp in position and 1e-9 rho0 in density.
TEST(SphSchemes, DefaultModeAgreesAcrossThreadCountsToRoundOff) {
  for (TimeScheme s : {TimeScheme::Symplectic, TimeScheme::Verlet}) {
    const auto a = run_dam(1, s, 60, false);
    const auto b = run_dam(2, s, 60, false);
    const auto [dx, drho] = max_difference(a, b);
    std::printf("%s: 1 vs 2 threads after 60 steps: max|dx| = %.3g m, max|drho| = %.3g kg/m^3\n",
                kelp::word_of(s), dx, drho);
    EXPECT_LT(dx, 1e-10 * 0.005) << kelp::word_of(s);
    EXPECT_LT(drho, 1e-9 * 1000.0) << kelp::word_of(s);
  }
}

TEST(SphSchemes, MovingBoundaryFollowsImposedMotion) {
  FluidOptions<2> opt;
  opt.dp = 0.01;
  opt.h_swl = 0.1;
  ParticleSet<2> p;
  add_box<2>(p, ParticleKind::Fluid, {Vec<2>(0, 0), Vec<2>(0.3, 0.1)}, opt.dp, opt.rho0);
  add_tank<2>(p, {Vec<2>(-0.05, 0), Vec<2>(0.3, 0.2)}, opt.dp, opt.rho0, 3);
  // Piston: 3 layers left of x = 0 inside the tank, moving right at 0.2 m/s.
  add_box<2>(p, ParticleKind::MovingBoundary, {Vec<2>(-0.03, 0), Vec<2>(0, 0.15)}, opt.dp, opt.rho0,
             1);
  Domain<2> dom;
  dom.lo = Vec<2>(-0.1, -0.05);
  dom.hi = Vec<2>(0.4, 0.4);
  Simulation<2> sim(std::move(p), opt, dom);
  const Real u = 0.2;
  sim.set_motion(1, {[u](Real t) { return Vec<2>(u * t, 0); }, [u](Real) { return Vec<2>(u, 0); }});
  sim.advance_to(0.05);
  const auto& q = sim.particles();
  Real fluid_u = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (q.kind[i] == ParticleKind::MovingBoundary) {
      EXPECT_NEAR(q.pos[i][0] - q.pos0[i][0], u * 0.05, 1e-12);
      EXPECT_EQ(q.vel[i][0], u);
    }
    if (is_fluid(q.kind[i]) && q.pos[i][0] < 0.03)
      fluid_u = std::max(fluid_u, q.vel[i][0]);
  }
  EXPECT_GT(fluid_u, 0.5 * u);  // the piston pushes the fluid next to it
  EXPECT_NEAR(sim.time(), 0.05, 1e-12);
}

TEST(SphSchemes, PeriodicChannelKeepsParticlesAndHydrostatics) {
  FluidOptions<2> opt;
  opt.dp = 0.01;
  opt.h_swl = 0.1;
  ParticleSet<2> p;
  add_box<2>(p, ParticleKind::Fluid, {Vec<2>(0, 0), Vec<2>(0.2, 0.1)}, opt.dp, opt.rho0);
  const bool periodic[2] = {true, false};
  add_tank<2>(p, {Vec<2>(0, 0), Vec<2>(0.2, 0.15)}, opt.dp, opt.rho0, 3, periodic);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (is_fluid(p.kind[i]))
      p.vel[i] = Vec<2>(0.3, 0);  // uniform stream along x
  }
  const auto m = make_fluid_model(opt);
  set_hydrostatic_density<2>(p, ParticleKind::Fluid, 0.1, 1000, 7, m.c0, 9.81);
  set_hydrostatic_density<2>(p, ParticleKind::FixedBoundary, 0.1, 1000, 7, m.c0, 9.81);
  Domain<2> dom;
  dom.lo = Vec<2>(0, -0.05);
  dom.hi = Vec<2>(0.2, 0.3);
  dom.periodic = {true, false};
  const std::size_t n = p.count(ParticleKind::Fluid);
  Simulation<2> sim(std::move(p), opt, dom);
  sim.advance_to(0.2);  // the stream travels 0.06 m: a third of the fluid wraps once
  const auto& q = sim.particles();
  const auto press = sim.pressures();
  Real max_err = 0, mean_u = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (!is_fluid(q.kind[i]))
      continue;
    EXPECT_GE(q.pos[i][0], 0.0);
    EXPECT_LT(q.pos[i][0], 0.2);
    EXPECT_GT(q.pos[i][1], 0.0);
    mean_u += q.vel[i][0] / static_cast<Real>(n);
    const Real z = q.pos[i][1];
    if (z > 0.03 && z < 0.07) {
      max_err =
          std::max(max_err, std::abs(press[i] - 1000 * 9.81 * (0.1 - z)) / (1000 * 9.81 * 0.1));
    }
  }
  std::printf("periodic channel: mean u = %.4f m/s, max hydrostatic error %.4f\n", mean_u, max_err);
  EXPECT_EQ(sim.particles().count(ParticleKind::Fluid), n);
  EXPECT_GT(mean_u, 0.2);  // the stream is not stopped by the wrap
  EXPECT_LT(max_err, 0.05);
}

// 3D: a doubly periodic water layer (x and y periodic, bottom wall) stays hydrostatic.
TEST(SphSchemes, PeriodicLayer3DHydrostatic) {
  FluidOptions<3> opt;
  opt.dp = 0.01;
  opt.h_swl = 0.08;
  const Real len = 0.11, depth = 0.08;  // periodic length >= 6h = 0.104 m
  ParticleSet<3> p;
  add_box<3>(p, ParticleKind::Fluid, {Vec<3>(0, 0, 0), Vec<3>(len, len, depth)}, opt.dp, opt.rho0);
  const bool periodic[3] = {true, true, false};
  add_tank<3>(p, {Vec<3>(0, 0, 0), Vec<3>(len, len, 0.1)}, opt.dp, opt.rho0, 3, periodic);
  const auto m = make_fluid_model(opt);
  set_hydrostatic_density<3>(p, ParticleKind::Fluid, depth, 1000, 7, m.c0, 9.81);
  set_hydrostatic_density<3>(p, ParticleKind::FixedBoundary, depth, 1000, 7, m.c0, 9.81);
  Domain<3> dom;
  dom.lo = Vec<3>(0, 0, -0.05);
  dom.hi = Vec<3>(len, len, 0.3);
  dom.periodic = {true, true, false};
  const std::size_t n = p.count(ParticleKind::Fluid);
  Simulation<3> sim(std::move(p), opt, dom);
  sim.advance_to(0.03);  // ~7 acoustic periods of the layer (4.5 ms each)
  const auto& q = sim.particles();
  const auto press = sim.pressures();
  Real max_err = 0, vmax = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (!is_fluid(q.kind[i]))
      continue;
    EXPECT_GT(q.pos[i][2], 0.0);
    vmax = std::max(vmax, q.vel[i].norm());
    const Real z = q.pos[i][2];
    if (z > 2 * m.h && z < depth - 2 * m.h) {
      max_err =
          std::max(max_err, std::abs(press[i] - 1000 * 9.81 * (depth - z)) / (1000 * 9.81 * depth));
    }
  }
  std::printf("3D periodic layer: %zu fluid, %ld steps, max hydrostatic error %.4f, max|v| %.4f\n",
              n, sim.steps(), max_err, vmax);
  EXPECT_EQ(sim.particles().count(ParticleKind::Fluid), n);
  EXPECT_LT(max_err, 0.02);
  EXPECT_LT(vmax, 0.02);
}

}  // namespace
}  // namespace kelp::sph
