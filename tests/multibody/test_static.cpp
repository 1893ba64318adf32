// Static small-load regression: chain equilibria under a uniform dead load against the
// Euler–Bernoulli deflection w(x) = q x^2 (6L^2 - 4Lx + x^2) / (24 EI), and the observed
// convergence order of the two joint placements (Hencky O(1/N^2), SegmentEnds O(1/N)).
#include <cmath>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "support.hpp"

namespace kelp::mb::test {
namespace {

struct StaticErrors {
  double tip = 0.0;      // |w_tip - w(L)| / w(L)
  double profile = 0.0;  // max over nodes |w_i - w(x_i)| / w(L)
  double tip_deflection = 0.0;
};

// Relaxes a stem of N segments under q along +x and compares it with beam theory.
StaticErrors static_errors(int n, JointPlacement placement, double q) {
  // Kelvin–Voigt damping only speeds the relaxation up: it does not move the equilibrium.
  const RodSpec rod = reference_rod(n, placement, 1e-4);
  const double EI = bending_stiffness(rod);
  const double L = rod.length;
  const double w_tip = beam::uniform_load_deflection(L, q, EI, L);
  ChainSystem chain(discretise(rod), solver_options(1e-8, 1e-8 * w_tip));
  chain.add_load(std::make_shared<UniformLineLoad>(q, Eigen::Vector3d::UnitX()));
  relax_to_equilibrium(chain, 1e-12, 30.0);
  const std::vector<Eigen::Vector3d> nodes = chain.nodes();
  StaticErrors e;
  e.tip_deflection = nodes.back().x();
  e.tip = std::abs(nodes.back().x() - w_tip) / w_tip;
  for (int i = 0; i <= n; ++i) {
    const double x = L * i / n;
    e.profile = std::max(
        e.profile, std::abs(nodes[i].x() - beam::uniform_load_deflection(x, q, EI, L)) / w_tip);
  }
  return e;
}

// q giving a tip deflection of 1e-4 L: geometric nonlinearity is ~1e-8 relative.
double tiny_load() {
  const RodSpec rod = reference_rod(1);
  return 8.0 * bending_stiffness(rod) * 1e-4 * rod.length / std::pow(rod.length, 4);
}

TEST(StaticSmallLoad, HenckyTipAndProfileConvergeAtSecondOrder) {
  const std::vector<int> ns = {5, 10, 20, 40};
  std::vector<double> tip;
  for (int n : ns) {
    const StaticErrors e = static_errors(n, JointPlacement::Hencky, tiny_load());
    tip.push_back(e.tip);
    record("hencky_tip_error_N" + std::to_string(n), e.tip);
    record("hencky_profile_error_N" + std::to_string(n), e.profile);
    // Measured: the Hencky chain's tip error under a uniform load is 1/N^2 to 1e-5.
    EXPECT_NEAR(e.tip * n * n, 1.0, 1e-3) << "N = " << n;
    // The profile is as accurate as the tip (the error grows towards the tip).
    EXPECT_LT(e.profile, 1.5 * e.tip + 1e-6) << "N = " << n;
  }
  const double order = fitted_order(ns, tip);
  record("hencky_static_order", order);
  EXPECT_GE(order, 1.8);
  EXPECT_LE(order, 2.2);
  for (std::size_t i = 1; i < ns.size(); ++i)
    EXPECT_LT(tip[i], tip[i - 1]);
  EXPECT_LT(tip.back(), 0.01);  // N = 40 within 1 % of q L^4 / (8 EI)
}

TEST(StaticSmallLoad, SegmentEndsConvergesAtFirstOrder) {
  const std::vector<int> ns = {5, 10, 20, 40};
  std::vector<double> tip;
  for (int n : ns) {
    const StaticErrors e = static_errors(n, JointPlacement::SegmentEnds, tiny_load());
    tip.push_back(e.tip);
    record("segment_ends_tip_error_N" + std::to_string(n), e.tip);
    // Measured: 2/N + 1/N^2 (the un-doubled clamp spring adds a rigid-rotation error 2/N).
    EXPECT_NEAR(e.tip, 2.0 / n + 1.0 / (n * n), 1e-3 / n) << "N = " << n;
  }
  const double order = fitted_order(ns, tip);
  record("segment_ends_static_order", order);
  EXPECT_GE(order, 0.8);
  EXPECT_LE(order, 1.2);
}

TEST(StaticSmallLoad, ShippedLoadTipWithinOnePercentAtN40) {
  const double q = 0.002;  // N/m, the shipped small-load case (tip ~ 1e-2 L)
  const StaticErrors e = static_errors(40, JointPlacement::Hencky, q);
  record("shipped_load_tip_m", e.tip_deflection);
  record("shipped_load_tip_error", e.tip);
  EXPECT_LT(e.tip, 0.01);
}

}  // namespace
}  // namespace kelp::mb::test
