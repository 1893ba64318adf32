// The interaction pass as a force law: the fluid's force on MovingBoundary particles
// (Rates::acc) obeys Newton's third law against the fluid's accelerations, and on a still tank
// it carries the hydrostatic load (weight of the water column on a bed plate).
#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

#include "cases.hpp"
#include "sph/geometry.hpp"
#include "sph/interaction.hpp"
#include "sph/simulation.hpp"

namespace kelp::sph {
namespace {

// Turns every boundary particle into a MovingBoundary (held still: no motion is imposed).
template <int D>
void make_walls_moving(ParticleSet<D>& p) {
  for (auto& k : p.kind) {
    if (!is_fluid(k))
      k = ParticleKind::MovingBoundary;
  }
}

// Sum over fluid of m (a - g) plus sum over moving boundaries of m a: the pair forces only,
// which cancel in pairs (Newton's third law). Returned relative to sum |m (a - g)|.
template <int D>
Real momentum_imbalance(FluidOptions<D> opt, const ParticleSet<D>& p, const Domain<D>& dom) {
  const FluidModel<D> model = make_fluid_model(opt);
  CellGrid<D> grid(dom, 2.0 * model.h, 2);
  grid.build(p.pos);
  Rates<D> r;
  compute_rates(p, grid, model, r);
  Vec<D> total = Vec<D>::Zero();
  Real scale = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec<D> pair_acc = is_fluid(p.kind[i]) ? Vec<D>(r.acc[i] - opt.gravity) : Vec<D>(r.acc[i]);
    total += p.mass[i] * pair_acc;
    scale += p.mass[i] * pair_acc.norm();
  }
  EXPECT_GT(scale, 0.0);
  return total.norm() / scale;
}

// A disturbed state: jittered lattice, random velocities and densities (so that pressure,
// viscosity and the tensile term all act), inside a tank of moving-boundary walls that move
// too (their velocities enter the viscous terms).
template <int D>
ParticleSet<D> disturbed_box(Real dp, const Vec<D>& size, Real rho0, Domain<D>& dom) {
  ParticleSet<D> p;
  add_box<D>(p, ParticleKind::Fluid, {Vec<D>::Zero(), size}, dp, rho0);
  add_tank<D>(p, {Vec<D>::Zero(), Vec<D>(size + Vec<D>::Constant(dp))}, dp, rho0, 3);
  make_walls_moving(p);
  test::disturb<D>(p, dp, rho0, 7);
  dom.lo = Vec<D>::Constant(-6 * dp);
  dom.hi = size + Vec<D>::Constant(6 * dp);
  return p;
}

TEST(SphInteraction, PairForcesConserveMomentum2D) {
  for (Kernel kernel : {Kernel::Wendland, Kernel::CubicSpline}) {
    for (Viscosity visc : {Viscosity::Artificial, Viscosity::Laminar}) {
      FluidOptions<2> opt;
      opt.dp = 0.01;
      opt.h_swl = 0.1;
      opt.kernel = kernel;
      opt.viscosity = visc;
      opt.nu = 1e-3;  // large, so that the laminar term is not lost in round-off
      Domain<2> dom;
      const auto p = disturbed_box<2>(opt.dp, Vec<2>(0.2, 0.1), opt.rho0, dom);
      const Real imbalance = momentum_imbalance<2>(opt, p, dom);
      std::printf("2D %s/%s: |sum m a_pair| / sum |m a_pair| = %.3g\n", kelp::word_of(kernel),
                  kelp::word_of(visc), imbalance);
      EXPECT_LT(imbalance, 1e-12) << kelp::word_of(kernel) << " " << kelp::word_of(visc);
    }
  }
}

TEST(SphInteraction, PairForcesConserveMomentum3D) {
  for (Kernel kernel : {Kernel::Wendland, Kernel::CubicSpline}) {
    FluidOptions<3> opt;
    opt.dp = 0.02;
    opt.h_swl = 0.1;
    opt.kernel = kernel;
    Domain<3> dom;
    const auto p = disturbed_box<3>(opt.dp, Vec<3>(0.16, 0.12, 0.1), opt.rho0, dom);
    const Real imbalance = momentum_imbalance<3>(opt, p, dom);
    std::printf("3D %s: |sum m a_pair| / sum |m a_pair| = %.3g\n", kelp::word_of(kernel),
                imbalance);
    EXPECT_LT(imbalance, 1e-12) << kelp::word_of(kernel);
  }
}

// Largest difference of two evaluations' accelerations and density rates, relative to the
// largest acceleration and density rate of the first.
template <int D>
Real max_rate_difference(const Rates<D>& a, const Rates<D>& b) {
  Real acc_scale = 0, drho_scale = 0, dacc = 0, ddrho = 0;
  for (std::size_t i = 0; i < a.acc.size(); ++i) {
    acc_scale = std::max(acc_scale, a.acc[i].norm());
    drho_scale = std::max(drho_scale, std::abs(a.drho[i]));
    dacc = std::max(dacc, (a.acc[i] - b.acc[i]).norm());
    ddrho = std::max(ddrho, std::abs(a.drho[i] - b.drho[i]));
  }
  return std::max(dacc / acc_scale, ddrho / drho_scale);
}

// Agreement of the default pass with the deterministic one. The default pass gathers its
// neighbours' fields (velocity, rho - rho0, p, 1/rho, the tensile coefficient, mass) as single
// precision: each has relative error <= 2^-24 = 6e-8 (positions, the pair terms and the sums
// stay double). A pair term is a product of up to 4 such fields (<= 4 * 2^-24), and a rate is
// a sum of terms of both signs whose magnitudes, here, exceed the largest rate by up to a
// factor of ~8: bound 32 * 2^-24 = 1.9e-6 relative to the largest rate (measured: 7.6e-8 on
// the disturbed boxes, 6.6e-7 in the dam break). The deterministic pass itself is double.
constexpr Real kSinglePrecisionRateTolerance = 32.0 / 16777216.0;

// The default pass (each pair once from a neighbour list, per-thread sums) against the
// deterministic pass (each particle sums its own pairs from the cell grid), on disturbed
// states with fluid, fixed and moving walls, every kernel/viscosity/diffusion variant, and with
// 1 and 2 threads: equal to the single-precision bound. Then a reused list (particles moved by less
// than half the skin) against a fresh one.
TEST(SphInteraction, PairOncePassMatchesPerParticlePass) {
  for (Kernel kernel : {Kernel::Wendland, Kernel::CubicSpline}) {
    for (Viscosity visc : {Viscosity::Artificial, Viscosity::Laminar}) {
      for (DensityDiffusion diff :
           {DensityDiffusion::None, DensityDiffusion::Molteni, DensityDiffusion::Fourtakas}) {
        FluidOptions<2> opt;
        opt.dp = 0.01;
        opt.h_swl = 0.1;
        opt.kernel = kernel;
        opt.viscosity = visc;
        opt.diffusion = diff;
        opt.nu = 1e-3;
        Domain<2> dom;
        auto p = disturbed_box<2>(opt.dp, Vec<2>(0.2, 0.1), opt.rho0, dom);
        for (std::size_t i = 0; i < p.size(); i += 3) {  // a third of the walls fixed
          if (!is_fluid(p.kind[i]))
            p.kind[i] = ParticleKind::FixedBoundary;
        }
        const FluidModel<2> fast = make_fluid_model(opt);
        opt.deterministic = true;
        const FluidModel<2> exact = make_fluid_model(opt);
        CellGrid<2> grid(dom, 2.0 * exact.h, 2);
        grid.build(p.pos);
        Rates<2> ref, one, two;
        compute_rates(p, grid, exact, ref);
        const int before = omp_get_max_threads();
        omp_set_num_threads(1);
        compute_rates(p, grid, fast, one);
        omp_set_num_threads(2);
        compute_rates(p, grid, fast, two);
        omp_set_num_threads(before);
        EXPECT_EQ(one.interactions, ref.interactions);
        const Real d1 = max_rate_difference(ref, one), d2 = max_rate_difference(ref, two);
        EXPECT_LT(d1, kSinglePrecisionRateTolerance)
            << kelp::word_of(kernel) << kelp::word_of(visc) << kelp::word_of(diff);
        EXPECT_LT(d2, kSinglePrecisionRateTolerance)
            << kelp::word_of(kernel) << kelp::word_of(visc) << kelp::word_of(diff);
        for (std::size_t i = 0; i < p.size(); ++i) {
          if (p.kind[i] == ParticleKind::FixedBoundary) {
            EXPECT_EQ(one.acc[i].norm(), 0.0);
          }
        }
        // Move every particle by up to 0.45 skin (below half the skin: the list is kept).
        std::mt19937 rng(11);
        std::uniform_real_distribution<Real> u(-1.0, 1.0);
        const Real move = 0.45 * opt.neighbour_skin * 2.0 * exact.h / std::sqrt(2.0);
        for (auto& x : p.pos)
          x += Vec<2>(move * u(rng), move * u(rng));
        ASSERT_TRUE(neighbour_list_reusable(p, fast, one));
        grid.build(p.pos);
        compute_rates(p, grid, exact, ref);
        compute_rates(p, grid, fast, one);
        EXPECT_EQ(one.list.builds, 1);
        EXPECT_EQ(one.interactions, ref.interactions);  // every pair within 2h is listed
        EXPECT_LT(max_rate_difference(ref, one), kSinglePrecisionRateTolerance);
        std::printf("%s/%s/%s: pair-once vs per-particle %.2g (1 thread), %.2g (2 threads)\n",
                    kelp::word_of(kernel), kelp::word_of(visc), kelp::word_of(diff), d1, d2);
      }
    }
  }
}

// A small 2D dam break: water 0.1 x 0.2 m at the left wall of a 0.5 m tank, dp 0.01 m.
Simulation<2> small_dam_break() {
  FluidOptions<2> opt;
  opt.dp = 0.01;
  opt.h_swl = 0.2;
  ParticleSet<2> p;
  add_box<2>(p, ParticleKind::Fluid, {Vec<2>(0, 0), Vec<2>(0.1, 0.2)}, opt.dp, opt.rho0);
  add_tank<2>(p, {Vec<2>(0, 0), Vec<2>(0.5, 0.25)}, opt.dp, opt.rho0, 3);
  Domain<2> dom;
  dom.lo = Vec<2>(-4 * opt.dp, -4 * opt.dp);
  dom.hi = Vec<2>(0.5 + 4 * opt.dp, 0.4);
  return Simulation<2>(std::move(p), opt, dom);
}

// A 2D dam break (fast flow: the list is rebuilt every few steps): after every step, while the
// simulation's list is still reusable for the current positions, it yields exactly the pairs
// within 2h that a fresh cell search finds, and the same rates to round-off.
TEST(SphInteraction, ReusedListHoldsEveryPairDuringADamBreak) {
  Simulation<2> sim = small_dam_break();
  FluidOptions<2> exact_opt = sim.model().opt;
  exact_opt.deterministic = true;
  const FluidModel<2> exact = make_fluid_model(exact_opt);
  CellGrid<2> grid(sim.domain(), 2.0 * exact.h, 2);
  int reused = 0;
  Real worst = 0;
  while (sim.time() < 0.15) {
    sim.step();
    if (!neighbour_list_reusable(sim.particles(), sim.model(), sim.rates()))
      continue;
    Rates<2> kept = sim.rates();  // the simulation's list, evaluated on the current state
    compute_rates(sim.particles(), grid, sim.model(), kept);
    ASSERT_EQ(kept.list.builds, sim.rates().list.builds);
    grid.build(sim.particles().pos);
    Rates<2> ref;
    compute_rates(sim.particles(), grid, exact, ref);
    ASSERT_EQ(kept.interactions, ref.interactions) << "step " << sim.steps();
    worst = std::max(worst, max_rate_difference(ref, kept));
    ++reused;
  }
  std::printf(
      "dam break: %ld steps, %ld list builds, %d reused lists checked, max rate "
      "difference %.2g\n",
      sim.steps(), sim.rates().list.builds, reused, worst);
  EXPECT_GT(sim.rates().list.builds, 10);  // the flow is fast enough to need rebuilds
  EXPECT_GT(reused, 100);
  EXPECT_LT(worst, kSinglePrecisionRateTolerance);
}

// The stage timer (Simulation::stage_times) accounts for the steps: every stage's time is
// non-negative, the list build's is positive exactly when the list was built, and the stages
// sum to the steps' wall time less the loop's own overhead.
TEST(SphInteraction, StageTimesAccountForTheSteps) {
  Simulation<2> sim = small_dam_break();
  const auto t0 = std::chrono::steady_clock::now();
  while (sim.time() < 0.1)
    sim.step();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const StageTimes& times = sim.stage_times();
  for (std::size_t k = 0; k < kStageCount; ++k)
    EXPECT_GE(times.seconds[k], 0.0) << word_of(static_cast<Stage>(k));
  ASSERT_GT(sim.rates().list.builds, 1);
  EXPECT_GT(times[Stage::ListBuild], 0.0);
  EXPECT_GT(times[Stage::Interaction], 0.0);
  EXPECT_EQ(times[Stage::Mdbc], 0.0);  // DBC
  EXPECT_LE(times.total(), wall);
  EXPECT_GT(times.total(), 0.5 * wall);
}

// Single precision must not cost position accuracy over long runs (positions are integrated
// and stored in double; only the gathered neighbour fields are float). A doubly periodic block
// of fluid at rest density translating at U, no gravity: p = 0 and v_ij = 0, so every rate is
// exactly zero and x(t) = x0 + U t (wrapped): the run isolates the accuracy of the stored,
// integrated positions through the pass's gather, the wraps and the reorders. (A compressed
// block is not a test of this: the square lattice under pressure is unstable and round-off
// grows.) 20 000 steps (the block crosses its length ~8 times). With float positions the
// rounding of x + v dt alone (ulp(0.2 m) = 1.5e-8 m against steps of v dt ~ 1e-4 m) would
// give errors ~1e-8 m per step, 1e-5..1e-4 m after the run; double positions keep the error
// below N ulp(x) ~ 20 000 * 2.8e-17 m = 6e-13 m (plus the time sum's own round-off). Bound:
// 1e-10 m (1e-8 dp), in the default and the deterministic pass.
TEST(SphInteraction, SinglePrecisionKeepsPositionsOfATranslatingBlock) {
  const Vec<2> length(0.2, 0.12);   // [m] periodic box
  const Vec<2> velocity(0.3, 0.1);  // [m/s]
  constexpr int kSteps = 20000;
  for (bool deterministic : {false, true}) {
    FluidOptions<2> opt;
    opt.dp = 0.01;
    opt.gravity = Vec<2>::Zero();
    opt.c0 = 10.0;
    opt.deterministic = deterministic;
    opt.scheme = TimeScheme::Verlet;
    ParticleSet<2> p;
    add_box<2>(p, ParticleKind::Fluid, {Vec<2>(0, 0), length}, opt.dp, opt.rho0);
    for (auto& v : p.vel)
      v = velocity;
    const std::vector<Vec<2>> start = p.pos;
    Domain<2> dom;
    dom.lo = Vec<2>(0, 0);
    dom.hi = length;
    dom.periodic = {true, true};
    Simulation<2> sim(std::move(p), opt, dom);
    for (int k = 0; k < kSteps; ++k)
      sim.step();
    const auto& q = sim.particles();
    Real worst = 0;
    for (std::size_t i = 0; i < q.size(); ++i) {
      const std::size_t k = static_cast<std::size_t>(q.id[i]);
      ASSERT_LT(k, start.size());
      Vec<2> d = q.pos[i] - (start[k] + velocity * sim.time());
      for (int a = 0; a < 2; ++a)
        d[a] -= length[a] * std::round(d[a] / length[a]);
      worst = std::max(worst, d.norm());
    }
    std::printf("translating block (%s pass): %ld steps, t = %.4f s, max |x - x_exact| %.2g m\n",
                deterministic ? "deterministic" : "default", sim.steps(), sim.time(), worst);
    EXPECT_LT(worst, 1e-10);
  }
}

// Still water in a 2D tank whose walls are MovingBoundary particles held still. Averaged over
// the last 0.1 s: the vertical force on a bed plate under the middle half of the tank equals
// the weight of the water column above it, rho0 g H w (per unit length), and the total
// vertical force on all walls equals the weight of all the water (the fluid is at rest).
TEST(SphInteraction, HydrostaticForceOnBedPlate) {
  const Real dp = 0.01, length = 0.4, depth = 0.2, g = 9.81;
  FluidOptions<2> opt;
  opt.dp = dp;
  opt.h_swl = depth;
  ParticleSet<2> p;
  add_box<2>(p, ParticleKind::Fluid, {Vec<2>(0, 0), Vec<2>(length, depth)}, dp, opt.rho0);
  add_tank<2>(p, {Vec<2>(0, 0), Vec<2>(length, depth + 4 * dp)}, dp, opt.rho0, 3);
  make_walls_moving(p);
  const FluidModel<2> m = make_fluid_model(opt);
  for (ParticleKind k : {ParticleKind::Fluid, ParticleKind::MovingBoundary})
    set_hydrostatic_density<2>(p, k, depth, opt.rho0, opt.gamma, m.c0, g);
  Real water_weight = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    water_weight += is_fluid(p.kind[i]) ? p.mass[i] * g : 0.0;
  Domain<2> dom;
  dom.lo = Vec<2>(-4 * dp, -4 * dp);
  dom.hi = Vec<2>(length + 4 * dp, 2 * depth);
  Simulation<2> sim(std::move(p), opt, dom);
  const Real plate_lo = 0.25 * length, plate_hi = 0.75 * length;
  Real plate_sum = 0, walls_sum = 0, time_sum = 0;
  while (sim.time() < 0.4) {
    const Real t0 = sim.time();
    sim.step();
    if (t0 < 0.3)
      continue;
    // rates() are those of the step's last evaluation; slots match particles() (reordering
    // happens at the start of a step).
    const auto& q = sim.particles();
    const auto& r = sim.rates();
    Real plate = 0, walls = 0;
    for (std::size_t i = 0; i < q.size(); ++i) {
      if (q.kind[i] != ParticleKind::MovingBoundary)
        continue;
      const Real fz = q.mass[i] * r.acc[i][1];
      walls += fz;
      if (q.pos[i][1] < 0 && q.pos[i][0] > plate_lo && q.pos[i][0] < plate_hi)
        plate += fz;
    }
    const Real dt = sim.time() - t0;
    plate_sum += plate * dt;
    walls_sum += walls * dt;
    time_sum += dt;
  }
  const Real plate_force = plate_sum / time_sum, walls_force = walls_sum / time_sum;
  const Real column_weight = opt.rho0 * g * depth * (plate_hi - plate_lo);
  std::printf(
      "bed plate: -F_z = %.2f N/m, rho0 g H w = %.2f N/m (%+.3f %%); all walls: -F_z = %.2f "
      "N/m, water weight %.2f N/m (%+.3f %%)\n",
      -plate_force, column_weight, 100 * (-plate_force / column_weight - 1), -walls_force,
      water_weight, 100 * (-walls_force / water_weight - 1));
  // The fluid pushes the bed down: F_z < 0.
  EXPECT_NEAR(-plate_force / column_weight, 1.0, 0.03);
  EXPECT_NEAR(-walls_force / water_weight, 1.0, 0.01);
}

}  // namespace
}  // namespace kelp::sph
