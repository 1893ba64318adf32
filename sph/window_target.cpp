// The recorded window target (see window_target.hpp).
#include "sph/window_target.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <string>

#include <unsupported/Eigen/FFT>

namespace kelp::sph {

namespace {
void require_increasing(const std::vector<double>& axis, const char* name) {
  if (axis.size() < 2) {
    throw std::invalid_argument(std::string("window record: the ") + name +
                                " axis needs at least 2 samples (got " +
                                std::to_string(axis.size()) + ")");
  }
  for (std::size_t k = 1; k < axis.size(); ++k) {
    if (!(axis[k] > axis[k - 1]) || !std::isfinite(axis[k]) || !std::isfinite(axis[k - 1])) {
      throw std::invalid_argument(std::string("window record: the ") + name +
                                  " axis is not increasing at sample " + std::to_string(k));
    }
  }
}
// The pistons' cutoff when none is given, as a multiple of the flux's peak frequency: between
// a regular wave's first harmonic (kept whole) and its second (taken out).
constexpr double kCutoffOverPeak = 1.5;
// Half width of the low-pass's roll-off, as a fraction of the cutoff: 1.5 +- 0.3 times the
// peak passes the first harmonic whole and takes out the second.
constexpr double kRollOff = 0.2;

// Zero-phase low-pass of a series q at times t (nearly uniform): resampled onto a uniform
// grid, extended at both ends by its odd reflection (so that the ends join smoothly) tapered
// to zero by a raised cosine (so that the extended series is periodic), its Fourier components
// above `cutoff` [Hz] removed, and resampled back. cutoff <= 0: kCutoffOverPeak times the
// frequency of the series' largest component (Hann-windowed). Returns the cutoff used.
double low_pass(const std::vector<double>& t, std::vector<double>& q, double cutoff) {
  constexpr double kPi = 3.14159265358979323846;
  const std::size_t n = t.size();
  const double dt = (t.back() - t.front()) / static_cast<double>(n - 1);
  std::vector<double> uniform(n);
  for (std::size_t k = 0, j = 0; k < n; ++k) {
    const double tk = t.front() + static_cast<double>(k) * dt;
    while (j + 2 < n && t[j + 1] < tk)
      ++j;
    const double f = std::clamp((tk - t[j]) / (t[j + 1] - t[j]), 0.0, 1.0);
    uniform[k] = q[j] + f * (q[j + 1] - q[j]);
  }
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> spectrum;
  if (!(cutoff > 0)) {
    std::vector<double> windowed(n);
    for (std::size_t k = 0; k < n; ++k)
      windowed[k] =
          uniform[k] *
          (0.5 - 0.5 * std::cos(2 * kPi * static_cast<double>(k) / static_cast<double>(n - 1)));
    fft.fwd(spectrum, windowed);
    std::size_t peak = 1;
    for (std::size_t k = 1; k <= n / 2; ++k) {
      if (std::abs(spectrum[k]) > std::abs(spectrum[peak]))
        peak = k;
    }
    cutoff = kCutoffOverPeak * static_cast<double>(peak) / (static_cast<double>(n) * dt);
  }
  // [tapered odd reflection at the start | the series | tapered odd reflection at the end]
  std::vector<double> padded(3 * n - 2);
  for (std::size_t k = 0; k < n; ++k) {
    const double taper =
        0.5 + 0.5 * std::cos(kPi * static_cast<double>(k) / static_cast<double>(n - 1));
    padded[n - 1 + k] = uniform[k];
    padded[n - 1 - k] = taper * (2 * uniform.front() - uniform[k]);
    padded[2 * n - 2 + k] = taper * (2 * uniform.back() - uniform[n - 1 - k]);
  }
  padded[n - 1] = uniform.front();
  padded[2 * n - 2] = uniform.back();
  fft.fwd(spectrum, padded);
  const std::size_t m = padded.size();
  const double df = 1.0 / (static_cast<double>(m) * dt);
  // A raised-cosine roll-off from (1 - w) cutoff (gain 1) to (1 + w) cutoff (gain 0): a brick
  // wall rings over the whole series for a record a few periods long.
  for (std::size_t k = 1; k < m; ++k) {
    const double f = static_cast<double>(std::min(k, m - k)) * df / cutoff;
    const double x = std::clamp((f - (1 - kRollOff)) / (2 * kRollOff), 0.0, 1.0);
    spectrum[k] *= 0.5 + 0.5 * std::cos(kPi * x);
  }
  std::vector<double> filtered;
  fft.inv(filtered, spectrum);
  for (std::size_t j = 0, k = 0; j < n; ++j) {
    const double x = (t[j] - t.front()) / dt;
    while (k + 2 < n && static_cast<double>(k + 1) < x)
      ++k;
    const double f = std::clamp(x - static_cast<double>(k), 0.0, 1.0);
    q[j] = filtered[n - 1 + k] + f * (filtered[n + k] - filtered[n - 1 + k]);
  }
  return cutoff;
}
}  // namespace

RecordedWindowTarget::RecordedWindowTarget(WindowRecordSamples samples, double offset,
                                           double piston_cutoff)
    : s_(std::move(samples)), offset_(offset) {
  require_increasing(s_.x, "x");
  require_increasing(s_.z, "z");
  require_increasing(s_.t, "t");
  const std::size_t nt = s_.t.size(), nx = s_.x.size(), nz = s_.z.size();
  if (s_.surface.size() != nt * nx || s_.u.size() != nt * nx * nz || s_.w.size() != nt * nx * nz)
    throw std::invalid_argument("window record: the arrays do not match its axes");
  if (!(s_.depth > 0))
    throw std::invalid_argument("window record: the still water depth must be > 0");
  flux_.assign(nt * nx, 0.0);
  volume_.assign(nt * nx, 0.0);
  for (std::size_t n = 0; n < nt; ++n) {
    for (std::size_t i = 0; i < nx; ++i) {
      const std::size_t c = n * nx + i;
      const double top = s_.surface[c];
      if (!(top > s_.z.front())) {
        throw std::invalid_argument(
            "window record: no water in the column at x = " + std::to_string(s_.x[i]) +
            " m, t = " + std::to_string(s_.t[n]) + " s");
      }
      // Levels above the surface (or unsampled) take the last wet level's velocity.
      double* u = &s_.u[c * nz];
      double* w = &s_.w[c * nz];
      std::size_t wet = 0;
      while (wet + 1 < nz && s_.z[wet + 1] <= top && std::isfinite(u[wet + 1]) &&
             std::isfinite(w[wet + 1]))
        ++wet;
      if (!std::isfinite(u[0]) || !std::isfinite(w[0])) {
        throw std::invalid_argument("window record: no velocity at the bed of the column at x = " +
                                    std::to_string(s_.x[i]) + " m, t = " + std::to_string(s_.t[n]) +
                                    " s");
      }
      for (std::size_t j = wet + 1; j < nz; ++j) {
        u[j] = u[wet];
        w[j] = w[wet];
      }
      // Q = integral of u dz from the bed to the still water level.
      double q = 0.0;
      const double still = s_.depth;
      for (std::size_t j = 0; j + 1 < nz && s_.z[j] < still; ++j) {
        const double z1 = std::min(s_.z[j + 1], still);
        const double f = (z1 - s_.z[j]) / (s_.z[j + 1] - s_.z[j]);
        const double u1 = u[j] + f * (u[j + 1] - u[j]);
        q += 0.5 * (u[j] + u1) * (z1 - s_.z[j]);
      }
      if (still > s_.z.back())
        q += u[nz - 1] * (still - s_.z.back());
      flux_[c] = q;
    }
  }
  // The mean flux of each column over the record (trapezoids) is taken out: a window closed
  // by pistons cannot pass a net transport, and a record's mean flux (a closed recording
  // window's zones drive one, a flume's return current cancels it) would walk them off. Then
  // the harmonics above the cutoff: a piston moving at them radiates free waves that the zones
  // do not take out (docs/WAVES.md); the zones impose the bound ones.
  const double span = s_.t.back() - s_.t.front();
  std::vector<double> column(nt);
  double lowest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < nx; ++i) {
    double mean = 0.0;
    for (std::size_t n = 1; n < nt; ++n)
      mean += 0.5 * (flux_[n * nx + i] + flux_[(n - 1) * nx + i]) * (s_.t[n] - s_.t[n - 1]);
    mean /= span;
    for (std::size_t n = 0; n < nt; ++n)
      column[n] = flux_[n * nx + i] - mean;
    lowest = std::min(lowest, low_pass(s_.t, column, piston_cutoff));
    for (std::size_t n = 0; n < nt; ++n) {
      const std::size_t c = n * nx + i;
      flux_[c] = column[n];
      if (n > 0)
        volume_[c] = volume_[c - nx] + 0.5 * (flux_[c - nx] + flux_[c]) * (s_.t[n] - s_.t[n - 1]);
    }
  }
  cutoff_ = lowest;
}

std::pair<std::size_t, double> RecordedWindowTarget::locate(const std::vector<double>& axis,
                                                            double v) {
  if (!(v > axis.front()))
    return {0, 0.0};
  if (!(v < axis.back()))
    return {axis.size() - 2, 1.0};
  const std::size_t k =
      static_cast<std::size_t>(std::upper_bound(axis.begin(), axis.end(), v) - axis.begin()) - 1;
  return {k, (v - axis[k]) / (axis[k + 1] - axis[k])};
}

double RecordedWindowTarget::column_value(const std::vector<double>& field, std::size_t n, double x,
                                          double z) const {
  const std::size_t nx = s_.x.size(), nz = s_.z.size();
  const auto [i, fx] = locate(s_.x, x);
  const auto [j, fz] = locate(s_.z, z);
  const auto at = [&](std::size_t ii, std::size_t jj) { return field[(n * nx + ii) * nz + jj]; };
  const double lo = at(i, j) + fz * (at(i, j + 1) - at(i, j));
  const double hi = at(i + 1, j) + fz * (at(i + 1, j + 1) - at(i + 1, j));
  return lo + fx * (hi - lo);
}

double RecordedWindowTarget::time_blend(const std::vector<double>& field, double x, double z,
                                        double t) const {
  const auto [n, ft] = locate(s_.t, t + offset_);
  const double a = column_value(field, n, x, z), b = column_value(field, n + 1, x, z);
  return a + ft * (b - a);
}

double RecordedWindowTarget::eta(double x, double t) const {
  const std::size_t nx = s_.x.size();
  const auto [n, ft] = locate(s_.t, t + offset_);
  const auto [i, fx] = locate(s_.x, x);
  const auto at = [&](std::size_t nn) {
    const double* row = &s_.surface[nn * nx];
    return row[i] + fx * (row[i + 1] - row[i]);
  };
  const double a = at(n), b = at(n + 1);
  return a + ft * (b - a) - s_.depth;
}

double RecordedWindowTarget::u(double x, double z, double t) const {
  return time_blend(s_.u, x, z, t);
}

double RecordedWindowTarget::w(double x, double z, double t) const {
  return time_blend(s_.w, x, z, t);
}

double RecordedWindowTarget::pressure(double x, double z, double t, double rho0, double g) const {
  return std::max(0.0, rho0 * g * (s_.depth + eta(x, t) - z));
}

double RecordedWindowTarget::piston_flux(double x, double t) const {
  const std::size_t nx = s_.x.size();
  const auto [n, ft] = locate(s_.t, t + offset_);
  const auto [i, fx] = locate(s_.x, x);
  const auto q = [&](std::size_t nn) {
    return flux_[nn * nx + i] + fx * (flux_[nn * nx + i + 1] - flux_[nn * nx + i]);
  };
  const double a = q(n), b = q(n + 1);
  return a + ft * (b - a);
}

double RecordedWindowTarget::piston_volume(double x, double t) const {
  // The exact integral of the piecewise-linear flux from the first sample, less its value at
  // window time 0.
  const std::size_t nx = s_.x.size();
  const auto [i, fx] = locate(s_.x, x);
  const auto column = [&](const std::vector<double>& f, std::size_t nn) {
    return f[nn * nx + i] + fx * (f[nn * nx + i + 1] - f[nn * nx + i]);
  };
  const auto integral = [&](double tr) {
    const auto [n, ft] = locate(s_.t, tr);
    const double dt = s_.t[n + 1] - s_.t[n], tau = ft * dt;
    const double q0 = column(flux_, n), q1 = column(flux_, n + 1);
    return column(volume_, n) + q0 * tau + 0.5 * (q1 - q0) * tau * ft;
  };
  return integral(t + offset_) - integral(offset_);
}

std::pair<double, double> RecordedWindowTarget::piston_travel(double x) const {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double tr : s_.t) {
    const double v = piston_volume(x, tr - offset_) / s_.depth;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  return {std::min(lo, 0.0), std::max(hi, 0.0)};
}

double RecordedWindowTarget::highest_crest(double x0, double x1) const {
  const std::size_t nx = s_.x.size();
  double crest = -std::numeric_limits<double>::infinity();
  for (std::size_t n = 0; n < s_.t.size(); ++n) {
    for (std::size_t i = 0; i < nx; ++i) {
      const bool inside = s_.x[i] >= x0 && s_.x[i] <= x1;
      const bool brackets = (i + 1 < nx && s_.x[i] < x0 && s_.x[i + 1] > x0) ||
                            (i > 0 && s_.x[i - 1] < x1 && s_.x[i] > x1);
      if (inside || brackets)
        crest = std::max(crest, s_.surface[n * nx + i] - s_.depth);
    }
  }
  return crest;
}

double RecordedWindowTarget::u_amplitude(double x, double z) const {
  double most = 0.0;
  for (std::size_t n = 0; n < s_.t.size(); ++n)
    most = std::max(most, std::abs(column_value(s_.u, n, x, z)));
  return most;
}

namespace {
// Samples per period of the highest component when a JONSWAP target's travel and crest are
// sought over one repeat of its sea.
constexpr double kSamplesPerShortestPeriod = 20;
// Columns sampled across [x0, x1] for a JONSWAP target's highest crest.
constexpr int kCrestColumns = 16;
// The least water column h + eta that Wheeler stretching divides by, as a fraction of h (a
// trough deeper than the depth lies outside linear theory).
constexpr double kMinStretchedColumn = 0.1;
}  // namespace

JonswapWindowTarget::JonswapWindowTarget(hydro::JonswapSea sea) : sea_(std::move(sea)) {
  const double cutoff = kCutoffOverPeak / sea_.spec().tp;
  for (std::size_t i = 0; i < sea_.size(); ++i) {
    omega_.push_back(2.0 * 3.14159265358979323846 * sea_.frequency(i));
    u_scale_.push_back(sea_.amplitude(i) * omega_.back() /
                       std::sinh(sea_.wave_number(i) * sea_.depth()));
    if (sea_.frequency(i) <= cutoff)
      piston_components_ = i + 1;  // the frequencies increase
  }
}

double JonswapWindowTarget::theta(std::size_t i, double x, double t) const {
  return sea_.wave_number(i) * (x - sea_.x_reference()) - omega_[i] * t - sea_.phase(i);
}

double JonswapWindowTarget::eta(double x, double t) const {
  return sea_.eta(x, t);
}

// Wheeler stretching: the height z over the bed at which a component's linear profile is
// evaluated, z h / (h + eta), so that the instantaneous surface maps to the still level (the
// linear profiles grow like exp(k z) above it: a component of k = 18 1/m, 3 fp here, would be
// 3.6 times too fast in a 0.07 m crest). Above the surface, the surface's value.
double JonswapWindowTarget::stretched(double z, double eta) const {
  const double h = sea_.depth();
  const double column = std::max(h + eta, kMinStretchedColumn * h);
  return std::clamp(z * h / column, 0.0, h);
}

double JonswapWindowTarget::u(double x, double z, double t) const {
  return velocity(x, z, t).first;
}

double JonswapWindowTarget::w(double x, double z, double t) const {
  return velocity(x, z, t).second;
}

std::pair<double, double> JonswapWindowTarget::velocity(double x, double z, double t) const {
  const std::size_t n = sea_.size();
  thread_local std::vector<double> cos_theta, sin_theta;  // per component (OpenMP callers)
  cos_theta.resize(n);
  sin_theta.resize(n);
  double eta = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double th = theta(i, x, t);
    cos_theta[i] = std::cos(th);
    sin_theta[i] = std::sin(th);
    eta += sea_.amplitude(i) * cos_theta[i];
  }
  const double zs = stretched(z, eta);
  double u = 0.0, w = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double e = std::exp(sea_.wave_number(i) * zs), inv = 1.0 / e;
    u += u_scale_[i] * 0.5 * (e + inv) * cos_theta[i];
    w += u_scale_[i] * 0.5 * (e - inv) * sin_theta[i];
  }
  return {u, w};
}

// Hydrostatic below the local surface plus the components' dynamic pressure at the stretched
// height.
double JonswapWindowTarget::pressure(double x, double z, double t, double rho0, double g) const {
  const double h = sea_.depth(), zs = stretched(z, sea_.eta(x, t));
  double p = rho0 * g * (h - z);
  for (std::size_t i = 0; i < sea_.size(); ++i) {
    const double k = sea_.wave_number(i);
    p += rho0 * g * sea_.amplitude(i) * std::cosh(k * zs) / std::cosh(k * h) *
         std::cos(theta(i, x, t));
  }
  return std::max(0.0, p);
}

double JonswapWindowTarget::piston_flux(double x, double t) const {
  double q = 0.0;
  for (std::size_t i = 0; i < piston_components_; ++i)
    q += sea_.amplitude(i) * omega_[i] / sea_.wave_number(i) * std::cos(theta(i, x, t));
  return q;
}

double JonswapWindowTarget::piston_volume(double x, double t) const {
  double v = 0.0;
  for (std::size_t i = 0; i < piston_components_; ++i) {
    v += sea_.amplitude(i) / sea_.wave_number(i) *
         (std::sin(theta(i, x, 0.0)) - std::sin(theta(i, x, t)));
  }
  return v;
}

std::vector<double> JonswapWindowTarget::repeat_times() const {
  const double repeat = 1.0 / sea_.df();
  const double step = 1.0 / (kSamplesPerShortestPeriod * sea_.frequency(sea_.size() - 1));
  std::vector<double> t;
  for (double s = 0.0; s <= repeat; s += step)
    t.push_back(s);
  return t;
}

std::pair<double, double> JonswapWindowTarget::piston_travel(double x) const {
  double lo = 0.0, hi = 0.0;
  for (const double t : repeat_times()) {
    const double v = piston_volume(x, t) / sea_.depth();
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  return {lo, hi};
}

double JonswapWindowTarget::highest_crest(double x0, double x1) const {
  double crest = 0.0;
  const std::vector<double> times = repeat_times();
  for (int c = 0; c <= kCrestColumns; ++c) {
    const double x = x0 + (x1 - x0) * c / kCrestColumns;
    for (const double t : times)
      crest = std::max(crest, sea_.eta(x, t));
  }
  return crest;
}

double JonswapWindowTarget::u_amplitude(double /*x*/, double z) const {
  const double h = sea_.depth();
  double sum = 0.0;
  for (std::size_t i = 0; i < sea_.size(); ++i) {
    const double k = sea_.wave_number(i);
    const double ui = sea_.amplitude(i) * omega_[i] * std::cosh(k * z) / std::sinh(k * h);
    sum += ui * ui;
  }
  return std::sqrt(2.0 * sum);
}

}  // namespace kelp::sph
