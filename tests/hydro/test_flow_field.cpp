// Flow fields: the uniform/oscillatory current and its power-law profile, and the measured
// velocity record (interpolation against hand values, error messages naming file/line/column).
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "hydro/flow_field.hpp"

namespace kh = kelp::hydro;

namespace {
constexpr double kPi = 3.14159265358979323846;

std::string record_error(const std::string& text) {
  try {
    kh::MeasuredRecord::from_text(text, "rec.csv", 0.5, Eigen::Vector3d::UnitX());
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

TEST(FlowField, OscillatoryPowerLawCurrent) {
  kh::CurrentParams p;
  p.depth = 0.4;
  p.speed = 0.1;
  p.amplitude = 0.05;
  p.period = 2.0;
  p.phase = 0.3;
  p.direction = Eigen::Vector3d(0, 2, 0);
  p.profile = kh::CurrentParams::Profile::Power;
  p.exponent = 1.0 / 7.0;
  const kh::UniformCurrent c(p);
  const double z = 0.1, t = 0.7;
  const double f = std::pow(z / 0.4, 1.0 / 7.0);
  const Eigen::Vector3d u = c.velocity({0, 0, z}, t);
  EXPECT_NEAR(u.y(), (0.1 + 0.05 * std::sin(kPi * t + 0.3)) * f, 1e-15);
  EXPECT_EQ(u.x(), 0.0);
  EXPECT_NEAR(c.acceleration({0, 0, z}, t).y(), 0.05 * kPi * std::cos(kPi * t + 0.3) * f, 1e-15);
  EXPECT_NEAR(c.oscillation_amplitude(z), 0.05 * f, 1e-15);
  EXPECT_EQ(c.velocity({0, 0, -0.1}, t).norm(), 0.0);  // below the bed
  EXPECT_EQ(c.free_surface(1.0, 2.0, 3.0), 0.4);
}

TEST(FlowField, MeasuredRecordInterpolatesInTimeAndHeight) {
  const std::string csv =
      "# two heights of u, one of w\n"
      "time,u@0.1,u@0.3,w@0.2\n"
      "0, 0.0, 0.2, 0.01\n"
      "1, 0.1, 0.5, 0.03\n"
      "3, 0.3, 0.1, -0.01\n";
  const kh::MeasuredRecord r =
      kh::MeasuredRecord::from_text(csv, "rec.csv", 0.5, Eigen::Vector3d(0, 1, 0));
  // t = 0.5, z = 0.2: u = mean of (0.05, 0.35) = 0.2; w = 0.02.
  Eigen::Vector3d v = r.velocity({0, 0, 0.2}, 0.5);
  EXPECT_NEAR(v.y(), 0.2, 1e-15);
  EXPECT_NEAR(v.z(), 0.02, 1e-15);
  // Below the lowest and above the highest height: held.
  EXPECT_NEAR(r.velocity({0, 0, 0.0}, 2.0).y(), 0.2, 1e-15);
  EXPECT_NEAR(r.velocity({0, 0, 0.45}, 2.0).y(), 0.3, 1e-15);
  // du/dt on (1, 3) at z = 0.1: (0.3 - 0.1) / 2.
  EXPECT_NEAR(r.acceleration({0, 0, 0.1}, 2.0).y(), 0.1, 1e-15);
  EXPECT_NEAR(r.acceleration({0, 0, 0.2}, 0.5).z(), 0.02, 1e-15);
  EXPECT_EQ(r.end_time(), 3.0);
  // Half ranges 0.15 (z = 0.1) and 0.2 (z = 0.3); no full oscillation at z = 0.1.
  EXPECT_NEAR(r.oscillation_amplitude(0.2), 0.175, 1e-15);
  EXPECT_EQ(r.oscillation_period(), 0.0);
}

TEST(FlowField, MeasuredRecordOscillationPeriod) {
  // u = sin(2 pi t / 2 + 0.1) sampled every 0.05 s over 10 s: period 2 s.
  std::string csv = "time,u@0.2\n";
  for (int i = 0; i <= 200; ++i) {
    const double t = 0.05 * i;
    csv += std::to_string(t) + "," + std::to_string(std::sin(kPi * t + 0.1)) + "\n";
  }
  const kh::MeasuredRecord r =
      kh::MeasuredRecord::from_text(csv, "rec.csv", 0.5, Eigen::Vector3d::UnitX());
  EXPECT_NEAR(r.oscillation_period(), 2.0, 1e-3);
  EXPECT_NEAR(r.oscillation_amplitude(0.0), 1.0, 2e-3);
}

TEST(FlowField, MeasuredRecordErrorsNameFileLineAndColumn) {
  EXPECT_NE(record_error("t,u@0.1\n0,1\n1,2\n")
                .find("rec.csv:1:1: velocity record: header "
                      "column 1 is 't'; expected 'time'"),
            std::string::npos);
  EXPECT_NE(record_error("time,u@0.1,v@0.2\n").find("rec.csv:1:3:"), std::string::npos);
  EXPECT_NE(record_error("time,u@0.3,u@0.1\n")
                .find("rec.csv:1:3: velocity record: height 0.1 "
                      "is not above"),
            std::string::npos);
  EXPECT_NE(record_error("time,u@0.1\n0,1\n1,abc\n")
                .find("rec.csv:3:2: velocity record: "
                      "velocity 'abc' is not a finite number"),
            std::string::npos);
  EXPECT_NE(record_error("time,u@0.1\n0,1\n0,2\n").find("rec.csv:3:1:"), std::string::npos);
  EXPECT_NE(record_error("time,u@0.1\n0,1,2\n").find("rec.csv:2: velocity record: row has 3"),
            std::string::npos);
  EXPECT_NE(record_error("time,w@0.1\n0,1\n").find("no 'u@HEIGHT' column"), std::string::npos);
  EXPECT_NE(record_error("time,u@0.1\n0,1\n").find("at least two rows"), std::string::npos);
}
