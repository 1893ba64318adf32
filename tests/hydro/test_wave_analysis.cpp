// Wave record analysis on synthetic records with known answers: zero-up-crossing statistics
// of a 2nd-order Stokes record, harmonic amplitudes, and the Goda & Suzuki split of a partly
// standing wave into its incident and reflected parts.
#include <cmath>
#include <complex>
#include <vector>

#include <gtest/gtest.h>

#include "hydro/wave_analysis.hpp"
#include "hydro/wave_theory.hpp"

namespace kh = kelp::hydro;

TEST(WaveAnalysis, CrossingsAndHarmonicsOfStokesRecord) {
  const kh::StokesWave w(0.09, 1.4, 0.35, 9.81);
  std::vector<double> t, eta;
  for (int i = 0; i <= 1400; ++i) {
    t.push_back(0.01 * i);
    eta.push_back(w.eta(0.7, t.back()));
  }
  const auto s = kh::zero_crossing_stats(t, eta, 0.0, 14.0);
  const double a2 = w.eta(0, 0) - 0.045;  // eta at the crest phase minus a
  EXPECT_GE(s.waves, 8);
  EXPECT_NEAR(s.period, 1.4, 1e-4);
  // Sampled at T/140: extrema within (pi/140)^2/2 ~ 2.5e-4 relative of the true ones.
  EXPECT_NEAR(s.height, 0.09, 3e-5);
  EXPECT_NEAR(s.crest, 0.045 + a2, 3e-5);
  EXPECT_NEAR(s.trough, -0.045 + a2, 3e-5);
  const auto z = kh::harmonic_fit(t, eta, w.omega(), 3, 0.0, 14.0);
  EXPECT_NEAR(std::abs(z[1]), 0.045, 1e-12);
  EXPECT_NEAR(std::abs(z[2]), a2, 1e-12);
  EXPECT_NEAR(std::abs(z[3]), 0.0, 1e-12);
  EXPECT_NEAR(z[0].real(), 0.0, 1e-12);
}

TEST(WaveAnalysis, GodaSuzukiSeparatesIncidentAndReflected) {
  const double k = 2.7529, omega = 2 * 3.14159265358979323846 / 1.4;
  const double ai = 0.045, ar = 0.006, phr = 0.9;
  std::vector<double> t, e1, e2;
  const double x1 = 1.71, x2 = 2.28;
  for (int i = 0; i <= 700; ++i) {
    const double tt = 0.01 * i;
    t.push_back(tt);
    e1.push_back(ai * std::cos(k * x1 - omega * tt) + ar * std::cos(k * x1 + omega * tt + phr));
    e2.push_back(ai * std::cos(k * x2 - omega * tt) + ar * std::cos(k * x2 + omega * tt + phr));
  }
  const auto z1 = kh::harmonic_fit(t, e1, omega, 1, 0.0, 7.0);
  const auto z2 = kh::harmonic_fit(t, e2, omega, 1, 0.0, 7.0);
  const auto r = kh::goda_suzuki(z1[1], x1, z2[1], x2, k);
  EXPECT_NEAR(r.incident, ai, 1e-10);
  EXPECT_NEAR(r.reflected, ar, 1e-10);
  EXPECT_NEAR(r.coefficient(), ar / ai, 1e-9);
  // The complex amplitudes: Z(x) = I e^{ikx} + R e^{-ikx} with I = ai, R = ar e^{-i phr}.
  EXPECT_NEAR(std::abs(r.incident_z - ai), 0.0, 1e-10);
  EXPECT_NEAR(std::abs(r.reflected_z - std::polar(ar, -phr)), 0.0, 1e-10);
  // Half a wavelength apart the two gauges see the same amplitudes: refused.
  EXPECT_THROW(kh::goda_suzuki(z1[1], 0.0, z2[1], 3.14159265358979323846 / k, k),
               std::invalid_argument);
}
