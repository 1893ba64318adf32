// Coupling-interface regression: per-segment wrenches set through set_segment_wrenches()
// equal to q l reproduce the UniformLineLoad equilibrium, and at equilibrium the clamp force
// balances the total applied load (Newton's third law); restarting IDA at every advance (the
// coupling's discontinuity treatment) follows the uninterrupted trajectory.
#include <algorithm>
#include <cmath>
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

}  // namespace
}  // namespace kelp::mb::test
