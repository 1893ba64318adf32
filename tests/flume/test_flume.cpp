// The reference-wave flume (H 0.09 m, T 1.40 s, h 0.35 m; L = 2.28 m, kh = 0.96) in 2D against
// second-order Stokes theory. Layout (docs/WAVES.md): piston at x = 0, gauges at 1.71 m and
// 2.28 m (= 1 L, the stem position; 0.25 L apart for Goda & Suzuki), velocity probe at
// (2.28, 0.175) m (mid-depth), damping zone from 2.8 m to the far wall at 5.25 m (1.07 L).
//  - Smoke (default suite): coarse dp, gauge at 1.0 m, 2 waves after the ramp.
//  - Validation (ctest label validation): the CI-size resolution, >= 5 waves at the stem gauge.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <vector>

#include "flume_run.hpp"
#include "hydro/wave_analysis.hpp"
#include "hydro/wavemaker.hpp"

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
// coefh 1.2 (h = 1.70 dp: with 1.0 the wave lost 15 % of its height over the first
// wavelength, with 1.2 9 %; docs/WAVES.md), coefsound 10, Verlet, laminar viscosity (nu = 1e-6
// m^2/s: the artificial viscosity acts like nu = alpha h c0 / 8 = 8e-4 m^2/s here, whose bed
// boundary layer damps the wave; docs/WAVES.md), 2nd-order paddle with a 2-period ramp, 5 waves
// after the ramp.
//  - generation gauge x = 0.5 m (0.22 L): height within 5 %, period within 1 %, crest and
//    trough within 0.05 H of 2nd-order Stokes;
//  - stem gauge x = 2.28 m (1 L): period within 1 %;
//  - both: first-harmonic u at mid-depth within 10 % of linear theory for the measured wave
//    field there: incident and reflected first harmonics I, R from a gauge pair 0.25 L apart
//    (0.5 / 1.07 m and 1.71 / 2.28 m, Goda & Suzuki), u1 = omega cosh(kz)/sinh(kh) |I e^{ikx} -
//    R e^{-ikx}| (the kinematics; the absolute u is low with the height, printed). With the
//    local elevation amplitude instead, the beach's reflection alone (Kr ~ 0.045) moves u/eta
//    by up to +-2 Kr = +-9 % along the flume;
//  - reflection from the gauges 1.71 / 2.28 m (0.25 L apart): Kr < 0.10;
//  - mass: no fluid particle lost, total mass unchanged.
// The stem gauge's height, crest, trough and u against the target wave are printed, not
// asserted: at this resolution the wave loses ~9 % of its height over the first wavelength
// (docs/WAVES.md, convergence), and u/Stokes scatters by +-2 % with the thread count.
TEST(Flume, Validation2DReferenceWave) {
  FlumeRunConfig c;
  c.dp = 0.025;
  c.coefh = 1.2;
  c.viscosity = sph::Viscosity::Laminar;
  c.gauges_x = {0.5, 0.5 + 0.25 * kStokes.wavelength(), 1.71, 2.28};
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
  const std::size_t gauge_of[] = {0, 3};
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
  // measured incident and reflected waves there, within 10 %, at both probes. (Against the
  // target wave it is 8-15 % low at the stem, with the height: docs/WAVES.md.)
  auto split_at = [&](std::size_t ga, std::size_t gb, double t0) {
    const double t1 = t0 + waves * kPeriod;
    const auto za = hydro::harmonic_fit(r.t, r.eta[ga], kStokes.omega(), 3, t0, t1);
    const auto zb = hydro::harmonic_fit(r.t, r.eta[gb], kStokes.omega(), 3, t0, t1);
    return hydro::goda_suzuki(za[1], c.gauges_x[ga], zb[1], c.gauges_x[gb], kStokes.k());
  };
  const std::size_t pair_of[2][2] = {{0, 1}, {2, 3}};
  for (int g = 0; g < 2; ++g) {
    const double x = c.probes_x[static_cast<std::size_t>(g)];
    const auto sp = split_at(pair_of[g][0], pair_of[g][1], window_start(c, x));
    const std::complex<double> e(0, kStokes.k() * x);
    const double u_pred =
        u_per_a * std::abs(sp.incident_z * std::exp(e) - sp.reflected_z * std::exp(-e));
    std::printf(
        "%s: incident %.4f m, Kr %.3f, u1 %.4f m/s vs linear theory of I and R %.4f m/s "
        "(%+.1f %%; of the local a1 %+.1f %%)\n",
        names[g], sp.incident, sp.coefficient(), at[g].u1, u_pred, 100 * (at[g].u1 / u_pred - 1),
        100 * (at[g].u1 / (std::abs(at[g].a1) * u_per_a) - 1));
    EXPECT_NEAR(at[g].u1 / u_pred, 1.0, 0.10) << names[g];
  }
  // Reflection: first harmonics at 1.71 and 2.28 m over the 5 waves at the stem gauge.
  const auto split = split_at(2, 3, window_start(c, 2.28));
  std::printf("reflection: incident %.4f m, reflected %.4f m, Kr = %.3f\n", split.incident,
              split.reflected, split.coefficient());
  EXPECT_LT(split.coefficient(), 0.10);
  EXPECT_EQ(r.fluid_count1, r.fluid_count0);
  EXPECT_DOUBLE_EQ(r.fluid_mass1, r.fluid_mass0);
}

// The same CI-size flume (dp = 0.025 m, laminar, coefh 1.2) with the settings that keep the wave
// over the first wavelength (docs/WAVES.md, "What damps the wave"): mDBC walls and paddle and
// the symplectic scheme. With them the stem gauge (2.28 m = 1 L) is asserted against the target
// wave, over 5 waves:
//  - height within 5 % (the band), period within 1 %;
//  - crest and trough within 0.05 H of 2nd-order Stokes;
//  - u1 at mid-depth within 10 % of Stokes;
//  - reflection from 1.71 / 2.28 m: Kr < 0.10; mass exact.
// Measured (15 Dec 2026, one core, another job running): this test 105 s, H -3.1 %, T -0.29 %,
// crest / trough 49.3 / -38.0 mm (Stokes 53.2 / -36.8), u1 -7.5 %, Kr 0.008. kelp run of
// xmlcases/flume2d_regular.xml with the same settings (81 s): H -1.1 % (DBC and Verlet: -9.1 %;
// coefh 1.0 as well: -16.5 %).
// The CI-size 2D flume with the settings that keep the wave (xmlcases/flume2d_regular.xml).
FlumeRunConfig wave_keeping_flume() {
  FlumeRunConfig c;
  c.dp = 0.025;
  c.coefh = 1.2;
  c.viscosity = sph::Viscosity::Laminar;
  c.boundary = sph::BoundaryMethod::Mdbc;
  c.scheme = sph::TimeScheme::Symplectic;
  return c;
}

TEST(Flume, Validation2DStemGaugeWithMdbcAndSymplectic) {
  FlumeRunConfig c = wave_keeping_flume();
  c.gauges_x = {1.71, 2.28};
  c.probes_x = {2.28};
  const int waves = 5;
  c.t_end = window_start(c, 2.28) + (waves + 1) * kPeriod + 0.05;
  const auto r = run_flume<2>(c);
  const double a = 0.5 * kHeight;
  const double eta2 = kStokes.eta(0, 0) - a;
  const double crest = a + eta2, trough = -a + eta2;
  const double u_amp = kStokes.u_amplitude(c.probe_z);
  const double t0 = window_start(c, 2.28);
  const Measured m = measure(r, 1, 0, t0, waves);
  const auto za = hydro::harmonic_fit(r.t, r.eta[0], kStokes.omega(), 3, t0, t0 + waves * kPeriod);
  const auto zb = hydro::harmonic_fit(r.t, r.eta[1], kStokes.omega(), 3, t0, t0 + waves * kPeriod);
  const auto split = hydro::goda_suzuki(za[1], c.gauges_x[0], zb[1], c.gauges_x[1], kStokes.k());
  std::printf(
      "stem gauge 2.28 m (mDBC, symplectic, coefh 1.2; %zu particles, %.1f s wall): %d waves, "
      "T %.4f s (%+.2f %%), H %.4f m (%+.1f %%), crest %.4f (Stokes %.4f), trough %.4f (Stokes "
      "%.4f), u1 %.4f m/s (Stokes %.4f, %+.1f %%), Kr %.3f\n",
      r.particles, r.wall_s, m.eta.waves, m.eta.period, 100 * (m.eta.period / kPeriod - 1),
      m.eta.height, 100 * (m.eta.height / kHeight - 1), m.eta.crest, crest, m.eta.trough, trough,
      m.u1, u_amp, 100 * (m.u1 / u_amp - 1), split.coefficient());
  EXPECT_GE(m.eta.waves, waves);
  EXPECT_NEAR(m.eta.height / kHeight, 1.0, 0.05);
  EXPECT_NEAR(m.eta.period / kPeriod, 1.0, 0.01);
  EXPECT_NEAR(m.eta.crest, crest, 0.05 * kHeight);
  EXPECT_NEAR(m.eta.trough, trough, 0.05 * kHeight);
  EXPECT_NEAR(m.u1 / u_amp, 1.0, 0.10);
  EXPECT_LT(split.coefficient(), 0.10);
  EXPECT_EQ(r.fluid_count1, r.fluid_count0);
  EXPECT_DOUBLE_EQ(r.fluid_mass1, r.fluid_mass0);
}

// The sign of Madsen's 2nd-order paddle term: the flume above, run with a 1st- and a 2nd-order
// paddle, 9 gauges every 0.25 m over 0.5-2.5 m (0.88 of the 2.28 m beat length between the bound
// and the free 2nd harmonic). At each gauge the free part of the 2nd harmonic is Z2 - C Z1^2
// (C = eta2 / a^2 = 4.05 1/m, the Stokes bound harmonic of the local first harmonic), fitted by
// F e^{i k2 x} (k2 = 8.26 1/m: the free wave at 2 omega), over 4 periods after the free wave's
// front (c_g = 0.56 m/s) has passed the last gauge. The X2 term's own wave is F2 - F1. Asserted:
// it opposes the 1st-order paddle's free wave (phase within twice its standard error of 180
// deg; sigma_F = rms / sqrt(9) per run, from the fits' residuals over the 9 gauges) and
// reduces the free wave, and its amplitude matches linear theory, Biesel's m1(k2 h) X2 =
// 1.53 mm, within twice its standard error (the same flume radiates 1.01-1.06 of Biesel for a
// 2 omega motion alone, the transfer test below).
// Measured (15 Dec 2026, session 7, with the bed under the paddle mirrored through the face's
// lower edge, PaddleWallGhosts; 150 s on one core): F1 3.46 mm, F2 1.67 mm, F2 - F1 1.90 +-
// 0.26 mm (1.24 of theory) at 166 +- 8 deg from F1. Before that fix the bed under the paddle had
// no pressure and the X2 wave was 1.10 +- 0.22 mm (0.72 of theory, 2 sigma low) with F2 2.21 mm.
// The 1st-order paddle's free wave is 2.3 times the theory's 1.53 mm; what makes the rest is
// not known, and it leaves a beat in |Z2| of 6.0-9.2 mm along the flume with the 2nd-order
// paddle (4.7-11.4 mm with the 1st). Before coefh 1.2, mDBC and the symplectic scheme, F2 - F1
// was measured at 126 deg from F1 (docs/WAVES.md).
TEST(Flume, ValidationSecondOrderPaddleTermOpposesTheFreeHarmonic) {
  const double k2 = hydro::wave_number(2.0 * kStokes.omega(), kDepth);
  const double a = 0.5 * kHeight;
  const double bound = (kStokes.eta(0, 0) - a) / (a * a);  // C [1/m]
  const double x2 = hydro::madsen_piston_second_order(kHeight, kStokes.k(), kDepth);
  const double theory = hydro::biesel_piston_transfer(k2 * kDepth) * x2;
  const double cg2 =
      0.5 * (1 + 2 * k2 * kDepth / std::sinh(2 * k2 * kDepth)) * 2.0 * kStokes.omega() / k2;
  std::complex<double> free[2];
  double sigma[2] = {0, 0};  // standard error of F [m]
  for (int order = 1; order <= 2; ++order) {
    FlumeRunConfig c = wave_keeping_flume();
    c.order = order == 1 ? hydro::WaveOrder::First : hydro::WaveOrder::Second;
    c.gauges_x.clear();
    for (int g = 0; g < 9; ++g)
      c.gauges_x.push_back(0.5 + 0.25 * g);
    c.probes_x = {2.28};
    const double t0 = c.ramp_periods * kPeriod + c.gauges_x.back() / cg2;
    const double t1 = t0 + 4 * kPeriod;
    c.t_end = t1 + 0.05;
    const auto r = run_flume<2>(c);
    // Least squares of the free parts on e^{i k2 x}: F = sum conj(e) f / sum |e|^2.
    std::complex<double> num = 0;
    std::vector<std::complex<double>> parts;
    for (std::size_t g = 0; g < c.gauges_x.size(); ++g) {
      const auto z = hydro::harmonic_fit(r.t, r.eta[g], kStokes.omega(), 3, t0, t1);
      const std::complex<double> f = z[2] - bound * z[1] * z[1];
      parts.push_back(f);
      num += std::exp(std::complex<double>(0, -k2 * c.gauges_x[g])) * f;
      std::printf("order %d, x %.2f m: |Z1| %.4f m, |Z2| %.4f m (bound %.4f), |free| %.4f m\n",
                  order, c.gauges_x[g], std::abs(z[1]), std::abs(z[2]), bound * std::norm(z[1]),
                  std::abs(f));
    }
    const auto n = static_cast<double>(c.gauges_x.size());
    free[order - 1] = num / n;
    double square = 0;
    for (std::size_t g = 0; g < parts.size(); ++g) {
      const std::complex<double> e(0, k2 * c.gauges_x[g]);
      square += std::norm(parts[g] - free[order - 1] * std::exp(e));
    }
    sigma[order - 1] = std::sqrt(square / n) / std::sqrt(n);
    std::printf(
        "order %d: free 2nd harmonic F = %.5f m (%.0f deg, standard error %.5f m), "
        "%.1f s wall\n",
        order, std::abs(free[order - 1]), std::arg(free[order - 1]) * 180 / M_PI, sigma[order - 1],
        r.wall_s);
  }
  const std::complex<double> x2_wave = free[1] - free[0];
  const double sigma_wave = std::hypot(sigma[0], sigma[1]);    // [m]
  const double angle = std::abs(std::arg(x2_wave / free[0]));  // [rad], in [0, pi]
  const double sigma_angle = sigma_wave / std::abs(x2_wave);   // [rad]
  std::printf(
      "X2 term's wave %.5f +- %.5f m (theory m1(k2h) X2 = %.5f m), %.0f +- %.0f deg "
      "from the 1st-order paddle's free wave\n",
      std::abs(x2_wave), sigma_wave, theory, angle * 180 / M_PI, sigma_angle * 180 / M_PI);
  EXPECT_GT(angle, M_PI - 2 * sigma_angle);
  EXPECT_LT(std::abs(free[1]), std::abs(free[0]));
  EXPECT_NEAR(std::abs(x2_wave), theory, 2 * sigma_wave);
}

// The SPH piston's linear transfer away from the reference wave's kh: a paddle moving as
// X = A sin(2 omega t) (the frequency of the reference wave's 2nd harmonic; k2 h = 2.89, wave
// length 0.76 m = 30 dp, Biesel H/S0 = m1 = 1.92) with A = 5 mm and A = 0.8 mm (the size of
// Madsen's term X2 for the reference wave), 1-period ramp, 2.5 m flume with a beach from
// 1.5 m, dp = 0.025 m: the first harmonic of the elevation at 0.5, 0.75 and 1.0 m against
// Biesel's m1 A within 10 % (measured 1.01-1.06 of it; the lattice start and the laminar
// decay). ~2 x 40 s on one core (label validation).
TEST(Flume, ValidationPaddleTransferAtTwiceTheWaveFrequency) {
  struct Harmonic : hydro::PaddleMotion {
    double amp, omega, ramp;
    Harmonic(double a, double w, double r) : amp(a), omega(w), ramp(r) {}
    double displacement(double t) const override {
      return hydro::half_cosine_ramp(t, ramp) * amp * std::sin(omega * t);
    }
    double velocity(double t) const override {
      return hydro::half_cosine_ramp_rate(t, ramp) * amp * std::sin(omega * t) +
             hydro::half_cosine_ramp(t, ramp) * amp * omega * std::cos(omega * t);
    }
    double target_elevation(double, double) const override { return 0; }
  };
  const double w2 = 2 * kStokes.omega();
  const double k2 = hydro::wave_number(w2, kDepth);
  const double m1 = hydro::biesel_piston_transfer(k2 * kDepth);
  for (const double amp : {0.005, 0.0008}) {
    sph::WaveFlumeSpec<2> spec;
    spec.depth = kDepth;
    spec.length = 2.5;
    spec.beach = {1.5, 2.5, 10, 0};
    spec.fluid.dp = 0.025;
    spec.fluid.coefsound = 10;
    spec.fluid.viscosity = sph::Viscosity::Laminar;
    spec.fluid.scheme = sph::TimeScheme::Verlet;
    const double period = 2 * M_PI / w2;
    auto flume = sph::make_wave_flume<2>(spec, std::make_shared<Harmonic>(amp, w2, period), amp);
    auto& sim = *flume.sim;
    sph::GaugeSampler<2> gauge(sim.model(), sim.domain());
    const std::vector<double> xs = {0.5, 0.75, 1.0};
    std::vector<double> t;
    std::vector<std::vector<double>> eta(xs.size());
    const double t0 = 5 * period, t1 = t0 + 4 * period;
    for (int k = 0; 0.01 * k <= t1 + 0.02; ++k) {
      if (k > 0)
        sim.advance_to(0.01 * k);
      gauge.bind(sim.particles());
      t.push_back(0.01 * k);
      for (std::size_t g = 0; g < xs.size(); ++g)
        eta[g].push_back(gauge.elevation(sph::Vec<2>(xs[g], 0)) - kDepth);
    }
    for (std::size_t g = 0; g < xs.size(); ++g) {
      const double a = std::abs(hydro::harmonic_fit(t, eta[g], w2, 2, t0, t1)[1]);
      std::printf("A %.4f m, x %.2f m: amplitude %.5f m, Biesel m1 A %.5f m (ratio %.3f)\n", amp,
                  xs[g], a, m1 * amp, a / (m1 * amp));
      EXPECT_NEAR(a / (m1 * amp), 1.0, 0.10) << "A = " << amp << ", x = " << xs[g];
    }
  }
}

}  // namespace
}  // namespace kelp::flume
