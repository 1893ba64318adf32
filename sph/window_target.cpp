// The recorded window target (see window_target.hpp).
#include "sph/window_target.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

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
}  // namespace

RecordedWindowTarget::RecordedWindowTarget(WindowRecordSamples samples, double offset)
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
      // Q = integral of u dz from the bed to the surface.
      double q = 0.0;
      for (std::size_t j = 0; j + 1 < nz && s_.z[j] < top; ++j) {
        const double z1 = std::min(s_.z[j + 1], top);
        const double f = (z1 - s_.z[j]) / (s_.z[j + 1] - s_.z[j]);
        const double u1 = u[j] + f * (u[j + 1] - u[j]);
        q += 0.5 * (u[j] + u1) * (z1 - s_.z[j]);
      }
      if (top > s_.z.back())
        q += u[nz - 1] * (top - s_.z.back());
      flux_[c] = q;
      if (n > 0) {
        volume_[c] = volume_[c - nx] + 0.5 * (flux_[c - nx] + q) * (s_.t[n] - s_.t[n - 1]);
      }
    }
  }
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

}  // namespace kelp::sph
