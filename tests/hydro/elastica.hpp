// Independent reference for the static tests: the planar inextensible elastica of a stem
// clamped at angle theta0 from the vertical (+z) towards +x, under a distributed load per unit
// length f(theta) = (f_x, f_z) that depends only on the local angle (flow-normal drag, dead
// weight, buoyancy). Solved by shooting on the tip angle: integrate the Kirchhoff equations
// from the free tip (M = 0, F = 0) to the clamp with RK4 and bisect theta_tip until
// theta(0) = theta0.
#pragma once

#include <array>
#include <cmath>
#include <functional>
#include <stdexcept>

namespace kelp::test {

struct Elastica {
  double tip_x = 0.0, tip_z = 0.0;    // tip relative to the clamp [m]
  double load_x = 0.0, load_z = 0.0;  // resultant of the distributed load [N]
  double tip_angle = 0.0;             // [rad]
  double clamp_angle_error = 0.0;     // |theta(0) - theta0| of the converged shot [rad]
};

using LoadOfAngle = std::function<std::array<double, 2>(double theta)>;

// State (theta, M, Fx, Fz, x, z): F is the resultant of the load beyond s, M its moment
// about the point s (about +y), x, z the position relative to the tip.
inline std::array<double, 6> elastica_rate(const std::array<double, 6>& y, double EI,
                                           const LoadOfAngle& f) {
  const double th = y[0];
  const std::array<double, 2> q = f(th);
  return {y[1] / EI,   -(std::cos(th) * y[2] - std::sin(th) * y[3]), -q[0], -q[1], std::sin(th),
          std::cos(th)};
}

// Integrates from the tip (s = L) with angle theta_tip down to the clamp; returns the state.
inline std::array<double, 6> shoot(double L, double EI, double theta_tip, const LoadOfAngle& f,
                                   int steps) {
  std::array<double, 6> y{theta_tip, 0, 0, 0, 0, 0};
  const double h = -L / steps;
  for (int i = 0; i < steps; ++i) {
    auto add = [](const std::array<double, 6>& a, const std::array<double, 6>& b, double c) {
      std::array<double, 6> r;
      for (int k = 0; k < 6; ++k)
        r[k] = a[k] + c * b[k];
      return r;
    };
    const auto k1 = elastica_rate(y, EI, f);
    const auto k2 = elastica_rate(add(y, k1, 0.5 * h), EI, f);
    const auto k3 = elastica_rate(add(y, k2, 0.5 * h), EI, f);
    const auto k4 = elastica_rate(add(y, k3, h), EI, f);
    for (int k = 0; k < 6; ++k)
      y[k] += h / 6.0 * (k1[k] + 2 * k2[k] + 2 * k3[k] + k4[k]);
  }
  return y;
}

// Bisects theta_tip in [lo, hi] (theta(0) - theta0 must change sign) until the bracket is at
// round-off.
inline Elastica solve_elastica(double L, double EI, double theta0, const LoadOfAngle& f, double lo,
                               double hi, int steps = 4000) {
  auto g = [&](double th) { return shoot(L, EI, th, f, steps)[0] - theta0; };
  double glo = g(lo);
  const double ghi = g(hi);
  if (glo * ghi > 0.0)
    throw std::runtime_error("elastica: tip angle not bracketed");
  for (int it = 0; it < 200 && hi - lo > 4e-16 * std::abs(hi); ++it) {
    const double mid = 0.5 * (lo + hi);
    const double gm = g(mid);
    if ((gm < 0.0) == (glo < 0.0)) {
      lo = mid;
      glo = gm;
    } else {
      hi = mid;
    }
  }
  const double th = 0.5 * (lo + hi);
  const std::array<double, 6> y = shoot(L, EI, th, f, steps);
  Elastica e;
  e.tip_angle = th;
  e.tip_x = -y[4];
  e.tip_z = -y[5];
  e.load_x = y[2];
  e.load_z = y[3];
  e.clamp_angle_error = std::abs(y[0] - theta0);
  return e;
}

}  // namespace kelp::test
