// Prescribed flow fields: Stokes waves, uniform (steady or oscillatory) current with an
// optional power-law profile, and measured velocity records read from CSV.
#include "hydro/flow_field.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "hydro/input_file.hpp"

namespace kelp::hydro {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

// --- StokesWaves ----------------------------------------------------------------------------

Eigen::Vector3d StokesWaves::velocity(const Eigen::Vector3d& x, double t) const {
  return {wave_.u(x.x(), x.z(), t), 0.0, wave_.w(x.x(), x.z(), t)};
}

Eigen::Vector3d StokesWaves::acceleration(const Eigen::Vector3d& x, double t) const {
  return {wave_.dudt(x.x(), x.z(), t), 0.0, wave_.dwdt(x.x(), x.z(), t)};
}

double StokesWaves::surface_elevation(double x, double, double t) const {
  return wave_.eta(x, t);
}

// --- UniformCurrent -------------------------------------------------------------------------

UniformCurrent::UniformCurrent(const CurrentParams& p) : p_(p) {
  if (!(p_.depth > 0.0))
    throw std::invalid_argument("UniformCurrent: depth must be > 0");
  if (p_.period < 0.0)
    throw std::invalid_argument("UniformCurrent: period must be >= 0");
  Eigen::Vector3d d = p_.direction;
  d.z() = 0.0;
  if (d.norm() == 0.0)
    throw std::invalid_argument("UniformCurrent: direction must be horizontal");
  p_.direction = d.normalized();
}

double UniformCurrent::profile(double z) const {
  if (p_.profile == CurrentParams::Profile::Uniform)
    return 1.0;
  const double s = std::clamp(z / p_.depth, 0.0, 1.0);
  return std::pow(s, p_.exponent);
}

Eigen::Vector3d UniformCurrent::velocity(const Eigen::Vector3d& x, double t) const {
  double U = p_.speed;
  if (p_.period > 0.0)
    U += p_.amplitude * std::sin(2.0 * kPi * t / p_.period + p_.phase);
  return U * profile(x.z()) * p_.direction;
}

Eigen::Vector3d UniformCurrent::acceleration(const Eigen::Vector3d& x, double t) const {
  if (p_.period == 0.0)
    return Eigen::Vector3d::Zero();
  const double omega = 2.0 * kPi / p_.period;
  return p_.amplitude * omega * std::cos(omega * t + p_.phase) * profile(x.z()) * p_.direction;
}

double UniformCurrent::oscillation_amplitude(double z) const {
  return p_.period > 0.0 ? std::abs(p_.amplitude) * profile(z) : 0.0;
}

// --- MeasuredRecord -------------------------------------------------------------------------

namespace {

[[noreturn]] void record_fail(const std::string& file, int line, int column,
                              const std::string& msg) {
  std::string where = file + ":" + std::to_string(line);
  if (column > 0)
    where += ":" + std::to_string(column);
  throw std::runtime_error(where + ": velocity record: " + msg);
}

std::string trim(const std::string& s) {
  const std::size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos)
    return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  std::string field;
  while (std::getline(in, field, ','))
    out.push_back(trim(field));
  if (!line.empty() && line.back() == ',')
    out.push_back("");
  return out;
}

bool parse_number(const std::string& s, double& v) {
  if (s.empty())
    return false;
  errno = 0;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end != s.c_str() && *end == '\0' && std::isfinite(v);
}

}  // namespace

MeasuredRecord MeasuredRecord::from_file(const std::string& path, double depth,
                                         const Eigen::Vector3d& direction) {
  std::string text;
  const std::string problem = read_regular_file(path, kMaxRecordBytes, "the file", text);
  if (!problem.empty())
    throw std::runtime_error(path + ": velocity record: " + problem);
  return from_text(text, path, depth, direction);
}

MeasuredRecord MeasuredRecord::from_text(const std::string& text, const std::string& file,
                                         double depth, const Eigen::Vector3d& direction) {
  MeasuredRecord r;
  if (!(depth > 0.0))
    record_fail(file, 0, 0, "depth must be > 0");
  r.depth_ = depth;
  Eigen::Vector3d d = direction;
  d.z() = 0.0;
  if (d.norm() == 0.0)
    record_fail(file, 0, 0, "direction must have a horizontal part");
  r.direction_ = d.normalized();

  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  bool have_header = false;
  std::vector<char> kind;  // per column >= 1: 'u' or 'w'
  std::vector<int> index;  // position within its series
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#')
      continue;
    const std::vector<std::string> f = split_csv(t);
    if (!have_header) {
      have_header = true;
      if (f.empty() || f[0] != "time") {
        record_fail(file, line_no, 1,
                    "header column 1 is '" + (f.empty() ? "" : f[0]) + "'; expected 'time'");
      }
      for (std::size_t c = 1; c < f.size(); ++c) {
        const int col = static_cast<int>(c) + 1;
        const std::string& h = f[c];
        double z = 0.0;
        if (h.size() < 3 || (h[0] != 'u' && h[0] != 'w') || h[1] != '@' ||
            !parse_number(h.substr(2), z)) {
          record_fail(file, line_no, col, "header '" + h + "' is not 'u@HEIGHT' or 'w@HEIGHT'");
        }
        Series& s = h[0] == 'u' ? r.u_ : r.w_;
        if (!s.heights.empty() && !(z > s.heights.back())) {
          record_fail(file, line_no, col,
                      "height " + h.substr(2) + " is not above the previous " +
                          std::string(1, h[0]) + " column's height");
        }
        s.heights.push_back(z);
        kind.push_back(h[0]);
        index.push_back(static_cast<int>(s.heights.size()) - 1);
      }
      if (r.u_.heights.empty()) {
        record_fail(file, line_no, 0, "the header has no 'u@HEIGHT' column");
      }
      continue;
    }
    if (f.size() != kind.size() + 1) {
      record_fail(file, line_no, 0,
                  "row has " + std::to_string(f.size()) + " fields; the header has " +
                      std::to_string(kind.size() + 1));
    }
    double time = 0.0;
    if (!parse_number(f[0], time))
      record_fail(file, line_no, 1, "time '" + f[0] + "' is not a number");
    if (!r.time_.empty() && !(time > r.time_.back())) {
      record_fail(file, line_no, 1, "time " + f[0] + " is not after the previous row's time");
    }
    r.time_.push_back(time);
    r.u_.values.emplace_back(r.u_.heights.size(), 0.0);
    r.w_.values.emplace_back(r.w_.heights.size(), 0.0);
    for (std::size_t c = 1; c < f.size(); ++c) {
      double v = 0.0;
      if (!parse_number(f[c], v)) {
        record_fail(file, line_no, static_cast<int>(c) + 1,
                    "velocity '" + f[c] + "' is not a finite number");
      }
      Series& s = kind[c - 1] == 'u' ? r.u_ : r.w_;
      s.values.back()[static_cast<std::size_t>(index[c - 1])] = v;
    }
  }
  if (!have_header)
    record_fail(file, line_no, 0, "no header line");
  if (r.time_.size() < 2)
    record_fail(file, line_no, 0, "needs at least two rows of data");
  r.compute_oscillation();
  return r;
}

double MeasuredRecord::sample(const Series& s, double z, double t, bool derivative) const {
  if (s.heights.empty())
    return 0.0;
  // Time bracket [i, i+1], held at the ends.
  const std::size_t n = time_.size();
  const std::size_t up =
      static_cast<std::size_t>(std::upper_bound(time_.begin(), time_.end(), t) - time_.begin());
  const std::size_t i = std::min(up == 0 ? 0 : up - 1, n - 2);
  const double dt = time_[i + 1] - time_[i];
  double a = std::clamp((t - time_[i]) / dt, 0.0, 1.0);
  const bool outside = t < time_.front() || t > time_.back();
  // Height bracket.
  const std::vector<double>& hz = s.heights;
  std::size_t j = 0;
  double b = 0.0;
  if (hz.size() > 1) {
    const std::size_t zu =
        static_cast<std::size_t>(std::upper_bound(hz.begin(), hz.end(), z) - hz.begin());
    j = std::min(zu == 0 ? 0 : zu - 1, hz.size() - 2);
    b = std::clamp((z - hz[j]) / (hz[j + 1] - hz[j]), 0.0, 1.0);
  }
  auto at = [&](std::size_t row) {
    const std::vector<double>& v = s.values[row];
    return hz.size() > 1 ? (1.0 - b) * v[j] + b * v[j + 1] : v[0];
  };
  if (derivative)
    return outside ? 0.0 : (at(i + 1) - at(i)) / dt;
  return (1.0 - a) * at(i) + a * at(i + 1);
}

Eigen::Vector3d MeasuredRecord::velocity(const Eigen::Vector3d& x, double t) const {
  return sample(u_, x.z(), t, false) * direction_ +
         sample(w_, x.z(), t, false) * Eigen::Vector3d::UnitZ();
}

Eigen::Vector3d MeasuredRecord::acceleration(const Eigen::Vector3d& x, double t) const {
  return sample(u_, x.z(), t, true) * direction_ +
         sample(w_, x.z(), t, true) * Eigen::Vector3d::UnitZ();
}

void MeasuredRecord::compute_oscillation() {
  half_range_.clear();
  for (std::size_t k = 0; k < u_.heights.size(); ++k) {
    double lo = u_.values[0][k], hi = lo;
    for (const std::vector<double>& row : u_.values) {
      lo = std::min(lo, row[k]);
      hi = std::max(hi, row[k]);
    }
    half_range_.push_back(0.5 * (hi - lo));
  }
  double mean = 0.0;
  for (const std::vector<double>& row : u_.values)
    mean += row[0];
  mean /= static_cast<double>(u_.values.size());
  std::vector<double> ups;
  for (std::size_t i = 0; i + 1 < time_.size(); ++i) {
    const double a = u_.values[i][0] - mean;
    const double b = u_.values[i + 1][0] - mean;
    if (a < 0.0 && b >= 0.0)
      ups.push_back(time_[i] + (time_[i + 1] - time_[i]) * (-a) / (b - a));
  }
  period_ = ups.size() < 2 ? 0.0 : (ups.back() - ups.front()) / static_cast<double>(ups.size() - 1);
}

double MeasuredRecord::oscillation_amplitude(double z) const {
  const std::vector<double>& hz = u_.heights;
  if (hz.size() == 1 || z <= hz.front())
    return half_range_.front();
  if (z >= hz.back())
    return half_range_.back();
  const std::size_t j =
      static_cast<std::size_t>(std::upper_bound(hz.begin(), hz.end(), z) - hz.begin()) - 1;
  const double b = (z - hz[j]) / (hz[j + 1] - hz[j]);
  return (1.0 - b) * half_range_[j] + b * half_range_[j + 1];
}

}  // namespace kelp::hydro
