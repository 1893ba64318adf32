// Unit tests of kelp sweep's combinations and metric extractors (tools/sweep.hpp,
// tools/sweep_metrics.hpp) on synthetic run files with known answers: sway, fluid force from a
// coupling CSV, wave height and period at a gauge over the last K periods, RMSE/MAE against a
// reference, the analytical references of the cantilever cases, and the plan's errors.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <string>

#include <gtest/gtest.h>

#include "casefile/parser.hpp"
#include "tools/sweep.hpp"
#include "tools/sweep_metrics.hpp"

namespace ka = kelp::app;

namespace {

constexpr double kPi = 3.14159265358979323846;

class TempDir {
 public:
  TempDir()
      : path_((std::filesystem::temp_directory_path() /
               ("kelp_test_sweep_" + std::to_string(::getpid())))
                  .string()) {
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// Writes time_s plus columns f_k(t) at t = i dt, i = 0..n.
template <class F>
void write_series(const std::string& path, const std::string& header, int n, double dt, F f) {
  std::ofstream out(path);
  out << std::setprecision(17) << header << "\n";
  for (int i = 0; i <= n; ++i)
    out << i * dt << "," << f(i * dt) << "\n";
}

std::string cantilever(const std::string& run, const std::string& stem_extra,
                       const std::string& scene_extra = "") {
  return R"(<kelp name="c">)" + scene_extra + R"(
  <solver rtol="1e-6" atol="1e-9"/>
  )" + run +
         R"(
  <stem name="s" length="0.25" diameter="0.01" youngs_modulus="0.82e6" poisson_ratio="0.5"
        density="290" segments="10" base="0 0 0" direction="1 0 0">)" +
         stem_extra + R"(</stem>
</kelp>)";
}

}  // namespace

TEST(SweepRuns, ProductVariesTheLastKeyFastestAndZipPairs) {
  ka::SweepOptions o;
  o.vary = {{"a", {"1", "2"}}, {"b.c", {"x", "y y", "z"}}};
  const std::vector<ka::SweepRun> runs = ka::sweep_runs(o);
  ASSERT_EQ(runs.size(), 6u);
  EXPECT_EQ(runs[0].name, "a=1,b.c=x");
  EXPECT_EQ(runs[1].name, "a=1,b.c=y_y");  // the space is not kept in the directory name
  EXPECT_EQ(runs[1].sets, (std::vector<std::string>{"a=1", "b.c=y y"}));
  EXPECT_EQ(runs[5].values, (std::vector<std::string>{"2", "z"}));
  o.zip = true;
  EXPECT_THROW(ka::sweep_runs(o), std::invalid_argument);
  o.vary[0].second.push_back("3");
  const std::vector<ka::SweepRun> zipped = ka::sweep_runs(o);
  ASSERT_EQ(zipped.size(), 3u);
  EXPECT_EQ(zipped[2].name, "a=3,b.c=z");
}

TEST(SweepMetrics, SwayForceWavesAndRmseOverTheLastPeriods) {
  TempDir dir;
  const double T = 1.4, dt = T / 40, A = 0.05, c = 0.02, F = 0.07, H = 0.09, shift = 0.003;
  const int n = 400;  // 10 periods
  // The tip sways about c; for t < 4 T it sways with twice the amplitude, which the window of
  // the last 2 periods must leave out.
  auto x = [&](double t) { return c + (t < 4 * T ? 2 * A : A) * std::sin(2 * kPi * t / T); };
  {
    std::ofstream out(dir.path() + "/s_tip.csv");
    out << std::setprecision(17) << "time_s,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s\n";
    for (int i = 0; i <= n; ++i)
      out << i * dt << "," << x(i * dt) << ",0,0.25,0,0,0\n";
  }
  write_series(dir.path() + "/s_coupling.csv", "time_s,Fx_N", n, dt,
               [&](double t) { return (t < 4 * T ? 3 * F : F) * std::cos(2 * kPi * t / T); });
  write_series(dir.path() + "/gauge_g.csv", "time_s,surface_z_m", n, dt,
               [&](double t) { return 0.35 + 0.5 * H * std::cos(2 * kPi * t / T); });

  ka::MetricPlan plan;
  plan.extractors = {"sway", "force", "waves", "rmse"};
  plan.stem = "s";
  plan.gauge = "g";
  plan.rmse_column = "x_m";
  plan.window_period = T;
  plan.periods = 2;
  EXPECT_EQ(plan.columns(), (std::vector<std::string>{"tip_xmax_m", "tip_xmin_m", "tip_dx_range_m",
                                                      "fx_max_N", "fx_min_N", "wave_height_m",
                                                      "wave_period_s", "rmse_x_m", "mae_x_m"}));
  ka::ReferenceSeries ref;
  for (int i = 0; i <= n / 2; ++i) {  // the first half of the record, offset by `shift`
    ref.t.push_back(i * dt);
    ref.y.push_back(x(i * dt) - shift);
  }
  const std::vector<double> m = ka::compute_metrics(plan, dir.path(), &ref);
  ASSERT_EQ(m.size(), 9u);
  EXPECT_NEAR(m[0], c + A, 1e-12);  // the samples hit the crests and troughs
  EXPECT_NEAR(m[1], c - A, 1e-12);
  EXPECT_NEAR(m[2], 2 * A, 1e-12);
  EXPECT_NEAR(m[3], F, 1e-12);
  EXPECT_NEAR(m[4], -F, 1e-12);
  EXPECT_NEAR(m[5], H, 1e-12);
  EXPECT_NEAR(m[6], T, 1e-9);
  EXPECT_NEAR(m[7], shift, 1e-12);  // on the run's samples inside the reference's record
  EXPECT_NEAR(m[8], shift, 1e-12);
  // without a reference, and from a directory without files: NaN, never an exception
  EXPECT_TRUE(std::isnan(ka::compute_metrics(plan, dir.path(), nullptr)[7]));
  for (double v : ka::compute_metrics(plan, dir.path() + "/missing", &ref))
    EXPECT_TRUE(std::isnan(v));
}

TEST(SweepMetrics, RmseMaeInterpolatesTheReference) {
  ka::ReferenceSeries ref{"r", {0.0, 1.0, 2.0}, {0.0, 1.0, 0.0}};
  // run samples at 0.5, 1.5 (reference 0.5, 0.5) and 3 (outside: left out)
  const auto [rmse, mae] = ka::rmse_mae({0.5, 1.5, 3.0}, {1.5, 0.0, 99.0}, ref);
  EXPECT_NEAR(rmse, std::sqrt((1.0 + 0.25) / 2), 1e-15);
  EXPECT_NEAR(mae, (1.0 + 0.5) / 2, 1e-15);
}

TEST(SweepMetrics, TornLastRowOfACsvIsDropped) {
  TempDir dir;
  {
    std::ofstream out(dir.path() + "/t.csv");
    out << "time_s,x_m\n0,1\n1,2\n2,";
  }
  const ka::CsvTable tab = ka::read_csv_table(dir.path() + "/t.csv");
  ASSERT_NE(tab.find("x_m"), nullptr);
  EXPECT_EQ(*tab.find("x_m"), (std::vector<double>{1, 2}));
  {
    std::ofstream out(dir.path() + "/bad.csv");
    out << "time_s,x_m\n0,abc\n1,2\n";
  }
  EXPECT_THROW(ka::read_csv_table(dir.path() + "/bad.csv"), std::runtime_error);
}

TEST(SweepMetrics, AnalyticalReferencesOfTheCantilever) {
  const double L = 0.25, D = 0.01, E = 0.82e6, rho = 290, q = 0.002, P = 1e-4;
  const double EI = E * kPi * std::pow(D, 4) / 64, A = kPi * D * D / 4;
  const std::string stat =
      R"(<run mode="static" end_time="60" output_interval="0.05" tolerance="1e-10"/>)";
  const std::string dyn = R"(<run mode="dynamic" end_time="4" output_interval="0.005"/>)";
  auto plan = [](const std::string& xml, const std::vector<std::string>& metrics = {}) {
    return ka::plan_metrics(kelp::casefile::parse_case_string(xml, "case.xml"), metrics, 5);
  };
  const ka::MetricPlan s = plan(cantilever(
      stat, R"(<line_load q="0.002" direction="0 0 -1"/><tip_load force="0 0 -1e-4"/>)"));
  ASSERT_TRUE(s.static_reference.has_value());
  EXPECT_NEAR(*s.static_reference, q * std::pow(L, 4) / (8 * EI) + P * std::pow(L, 3) / (3 * EI),
              1e-15);
  EXPECT_EQ(s.extractors, (std::vector<std::string>{"tip", "static_error", "rmse"}));
  EXPECT_EQ(s.rmse_column, "z_m");

  const ka::MetricPlan d = plan(cantilever(
      dyn, R"(<initial_velocity shape="first_mode" tip_speed="0.01" direction="0 0 1"/>)"));
  ASSERT_TRUE(d.period_reference.has_value());
  const double omega1 =
      std::pow(1.8751040687119611, 2) * std::sqrt(EI / (rho * A * std::pow(L, 4)));
  EXPECT_NEAR(*d.period_reference, 2 * kPi / omega1, 1e-12);
  EXPECT_EQ(d.extractors, (std::vector<std::string>{"tip", "period", "rmse"}));

  // gravity: no analytical reference, so static_error is refused; unknown names too
  const std::string heavy =
      cantilever(stat, R"(<line_load q="0.002"/>)", R"(<gravity acceleration="0 0 -9.81"/>)");
  EXPECT_FALSE(plan(heavy).static_reference.has_value());
  EXPECT_THROW(plan(heavy, {"static_error"}), std::invalid_argument);
  EXPECT_THROW(plan(heavy, {"speed"}), std::invalid_argument);
  EXPECT_THROW(plan(heavy, {"waves"}), std::invalid_argument);  // no gauge
  EXPECT_EQ(plan(heavy, {"rmse:y_m"}).columns(), (std::vector<std::string>{"rmse_y_m", "mae_y_m"}));
}
