// The Morison cases through the whole pipeline (case file -> run driver -> output):
// static reconfiguration in a current against the shooting elastica over Ca = 0.1 ... 1000,
// the effective-length scaling of Luhar & Nepf (2011), buoyancy only (upright buoyant stem,
// tilted dense stem settling to the elastica under its submerged weight), and the 10-wave
// Morison wave case.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

#include "app/stem_run.hpp"
#include "casefile/parser.hpp"
#include "elastica.hpp"

namespace kc = kelp::casefile;
namespace ka = kelp::app;
namespace kt = kelp::test;

namespace {

constexpr double kPi = 3.14159265358979323846;
// The reference stem.
constexpr double kL = 0.25, kD = 0.01, kE = 0.82e6, kRhoS = 290.0;
constexpr double kRho = 1000.0, kG = 9.81, kCd = 1.95;
const double kA = kPi * kD * kD / 4.0;
const double kEI = kE * kPi * std::pow(kD, 4) / 64.0;

std::string source(const std::string& rel) {
  return std::string(KELP_SOURCE_DIR) + "/" + rel;
}

std::string out_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("kelp_test_hydro_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(dir);
  return dir.string();
}

ka::RunSummary run(const kc::CaseSpec& spec, const std::string& name) {
  ka::RunOptions o;
  o.output_dir = out_dir(name);
  struct Cleanup {  // the summary is all these tests need; the output goes
    std::string dir;
    ~Cleanup() { std::filesystem::remove_all(dir); }
  } cleanup{o.output_dir};
  return ka::run_case(spec, o);
}

std::string real(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

// Cauchy number Ca = rho C_D D U^2 L^3 / (2 EI) -> current speed U.
double speed_for_cauchy(double ca) {
  return std::sqrt(2.0 * kEI * ca / (kRho * kCd * kD * kL * kL * kL));
}

// Flow-normal drag per length for an upright stem in a current U along +x:
// q(theta) = q0 cos^2(theta) along the normal (cos(theta), -sin(theta)); plus a vertical
// dead load per length fz (net buoyancy > 0 up).
kt::LoadOfAngle drag_load(double q0, double fz) {
  return [q0, fz](double th) {
    const double c = std::cos(th);
    return std::array<double, 2>{q0 * c * c * c, -q0 * c * c * std::sin(th) + fz};
  };
}

struct SweepPoint {
  double ca, tip_error, le_chain, le_ref;
};

}  // namespace

// Pure Cauchy sweep: constant C_D = 1.95, no skin friction, no weight and no buoyancy
// (gravity set to zero), N = 40; tip within 1 % of L of the shooting elastica.
TEST(MorisonCases, ReconfigurationInCurrentMatchesElasticaOverCauchyRange) {
  const std::vector<double> cauchy = {0.1, 1.0, 10.0, 100.0, 300.0, 1000.0};
  std::vector<SweepPoint> points;
  for (double ca : cauchy) {
    const double U = speed_for_cauchy(ca);
    const kc::CaseSpec spec = kc::parse_case_file(
        source("xmlcases/stem_in_current.xml"),
        {"gravity.acceleration=0 0 0", "hydrodynamics.current.speed=" + real(U)});
    ASSERT_EQ(spec.stems[0].rod.segments, 40);
    const ka::RunSummary s = run(spec, "sweep");
    ASSERT_EQ(s.status, ka::RunStatus::Completed) << "Ca " << ca << ": " << s.diagnosis;
    ASSERT_TRUE(s.static_converged);
    const double q0 = 0.5 * kRho * kCd * kD * U * U;
    const kt::Elastica ref = kt::solve_elastica(kL, kEI, 0.0, drag_load(q0, 0.0), 0.0, kPi / 2);
    ASSERT_LT(ref.clamp_angle_error, 1e-9);
    const Eigen::Vector3d tip = s.stems[0].tip;
    const double err = std::hypot(tip.x() - ref.tip_x, tip.z() - ref.tip_z) / kL;
    // The clamp's horizontal reaction balances the drag: l_e = F_x / (1/2 rho C_D D U^2).
    points.push_back({ca, err, -s.stems[0].base_reaction.x() / q0, ref.load_x / q0});
    std::printf(
        "  Ca %8.1f  U %.4f m/s  tip chain (%.6f, %.6f)  elastica (%.6f, %.6f)  "
        "error %.2e L  l_e/L chain %.4f elastica %.4f\n",
        ca, U, tip.x(), tip.z(), ref.tip_x, ref.tip_z, err, points.back().le_chain / kL,
        points.back().le_ref / kL);
    EXPECT_LT(err, 0.01) << "Ca " << ca;
    EXPECT_NEAR(tip.y(), 0.0, 1e-12);
  }
  // Effective length: Luhar & Nepf (2011) l_e / L ~ Ca^(-1/3) at large Ca (their fit
  // 1 - (1 - 0.9 Ca^(-1/3)) / (1 + 8 Ca^(-3/2)) gives -0.347 over Ca = 100 ... 1000).
  // Least-squares exponent of the chain's l_e over Ca >= 100: within 0.05 of -1/3.
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (const SweepPoint& p : points) {
    EXPECT_NEAR(p.le_chain, p.le_ref, 0.01 * kL) << "Ca " << p.ca;
    if (p.ca < 100.0)
      continue;
    const double x = std::log(p.ca), y = std::log(p.le_chain / kL);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    ++n;
  }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  std::printf("  effective length exponent (Ca 100-1000): %.4f (Ca^-1/3 scaling: -0.3333)\n",
              slope);
  EXPECT_NEAR(slope, -1.0 / 3.0, 0.05);
}

// The shipped case as it is: drag plus the net buoyancy (rho - rho_s) A g of the stem.
TEST(MorisonCases, ShippedCurrentCaseWithBuoyancyMatchesElastica) {
  const kc::CaseSpec spec = kc::parse_case_file(source("xmlcases/stem_in_current.xml"));
  ASSERT_TRUE(spec.hydrodynamics && spec.hydrodynamics->current);
  const double U = spec.hydrodynamics->current->speed;
  const ka::RunSummary s = run(spec, "current");
  ASSERT_EQ(s.status, ka::RunStatus::Completed) << s.diagnosis;
  const double q0 = 0.5 * kRho * kCd * kD * U * U;
  const double net_buoyancy = (kRho - kRhoS) * kA * kG;
  const kt::Elastica ref =
      kt::solve_elastica(kL, kEI, 0.0, drag_load(q0, net_buoyancy), 0.0, kPi / 2);
  const Eigen::Vector3d tip = s.stems[0].tip;
  const double err = std::hypot(tip.x() - ref.tip_x, tip.z() - ref.tip_z) / kL;
  std::printf("  shipped current case: tip (%.6f, %.6f), elastica (%.6f, %.6f), error %.2e L\n",
              tip.x(), tip.z(), ref.tip_x, ref.tip_z, err);
  EXPECT_LT(err, 0.01);
  // Clamp reaction balances drag and net buoyancy (conservation of momentum at rest).
  EXPECT_NEAR(s.stems[0].base_reaction.x(), -ref.load_x, 1e-3 * q0 * kL);
  EXPECT_NEAR(s.stems[0].base_reaction.z(), -ref.load_z, 1e-3 * net_buoyancy * kL);
}

namespace {
// A still-water scene (current of speed 0) with one stem; `stem_extra` adds stem attributes.
std::string still_water_case(double density, double depth, const std::string& direction,
                             const std::string& base, const std::string& extra) {
  return R"(<kelp name="still">
  <gravity acceleration="0 0 -9.81"/>
  <solver rtol="1e-8" atol="1e-10"/>
  <run mode="static" end_time="60" output_interval="0.05" tolerance="1e-8"/>
  <stem name="stem" length="0.25" diameter="0.01" youngs_modulus="0.82e6" poisson_ratio="0.5"
        density=")" +
         real(density) + R"(" segments="40" base=")" + base + R"(" direction=")" + direction +
         R"(">)" + extra + R"(</stem>
  <hydrodynamics model="morison" drag="constant" cd="1.2" cf="0.01" ca="1">
    <current depth=")" +
         real(depth) + R"(" speed="0"/>
  </hydrodynamics>
</kelp>
)";
}
}  // namespace

// Buoyant stem (290 kg/m^3) upright in still water, perturbed with a first-mode velocity:
// it returns upright; the clamp holds the net buoyancy, which with the top 0.05 m above
// the surface (depth 0.2 m) is (rho A 0.2 - rho_s A 0.25) g (Archimedes on the submerged
// part only).
TEST(MorisonCases, BuoyantStemStandsUprightWithArchimedesReaction) {
  for (double depth : {0.5, 0.2}) {
    const kc::CaseSpec spec = kc::parse_case_string(
        still_water_case(
            kRhoS, depth, "0 0 1", "0 0 0",
            R"(<initial_velocity shape="first_mode" tip_speed="0.05" direction="1 0 0"/>)"),
        "still.xml");
    const ka::RunSummary s = run(spec, "upright");
    ASSERT_EQ(s.status, ka::RunStatus::Completed) << s.diagnosis;
    const double submerged = std::min(depth, kL);
    const double net = (kRho * kA * submerged - kRhoS * kA * kL) * kG;
    std::printf(
        "  upright, depth %.2f: tip (%.3e, %.3e, %.8f), base Fz %.8f N, Archimedes %.8f N\n", depth,
        s.stems[0].tip.x(), s.stems[0].tip.y(), s.stems[0].tip.z(), s.stems[0].base_reaction.z(),
        -net);
    EXPECT_NEAR(s.stems[0].tip.x(), 0.0, 1e-6 * kL);
    EXPECT_NEAR(s.stems[0].tip.z(), kL, 1e-6 * kL);
    EXPECT_NEAR(s.stems[0].base_reaction.z(), -net, 1e-6 * std::abs(net));
  }
}

// A stem denser than water (1100 kg/m^3), clamped 30 degrees from the vertical, released
// straight in still water: it settles to the elastica under its submerged weight
// (rho_s - rho) A g per length (qL^3/EI = 3.0).
TEST(MorisonCases, DenseTiltedStemSettlesToSubmergedWeightElastica) {
  const double rho_s = 1100.0, theta0 = kPi / 6.0;
  const std::string dir = real(std::sin(theta0)) + " 0 " + real(std::cos(theta0));
  const kc::CaseSpec spec =
      kc::parse_case_string(still_water_case(rho_s, 1.0, dir, "0 0 0.3", ""), "still.xml");
  const ka::RunSummary s = run(spec, "dense");
  ASSERT_EQ(s.status, ka::RunStatus::Completed) << s.diagnosis;
  const double w = (rho_s - kRho) * kA * kG;
  const kt::LoadOfAngle weight = [w](double) { return std::array<double, 2>{0.0, -w}; };
  const kt::Elastica ref = kt::solve_elastica(kL, kEI, theta0, weight, theta0, kPi);
  const Eigen::Vector3d tip = s.stems[0].tip - Eigen::Vector3d(0, 0, 0.3);
  const double err = std::hypot(tip.x() - ref.tip_x, tip.z() - ref.tip_z) / kL;
  std::printf("  dense tilted stem: tip (%.6f, %.6f), elastica (%.6f, %.6f), error %.2e L\n",
              tip.x(), tip.z(), ref.tip_x, ref.tip_z, err);
  EXPECT_LT(err, 0.01);
  EXPECT_NEAR(s.stems[0].base_reaction.z(), w * kL, 1e-6 * w * kL);
}

namespace {
struct TipRow {
  double t, x, z;
};
std::vector<TipRow> read_tip_csv(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  std::vector<TipRow> rows;
  while (std::getline(in, line)) {
    TipRow r{};
    double y = 0.0;
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf", &r.t, &r.x, &y, &r.z) == 4)
      rows.push_back(r);
  }
  return rows;
}
}  // namespace

// The 10-wave Morison wave case as shipped: completes, writes the standard output (results.h5,
// the tip CSV with one row per frame) and, once the start-up has passed, sways periodically
// at the wave period (zero up-crossings of the tip sway over waves 6-10 within 1 % of T; the
// sway amplitude of the last two waves within 1 % of each other).
TEST(MorisonCases, WaveCaseRunsTenPeriodicWaves) {
  const kc::CaseSpec spec = kc::parse_case_file(source("xmlcases/stem_in_waves_morison.xml"));
  ASSERT_TRUE(spec.hydrodynamics && spec.hydrodynamics->waves);
  const double T = spec.hydrodynamics->waves->period;
  const auto cpu0 = std::clock();
  ka::RunOptions o;
  o.output_dir = out_dir("waves");
  const ka::RunSummary s = ka::run_case(spec, o);
  const double cpu = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  ASSERT_EQ(s.status, ka::RunStatus::Completed) << s.diagnosis;
  EXPECT_TRUE(std::filesystem::exists(o.output_dir + "/results.h5"));
  const std::vector<TipRow> rows = read_tip_csv(o.output_dir + "/stem_tip.csv");
  ASSERT_EQ(static_cast<int>(rows.size()), s.frames);
  double mean = 0.0;
  int count = 0;
  for (const TipRow& r : rows) {
    if (r.t >= 5 * T - 1e-9) {
      mean += r.x;
      ++count;
    }
  }
  mean /= count;
  std::vector<double> ups;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const double a = rows[i - 1].x - mean, b = rows[i].x - mean;
    if (rows[i - 1].t >= 5 * T - 1e-9 && a < 0.0 && b >= 0.0) {
      ups.push_back(rows[i - 1].t + (rows[i].t - rows[i - 1].t) * (-a) / (b - a));
    }
  }
  ASSERT_GE(ups.size(), 4u);
  const double period = (ups.back() - ups.front()) / static_cast<double>(ups.size() - 1);
  auto amplitude = [&](double t0, double t1) {
    double lo = 1e9, hi = -1e9;
    for (const TipRow& r : rows) {
      if (r.t >= t0 - 1e-9 && r.t <= t1 + 1e-9) {
        lo = std::min(lo, r.x);
        hi = std::max(hi, r.x);
      }
    }
    return 0.5 * (hi - lo);
  };
  const double a9 = amplitude(8 * T, 9 * T), a10 = amplitude(9 * T, 10 * T);
  std::printf(
      "  wave case: %d frames, CPU %.2f s, wall %.2f s, %ld IDA steps; sway period %.4f s "
      "(T %.2f), tip sway amplitude wave 9 %.5f m, wave 10 %.5f m, mean tip x %.5f m\n",
      s.frames, cpu, s.wall_seconds, s.stems[0].ida_steps, period, T, a9, a10, mean);
  EXPECT_NEAR(period, T, 0.01 * T);
  EXPECT_NEAR(a10, a9, 0.01 * a9);
  std::filesystem::remove_all(o.output_dir);
}

// A measured record of a steady uniform 0.1 m/s flow (two heights, linear in time) drives the
// stem to the same equilibrium as the <current> of the shipped case; a record that does not
// cover the run, or a missing file, is a case error naming the file and the line.
TEST(MorisonCases, VelocityRecordMatchesEquivalentCurrent) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("kelp_test_hydro_" + std::to_string(::getpid()) + "_record_input");
  std::filesystem::create_directories(dir);
  {
    std::ofstream csv(dir / "flow.csv");
    csv << "time,u@0.0,u@0.5\n0,0.1,0.1\n100,0.1,0.1\n";
  }
  std::ifstream in(source("xmlcases/stem_in_current.xml"));
  std::stringstream text;
  text << in.rdbuf();
  std::string xml = text.str();
  const std::string current =
      R"(<current depth="0.5" speed="0.1" direction="1 0 0" profile="uniform"/>)";
  const std::size_t at = xml.find(current);
  ASSERT_NE(at, std::string::npos);
  xml.replace(at, current.size(), R"(<velocity_record file="flow.csv" depth="0.5"/>)");
  const std::string case_path = (dir / "record.xml").string();
  const kc::CaseSpec by_record = kc::parse_case_string(xml, case_path);
  const kc::CaseSpec by_current = kc::parse_case_file(source("xmlcases/stem_in_current.xml"));
  const ka::RunSummary a = run(by_record, "record");
  const ka::RunSummary b = run(by_current, "record_current");
  ASSERT_EQ(a.status, ka::RunStatus::Completed) << a.diagnosis;
  ASSERT_EQ(b.status, ka::RunStatus::Completed) << b.diagnosis;
  EXPECT_NEAR((a.stems[0].tip - b.stems[0].tip).norm(), 0.0, 1e-9);

  kc::CaseSpec too_long = by_record;
  too_long.run.end_time = 200.0;
  try {
    run(too_long, "record_short");
    ADD_FAILURE() << "no error for a record shorter than the run";
  } catch (const kc::CaseError& e) {
    EXPECT_NE(
        std::string(e.what()).find(case_path + ":26: <velocity_record>: file 'flow.csv' "
                                               "covers t = 0 to 100 s; the run needs 0 to 200 s"),
        std::string::npos)
        << e.what();
  }
  std::filesystem::remove(dir / "flow.csv");
  const kc::CaseSpec missing = by_record;
  try {
    run(missing, "record_missing");
    ADD_FAILURE() << "no error for a missing record";
  } catch (const kc::CaseError& e) {
    EXPECT_NE(std::string(e.what()).find("flow.csv: velocity record: cannot open the file"),
              std::string::npos)
        << e.what();
  }
  std::filesystem::remove_all(dir);
}
