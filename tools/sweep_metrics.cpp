// Metrics of `kelp sweep`: the extractors over a run's output files (tools/sweep_metrics.hpp).
#include "tools/sweep_metrics.hpp"

#include <hdf5.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

#include "hydro/wave_analysis.hpp"

namespace kelp::app {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;
constexpr double kBeta1L = 1.8751040687119611;  // first root of cos x cosh x = -1

bool is_file(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

// Owns an HDF5 identifier.
class H5Id {
 public:
  H5Id(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~H5Id() {
    if (id_ >= 0)
      close_(id_);
  }
  H5Id(const H5Id&) = delete;
  H5Id& operator=(const H5Id&) = delete;
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

// Sum over the segments of force[:, :, 0] of /stems/<stem> in results.h5, with its time.
bool read_force_x(const std::string& path, const std::string& stem, std::vector<double>& t,
                  std::vector<double>& fx) {
  H5E_auto2_t old_func = nullptr;
  void* old_data = nullptr;
  H5Eget_auto2(H5E_DEFAULT, &old_func, &old_data);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  struct Restore {
    H5E_auto2_t f;
    void* d;
    ~Restore() { H5Eset_auto2(H5E_DEFAULT, f, d); }
  } restore{old_func, old_data};
  H5Id file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.valid())
    return false;
  H5Id time(H5Dopen2(file.get(), ("/stems/" + stem + "/time").c_str(), H5P_DEFAULT), H5Dclose);
  H5Id force(H5Dopen2(file.get(), ("/stems/" + stem + "/force").c_str(), H5P_DEFAULT), H5Dclose);
  if (!time.valid() || !force.valid())
    return false;
  H5Id space(H5Dget_space(force.get()), H5Sclose);
  hsize_t dims[3] = {0, 0, 0};
  if (H5Sget_simple_extent_ndims(space.get()) != 3 ||
      H5Sget_simple_extent_dims(space.get(), dims, nullptr) != 3 || dims[2] != 3)
    return false;
  H5Id tspace(H5Dget_space(time.get()), H5Sclose);
  hsize_t tdims[1] = {0};
  if (H5Sget_simple_extent_ndims(tspace.get()) != 1)
    return false;
  H5Sget_simple_extent_dims(tspace.get(), tdims, nullptr);
  if (tdims[0] != dims[0])
    return false;
  t.assign(tdims[0], 0.0);
  std::vector<double> f(dims[0] * dims[1] * dims[2]);
  if (!t.empty() &&
      (H5Dread(time.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, t.data()) < 0 ||
       H5Dread(force.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, f.data()) < 0))
    return false;
  fx.assign(dims[0], 0.0);
  for (hsize_t i = 0; i < dims[0]; ++i) {
    for (hsize_t k = 0; k < dims[1]; ++k)
      fx[i] += f[(i * dims[1] + k) * 3];
  }
  return true;
}

// Index of the dominant axis of a direction (0, 1, 2).
int axis_of(const Eigen::Vector3d& d) {
  int i = 0;
  d.cwiseAbs().maxCoeff(&i);
  return i;
}

const char* tip_column(int axis) {
  static const char* names[3] = {"x_m", "y_m", "z_m"};
  return names[axis];
}

// max / min of y over t in [t0, t1].
std::pair<double, double> range_in(const std::vector<double>& t, const std::vector<double>& y,
                                   double t0) {
  double hi = -std::numeric_limits<double>::infinity(), lo = -hi;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] >= t0 - 1e-12 && std::isfinite(y[i])) {
      hi = std::max(hi, y[i]);
      lo = std::min(lo, y[i]);
    }
  }
  if (!(hi >= lo))
    return {kNaN, kNaN};
  return {hi, lo};
}

// Mean zero-up-crossing period of y(t) over [t0, end]; NaN with fewer than one whole wave.
double crossing_period(const std::vector<double>& t, const std::vector<double>& y, double t0) {
  if (t.size() < 4)
    return kNaN;
  const hydro::CrossingStats s = hydro::zero_crossing_stats(t, y, t0, t.back());
  return s.waves >= 1 ? s.period : kNaN;
}

}  // namespace

std::vector<std::string> split_fields(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string cell;
  while (std::getline(ss, cell, sep))
    out.push_back(cell);
  if (!s.empty() && s.back() == sep)
    out.emplace_back();
  return out;
}

const std::vector<double>* CsvTable::find(const std::string& name) const {
  const auto it = std::find(header.begin(), header.end(), name);
  return it == header.end() ? nullptr : &columns[static_cast<std::size_t>(it - header.begin())];
}

CsvTable read_csv_table(const std::string& path) {
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error(path + ": cannot open");
  CsvTable tab;
  tab.path = path;
  std::string line;
  if (!std::getline(in, line) || line.empty())
    throw std::runtime_error(path + ":1: empty file, expected a header line");
  tab.header = split_fields(line, ',');
  tab.columns.assign(tab.header.size(), {});
  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty())
      continue;
    // A last line without its newline is a row being written (or cut short by a kill): it is
    // dropped when it is not a whole row.
    const bool unterminated = in.eof();
    const std::vector<std::string> cells = split_fields(line, ',');
    std::vector<double> row;
    std::string problem;
    if (cells.size() != tab.header.size())
      problem = std::to_string(cells.size()) + " values, the header has " +
                std::to_string(tab.header.size());
    for (std::size_t c = 0; c < cells.size() && problem.empty(); ++c) {
      char* end = nullptr;
      row.push_back(std::strtod(cells[c].c_str(), &end));
      if (cells[c].empty() || *end != '\0')
        problem = "'" + cells[c] + "' in column " + tab.header[c] + " is not a number";
    }
    if (!problem.empty() && unterminated)
      break;
    if (!problem.empty())
      throw std::runtime_error(path + ":" + std::to_string(number) + ": " + problem);
    for (std::size_t c = 0; c < row.size(); ++c)
      tab.columns[c].push_back(row[c]);
  }
  return tab;
}

std::vector<std::string> MetricPlan::columns() const {
  std::vector<std::string> out;
  for (const std::string& e : extractors) {
    if (e == "tip") {
      out.insert(out.end(), {"tip_dx_m", "tip_dz_m", "tip_deflection_m"});
    } else if (e == "static_error") {
      out.insert(out.end(), {"tip_deflection_ref_m", "tip_error_rel"});
    } else if (e == "period") {
      out.insert(out.end(), {"period_s", "period_ref_s", "period_error_rel"});
    } else if (e == "sway") {
      out.insert(out.end(), {"tip_xmax_m", "tip_xmin_m", "tip_dx_range_m"});
    } else if (e == "force") {
      out.insert(out.end(), {"fx_max_N", "fx_min_N"});
    } else if (e == "waves") {
      out.insert(out.end(), {"wave_height_m", "wave_period_s"});
    } else if (e == "rmse") {
      out.push_back("rmse_" + rmse_column);
      out.push_back("mae_" + rmse_column);
    }
  }
  return out;
}

bool MetricPlan::uses_reference() const {
  return std::find(extractors.begin(), extractors.end(), "rmse") != extractors.end();
}

MetricPlan plan_metrics(const casefile::CaseSpec& spec, const std::vector<std::string>& requested,
                        int periods, const std::string& gauge) {
  MetricPlan plan;
  plan.periods = periods;
  plan.static_run = spec.run.mode == casefile::RunSpec::Mode::Static;
  const bool has_stem = !spec.stems.empty();
  if (has_stem)
    plan.stem = spec.stems.front().rod.name;
  if (spec.fluid) {
    for (const auto& g : spec.fluid->gauges) {
      if (g.quantity == sph::GaugeQuantity::Elevation && (gauge.empty() || g.name == gauge)) {
        plan.gauge = g.name;
        break;
      }
    }
  }
  if (!gauge.empty() && plan.gauge != gauge)
    throw std::invalid_argument("--gauge " + gauge + ": case '" + spec.name +
                                "' has no elevation gauge of that name");
  const bool flow = spec.hydrodynamics.has_value() || spec.fluid.has_value();
  if (spec.hydrodynamics && spec.hydrodynamics->waves)
    plan.window_period = spec.hydrodynamics->waves->period;
  else if (spec.hydrodynamics && spec.hydrodynamics->current)
    plan.window_period = spec.hydrodynamics->current->period;
  else if (spec.fluid && spec.fluid->wavemaker &&
           spec.fluid->wavemaker->wave == sph::WaveKind::Regular)
    plan.window_period = spec.fluid->wavemaker->period;

  // The direction a stem deflects in: its loads, else the flow, else gravity.
  Eigen::Vector3d motion = Eigen::Vector3d::Zero();
  if (has_stem) {
    const casefile::StemCaseSpec& s = spec.stems.front();
    Eigen::Vector3d load = Eigen::Vector3d::Zero();
    if (s.line_load)
      load += s.line_load->q * s.line_load->direction;
    if (s.tip_load)
      load += s.tip_load->force;
    if (load.norm() > 0)
      plan.load_direction = load.normalized();
    if (s.initial_velocity)
      motion = s.initial_velocity->direction;
    else if (load.norm() > 0)
      motion = load;
    else if (spec.hydrodynamics && spec.hydrodynamics->current)
      motion = spec.hydrodynamics->current->direction;
    else if (flow)
      motion = Eigen::Vector3d::UnitX();
    else if (spec.gravity)
      motion = spec.gravity->acceleration;
    if (plan.load_direction.norm() == 0 && flow && plan.static_run)
      plan.load_direction = motion.norm() > 0 ? motion.normalized() : motion;
    if (motion.norm() == 0)
      motion = Eigen::Vector3d::UnitZ();
    plan.rmse_column = tip_column(axis_of(motion));
  } else {
    plan.rmse_column = "surface_z_m";
  }

  // Analytical references: the small-deflection cantilever (static, line and tip load only)
  // and its first bending mode (free vibration from the first-mode velocity, no loads).
  if (has_stem && spec.stems.size() == 1 && !spec.fluid && !spec.hydrodynamics && !spec.buoyancy &&
      !spec.gravity) {
    const casefile::StemCaseSpec& s = spec.stems.front();
    const double L = s.rod.length, EI = s.rod.youngs_modulus * s.rod.section.second_moment();
    const double rhoA = s.rod.density * s.rod.section.area();
    const Eigen::Vector3d axis = s.rod.direction.normalized();
    if (plan.static_run && (s.line_load || s.tip_load) && !s.initial_velocity) {
      double w = 0;
      if (s.line_load) {
        const Eigen::Vector3d q = s.line_load->q * s.line_load->direction;
        w += (q - q.dot(axis) * axis).dot(plan.load_direction) * std::pow(L, 4) / (8 * EI);
      }
      if (s.tip_load) {
        const Eigen::Vector3d p = s.tip_load->force;
        w += (p - p.dot(axis) * axis).dot(plan.load_direction) * std::pow(L, 3) / (3 * EI);
      }
      plan.static_reference = w;
    }
    if (!plan.static_run && s.initial_velocity && !s.line_load && !s.tip_load) {
      const double omega1 = kBeta1L * kBeta1L * std::sqrt(EI / (rhoA * std::pow(L, 4)));
      plan.period_reference = 2 * kPi / omega1;
    }
  }

  static const std::vector<std::string> known = {"tip",   "static_error", "period", "sway",
                                                 "force", "waves",        "rmse"};
  if (requested.empty()) {
    if (has_stem) {
      plan.extractors.push_back("tip");
      if (plan.static_run) {
        if (plan.static_reference)
          plan.extractors.push_back("static_error");
      } else {
        plan.extractors.push_back("period");
        if (flow)
          plan.extractors.insert(plan.extractors.end(), {"sway", "force"});
      }
    }
    if (!plan.gauge.empty() && !plan.static_run)
      plan.extractors.push_back("waves");
    plan.extractors.push_back("rmse");
    return plan;
  }
  for (const std::string& r : requested) {
    std::string name = r;
    const auto colon = r.find(':');
    if (colon != std::string::npos) {
      name = r.substr(0, colon);
      if (name != "rmse" || colon + 1 == r.size())
        throw std::invalid_argument("--metric '" + r + "': only rmse takes a column (rmse:COL)");
      plan.rmse_column = r.substr(colon + 1);
    }
    if (std::find(known.begin(), known.end(), name) == known.end())
      throw std::invalid_argument(
          "--metric '" + r +
          "': unknown; known: tip, static_error, period, sway, force, waves, rmse[:COL]");
    if (std::find(plan.extractors.begin(), plan.extractors.end(), name) != plan.extractors.end())
      throw std::invalid_argument("--metric '" + name + "' is given twice");
    if (name == "static_error" && !plan.static_reference)
      throw std::invalid_argument(
          "--metric static_error: case '" + spec.name +
          "' has no analytical reference (one static stem with a line or tip load, no gravity, "
          "flow or fluid)");
    if ((name == "tip" || name == "period" || name == "sway" || name == "force") && !has_stem)
      throw std::invalid_argument("--metric " + name + ": case '" + spec.name + "' has no stem");
    if (name == "waves" && plan.gauge.empty())
      throw std::invalid_argument("--metric waves: case '" + spec.name +
                                  "' has no elevation gauge");
    plan.extractors.push_back(name);
  }
  return plan;
}

ReferenceSeries load_reference(const MetricPlan& plan, const std::string& run_dir_or_csv) {
  std::vector<std::string> candidates;
  if (is_file(run_dir_or_csv)) {
    candidates.push_back(run_dir_or_csv);
  } else {
    if (!plan.stem.empty())
      candidates.push_back(run_dir_or_csv + "/" + plan.stem + "_tip.csv");
    if (!plan.gauge.empty())
      candidates.push_back(run_dir_or_csv + "/gauge_" + plan.gauge + ".csv");
  }
  for (const std::string& path : candidates) {
    if (!is_file(path))
      continue;
    const CsvTable tab = read_csv_table(path);
    const std::vector<double>* t = tab.find("time_s");
    const std::vector<double>* y = tab.find(plan.rmse_column);
    if (t && y && !t->empty())
      return {path, *t, *y};
  }
  throw std::runtime_error("reference '" + run_dir_or_csv + "': no file with time_s and " +
                           plan.rmse_column + " columns and at least one row");
}

std::pair<double, double> rmse_mae(const std::vector<double>& t, const std::vector<double>& y,
                                   const ReferenceSeries& ref) {
  double sq = 0, ab = 0;
  std::size_t n = 0, j = 0;
  if (ref.t.empty())
    return {kNaN, kNaN};
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < ref.t.front() - 1e-12 || t[i] > ref.t.back() + 1e-12)
      continue;
    while (j + 1 < ref.t.size() && ref.t[j + 1] < t[i])
      ++j;
    double r = ref.y[j];
    if (j + 1 < ref.t.size() && ref.t[j + 1] > ref.t[j]) {
      const double w = std::clamp((t[i] - ref.t[j]) / (ref.t[j + 1] - ref.t[j]), 0.0, 1.0);
      r = (1 - w) * ref.y[j] + w * ref.y[j + 1];
    }
    const double d = y[i] - r;
    sq += d * d;
    ab += std::abs(d);
    ++n;
  }
  if (n == 0)
    return {kNaN, kNaN};
  return {std::sqrt(sq / static_cast<double>(n)), ab / static_cast<double>(n)};
}

std::vector<double> compute_metrics(const MetricPlan& plan, const std::string& run_dir,
                                    const ReferenceSeries* ref) {
  std::vector<double> out;
  // The stem's tip history, read once.
  CsvTable tip;
  const std::vector<double>*tt = nullptr, *tx = nullptr, *ty = nullptr, *tz = nullptr;
  if (!plan.stem.empty()) {
    try {
      tip = read_csv_table(run_dir + "/" + plan.stem + "_tip.csv");
      tt = tip.find("time_s");
      tx = tip.find("x_m");
      ty = tip.find("y_m");
      tz = tip.find("z_m");
      if (!tt || !tx || !ty || !tz || tt->empty())
        tt = nullptr;
    } catch (const std::runtime_error&) {
      tt = nullptr;
    }
  }
  // The measured period of the motion (the rmse column's axis) and the analysis window.
  double period = kNaN;
  if (tt) {
    const std::vector<double>* m = tip.find(plan.rmse_column);
    period = crossing_period(*tt, m ? *m : *tz, tt->front());
  }
  auto window_start = [&](const std::vector<double>& t) {
    const double T = plan.window_period > 0 ? plan.window_period : period;
    if (t.empty())
      return 0.0;
    if (!(T > 0))
      return t.front();
    return std::max(t.front(), t.back() - plan.periods * T);
  };

  for (const std::string& e : plan.extractors) {
    if (e == "tip") {
      if (!tt) {
        out.insert(out.end(), {kNaN, kNaN, kNaN});
        continue;
      }
      const Eigen::Vector3d d(tx->back() - tx->front(), ty->back() - ty->front(),
                              tz->back() - tz->front());
      const double defl = plan.load_direction.norm() > 0 ? d.dot(plan.load_direction) : d.norm();
      out.insert(out.end(), {d.x(), d.z(), defl});
    } else if (e == "static_error") {
      const double ref_w = plan.static_reference ? *plan.static_reference : kNaN;
      double defl = kNaN;
      if (tt) {
        const Eigen::Vector3d d(tx->back() - tx->front(), ty->back() - ty->front(),
                                tz->back() - tz->front());
        defl = plan.load_direction.norm() > 0 ? d.dot(plan.load_direction) : d.norm();
      }
      out.insert(out.end(), {ref_w, std::abs(defl - ref_w) / std::abs(ref_w)});
    } else if (e == "period") {
      const double r = plan.period_reference ? *plan.period_reference : kNaN;
      out.insert(out.end(), {period, r, std::abs(period - r) / r});
    } else if (e == "sway") {
      if (!tt) {
        out.insert(out.end(), {kNaN, kNaN, kNaN});
        continue;
      }
      const auto [hi, lo] = range_in(*tt, *tx, window_start(*tt));
      out.insert(out.end(), {hi, lo, hi - lo});
    } else if (e == "force") {
      std::vector<double> t, fx;
      bool ok = false;
      const std::string coupling = run_dir + "/" + plan.stem + "_coupling.csv";
      if (is_file(coupling)) {
        try {
          const CsvTable c = read_csv_table(coupling);
          if (c.find("time_s") && c.find("Fx_N")) {
            t = *c.find("time_s");
            fx = *c.find("Fx_N");
            ok = true;
          }
        } catch (const std::runtime_error&) {
        }
      } else {
        ok = read_force_x(run_dir + "/results.h5", plan.stem, t, fx);
      }
      if (!ok || t.empty()) {
        out.insert(out.end(), {kNaN, kNaN});
        continue;
      }
      const auto [hi, lo] = range_in(t, fx, window_start(t));
      out.insert(out.end(), {hi, lo});
    } else if (e == "waves") {
      double h = kNaN, T = kNaN;
      try {
        const CsvTable g = read_csv_table(run_dir + "/gauge_" + plan.gauge + ".csv");
        const std::vector<double>* t = g.find("time_s");
        const std::vector<double>* z = g.find("surface_z_m");
        if (t && z && t->size() >= 4) {
          const hydro::CrossingStats s =
              hydro::zero_crossing_stats(*t, *z, window_start(*t), t->back());
          if (s.waves >= 1) {
            h = s.height;
            T = s.period;
          }
        }
      } catch (const std::runtime_error&) {
      }
      out.insert(out.end(), {h, T});
    } else if (e == "rmse") {
      double rmse = kNaN, mae = kNaN;
      if (ref) {
        try {
          const ReferenceSeries run = load_reference(plan, run_dir);
          if (plan.static_run) {
            rmse = mae = std::abs(run.y.back() - ref->y.back());
          } else {
            std::tie(rmse, mae) = rmse_mae(run.t, run.y, *ref);
          }
        } catch (const std::runtime_error&) {
        }
      }
      out.insert(out.end(), {rmse, mae});
    }
  }
  return out;
}

}  // namespace kelp::app
