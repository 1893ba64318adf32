// Closed-form Euler–Bernoulli results for a clamped–free beam, used to set up runs (first-mode
// velocity field, time scales) and as references in tests and post-processing.
#pragma once

#include <cmath>

namespace kelp::mb::beam {

// beta_1 L for the first clamped-free mode: root of 1 + cos(x) cosh(x) = 0.
constexpr double kFirstModeBetaL = 1.8751040687119611;

// First natural angular frequency omega_1 = (beta_1 L)^2 sqrt(EI / (rho A L^4)) [rad/s].
inline double first_mode_omega(double EI, double mass_per_length, double length) {
  return kFirstModeBetaL * kFirstModeBetaL *
         std::sqrt(EI / (mass_per_length * std::pow(length, 4)));
}

// Unnormalised first mode shape phi_1(x) of a clamped-free beam, phi_1(0) = phi_1'(0) = 0.
inline double first_mode_shape(double x, double length) {
  const double bl = kFirstModeBetaL;
  const double b = bl / length;
  const double sigma = (std::cosh(bl) + std::cos(bl)) / (std::sinh(bl) + std::sin(bl));
  return std::cosh(b * x) - std::cos(b * x) - sigma * (std::sinh(b * x) - std::sin(b * x));
}

// Deflection w(x) under a uniform load q: q x^2 (6L^2 - 4Lx + x^2) / (24 EI) [m].
inline double uniform_load_deflection(double x, double q, double EI, double length) {
  return q * x * x * (6.0 * length * length - 4.0 * length * x + x * x) / (24.0 * EI);
}

// Deflection w(x) under a tip force P: P x^2 (3L - x) / (6 EI) [m].
inline double tip_load_deflection(double x, double P, double EI, double length) {
  return P * x * x * (3.0 * length - x) / (6.0 * EI);
}

}  // namespace kelp::mb::beam
