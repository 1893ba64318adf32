// Large-deflection regression at N = 40: tip positions under a dead tip force and a uniform
// dead load (P L^2/EI, q L^3/EI = 1, 3, 10, perpendicular to the stem) against an elastica
// reference computed here independently, by RK4 shooting on EI theta'' = -M'(s) along the arc.
#include <cmath>
#include <functional>
#include <memory>
#include <ostream>
#include <string>

#include <gtest/gtest.h>

#include "support.hpp"

namespace kelp::mb::test {
namespace {

struct Tip {
  double x = 0.0;  // along the load
  double z = 0.0;  // along the undeformed stem
};

// Integrates theta'' = f(s, theta) (theta from the stem axis towards +x) from theta(0) = 0,
// theta'(0) = kappa0 with RK4; returns theta'(L) and the tip from x' = sin, z' = cos.
double shoot(const std::function<double(double, double)>& f, double kappa0, double L, Tip* tip) {
  const int steps = 4000;
  const double h = L / steps;
  // State: theta, theta', x, z.
  double y[4] = {0.0, kappa0, 0.0, 0.0};
  auto rhs = [&](double s, const double* u, double* d) {
    d[0] = u[1];
    d[1] = f(s, u[0]);
    d[2] = std::sin(u[0]);
    d[3] = std::cos(u[0]);
  };
  for (int i = 0; i < steps; ++i) {
    const double s = i * h;
    double k1[4], k2[4], k3[4], k4[4], u[4];
    rhs(s, y, k1);
    for (int c = 0; c < 4; ++c)
      u[c] = y[c] + 0.5 * h * k1[c];
    rhs(s + 0.5 * h, u, k2);
    for (int c = 0; c < 4; ++c)
      u[c] = y[c] + 0.5 * h * k2[c];
    rhs(s + 0.5 * h, u, k3);
    for (int c = 0; c < 4; ++c)
      u[c] = y[c] + h * k3[c];
    rhs(s + h, u, k4);
    for (int c = 0; c < 4; ++c)
      y[c] += h / 6.0 * (k1[c] + 2.0 * k2[c] + 2.0 * k3[c] + k4[c]);
  }
  if (tip != nullptr) {
    tip->x = y[2];
    tip->z = y[3];
  }
  return y[1];
}

// Bisection on theta'(0) in [0, kappa_max] for the free-end condition theta'(L) = 0.
Tip elastica_tip(const std::function<double(double, double)>& f, double kappa_max, double L) {
  double lo = 0.0, hi = kappa_max;
  EXPECT_LT(shoot(f, lo, L, nullptr), 0.0);
  EXPECT_GE(shoot(f, hi, L, nullptr), 0.0);
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (shoot(f, mid, L, nullptr) < 0.0 ? lo : hi) = mid;
  }
  Tip tip;
  shoot(f, 0.5 * (lo + hi), L, &tip);
  return tip;
}

struct Case {
  const char* name;
  bool tip_force;      // true: tip force P, false: uniform load q
  double load_number;  // P L^2 / EI or q L^3 / EI
};

// Readable test names in ctest (instead of a byte dump).
void PrintTo(const Case& c, std::ostream* os) {
  *os << c.name;
}

class LargeDeflection : public ::testing::TestWithParam<Case> {};

TEST_P(LargeDeflection, TipMatchesElasticaAtN40) {
  const Case c = GetParam();
  const RodSpec rod = reference_rod(40, JointPlacement::Hencky, 1e-4);
  const double EI = bending_stiffness(rod);
  const double L = rod.length;
  Tip ref;
  ChainSystem chain(discretise(rod), solver_options(1e-6, 1e-9));
  if (c.tip_force) {
    const double P = c.load_number * EI / (L * L);
    ref = elastica_tip([&](double, double th) { return -P * std::cos(th) / EI; }, P * L / EI, L);
    chain.add_load(std::make_shared<TipPointLoad>(Eigen::Vector3d(P, 0.0, 0.0)));
  } else {
    const double q = c.load_number * EI / (L * L * L);
    ref = elastica_tip([&](double s, double th) { return -q * (L - s) * std::cos(th) / EI; },
                       0.5 * q * L * L / EI, L);
    chain.add_load(std::make_shared<UniformLineLoad>(q, Eigen::Vector3d::UnitX()));
  }
  Stopwatch clock;
  relax_to_equilibrium(chain, 1e-7, 60.0);
  const Eigen::Vector3d tip = chain.tip();
  const double dx = tip.x() - ref.x;
  const double dz = tip.z() - ref.z;
  const double distance = std::hypot(dx, dz);
  const double displacement = std::hypot(ref.x, L - ref.z);  // reference tip displacement
  const std::string key = std::string("elastica_") + c.name;
  record(key + "_ref_tip_x_over_L", ref.x / L);
  record(key + "_ref_tip_z_over_L", ref.z / L);
  record(key + "_miss_over_L", distance / L);
  record(key + "_miss_over_displacement", distance / displacement);
  record(key + "_wall_s", clock.seconds());
  EXPECT_LT(distance, 0.01 * L);
  EXPECT_LT(distance, 0.01 * displacement);
  EXPECT_LT(std::abs(tip.y()), 1e-9 * L);  // stays in the load plane
}

INSTANTIATE_TEST_SUITE_P(
    Elastica, LargeDeflection,
    ::testing::Values(Case{"tip_force_1", true, 1.0}, Case{"tip_force_3", true, 3.0},
                      Case{"tip_force_10", true, 10.0}, Case{"uniform_1", false, 1.0},
                      Case{"uniform_3", false, 3.0}, Case{"uniform_10", false, 10.0}),
    [](const ::testing::TestParamInfo<Case>& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace kelp::mb::test
