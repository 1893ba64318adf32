// Coupling-interface regression: per-segment wrenches set through set_segment_wrenches()
// equal to q l reproduce the UniformLineLoad equilibrium, and at equilibrium the clamp force
// balances the total applied load (Newton's third law); restarting IDA at every advance (the
// coupling's discontinuity treatment) follows the uninterrupted trajectory, with and without
// reusing the Newton matrix across restarts, and leaves no sliver of a step at an advance's end.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "support.hpp"

namespace kelp::mb::test {
namespace {

TEST(Interface, SegmentWrenchesReproduceLineLoadAndClampBalancesLoad) {
  const int n = 10;
  const double q = 0.002;  // N/m along +x
  const RodSpec rod = reference_rod(n, JointPlacement::Hencky, 1e-4);
  const double L = rod.length;
  const ChainModel model = discretise(rod);
  const ChainOptions options = solver_options(1e-8, 1e-12);

  ChainSystem line(model, options);
  line.add_load(std::make_shared<UniformLineLoad>(q, Eigen::Vector3d::UnitX()));
  relax_to_equilibrium(line, 1e-13, 60.0);

  ChainSystem coupled(model, options);
  std::vector<Wrench> w(n);
  for (int i = 0; i < n; ++i)
    w[i].force = Eigen::Vector3d(q * model.segments[i].length, 0, 0);
  coupled.set_segment_wrenches(w);
  relax_to_equilibrium(coupled, 1e-13, 60.0);

  const std::vector<Eigen::Vector3d> a = line.nodes(), b = coupled.nodes();
  double diff = 0.0;
  for (int i = 0; i <= n; ++i)
    diff = std::max(diff, (a[i] - b[i]).norm());
  const double tip = a.back().x();
  record("interface_node_difference_over_tip", diff / tip);
  EXPECT_LT(diff, 1e-8 * tip);

  const Eigen::Vector3d total_load(q * L, 0.0, 0.0);
  for (const ChainSystem* chain : {&line, &coupled}) {
    Eigen::Vector3d applied = Eigen::Vector3d::Zero();
    for (const Wrench& x : chain->applied_wrenches())
      applied += x.force;
    EXPECT_LT((applied - total_load).norm(), 1e-8 * q * L);
    // The clamp pushes back: clamp force + applied load = 0.
    const Eigen::Vector3d clamp = chain->base_reaction_force();
    const double imbalance = (clamp + applied).norm() / (q * L);
    record(chain == &line ? "clamp_imbalance_line_load" : "clamp_imbalance_wrenches", imbalance);
    EXPECT_LT(imbalance, 1e-8);
    EXPECT_LT(clamp.x(), 0.0);
  }
}

// ChainSystem::restart() at every advance (as the fluid coupling does, where its held wrenches
// jump) follows the trajectory of one uninterrupted integration: the stem swinging in its first
// mode under a wrench that reverses every 20 advances, 400 advances of 1 ms (about half a
// first-mode period), tips within 1e-7 L. The restarted integrator's counts add up over the
// restarts (at least one step per advance).
TEST(Interface, RestartAtEveryAdvanceFollowsTheSameTrajectory) {
  const int n = 10;
  const RodSpec rod = reference_rod(n, JointPlacement::Hencky, 0.0);
  const ChainModel model = discretise(rod);
  const ChainOptions options = solver_options(1e-8, 1e-12);
  ChainState start = rest_state(model);
  set_first_mode_velocity(model, 0.01, Eigen::Vector3d::UnitX(), start);
  std::vector<Wrench> w(n);
  for (int i = 0; i < n; ++i)
    w[i].force = Eigen::Vector3d(0.002 * model.segments[i].length, 0, 0);

  ChainSystem kept(model, options), restarted(model, options);
  for (ChainSystem* chain : {&kept, &restarted}) {
    chain->set_segment_wrenches(w);
    chain->start(start);
  }
  constexpr int kAdvances = 400;
  constexpr double kDt = 1e-3;  // [s]
  for (int k = 1; k <= kAdvances; ++k) {
    if (k % 20 == 0) {  // the wrench jumps (reverses) every 20 advances
      for (Wrench& x : w)
        x.force = -x.force;
      kept.set_segment_wrenches(w);
      restarted.set_segment_wrenches(w);
    }
    kept.advance_to(k * kDt);
    restarted.restart_for_advance_to(k * kDt);
    restarted.advance_to(k * kDt);
  }
  const double diff = (kept.tip() - restarted.tip()).norm();
  record("restart_tip_difference_over_L", diff / rod.length);
  EXPECT_GT((kept.tip() - start.position.back()).norm(), 1e-3 * rod.length);  // it moved
  EXPECT_LT(diff, 1e-7 * rod.length);
  EXPECT_GE(restarted.stats().steps, kAdvances);
}

// The coupling's regime (rtol 1e-4, advances of 1e-4 s, a few steps each) with the first Newton
// matrix of every restart reused from the previous run's factorisation
// (IntegratorOptions::reuse_newton_matrix, the default) and without. A stale matrix changes
// only how Newton converges, not what it converges to: the two runs agree to IDA's Newton
// tolerance, far inside the tolerance of the integration (the uninterrupted run differs from
// both by the error of the restarts' BDF1 steps), and the reuse builds fewer Jacobians. (Factors
// copied by SUNMatCopy, which drops the LU's fill-in rows, give a wrong reused matrix: 1446
// steps instead of 836, and more Jacobians than without reuse; this test catches that.)
TEST(Interface, NewtonMatrixReuseAcrossRestartsKeepsTheTrajectory) {
  const int n = 10;
  const RodSpec rod = reference_rod(n, JointPlacement::Hencky, 0.0);
  const ChainModel model = discretise(rod);
  ChainOptions reuse = solver_options(1e-4, 1e-9), fresh = reuse;
  fresh.integrator.reuse_newton_matrix = false;
  ASSERT_TRUE(reuse.integrator.reuse_newton_matrix);
  ChainState start = rest_state(model);
  set_first_mode_velocity(model, 0.01, Eigen::Vector3d::UnitX(), start);
  std::vector<Wrench> w(n);
  for (int i = 0; i < n; ++i)
    w[i].force = Eigen::Vector3d(0.002 * model.segments[i].length, 0, 0);
  ChainSystem kept(model, reuse), reusing(model, reuse), rebuilding(model, fresh);
  for (ChainSystem* chain : {&kept, &reusing, &rebuilding}) {
    chain->set_segment_wrenches(w);
    chain->start(start);
  }
  constexpr int kAdvances = 400;
  constexpr double kDt = 1e-4;  // [s]
  for (int k = 1; k <= kAdvances; ++k) {
    if (k % 100 == 0) {
      for (Wrench& x : w)
        x.force = -x.force;
      for (ChainSystem* chain : {&kept, &reusing, &rebuilding})
        chain->set_segment_wrenches(w);
    }
    kept.advance_to(k * kDt);
    for (ChainSystem* chain : {&reusing, &rebuilding}) {
      chain->restart_for_advance_to(k * kDt);
      chain->advance_to(k * kDt);
    }
  }
  const IntegratorStats a = reusing.stats(), b = rebuilding.stats();
  const double moved = (kept.tip() - start.position.back()).norm();
  const double between = (reusing.tip() - rebuilding.tip()).norm();
  const double from_kept = (rebuilding.tip() - kept.tip()).norm();
  std::printf(
      "tip moved %.3e m; reuse vs rebuild %.3e m, rebuild vs uninterrupted %.3e m; "
      "with reuse: %ld Jacobians, %ld reuses, %ld residuals, %ld steps; without: %ld "
      "Jacobians, %ld residuals, %ld steps\n",
      moved, between, from_kept, a.jacobian_evals, a.jacobian_reuses, a.residual_evals, a.steps,
      b.jacobian_evals, b.residual_evals, b.steps);
  record("reuse_tip_difference_over_L", between / rod.length);
  EXPECT_GT(moved, 1e-4 * rod.length);
  // Within the absolute position tolerance (atol 1e-9 m; measured 1.9e-11 m).
  EXPECT_LT(between, 1e-9);
  EXPECT_EQ(b.jacobian_reuses, 0);
  EXPECT_GE(b.jacobian_evals, kAdvances);
  // The same setups, some served by the kept factors (measured 374 + 212 = 586), and IDA's
  // path unchanged (the same steps within 5 %; measured 836 both).
  EXPECT_GT(a.jacobian_reuses, kAdvances / 4);
  EXPECT_NEAR(static_cast<double>(a.jacobian_evals + a.jacobian_reuses),
              static_cast<double>(b.jacobian_evals), 0.05 * static_cast<double>(b.jacobian_evals));
  EXPECT_NEAR(static_cast<double>(a.steps), static_cast<double>(b.steps),
              0.05 * static_cast<double>(b.steps));
}

// A run's first step a hair short of the advance (the restart's first step is chosen from the
// previous advance's steps, and the advances of the coupling vary) must not leave a sliver of a
// step for the end: the index-2 Newton matrix is conditioned like 1/h^2, and IDA fails to
// converge on a 1e-12 s remainder (as in the still tank of bench_coupled_step without the
// split). The advance loop splits a remainder between one and two steps into halves from the
// first step on.
TEST(Interface, FirstStepJustShortOfTheAdvanceLeavesNoSliver) {
  const int n = 10;
  const RodSpec rod = reference_rod(n, JointPlacement::Hencky, 0.0);
  const ChainModel model = discretise(rod);
  ChainSystem chain(model, solver_options(1e-4, 1e-9));
  ChainState start = rest_state(model);
  set_first_mode_velocity(model, 0.01, Eigen::Vector3d::UnitX(), start);
  chain.start(start);
  constexpr double kDt = 1e-4;  // [s]
  for (int k = 1; k <= 50; ++k) {
    const long before = chain.stats().steps;
    chain.restart((1.0 - 1e-8) * kDt);
    ASSERT_NO_THROW(chain.advance_to(k * kDt)) << "advance " << k;
    EXPECT_GT(chain.stats().last_step, 1e-3 * kDt)
        << "advance " << k << ": " << chain.stats().steps - before << " steps, last "
        << chain.stats().last_step << " s, largest " << chain.stats().largest_step << " s";
  }
}

}  // namespace
}  // namespace kelp::mb::test
