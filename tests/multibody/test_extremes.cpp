// Extreme-parameter regression: very soft and very stiff material (E = 1 kPa, 10 GPa), very
// light and very heavy stems (rho_s = 10, 10,000 kg/m^3), one segment and 200 segments. Each
// must run and match the analytical static answer; plus the deliberate failures (too few
// steps, a non-finite coupling wrench) and the diagnoses they must give.
#include <cmath>
#include <limits>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support.hpp"

namespace kelp::mb::test {
namespace {

struct Extreme {
  const char* name;
  double youngs_modulus;
  double density;
  int segments;
};

// Readable test names in ctest (instead of a byte dump).
void PrintTo(const Extreme& c, std::ostream* os) {
  *os << c.name;
}

class ExtremeParameters : public ::testing::TestWithParam<Extreme> {};

// Uniform load scaled so that the tip deflects 1e-4 L: the linear answer holds to ~1e-8. The
// Hencky chain's tip error is 1/N^2 (measured 0.99996/N^2 for N = 5..40 at the reference), and
// in these dimensionless terms it does not depend on E or rho.
TEST_P(ExtremeParameters, StaticDeflectionMatchesBeamTheory) {
  const Extreme c = GetParam();
  RodSpec rod = reference_rod(c.segments);
  rod.youngs_modulus = c.youngs_modulus;
  rod.shear_modulus = c.youngs_modulus / 3.0;
  rod.density = c.density;
  const double period = 2.0 * kPi / first_omega(rod);
  rod.damping_time = 1e-4 * period;  // same damping ratio as 1e-4 s at the reference stem
  const double EI = bending_stiffness(rod);
  const double L = rod.length;
  const double q = 8.0 * EI * 1e-4 * L / std::pow(L, 4);
  const double w_tip = beam::uniform_load_deflection(L, q, EI, L);
  ChainSystem chain(discretise(rod), solver_options(1e-8, 1e-6 * w_tip));
  chain.add_load(std::make_shared<UniformLineLoad>(q, Eigen::Vector3d::UnitX()));
  Stopwatch clock;
  relax_to_equilibrium(chain, 1e-12, 60.0 * period);
  const double error = std::abs(chain.tip().x() - w_tip) / w_tip;
  const double n2 = static_cast<double>(c.segments) * c.segments;
  record(std::string("extreme_") + c.name + "_tip_error", error);
  record(std::string("extreme_") + c.name + "_tip_error_times_N2", error * n2);
  record(std::string("extreme_") + c.name + "_wall_s", clock.seconds());
  if (c.segments == 1) {
    // One link under a uniform load: k theta = (q L) (L/2) cos theta with k = 2 EI / L.
    // Small angle: tip = q L^3 / (4 EI) = 2 w_tip, so the "error" is exactly 1.
    EXPECT_NEAR(error, 1.0, 1e-4);
  } else {
    EXPECT_LT(error, 1.05 / n2);
    EXPECT_GT(error, 0.95 / n2);
  }
  EXPECT_LT(chain.max_joint_gap(), 1e-9 * L);
}

INSTANTIATE_TEST_SUITE_P(Extremes, ExtremeParameters,
                         ::testing::Values(Extreme{"soft_E_1kPa", 1e3, 290.0, 10},
                                           Extreme{"stiff_E_10GPa", 1e10, 290.0, 10},
                                           Extreme{"light_rho_10", 0.82e6, 10.0, 10},
                                           Extreme{"heavy_rho_10000", 0.82e6, 1e4, 10},
                                           Extreme{"one_segment", 0.82e6, 290.0, 1},
                                           Extreme{"N200", 0.82e6, 290.0, 200}),
                         [](const ::testing::TestParamInfo<Extreme>& p) {
                           return std::string(p.param.name);
                         });

// N = 1 is a rigid bar on a clamp spring k = 2 EI / L: under a tip force P the exact
// equilibrium solves k theta = P L cos(theta); for small angles theta ~ P L^2 / (2 EI) and
// the tip deflection is L theta ~ P L^3 / (2 EI).
TEST(ExtremeParameters, OneSegmentTipForceMatchesRigidLink) {
  const RodSpec rod = reference_rod(1, JointPlacement::Hencky, 1e-4);
  const double EI = bending_stiffness(rod);
  const double L = rod.length;
  for (double load_number : {0.02, 2.0}) {
    const double P = load_number * EI / (L * L);
    const double k = 2.0 * EI / L;
    double theta = 0.0;
    for (int it = 0; it < 50; ++it) {
      theta -= (k * theta - P * L * std::cos(theta)) / (k + P * L * std::sin(theta));
    }
    ChainSystem chain(discretise(rod), solver_options(1e-8, 1e-12));
    chain.add_load(std::make_shared<TipPointLoad>(Eigen::Vector3d(P, 0.0, 0.0)));
    relax_to_equilibrium(chain, 1e-10, 30.0);
    const Eigen::Vector3d tip = chain.tip();
    const double miss = std::hypot(tip.x() - L * std::sin(theta), tip.z() - L * std::cos(theta));
    record("one_link_PL2EI_" + std::to_string(load_number) + "_miss_over_L", miss / L);
    EXPECT_LT(miss, 1e-8 * L);
    if (load_number < 0.1) {
      const double small = P * L * L * L / (2.0 * EI);
      EXPECT_NEAR(tip.x(), small, 2e-4 * small);
    }
  }
}

TEST(DeliberateFailure, TooFewStepsGivesTooMuchWorkWithAdvice) {
  const RodSpec rod = reference_rod(10);
  const ChainModel model = discretise(rod);
  ChainOptions options = solver_options(1e-6, 1e-9);
  options.integrator.max_steps = 5;
  ChainSystem chain(model, options);
  ChainState state = rest_state(model);
  set_first_mode_velocity(model, 0.01, Eigen::Vector3d::UnitX(), state);
  chain.start(state);
  try {
    chain.advance_to(0.1);
    FAIL() << "5 steps cannot reach t = 0.1 s";
  } catch (const IntegrationError& e) {
    const std::string what = e.what();
    std::printf("[ measured ] diagnosis: %s\n", what.c_str());
    EXPECT_NE(what.find("IDA_TOO_MUCH_WORK"), std::string::npos) << what;
    EXPECT_NE(what.find("What to try"), std::string::npos) << what;
    EXPECT_NE(what.find("max_steps"), std::string::npos) << what;
    EXPECT_GT(e.time(), 0.0);
    EXPECT_LT(e.time(), 0.1);
  }
}

TEST(DeliberateFailure, NonFiniteCouplingWrenchNamesTheSegment) {
  const ChainModel model = discretise(reference_rod(6));
  ChainSystem chain(model, solver_options(1e-6, 1e-9));
  std::vector<Wrench> w(6);
  w[3].force.x() = std::numeric_limits<double>::quiet_NaN();
  try {
    chain.set_segment_wrenches(w);
    FAIL() << "a NaN force must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("segment 3"), std::string::npos) << e.what();
  }
  w[3].force.x() = 0.0;
  w[5].torque.z() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(chain.set_segment_wrenches(w), std::invalid_argument);
  EXPECT_THROW(chain.set_segment_wrenches(std::vector<Wrench>(5)), std::invalid_argument);
}

}  // namespace
}  // namespace kelp::mb::test
