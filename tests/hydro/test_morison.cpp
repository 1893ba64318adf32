// MorisonLoad and the added-mass rows of the chain DAE, on ChainSystem directly: the force on
// one segment against the hand formulas (drag, skin friction, buoyancy, free-surface cut), a
// one-segment spring pendulum whose frequency drops by the added mass exactly as
// omega = sqrt(k / (I + m_a (l/2)^2)) predicts, and the linear check: a stiff stem in a small
// oscillatory flow reproduces the Morison force on a rigid cylinder.
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "hydro/flow_field.hpp"
#include "hydro/morison_load.hpp"
#include "multibody/chain_system.hpp"
#include "multibody/rod.hpp"

namespace kh = kelp::hydro;
namespace mb = kelp::mb;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRho = 1000.0;

mb::RodSpec reference_rod(int segments, double E) {
  mb::RodSpec r;
  r.name = "stem";
  r.length = 0.25;
  r.section.diameter = 0.01;
  r.youngs_modulus = E;
  r.shear_modulus = E / 3.0;
  r.density = 290.0;
  r.segments = segments;
  r.direction = Eigen::Vector3d::UnitZ();
  return r;
}

std::shared_ptr<kh::UniformCurrent> current(double depth, double speed, double amplitude = 0.0,
                                            double period = 0.0) {
  kh::CurrentParams p;
  p.depth = depth;
  p.speed = speed;
  p.amplitude = amplitude;
  p.period = period;
  return std::make_shared<kh::UniformCurrent>(p);
}

}  // namespace

TEST(MorisonLoad, SegmentForceMatchesHandFormulas) {
  const mb::ChainModel model = mb::discretise(reference_rod(1, 0.82e6));
  const double l = 0.25, D = 0.01, A = kPi * D * D / 4, U = 0.2, cd = 1.3, cf = 0.02, ca = 1.0;
  const Eigen::Vector3d g(0, 0, -9.81);
  mb::BodyKinematics b;
  const double th = kPi / 4;  // 45 degrees from the vertical towards +x
  b.rotation = Eigen::AngleAxisd(th, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d t = b.rotation.col(2);
  b.position = 0.5 * l * t;
  kh::MorisonParams p;
  p.cd = cd;
  p.cf = cf;
  p.ca = ca;
  p.gravity = g;
  // Fully submerged (depth 1 m).
  {
    const kh::MorisonLoad load(current(1.0, U), p);
    std::vector<mb::Wrench> w(1);
    load.add_to(0.0, model, {b}, w);
    const Eigen::Vector3d n(std::cos(th), 0, -std::sin(th));
    const double un = U * std::cos(th), ut = U * std::sin(th);
    const Eigen::Vector3d expected = 0.5 * kRho * cd * D * un * un * l * n +
                                     0.5 * kRho * cf * kPi * D * ut * ut * l * t - kRho * A * l * g;
    EXPECT_NEAR((w[0].force - expected).norm(), 0.0, 1e-14);
    EXPECT_NEAR(w[0].torque.norm(), 0.0, 1e-16);
    std::vector<Eigen::Matrix3d> m(1, Eigen::Matrix3d::Zero());
    load.add_added_mass(0.0, model, {b}, m);
    const Eigen::Matrix3d expected_m =
        kRho * ca * A * l * (Eigen::Matrix3d::Identity() - t * t.transpose());
    EXPECT_NEAR((m[0] - expected_m).norm(), 0.0, 1e-15);
  }
  // Free surface through the middle of the segment: half the length is wetted, the forces
  // act at the centre of the lower half.
  {
    const double surface = 0.5 * l * t.z();
    const kh::MorisonLoad load(current(surface, U), p);
    std::vector<mb::Wrench> w(1);
    load.add_to(0.0, model, {b}, w);
    const Eigen::Vector3d n(std::cos(th), 0, -std::sin(th));
    const double un = U * std::cos(th), ut = U * std::sin(th);
    const Eigen::Vector3d expected =
        0.5 * (0.5 * kRho * cd * D * un * un * l * n + 0.5 * kRho * cf * kPi * D * ut * ut * l * t -
               kRho * A * l * g);
    EXPECT_NEAR((w[0].force - expected).norm(), 0.0, 1e-14);
    const Eigen::Vector3d arm = -0.25 * l * t;
    EXPECT_NEAR((w[0].torque - arm.cross(expected)).norm(), 0.0, 1e-15);
    // Fully above the surface: nothing.
    const kh::MorisonLoad dry(current(1e-3, U), p);
    b.position.z() += 1.0;
    std::vector<mb::Wrench> w2(1);
    dry.add_to(0.0, model, {b}, w2);
    EXPECT_EQ(w2[0].force.norm(), 0.0);
  }
}

TEST(MorisonLoad, LuharNepfDragLaw) {
  EXPECT_DOUBLE_EQ(kh::luhar_nepf_drag(1000.0), 1.95);
  EXPECT_NEAR(kh::luhar_nepf_drag(8.0), 5.0, 1e-14);
  EXPECT_DOUBLE_EQ(kh::luhar_nepf_drag(0.0), 1.95);  // steady flow
}

// One rigid segment on the Hencky clamp spring k = 2 EI / l in still water, no drag, no
// gravity: a torsion pendulum about the clamp. The added mass m_a = rho C_A A l acts on the
// centre-of-mass acceleration, so omega = sqrt(k / (I_c + m (l/2)^2 + m_a (l/2)^2)).
TEST(MorisonLoad, AddedMassLowersPendulumFrequencyAsPredicted) {
  for (double ca : {0.0, 1.0}) {
    const mb::RodSpec rod = reference_rod(1, 0.82e6);
    mb::ChainOptions o;
    o.integrator.rtol = 1e-10;
    o.atol_position = 1e-13;
    mb::ChainSystem chain(mb::discretise(rod), o);
    kh::MorisonParams p;
    p.cd = 0.0;
    p.ca = ca;
    chain.add_load(std::make_shared<kh::MorisonLoad>(current(1.0, 0.0), p));
    mb::ChainState s = mb::rest_state(chain.model());
    mb::set_first_mode_velocity(chain.model(), 1e-3, Eigen::Vector3d::UnitX(), s);
    chain.start(s);
    const double l = rod.length, r = 0.5 * rod.section.diameter, A = rod.section.area();
    const double m = rod.density * A * l, ma = kRho * ca * A * l;
    const double k = 2.0 * rod.youngs_modulus * rod.section.second_moment() / l;
    const double inertia = m * (3 * r * r + l * l) / 12 + (m + ma) * l * l / 4;
    const double omega = std::sqrt(k / inertia);
    // The tip starts at x = 0 moving towards +x: it crosses x = 0 upwards at T, 2T, 3T.
    std::vector<double> up;
    double prev = 0.0, t = 0.0;
    const double dt = 2e-3;
    chain.advance_to(dt);
    prev = chain.tip().x();
    t = dt;
    while (up.size() < 3) {
      chain.advance_to(t + dt);
      const double x = chain.tip().x();
      if (prev < 0.0 && x >= 0.0)
        up.push_back(t + dt * (-prev) / (x - prev));
      prev = x;
      t += dt;
      ASSERT_LT(t, 20.0);
    }
    const double period = (up[2] - up[0]) / 2.0;
    std::printf("  C_A = %.0f: period %.6f s, predicted %.6f s\n", ca, period, 2 * kPi / omega);
    EXPECT_NEAR(period, 2 * kPi / omega, 1e-4 * 2 * kPi / omega);
  }
}

// Linear check: a stiff stem (E = 1e10 Pa, first mode ~400 rad/s) fully submerged in a small
// oscillatory uniform flow u = U1 sin(omega t) (KC = U1 T / D = 10, drag and inertia of the
// same size). The clamp must carry the Morison force of a rigid cylinder of length L,
// F(t) = L [1/2 rho C_D D |u| u + rho (1 + C_A) A du/dt], within 1 % (RMS over two periods).
TEST(MorisonLoad, StiffStemReproducesRigidCylinderMorisonForce) {
  const double U1 = 0.05, T = 2.0, cd = 1.95, ca = 1.0;
  mb::RodSpec rod = reference_rod(20, 1e10);
  rod.damping_time = 0.01;  // overdamps the start-up vibration of the stiff stem
  mb::ChainOptions o;
  o.integrator.rtol = 1e-8;
  o.atol_position = 1e-12;
  mb::ChainSystem chain(mb::discretise(rod), o);
  kh::MorisonParams p;
  p.cd = cd;
  p.ca = ca;
  chain.add_load(std::make_shared<kh::MorisonLoad>(current(0.5, 0.0, U1, T), p));
  chain.start(mb::rest_state(chain.model()));
  const double w = 2 * kPi / T, L = rod.length, D = rod.section.diameter, A = rod.section.area();
  double err2 = 0.0, applied_err2 = 0.0, ref2 = 0.0, peak = 0.0, peak_ref = 0.0;
  const int per_period = 200;
  for (int i = 1; i <= 3 * per_period; ++i) {
    const double t = T * i / per_period;
    chain.advance_to(t);
    if (i <= per_period)
      continue;  // start-up
    const double u = U1 * std::sin(w * t);
    const double f_ref = L * (0.5 * kRho * cd * D * std::abs(u) * u +
                              kRho * (1 + ca) * A * U1 * w * std::cos(w * t));
    const double f = -chain.base_reaction_force().x();
    double f_applied = 0.0;  // the fluid force the output reports, added-mass reaction included
    for (const mb::Wrench& wr : chain.applied_wrenches())
      f_applied += wr.force.x();
    err2 += (f - f_ref) * (f - f_ref);
    applied_err2 += (f_applied - f_ref) * (f_applied - f_ref);
    ref2 += f_ref * f_ref;
    peak = std::max(peak, std::abs(f));
    peak_ref = std::max(peak_ref, std::abs(f_ref));
  }
  const double rel = std::sqrt(err2 / ref2);
  const double rel_applied = std::sqrt(applied_err2 / ref2);
  std::printf("  stiff stem Morison force: RMS error %.3e, peak %.6f N vs %.6f N\n", rel, peak,
              peak_ref);
  std::printf("  summed applied (fluid) force: RMS error %.3e\n", rel_applied);
  EXPECT_LT(rel, 0.01);
  EXPECT_LT(rel_applied, 0.01);
  EXPECT_NEAR(peak, peak_ref, 0.01 * peak_ref);
}
