// The coupled stem in waves at the coarse resolution (issue 5): xmlcases/stem_in_waves_short.xml
// (the reference wave H 0.09 m, T 1.4 s, h 0.35 m; the reference stem in a 5 cm envelope,
// dp = 0.025 m, 0.75 m from the paddle) run through the fluid driver, against the wave period and
// an independent reduced-order model of the same stem.
//
// Reference: the Morison model of kelp's hydro/ (reduced order, no particles) for a stem of the
// envelope's diameter D_env with the structural stem's EI and mass per length (E (D/D_env)^4,
// rho_s (D/D_env)^2), in the 2nd-order Stokes wave of the paddle's height and period: what the
// envelope would do if its fluid force were Morison's. Two quantities are insensitive to what
// Morison cannot say about a 2 x 2-particle envelope (its C_D):
// - the sway's first harmonic: buoyancy holds the stem, so it follows the wave's excursion
//   (69 mm for C_D = 1 and 3 alike). The SPH wave reaching the stem is weaker than Stokes' (the
//   flume's decay at this dp, docs/WAVES.md), so the Morison sway is scaled by the ratio of the
//   SPH velocity's first harmonic at z = 0.175 m to Stokes'; band +-20 % (the envelope's square
//   section and the particles' force against Morison's cylinder);
// - the lag of the tip behind the velocity: from a drag-held response (in phase with u) to an
//   inertia-held one (ahead, the force ~ du/dt): within the Morison lags for C_D from 1 to 3
//   (Sarpkaya's range for a cylinder at the envelope's Keulegan-Carpenter number U T / D_env
//   ~ 5), widened by 0.03 T (the two models' wave phases). Measured 15 Dec 2026 (this test,
//   1334 s on one core, window 2.69-5.6 s): sway period 1.3911 s, u 1.3883 s; sway first
//   harmonic 59.7 mm against the scaled Morison 60.0 mm (-0.5 %); the tip 0.041 T ahead of u,
//   in the Morison band -0.091 ... +0.030 T.
// Also: the run completes (no guard, IDA or SPH stop), the tip sways and the flow oscillates at
// the paddle's period (zero-up-crossing periods within 3 %).
// Too long for the default suite (~29 000 particles, 5.6 s: ~22 min on one core, half of it
// the stem's IDA in the last waves): label validation.
#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "casefile/parser.hpp"
#include "hydro/wave_analysis.hpp"
#include "hydro/wave_theory.hpp"
#include "tools/run_driver.hpp"
#include "tools/sph_driver.hpp"

namespace kelp::coupling {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kGroupSpeed = 1.282;  // [m/s] c_g of the reference wave (docs/WAVES.md)
constexpr double kGaugeZ = 0.175;      // [m] the velocity gauge's height (mid-depth)
constexpr double kPeriodTolerance = 0.03;
constexpr double kSwayTolerance = 0.2;         // [-] relative, against the scaled Morison sway
constexpr double kLagMargin = 0.03;            // [T] beyond the Morison band
constexpr double kCdLow = 1.0, kCdHigh = 3.0;  // [-] the envelope's plausible C_D
constexpr double kMorisonEnd = 14.0;           // [s] 10 waves; fitted over the last 5
constexpr double kMorisonFrom = 7.0;           // [s]

// Column `col` (0-based) of a CSV with one header line, as (time, value) pairs.
void read_columns(const std::string& path, int col, std::vector<double>& t,
                  std::vector<double>& y) {
  std::ifstream in(path);
  ASSERT_TRUE(in) << path;
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::string cell;
    std::vector<double> v;
    while (std::getline(s, cell, ','))
      v.push_back(std::stod(cell));
    if (static_cast<int>(v.size()) > col && std::isfinite(v[static_cast<std::size_t>(col)])) {
      t.push_back(v[0]);
      y.push_back(v[static_cast<std::size_t>(col)]);
    }
  }
}

// The phase lag [s] of y's first harmonic behind that of a signal with argument `ref`, in
// [-T/2, T/2): y = |Z| cos(omega t - arg Z) peaks arg Z / omega after t = 0.
double lag_behind(std::complex<double> z, double ref, double period) {
  const double omega = 2.0 * kPi / period;
  double lag = (std::arg(z) - ref) / omega;
  return lag - period * std::floor(lag / period + 0.5);
}

struct MorisonSway {
  double first_harmonic = 0.0;  // [m]
  double lag = 0.0;             // [s] behind u at the base's x (crest there at t = 0)
};

// The envelope-equivalent stem in the Morison model: the same EI and mass per length with the
// envelope's diameter, in the 2nd-order Stokes wave (crest at the base at t = 0, so u's first
// harmonic peaks at t = 0 at every height).
MorisonSway morison_sway(const casefile::CaseSpec& spec, double height, double period, double depth,
                         double cd) {
  const mb::RodSpec& rod = spec.stems.front().rod;
  const double d = rod.section.diameter;
  const double envelope = spec.stems.front().coupling.envelope.value_or(d);
  const double ratio = d / envelope;
  std::ostringstream xml;
  xml.precision(10);
  xml << "<kelp name=\"envelope_morison\">\n"
      << "  <gravity acceleration=\"0 0 -9.81\"/>\n"
      << "  <solver rtol=\"1e-6\" atol=\"1e-6\" max_order=\"2\"/>\n"
      << "  <run mode=\"dynamic\" end_time=\"" << kMorisonEnd << "\" output_interval=\""
      << period / 40 << "\"/>\n"
      << "  <stem name=\"stem\" length=\"" << rod.length << "\" diameter=\"" << envelope
      << "\" youngs_modulus=\"" << rod.youngs_modulus * std::pow(ratio, 4)
      << "\" poisson_ratio=\"0.5\" density=\"" << rod.density * ratio * ratio
      << "\" segments=\"20\" joints=\"hencky\" base=\"0 0 0\" direction=\"0 0 1\"/>\n"
      << "  <hydrodynamics model=\"morison\" fluid_density=\"1000\" drag=\"constant\" cd=\"" << cd
      << "\" cf=\"0\" ca=\"1\">\n"
      << "    <waves theory=\"stokes2\" height=\"" << height << "\" period=\"" << period
      << "\" depth=\"" << depth << "\" phase_at=\"0\" phase=\"0\"/>\n"
      << "  </hydrodynamics>\n</kelp>\n";
  const casefile::CaseSpec morison = casefile::parse_case_string(xml.str(), "envelope_morison.xml");
  app::RunOptions options;
  options.output_dir = (std::filesystem::temp_directory_path() /
                        ("kelp_test_envelope_morison_" + std::to_string(cd)))
                           .string();
  std::filesystem::remove_all(options.output_dir);
  const app::RunSummary run = app::run_case(morison, options);
  EXPECT_EQ(run.status, app::RunStatus::Completed) << run.diagnosis;
  std::vector<double> t, x;
  read_columns(options.output_dir + "/stem_tip.csv", 1, t, x);
  const auto z = hydro::harmonic_fit(t, x, 2.0 * kPi / period, 2, kMorisonFrom, kMorisonEnd);
  return {std::abs(z[1]), lag_behind(z[1], 0.0, period)};
}

TEST(StemInWavesValidation, TipSwaysAtTheWavePeriodAsTheEnvelopesMorisonModel) {
  const std::string dir =
      (std::filesystem::temp_directory_path() / "kelp_test_stem_in_waves").string();
  std::filesystem::remove_all(dir);
  const casefile::CaseSpec spec =
      casefile::parse_case_file(std::string(KELP_SOURCE_DIR) + "/xmlcases/stem_in_waves_short.xml");
  ASSERT_TRUE(spec.fluid && spec.fluid->wavemaker);
  const sph::WavemakerSceneSpec& paddle = *spec.fluid->wavemaker;
  const double period = paddle.period;
  const double depth = paddle.depth.value_or(spec.fluid->h_swl.value_or(0.0));
  ASSERT_GT(depth, 0.0);
  const double stem_x = spec.stems.front().rod.base.x() - paddle.x;

  app::RunOptions options;
  options.output_dir = dir;
  const app::RunSummary run = app::run_fluid_case(spec, options);
  ASSERT_EQ(run.status, app::RunStatus::Completed) << run.diagnosis;

  std::vector<double> t_tip, x_tip, t_u, u;
  read_columns(dir + "/stem_tip.csv", 1, t_tip, x_tip);
  read_columns(dir + "/gauge_u_stem_z0175.csv", 1, t_u, u);
  // From the ramp's end plus the travel of the wave front to the stem and half a period.
  const double t0 = paddle.ramp_periods * period + stem_x / kGroupSpeed + 0.5 * period;
  const double t1 = spec.run.end_time;
  const double omega = 2.0 * kPi / period;
  const hydro::CrossingStats sway = hydro::zero_crossing_stats(t_tip, x_tip, t0, t1);
  const hydro::CrossingStats flow = hydro::zero_crossing_stats(t_u, u, t0, t1);
  const auto zx = hydro::harmonic_fit(t_tip, x_tip, omega, 2, t0, t1);
  const auto zu = hydro::harmonic_fit(t_u, u, omega, 2, t0, t1);
  const double lag = lag_behind(zx[1], std::arg(zu[1]), period);

  const hydro::StokesWave stokes(paddle.height, period, depth);
  const double wave_ratio = std::abs(zu[1]) / stokes.u_amplitude(kGaugeZ);
  const MorisonSway low = morison_sway(spec, paddle.height, period, depth, kCdLow);
  const MorisonSway high = morison_sway(spec, paddle.height, period, depth, kCdHigh);
  const double expected_sway = 0.5 * (low.first_harmonic + high.first_harmonic) * wave_ratio;
  std::printf(
      "window [%.2f, %.2f] s: tip sway %d waves, period %.4f s, first harmonic %.4g m (Morison "
      "%.4g / %.4g m at C_D %g / %g, x u1 ratio %.3f: %.4g m, %+.1f %%); u: %d waves, period "
      "%.4f s, first harmonic %.4g m/s (Stokes %.4g); tip lags u by %.4f T (Morison %.4f ... "
      "%.4f T); wall %.0f s\n",
      t0, t1, sway.waves, sway.period, std::abs(zx[1]), low.first_harmonic, high.first_harmonic,
      kCdLow, kCdHigh, wave_ratio, expected_sway,
      100 * (std::abs(zx[1]) - expected_sway) / expected_sway, flow.waves, flow.period,
      std::abs(zu[1]), stokes.u_amplitude(kGaugeZ), lag / period, low.lag / period,
      high.lag / period, run.wall_seconds);
  // The window holds 2.1 periods: one complete zero-up-crossing wave (two would need the first
  // crossing within 0.1 T of its start); the harmonic fits use the whole window.
  ASSERT_GE(sway.waves, 1);
  ASSERT_GE(flow.waves, 1);
  EXPECT_NEAR(sway.period, period, kPeriodTolerance * period);
  EXPECT_NEAR(flow.period, period, kPeriodTolerance * period);
  EXPECT_NEAR(std::abs(zx[1]), expected_sway, kSwayTolerance * expected_sway);
  EXPECT_GE(lag, std::min(low.lag, high.lag) - kLagMargin * period);
  EXPECT_LE(lag, std::max(low.lag, high.lag) + kLagMargin * period);
}

}  // namespace
}  // namespace kelp::coupling
