// `kelp waves CASE.xml RUN_DIR`: the regular wave a flume run measured at its gauges, against the
// wave its paddle was set to make (second-order Stokes theory, hydro/wave_theory.hpp). Reads the
// run's gauge CSVs (gauge_<name>.csv) and the case (the same --set overrides as the run) for
// the wave, the gauges' positions and the paddle; analyses with hydro/wave_analysis.hpp as the
// flume tests do (docs/WAVES.md): per elevation gauge the zero-up-crossing height, period, crest
// and trough and the first two harmonics; per velocity gauge the first harmonic of u; the
// incident and reflected waves of a gauge pair (Goda & Suzuki); the decay along the flume.
#pragma once

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "casefile/case_spec.hpp"
#include "hydro/wave_analysis.hpp"
#include "hydro/wave_theory.hpp"

namespace kelp::app {

struct WaveReportOptions {
  int waves = 5;  // waves analysed per gauge (fewer if the record is shorter)
  // The gauge pair for the reflection split; absent: the two elevation gauges whose spacing is
  // nearest a quarter wavelength (Goda & Suzuki's optimum).
  std::optional<std::pair<std::string, std::string>> pair;
};

// The analysis window at a gauge x from the paddle: the ramped front has passed, travelling at
// the group velocity, plus one period: t0 = ramp + x / c_g + T. Statistics over
// [t0, t0 + (n + 1) T] (which holds n complete zero-up-crossing waves), harmonics over exactly
// n periods from t0.
struct ElevationResult {
  std::string gauge;
  double x = 0;   // distance from the paddle's rest face [m]
  double t0 = 0;  // window start [s]
  int waves = 0;  // complete waves found (0: the record ends before the window)
  double height = 0, period = 0, crest = 0, trough = 0;  // [m], [s]
  double first = 0, second = 0;  // |Z1|, |Z2|: first and second harmonic amplitudes [m]
};
struct VelocityResult {
  std::string gauge;
  double x = 0, z = 0;  // from the paddle; above the bed [m]
  double t0 = 0;
  int waves = 0;
  double first = 0;       // first-harmonic amplitude of u [m/s]
  double half_range = 0;  // mean (max - min) / 2 of u per wave [m/s]
  double stokes = 0;      // the target wave's u amplitude at z [m/s]
};
struct ReflectionResult {
  std::string first, second;           // gauges
  double spacing = 0;                  // [m]
  double incident = 0, reflected = 0;  // first-harmonic amplitudes [m]
  double coefficient() const { return reflected / incident; }
};
struct WaveReport {
  hydro::StokesWave target;
  double paddle_x = 0, ramp_time = 0, group_velocity = 0;
  std::vector<ElevationResult> elevation;  // in the case's gauge order
  std::vector<VelocityResult> velocity;
  std::optional<ReflectionResult> reflection;
  std::vector<std::string> notes;  // gauges skipped and why
};

// Throws casefile::CaseError (no fluid, no regular wavemaker, no elevation gauge) or
// std::runtime_error (a gauge CSV missing or malformed: the file, the line).
WaveReport analyse_wave_run(const casefile::CaseSpec& spec, const std::string& run_dir,
                            const WaveReportOptions& options);
// The report as a table: measured, target and error for each figure.
void print_wave_report(const WaveReport& report, std::ostream& out);

// `kelp waves` on a wave-window run (<wave_window>, docs/WAVES.md "Wave window"): every gauge
// against the target wave sampled at the gauge's own times, over `waves` periods from
// `skip_periods` after t = 0 (the window starts from the wave's field, no ramp to wait for):
// first-harmonic amplitude and phase, second harmonic, mean level and its drift.
struct WindowGaugeResult {
  std::string gauge;
  bool elevation = true;  // false: horizontal velocity u
  double x = 0, z = 0;    // [m]; z above the bed (velocity)
  int periods = 0;        // periods fitted (0: the record is too short)
  hydro::HarmonicComparison fit;
};
struct WindowReport {
  hydro::StokesWave target;
  std::string order;  // "2nd-order Stokes" or "linear"
  double t0 = 0, t1 = 0;
  std::vector<WindowGaugeResult> gauges;
  std::vector<std::string> notes;
};
struct WindowReportOptions {
  int waves = 8;            // periods fitted
  double skip_periods = 1;  // periods skipped after t = 0
};
WindowReport analyse_window_run(const casefile::CaseSpec& spec, const std::string& run_dir,
                                const WindowReportOptions& options);
void print_window_report(const WindowReport& report, std::ostream& out);

}  // namespace kelp::app
