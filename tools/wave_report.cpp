// `kelp waves`: a flume run's gauges against the target regular wave (tools/wave_report.hpp).
#include "tools/wave_report.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "casefile/parser.hpp"
#include "casefile/schema.hpp"
#include "hydro/wave_analysis.hpp"
#include "sph/wave_window.hpp"

namespace kelp::app {

namespace {

// One gauge CSV: the time column and one value column, by header name.
struct Series {
  std::vector<double> t, value;
};

Series read_gauge_column(const std::string& path, const std::string& column) {
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error(path + ": cannot open (was the run's output directory given?)");
  std::string line;
  if (!std::getline(in, line))
    throw std::runtime_error(path + ":1: empty file, expected a header line");
  std::vector<std::string> header;
  {
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ','))
      header.push_back(cell);
  }
  const auto col = std::find(header.begin(), header.end(), column);
  if (header.empty() || header[0] != "time_s" || col == header.end()) {
    throw std::runtime_error(path + ":1: header '" + line + "' has no time_s first and " + column +
                             " column");
  }
  const auto want = static_cast<std::size_t>(col - header.begin());
  Series s;
  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty())
      continue;
    std::stringstream ss(line);
    std::string cell;
    std::size_t i = 0;
    double t = std::numeric_limits<double>::quiet_NaN(), v = t;
    while (std::getline(ss, cell, ',')) {
      char* end = nullptr;
      const double x = std::strtod(cell.c_str(), &end);
      if (cell.empty() || *end != '\0') {
        throw std::runtime_error(path + ":" + std::to_string(number) + ": '" + cell +
                                 "' is not a number");
      }
      if (i == 0)
        t = x;
      if (i == want)
        v = x;
      ++i;
    }
    if (i != header.size()) {
      throw std::runtime_error(path + ":" + std::to_string(number) + ": " + std::to_string(i) +
                               " values, the header has " + std::to_string(header.size()));
    }
    s.t.push_back(t);
    s.value.push_back(v);
  }
  return s;
}

std::string gauge_file(const std::string& run_dir, const std::string& name) {
  return run_dir + "/gauge_" + name + ".csv";
}

// Complete waves the record holds after t0, at most `wanted`: statistics need (n + 1) T.
int waves_in_record(const Series& s, double t0, double period, int wanted) {
  if (s.t.empty())
    return 0;
  const int fit = static_cast<int>(std::floor((s.t.back() - t0) / period + 1e-9)) - 1;
  return std::max(0, std::min(wanted, fit));
}

std::string too_short(const std::string& gauge, const Series& s, double t0) {
  char buf[160];
  std::snprintf(buf, sizeof buf,
                ": the record ends at %.4g s, before two periods past the "
                "window start %.4g s",
                s.t.empty() ? 0.0 : s.t.back(), t0);
  return "gauge " + gauge + buf;
}

std::string percent(double measured, double target) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%+.1f %%", 100.0 * (measured / target - 1.0));
  return buf;
}

}  // namespace

WaveReport analyse_wave_run(const casefile::CaseSpec& spec, const std::string& run_dir,
                            const WaveReportOptions& options) {
  const std::string where = spec.file + ": ";
  if (!spec.fluid)
    throw casefile::CaseError(where + "no <fluid> scene: kelp waves analyses a wave flume run");
  const sph::FluidSceneSpec& f = *spec.fluid;
  if (!f.wavemaker || f.wavemaker->wave != sph::WaveKind::Regular) {
    throw casefile::CaseError(where + "line " + std::to_string(f.line) +
                              ": <fluid> has no <wavemaker wave=\"regular\">: kelp waves "
                              "compares the gauges with the regular wave the paddle makes");
  }
  if (!f.h_swl) {
    throw casefile::CaseError(where + "line " + std::to_string(f.line) +
                              ": <fluid> has no h_swl: the still water level the elevations "
                              "are measured from; allowed: h_swl=\"...\" in metres");
  }
  if (options.waves < 1)
    throw std::invalid_argument("kelp waves: --waves must be >= 1");
  const sph::WavemakerSceneSpec& w = *f.wavemaker;
  const double g = spec.gravity ? spec.gravity->acceleration.norm() : hydro::kStandardGravity;
  const double depth = w.depth ? *w.depth : *f.h_swl;
  const double still = *f.h_swl, bed = still - depth;
  WaveReport r{hydro::StokesWave(w.height, w.period, depth, g, w.x),
               w.x,
               w.ramp_periods * w.period,
               0.0,
               {},
               {},
               {},
               {}};
  const hydro::StokesWave& wave = r.target;
  r.group_velocity = hydro::group_velocity(wave.omega(), wave.k(), depth);
  const double T = wave.period();
  auto window_start = [&](double x) { return r.ramp_time + x / r.group_velocity + T; };

  std::vector<Series> records;  // the elevation records, per elevation row
  for (const sph::GaugeSceneSpec& gs : f.gauges) {
    const double x = gs.point.x() - w.x;
    if (gs.quantity == sph::GaugeQuantity::Elevation) {
      Series s = read_gauge_column(gauge_file(run_dir, gs.name), "surface_z_m");
      for (double& v : s.value)
        v -= still;
      ElevationResult e;
      e.gauge = gs.name;
      e.x = x;
      e.t0 = window_start(x);
      const int n = waves_in_record(s, e.t0, T, options.waves);
      if (n > 0) {
        const hydro::CrossingStats st =
            hydro::zero_crossing_stats(s.t, s.value, e.t0, e.t0 + (n + 1) * T);
        const auto z = hydro::harmonic_fit(s.t, s.value, wave.omega(), 3, e.t0, e.t0 + n * T);
        e.waves = st.waves;
        e.height = st.height;
        e.period = st.period;
        e.crest = st.crest;
        e.trough = st.trough;
        e.first = std::abs(z[1]);
        e.second = std::abs(z[2]);
      } else {
        r.notes.push_back(too_short(gs.name, s, e.t0));
      }
      r.elevation.push_back(e);
      records.push_back(std::move(s));
    } else if (gs.quantity == sph::GaugeQuantity::Velocity) {
      const Series s = read_gauge_column(gauge_file(run_dir, gs.name), "vx_m_s");
      VelocityResult v;
      v.gauge = gs.name;
      v.x = x;
      v.z = gs.point.z() - bed;
      v.t0 = window_start(x);
      v.stokes = wave.u_amplitude(v.z);
      const int n = waves_in_record(s, v.t0, T, options.waves);
      if (n > 0) {
        const hydro::CrossingStats st =
            hydro::zero_crossing_stats(s.t, s.value, v.t0, v.t0 + (n + 1) * T);
        v.waves = st.waves;
        v.half_range = 0.5 * st.height;
        v.first =
            std::abs(hydro::harmonic_fit(s.t, s.value, wave.omega(), 3, v.t0, v.t0 + n * T)[1]);
      } else {
        r.notes.push_back(too_short(gs.name, s, v.t0));
      }
      r.velocity.push_back(v);
    }
  }
  if (r.elevation.empty()) {
    throw casefile::CaseError(where + "line " + std::to_string(f.line) +
                              ": no <gauge quantity=\"elevation\">: nothing to compare");
  }

  // The reflection pair: named, or the spacing nearest L/4.
  const double L = wave.wavelength();
  std::optional<std::pair<std::size_t, std::size_t>> pair;
  auto index_of = [&](const std::string& name) -> std::size_t {
    for (std::size_t i = 0; i < r.elevation.size(); ++i)
      if (r.elevation[i].gauge == name)
        return i;
    throw std::invalid_argument("kelp waves: --pair names '" + name +
                                "', which is not an elevation gauge of the case");
  };
  if (options.pair) {
    pair = std::make_pair(index_of(options.pair->first), index_of(options.pair->second));
  } else {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < r.elevation.size(); ++i) {
      for (std::size_t j = i + 1; j < r.elevation.size(); ++j) {
        const double off = std::abs(std::abs(r.elevation[j].x - r.elevation[i].x) / L - 0.25);
        if (off < 0.2 && off < best) {
          best = off;
          pair = std::make_pair(i, j);
        }
      }
    }
  }
  if (pair) {
    const ElevationResult &a = r.elevation[pair->first], &b = r.elevation[pair->second];
    // A common window: the later start, as many waves as both records hold.
    const double t0 = std::max(a.t0, b.t0);
    const Series &sa = records[pair->first], &sb = records[pair->second];
    const int n = std::min(waves_in_record(sa, t0, T, options.waves),
                           waves_in_record(sb, t0, T, options.waves));
    if (n > 0) {
      const auto za = hydro::harmonic_fit(sa.t, sa.value, wave.omega(), 1, t0, t0 + n * T);
      const auto zb = hydro::harmonic_fit(sb.t, sb.value, wave.omega(), 1, t0, t0 + n * T);
      try {
        const hydro::ReflectionSplit split = hydro::goda_suzuki(za[1], a.x, zb[1], b.x, wave.k());
        r.reflection = ReflectionResult{a.gauge, b.gauge, std::abs(b.x - a.x), split.incident,
                                        split.reflected};
      } catch (const std::invalid_argument& e) {
        r.notes.push_back(std::string("reflection: ") + e.what());
      }
    } else {
      r.notes.push_back("reflection: the records of " + a.gauge + " and " + b.gauge +
                        " are too short for a common window");
    }
  } else {
    r.notes.push_back("reflection: no pair of elevation gauges 0.05-0.45 L apart");
  }
  return r;
}

void print_wave_report(const WaveReport& r, std::ostream& out) {
  const hydro::StokesWave& w = r.target;
  const double a = 0.5 * w.height();
  const double bound = w.eta(r.paddle_x, 0.0) - a;  // second-order Stokes harmonic [m]
  const double crest = a + bound, trough = -a + bound;
  out << std::setprecision(4) << "target: second-order Stokes H = " << w.height()
      << " m, T = " << w.period() << " s, h = " << w.depth() << " m: L = " << w.wavelength()
      << " m, kh = " << w.k() * w.depth() << ", crest " << crest << " m, trough " << trough
      << " m, 2nd harmonic " << bound << " m; c_g = " << r.group_velocity
      << " m/s, window from ramp " << r.ramp_time << " s + x / c_g + T\n";
  out << "elevation gauges (x from the paddle's rest face):\n";
  // The decay is reported against the gauge nearest the paddle that has waves.
  const ElevationResult* nearest = nullptr;
  for (const ElevationResult& e : r.elevation)
    if (e.waves > 0 && (!nearest || e.x < nearest->x))
      nearest = &e;
  for (const ElevationResult& e : r.elevation) {
    out << "  " << std::left << std::setw(14) << e.gauge << std::right << " x " << std::setw(6)
        << e.x << " m, from " << std::setw(6) << e.t0 << " s: ";
    if (e.waves == 0) {
      out << "no complete wave in the record\n";
      continue;
    }
    out << e.waves << " waves, H " << e.height << " m (" << percent(e.height, w.height()) << "), T "
        << e.period << " s (" << percent(e.period, w.period()) << "), crest " << e.crest << " m ("
        << std::showpos << (e.crest - crest) / w.height() << std::noshowpos << " H), trough "
        << e.trough << " m (" << std::showpos << (e.trough - trough) / w.height() << std::noshowpos
        << " H), |Z1| " << e.first << " m, |Z2| " << e.second << " m";
    if (nearest && &e != nearest)
      out << ", H against " << nearest->gauge << " " << percent(e.height, nearest->height);
    out << "\n";
  }
  if (!r.velocity.empty())
    out << "velocity gauges (u along x; z above the bed):\n";
  for (const VelocityResult& v : r.velocity) {
    out << "  " << std::left << std::setw(14) << v.gauge << std::right << " x " << std::setw(6)
        << v.x << " m, z " << v.z << " m, from " << v.t0 << " s: ";
    if (v.waves == 0) {
      out << "no complete wave in the record\n";
      continue;
    }
    out << v.waves << " waves, u1 " << v.first << " m/s (" << percent(v.first, v.stokes)
        << " of Stokes " << v.stokes << " m/s), (max - min)/2 " << v.half_range << " m/s ("
        << percent(v.half_range, v.stokes) << ")\n";
  }
  if (r.reflection) {
    const ReflectionResult& f = *r.reflection;
    out << "reflection (Goda & Suzuki, " << f.first << " / " << f.second << ", " << f.spacing
        << " m = " << f.spacing / w.wavelength() << " L apart): incident " << f.incident << " m ("
        << percent(2.0 * f.incident, w.height()) << " in height), reflected " << f.reflected
        << " m, Kr " << f.coefficient() << "\n";
  }
  for (const std::string& n : r.notes)
    out << "note: " << n << "\n";
}

WindowReport analyse_window_run(const casefile::CaseSpec& spec, const std::string& run_dir,
                                const WindowReportOptions& options) {
  const std::string where = spec.file + ": ";
  if (!spec.fluid || !spec.fluid->wave_window)
    throw casefile::CaseError(where + "no <wave_window>: nothing to compare with");
  const sph::FluidSceneSpec& f = *spec.fluid;
  const sph::WaveWindowSceneSpec& w = *f.wave_window;
  if (w.source != sph::WindowSource::Stokes) {
    throw casefile::CaseError(spec.file + ":" + std::to_string(w.line) +
                              ": <wave_window source=\"" + word_of(w.source) +
                              "\">: kelp waves compares a window's gauges with its Stokes wave, "
                              "and this window follows another target (a JONSWAP sea, or a "
                              "nesting record: compare with the recording run's gauges)");
  }
  if (options.waves < 1)
    throw std::invalid_argument("kelp waves: --waves must be >= 1");
  if (f.tanks.size() != 1)
    throw casefile::CaseError(where + "a <wave_window> needs exactly one <tank>");
  const sph::TankSpec& tank = f.tanks.front();
  const double g = spec.gravity ? spec.gravity->acceleration.norm() : hydro::kStandardGravity;
  const double depth = w.depth ? *w.depth : (f.h_swl ? *f.h_swl : 0.0);
  const double bed = tank.lo.z(), still = bed + depth;
  const double x0 = w.x0 ? *w.x0 : 0.5 * (tank.lo.x() + tank.hi.x());
  const sph::WindowWave wave(hydro::StokesWave(w.height, w.period, depth, g, x0, w.phase), w.order);
  const double T = wave.stokes().period();
  WindowReport r{wave.stokes(),
                 w.order == sph::WindowWaveOrder::Second ? "2nd-order Stokes" : "linear",
                 options.skip_periods * T,
                 (options.skip_periods + options.waves) * T,
                 {},
                 {}};
  for (const sph::GaugeSceneSpec& gs : f.gauges) {
    const bool elevation = gs.quantity == sph::GaugeQuantity::Elevation;
    if (!elevation && gs.quantity != sph::GaugeQuantity::Velocity)
      continue;
    Series s =
        read_gauge_column(gauge_file(run_dir, gs.name), elevation ? "surface_z_m" : "vx_m_s");
    WindowGaugeResult res;
    res.gauge = gs.name;
    res.elevation = elevation;
    res.x = gs.point.x();
    res.z = gs.point.z() - bed;
    std::vector<double> target(s.t.size());
    for (std::size_t i = 0; i < s.t.size(); ++i) {
      if (elevation)
        s.value[i] -= still;
      target[i] = elevation ? wave.eta(res.x, s.t[i]) : wave.u(res.x, res.z, s.t[i]);
    }
    if (s.t.empty() || s.t.back() < r.t1 - 1e-9) {
      r.notes.push_back("gauge " + gs.name + ": the record ends at " +
                        (s.t.empty() ? std::string("0") : casefile::format_real(s.t.back())) +
                        " s, before the window's end " + casefile::format_real(r.t1) + " s");
    } else {
      res.periods = options.waves;
      res.fit = hydro::compare_harmonics(s.t, s.value, target, wave.stokes().omega(), r.t0, r.t1);
    }
    r.gauges.push_back(res);
  }
  return r;
}

void print_window_report(const WindowReport& r, std::ostream& out) {
  const hydro::StokesWave& w = r.target;
  out << std::setprecision(4) << "target: " << r.order << " H = " << w.height()
      << " m, T = " << w.period() << " s, h = " << w.depth() << " m: L = " << w.wavelength()
      << " m; fitted over t = " << r.t0 << " .. " << r.t1 << " s (" << (r.t1 - r.t0) / w.period()
      << " periods)\n";
  for (const WindowGaugeResult& g : r.gauges) {
    out << "  " << std::left << std::setw(16) << g.gauge << std::right << " x " << g.x << " m";
    if (!g.elevation)
      out << ", z " << g.z << " m";
    out << ": ";
    if (g.periods == 0) {
      out << "record too short\n";
      continue;
    }
    const hydro::HarmonicComparison& c = g.fit;
    const char* unit = g.elevation ? " m" : " m/s";
    out << (g.elevation ? "eta1 " : "u1 ") << c.amplitude1 << unit << " ("
        << percent(c.amplitude1, c.target1) << " of " << c.target1 << unit << "), phase "
        << std::showpos << std::fixed << std::setprecision(2) << c.phase1_deg << std::noshowpos
        << std::defaultfloat << std::setprecision(4) << " deg; 2nd harmonic " << c.amplitude2
        << unit << " (target " << c.target2 << unit << ", " << percent(c.amplitude2, c.target2)
        << "); mean " << c.mean << unit << ", drift " << c.mean_drift << unit << "\n";
  }
  for (const std::string& n : r.notes)
    out << "note: " << n << "\n";
}

}  // namespace kelp::app
