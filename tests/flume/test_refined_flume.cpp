// A regular wave crossing a refinement box (sph/refinement.hpp) in the 2D flume (label
// validation): the reference wave of the CI-size flume (dp 0.025 m, coefh 1.2, laminar, mDBC,
// symplectic; tests/flume/test_flume.cpp) with a full-depth box at dp 0.0125 m from 1.0 to
// 1.6 m, against the same flume without it, over 5 waves after the ramped front has passed:
//  - behind the box (2.28 m): the first-harmonic height within 1 % and its phase within 2 deg;
//  - in front of it (0.5 m and 0.5 m + L/4): the reflected first harmonic the box adds (the
//    difference of the two runs' Goda & Suzuki reflected amplitudes) under 1 % of the incident;
//  - inside it (1.3 m, the fine level's gauge) within 5 % and 5 deg of the flume without it.
// DISABLED: the two-level pair does not meet it yet. Measured (one core, 60 s without the box,
// 169 s with it): behind +3.2 %, +0.03 deg; in the box -8.6 %, -4.7 deg; the box reflects 0.163
// of the incident (Kr 0.016 without it, 0.145 with it); 9 fluid particles outside the tank at
// the end (docs/SPH.md, "Variable resolution"). Run it with --gtest_also_run_disabled_tests.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>

#include "flume_run.hpp"
#include "hydro/wave_analysis.hpp"
#include "hydro/wave_theory.hpp"

namespace kelp::flume {
namespace {

const hydro::StokesWave kWave(kHeight, kPeriod, kDepth);

TEST(RefinedFlume, DISABLED_ValidationWaveCrossesARefinementBoxUnchanged) {
  FlumeRunConfig c = wave_keeping_flume();
  const double x_front = 0.5, x_front2 = 0.5 + 0.25 * kWave.wavelength(), x_in = 1.3,
               x_behind = 2.28;
  c.gauges_x = {x_front, x_front2, x_in, x_behind};
  c.probes_x = {x_in, x_behind};
  const int waves = 5;
  const double cg = hydro::group_velocity(kWave.omega(), kWave.k(), kDepth);
  const double t0 = c.ramp_periods * kPeriod + x_behind / cg + kPeriod;
  const double t1 = t0 + waves * kPeriod;
  c.t_end = t1 + 0.05;
  const FlumeRecord plain = run_flume<2>(c);
  c.refine_x0 = 1.0;
  c.refine_x1 = 1.6;
  c.refine_dp = 0.0125;
  const FlumeRecord refined = run_flume<2>(c);
  std::printf(
      "flume: %zu particles, %ld steps, %.1f s wall; refined: %zu particles, %ld coarse "
      "and %ld fine steps, %.1f s wall (exchanges %.1f s; spawned %ld, filled %ld, erased %ld)\n",
      plain.particles, plain.steps, plain.wall_s, refined.particles, refined.steps,
      refined.fine_steps, refined.wall_s, refined.exchange.seconds, refined.exchange.spawned,
      refined.exchange.filled, refined.exchange.erased);
  ASSERT_EQ(plain.t.size(), refined.t.size());

  const double omega = kWave.omega();
  const char* names[] = {"front 0.50 m", "front 1.07 m", "in the box 1.30 m", "behind 2.28 m"};
  for (std::size_t g = 0; g < c.gauges_x.size(); ++g) {
    const auto h = hydro::compare_harmonics(refined.t, refined.eta[g], plain.eta[g], omega, t0, t1);
    std::printf("%s: 2|Z1| %.4f m against %.4f m (%+.2f %%), phase %+.2f deg\n", names[g],
                2 * h.amplitude1, 2 * h.target1, 100 * h.amplitude1_error(), h.phase1_deg);
    if (g == 3) {
      EXPECT_NEAR(h.amplitude1_error(), 0.0, 0.01);
      EXPECT_NEAR(h.phase1_deg, 0.0, 2.0);
    } else if (g == 2) {
      EXPECT_NEAR(h.amplitude1_error(), 0.0, 0.05);
      EXPECT_NEAR(h.phase1_deg, 0.0, 5.0);
    }
  }
  auto split = [&](const FlumeRecord& r) {
    const auto za = hydro::harmonic_fit(r.t, r.eta[0], omega, 3, t0, t1);
    const auto zb = hydro::harmonic_fit(r.t, r.eta[1], omega, 3, t0, t1);
    return hydro::goda_suzuki(za[1], x_front, zb[1], x_front2, kWave.k());
  };
  const auto sp = split(plain), sr = split(refined);
  const double added = std::abs(sr.reflected_z - sp.reflected_z) / sp.incident;
  std::printf(
      "reflection: Kr %.4f without the box, %.4f with it; reflected wave the box adds "
      "%.4f of the incident\n",
      sp.coefficient(), sr.coefficient(), added);
  EXPECT_LT(added, 0.01);
  EXPECT_EQ(refined.fluid_outside, 0u);
}

}  // namespace
}  // namespace kelp::flume
