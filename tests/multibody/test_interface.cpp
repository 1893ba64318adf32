// Coupling-interface regression: per-segment wrenches set through set_segment_wrenches()
// equal to q l reproduce the UniformLineLoad equilibrium, and at equilibrium the clamp force
// balances the total applied load (Newton's third law).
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

}  // namespace
}  // namespace kelp::mb::test
