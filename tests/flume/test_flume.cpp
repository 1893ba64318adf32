// The reference-wave flume (H 0.09 m, T 1.40 s, h 0.35 m; L = 2.28 m, kh = 0.96) in 2D against
// second-order Stokes theory. Layout (docs/WAVES.md): piston at x = 0, gauges at 1.71 m and
// 2.28 m (= 1 L, the stem position; 0.25 L apart for Goda & Suzuki), velocity probe at
// (2.28, 0.175) m (mid-depth), damping zone from 2.8 m to the far wall at 5.25 m (1.07 L).
//  - Smoke (default suite): coarse dp, gauge at 1.0 m, 2 waves after the ramp.
//  - Validation (ctest label validation): the CI-size resolution, >= 5 waves at the stem gauge.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "flume_run.hpp"
#include "hydro/wave_analysis.hpp"

namespace kelp::flume {
namespace {

const hydro::StokesWave kStokes(kHeight, kPeriod, kDepth);

double group_velocity() {
  const double kh = kStokes.k() * kDepth;
  return 0.5 * (1 + 2 * kh / std::sinh(2 * kh)) * kStokes.omega() / kStokes.k();
}

// Start of the analysis window at x: the ramped front (ramp_periods T) has passed x travelling
// at the group velocity, plus one period.
double window_start(const FlumeRunConfig& c, double x) {
  return c.ramp_periods * kPeriod + x / group_velocity() + kPeriod;
}

struct Measured {
  hydro::CrossingStats eta, u;
  std::complex<double> a1, a2;  // elevation harmonics [m]
  double u1 = 0;                // first-harmonic amplitude of u [m/s]
};

// Statistics over [t0, t0 + (waves + 1) T] (which holds >= `waves` complete zero-up-crossing
// waves), harmonics over exactly `waves` periods from t0.
Measured measure(const FlumeRecord& r, std::size_t gauge, std::size_t probe, double t0, int waves) {
  const double t1 = t0 + waves * kPeriod;
  Measured m;
  m.eta = hydro::zero_crossing_stats(r.t, r.eta[gauge], t0, t1 + kPeriod);
  m.u = hydro::zero_crossing_stats(r.t, r.u[probe], t0, t1 + kPeriod);
  const auto z = hydro::harmonic_fit(r.t, r.eta[gauge], kStokes.omega(), 3, t0, t1);
  m.a1 = z[1];
  m.a2 = z[2];
  m.u1 = std::abs(hydro::harmonic_fit(r.t, r.u[probe], kStokes.omega(), 3, t0, t1)[1]);
  return m;
}

// 2D smoke run (8-30 s, by machine load): dp = 0.035 m (h/dp = 10, H/dp = 2.6), laminar viscosity,
// a 2.52 m flume with the beach from 1.0 m, the gauge at 0.5 m (0.22 L: the paddle's evanescent
// modes are down to ~1 %, e^(-pi x / h)), 1-period ramp, >= 2 waves: the period within 1 % and the
// height within 5 % (the validation bands, at the generation gauge), mass exact.
TEST(Flume, Smoke2DRegularWave) {
  FlumeRunConfig c;
  c.dp = 0.035;
  c.viscosity = sph::Viscosity::Laminar;  // as the validation run (see there)
  c.length = 2.52;
  c.beach_start = 1.0;
  c.beach_end = 2.52;
  c.ramp_periods = 1;
  c.gauges_x = {0.5};
  c.probes_x = {0.5};
  const double t0 = window_start(c, 0.5);
  c.t_end = t0 + 3 * kPeriod + 0.05;
  const auto r = run_flume<2>(c);
  const auto m = measure(r, 0, 0, t0, 2);
  std::printf("smoke: %ld steps, %.1f s wall; waves %d, T %.4f s, H %.4f m (%+.1f %%)\n", r.steps,
              r.wall_s, m.eta.waves, m.eta.period, m.eta.height,
              100 * (m.eta.height / kHeight - 1));
  EXPECT_GE(m.eta.waves, 2);
  EXPECT_NEAR(m.eta.period / kPeriod, 1.0, 0.01);
  EXPECT_NEAR(m.eta.height / kHeight, 1.0, 0.05);
  EXPECT_EQ(r.fluid_count1, r.fluid_count0);
  EXPECT_DOUBLE_EQ(r.fluid_mass1, r.fluid_mass0);
}

// CI-size validation (~2 min, label validation): dp = 0.025 m (H/dp = 3.6, h/dp = 14),
// coefsound 10, Verlet, laminar viscosity (nu = 1e-6 m^2/s: the artificial viscosity acts
// like nu = alpha h c0 / 8 = 8e-4 m^2/s here, whose bed boundary layer damps the wave;
// docs/WAVES.md), 2nd-order paddle with a 2-period ramp, 5 waves after the ramp.
//  - generation gauge x = 0.5 m (0.22 L): height within 5 %, period within 1 %, crest and
//    trough within 0.05 H of 2nd-order Stokes;
//  - stem gauge x = 2.28 m (1 L): period within 1 %;
//  - both: first-harmonic u at mid-depth within 10 % of linear theory for the local elevation
//    amplitude (the kinematics; the absolute u is low with the height, printed);
//  - reflection from the gauges 1.71 / 2.28 m (0.25 L apart): Kr < 0.10;
//  - mass: no fluid particle lost, total mass unchanged.
// The stem gauge's height, crest, trough and u against the target wave are printed, not
// asserted: at this resolution the wave loses ~15 % of its height over the first wavelength
// (docs/WAVES.md, convergence), and u/Stokes scatters by +-2 % with the thread count.
TEST(Flume, Validation2DReferenceWave) {
  FlumeRunConfig c;
  c.dp = 0.025;
  c.viscosity = sph::Viscosity::Laminar;
  c.gauges_x = {0.5, 1.71, 2.28};
  c.probes_x = {0.5, 2.28};
  const int waves = 5;
  c.t_end = window_start(c, 2.28) + (waves + 1) * kPeriod + 0.05;
  const auto r = run_flume<2>(c);
  const double a = 0.5 * kHeight;
  const double eta2 = kStokes.eta(0, 0) - a;  // bound 2nd-harmonic amplitude, 8.2 mm
  const double crest = a + eta2, trough = -a + eta2;
  const double u_amp = kStokes.u_amplitude(c.probe_z);
  const double u_per_a = u_amp / a;  // omega cosh(kz) / sinh(kh) [1/s]
  std::printf("validation: %zu particles, %ld steps, %.1f s wall\n", r.particles, r.steps,
              r.wall_s);
  const char* names[] = {"generation 0.50 m", "stem 2.28 m"};
  const std::size_t gauge_of[] = {0, 2};
  Measured at[2];
  for (int g = 0; g < 2; ++g) {
    const double x = c.gauges_x[gauge_of[g]];
    at[g] = measure(r, gauge_of[g], static_cast<std::size_t>(g), window_start(c, x), waves);
    const auto& m = at[g];
    std::printf(
        "%s: %d waves, T %.4f s (%+.2f %%), H %.4f m (%+.1f %%), crest %.4f (Stokes %.4f), "
        "trough %.4f (Stokes %.4f), a1 %.4f, a2 %.4f (bound %.4f), u (max-min)/2 %.4f m/s "
        "(Stokes %.4f, %+.1f %%), u1 %.4f m/s (Stokes %+.1f %%, linear theory of the local a1 "
        "%+.1f %%)\n",
        names[g], m.eta.waves, m.eta.period, 100 * (m.eta.period / kPeriod - 1), m.eta.height,
        100 * (m.eta.height / kHeight - 1), m.eta.crest, crest, m.eta.trough, trough,
        std::abs(m.a1), std::abs(m.a2), eta2, 0.5 * m.u.height, u_amp,
        100 * (0.5 * m.u.height / u_amp - 1), m.u1, 100 * (m.u1 / u_amp - 1),
        100 * (m.u1 / (std::abs(m.a1) * u_per_a) - 1));
  }
  const auto& g0 = at[0];
  EXPECT_GE(g0.eta.waves, waves);
  EXPECT_NEAR(g0.eta.height / kHeight, 1.0, 0.05);
  EXPECT_NEAR(g0.eta.period / kPeriod, 1.0, 0.01);
  EXPECT_NEAR(g0.eta.crest, crest, 0.05 * kHeight);
  EXPECT_NEAR(g0.eta.trough, trough, 0.05 * kHeight);
  EXPECT_GT(g0.eta.crest, -g0.eta.trough);  // the 2nd-order crest-trough asymmetry
  const auto& g1 = at[1];
  EXPECT_GE(g1.eta.waves, waves);
  EXPECT_NEAR(g1.eta.period / kPeriod, 1.0, 0.01);
  // Kinematics: the first-harmonic velocity at mid-depth is that of linear theory for the
  // locally measured first-harmonic elevation, within 10 %, at both gauges. (Against the
  // target wave it is 8-15 % low at the stem, with the height: docs/WAVES.md.)
  for (const auto& m : at)
    EXPECT_NEAR(m.u1 / (std::abs(m.a1) * u_per_a), 1.0, 0.10);
  // Reflection: first harmonics at 1.71 and 2.28 m over the 5 waves at the stem gauge.
  const double t0 = window_start(c, 2.28), t1 = t0 + waves * kPeriod;
  const auto z1 = hydro::harmonic_fit(r.t, r.eta[1], kStokes.omega(), 3, t0, t1);
  const auto z2 = hydro::harmonic_fit(r.t, r.eta[2], kStokes.omega(), 3, t0, t1);
  const auto split = hydro::goda_suzuki(z1[1], 1.71, z2[1], 2.28, kStokes.k());
  std::printf("reflection: incident %.4f m, reflected %.4f m, Kr = %.3f\n", split.incident,
              split.reflected, split.coefficient());
  EXPECT_LT(split.coefficient(), 0.10);
  EXPECT_EQ(r.fluid_count1, r.fluid_count0);
  EXPECT_DOUBLE_EQ(r.fluid_mass1, r.fluid_mass0);
}

}  // namespace
}  // namespace kelp::flume
