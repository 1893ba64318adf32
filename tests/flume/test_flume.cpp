// The reference-wave flume (H 0.09 m, T 1.40 s, h 0.35 m; L = 2.28 m, kh = 0.96) in 2D against
// second-order Stokes theory. Layout (docs/WAVES.md): piston at x = 0, gauges at 1.71 m and
// 2.28 m (= 1 L, the stem position; 0.25 L apart for Goda & Suzuki), velocity probe at
// (2.28, 0.175) m (mid-depth), damping zone from 2.8 m to the far wall at 5.25 m (1.07 L).
//  - Smoke (default suite): coarse dp, gauge at 1.0 m, 2 waves after the ramp.
//  - Validation (ctest label validation): the CI-size resolution, >= 5 waves at the stem gauge.
#include <gtest/gtest.h>
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <iterator>
#include <vector>

#include "flume_run.hpp"
#include "hydro/wave_analysis.hpp"
#include "hydro/wavemaker.hpp"

namespace kelp::flume {
namespace {

const hydro::StokesWave kStokes(kHeight, kPeriod, kDepth);

double group_velocity() {
  return hydro::group_velocity(kStokes.omega(), kStokes.k(), kDepth);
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

// 2D smoke run (7 s on one core; 14 s with 2 threads while another run shares the machine):
// dp = 0.025 m (H/dp = 3.6, h/dp = 14), coefh 1.2, laminar viscosity, a 2.5 m flume with the
// beach from 1.0 m, the gauge at 0.5 m (0.22 L: the paddle's evanescent modes are down to ~1 %,
// e^(-pi x / h)), 2-period ramp, 3 waves: the zero-crossing period within 1 % and the
// first-harmonic wave height 2 |Z1| within 5 % (the validation bands, at the generation gauge),
// no fluid outside the tank at the end. Measured (1 and 2 threads): T +0.04 to +0.5 %, 2 |Z1| -1.2
// to -2.3 % (the zero-crossing height, printed, +3.8 to +4.6 %: the crests and troughs carry
// particle noise and the near beach's reflection). The first harmonic is asserted rather than the
// zero-crossing height, and dp 0.025 m over 3 waves rather than a coarser, shorter run: with 2
// threads (whose sums differ at round-off from run to run) a dp = 0.035 m run over 2 waves
// reads H -1.0 to -6.9 % and T +0.5 to +2.0 % over repeated runs.
TEST(Flume, Smoke2DRegularWave) {
  FlumeRunConfig c;
  c.dp = 0.025;
  c.coefh = 1.2;
  c.viscosity = sph::Viscosity::Laminar;  // as the validation run (see there)
  c.length = 2.5;
  c.beach_start = 1.0;
  c.beach_end = 2.5;
  c.ramp_periods = 2;
  c.gauges_x = {0.5};
  c.probes_x = {0.5};
  const int waves = 3;
  const double t0 = window_start(c, 0.5);
  c.t_end = t0 + (waves + 1) * kPeriod + 0.05;
  const auto r = run_flume<2>(c);
  const auto m = measure(r, 0, 0, t0, waves);
  const double height1 = 2 * std::abs(m.a1);
  std::printf(
      "smoke: %ld steps, %.1f s wall; waves %d, T %.4f s (%+.2f %%), 2|Z1| %.4f m "
      "(%+.1f %%), zero-crossing H %.4f m (%+.1f %%)\n",
      r.steps, r.wall_s, m.eta.waves, m.eta.period, 100 * (m.eta.period / kPeriod - 1), height1,
      100 * (height1 / kHeight - 1), m.eta.height, 100 * (m.eta.height / kHeight - 1));
  EXPECT_GE(m.eta.waves, waves);
  EXPECT_NEAR(m.eta.period / kPeriod, 1.0, 0.01);
  EXPECT_NEAR(height1 / kHeight, 1.0, 0.05);
  EXPECT_EQ(r.fluid_outside, 0u);
}

// CI-size validation (~2 min, label validation): dp = 0.025 m (H/dp = 3.6, h/dp = 14),
// coefh 1.2 (h = 1.70 dp: with 1.0 the wave loses 15 % of its height over the first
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
//  - no fluid particle outside the tank at the end (behind the paddle, under the bed).
// The stem gauge's height, crest, trough and u against the target wave are printed, not
// asserted: with DBC and Verlet at this resolution the wave loses ~9 % of its height over the
// first wavelength (docs/WAVES.md, "What damps the wave"), and u/Stokes scatters by +-2 % with
// the thread count.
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
  EXPECT_EQ(r.fluid_outside, 0u);
}

// The same CI-size flume (dp = 0.025 m, laminar, coefh 1.2) with the settings that keep the wave
// over the first wavelength (docs/WAVES.md, "What damps the wave"): mDBC walls and paddle and
// the symplectic scheme. With them the stem gauge (2.28 m = 1 L) is asserted against the target
// wave, over 5 waves:
//  - height within 5 %, period within 1 %;
//  - crest and trough within 0.05 H of 2nd-order Stokes;
//  - u1 at mid-depth within 10 % of Stokes;
//  - reflection from 1.71 / 2.28 m: Kr < 0.10; no fluid outside the tank.
// Measured (with the complete theory's 2nd-order paddle term; one core, another job running):
// this test 154 s, H -1.7 %, T -0.08 %, crest / trough 52.1 / -36.4 mm (Stokes 53.2 / -36.8),
// u1 -7.3 %, Kr 0.010. kelp run of xmlcases/flume2d_regular.xml (68 s): H -0.5 %
// (docs/WAVES.md; DBC and Verlet: -9.1 %; coefh 1.0 as well: -16.5 %, both with Madsen's term).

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
  EXPECT_EQ(r.fluid_outside, 0u);
}

// Joint least-squares fit of the free 2nd-harmonic parts f_{p,g} of several runs p at gauges
// x_g by F_p e^{(i k2 - mu) x_g}, one decay rate mu for all runs: mu by a scan (the F_p are
// linear given mu), then the covariance of the 1 + 2P real parameters from the Jacobian,
// s^2 (J^T J)^-1 with s^2 the residual variance, and standard errors of derived quantities by
// their gradients.
struct DecayingFreeWaveFit {
  double k2 = 0;
  std::vector<double> xs;
  std::vector<std::vector<std::complex<double>>> parts;  // [run][gauge]
  Eigen::VectorXd p;                                     // mu, Re F_0, Im F_0, Re F_1, ...
  Eigen::MatrixXd cov;

  std::complex<double> F(const Eigen::VectorXd& q, std::size_t run) const {
    return {q(1 + 2 * static_cast<Eigen::Index>(run)), q(2 + 2 * static_cast<Eigen::Index>(run))};
  }
  std::complex<double> F(std::size_t run) const { return F(p, run); }
  double mu() const { return p(0); }
  Eigen::VectorXd linear_part(double mu) const {
    Eigen::VectorXd q(1 + 2 * parts.size());
    q(0) = mu;
    double weight = 0;
    for (double x : xs)
      weight += std::exp(-2 * mu * x);
    for (std::size_t r = 0; r < parts.size(); ++r) {
      std::complex<double> num = 0;
      for (std::size_t g = 0; g < xs.size(); ++g)
        num += std::conj(std::exp(std::complex<double>(-mu, k2) * xs[g])) * parts[r][g];
      q(1 + 2 * static_cast<Eigen::Index>(r)) = (num / weight).real();
      q(2 + 2 * static_cast<Eigen::Index>(r)) = (num / weight).imag();
    }
    return q;
  }
  double residual(const Eigen::VectorXd& q) const {
    double sum = 0;
    for (std::size_t r = 0; r < parts.size(); ++r)
      for (std::size_t g = 0; g < xs.size(); ++g)
        sum += std::norm(parts[r][g] - F(q, r) * std::exp(std::complex<double>(-q(0), k2) * xs[g]));
    return sum;
  }
  void fit() {
    double best_mu = 0, best = residual(linear_part(0));
    for (double m = 0.001; m <= 2.0; m += 0.001) {
      const double s = residual(linear_part(m));
      if (s < best) {
        best = s;
        best_mu = m;
      }
    }
    p = linear_part(best_mu);
    // Jacobian of the residuals (real, imaginary per gauge and run) in the parameters.
    const auto n_obs = static_cast<Eigen::Index>(2 * parts.size() * xs.size());
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(n_obs, p.size());
    Eigen::Index row = 0;
    for (std::size_t r = 0; r < parts.size(); ++r) {
      const auto c = 1 + 2 * static_cast<Eigen::Index>(r);
      for (std::size_t g = 0; g < xs.size(); ++g, row += 2) {
        const std::complex<double> e = std::exp(std::complex<double>(-mu(), k2) * xs[g]);
        const std::complex<double> d_mu = F(r) * xs[g] * e;  // d(f - F e)/d mu
        const std::complex<double> d_re = -e, d_im = std::complex<double>(0, -1) * e;
        J(row, 0) = d_mu.real();
        J(row + 1, 0) = d_mu.imag();
        J(row, c) = d_re.real();
        J(row + 1, c) = d_re.imag();
        J(row, c + 1) = d_im.real();
        J(row + 1, c + 1) = d_im.imag();
      }
    }
    const double s2 = best / static_cast<double>(n_obs - p.size());
    cov = s2 * (J.transpose() * J).inverse();
  }
  // Standard error of a derived quantity q -> value, by a central-difference gradient.
  template <class Fn>
  double sigma(Fn value) const {
    Eigen::VectorXd grad(p.size());
    for (Eigen::Index j = 0; j < p.size(); ++j) {
      Eigen::VectorXd a = p, b = p;
      const double d = 1e-7 * std::max(1e-3, std::abs(p(j)));
      a(j) += d;
      b(j) -= d;
      grad(j) = (value(a) - value(b)) / (2 * d);
    }
    return std::sqrt(grad.dot(cov * grad));
  }
};

// The 2nd-order paddle term against the free 2nd harmonic (docs/WAVES.md, "2nd-order paddle"):
// the flume above run with three paddles, 1st order, 2nd order with Madsen's term and 2nd order
// with the complete theory's term, 9 gauges every 0.25 m over 0.5-2.5 m (0.88 of the 2.28 m beat
// length between the bound and the free 2nd harmonic). At each gauge the free part of the 2nd
// harmonic is Z2 - C Z1^2 (C = eta2 / a^2 = 4.05 1/m, the Stokes bound harmonic of the local
// first harmonic), over 4 periods after the free wave's front (c_g = 0.56 m/s) has passed the
// last gauge. The free parts of the three runs are fitted by F e^{(i k2 - mu) x} (k2 = 8.26 1/m,
// the free wave at 2 omega; one decay rate mu for the three runs: the SPH damps the 0.76 m free
// wave, 30 dp long, faster than the primary wave), so F is the free wave at the paddle, where
// theory gives it; standard errors from the joint fit's covariance (DecayingFreeWaveFit).
// Asserted:
//  - the 1st-order paddle's free wave is the complete theory's (4.37 mm) within 2 sigma, and
//    further than 2 sigma from Madsen's long-wave value m1(k2 h) X2 = 1.53 mm;
//  - each 2nd-order term reduces it (the sign of the term); the complete theory's leaves less
//    than a quarter of it;
//  - with the complete theory's term |Z2| stays with the local bound harmonic along the flume:
//    rms deviation over the 9 gauges below 10 % (no beating).
// Measured (two runs of the three paddles, ~7.5 min on one core; the
// runs differ at round-off with the threads, and so by ~0.3 mm in the free parts): the free
// wave decays as e^{-mu x}, mu = 0.31 +- 0.06 and 0.23 +- 0.06 1/m; at the paddle 4.65 +- 0.41
// and 4.62 +- 0.39 mm with the 1st-order paddle, 2.18 and 2.20 mm with Madsen's term, 0.39 +-
// 0.20 and 0.28 +- 0.18 mm with the complete theory's; |Z2| deviates from the bound harmonic by
// rms 28-31 %, 13 % and 7 % (largest 41-47 %, 23 %, 13-17 %). The complete term's own wave is
// 4.87 +- 0.47 and 4.68 +- 0.43 mm (theory 4.37) at 176-177 +- 2 deg from the free wave;
// Madsen's 2.63 +- 0.35 and 2.45 +- 0.31 mm (theory 1.53: 3 sigma off in both runs; not
// explained) at 166-174 +- 5 deg. Without the decay in the fit the free waves read ~0.7 of
// these (the mean over 0.5-2.5 m of a decaying wave).
TEST(Flume, ValidationSecondOrderPaddleTermOpposesTheFreeHarmonic) {
  const double k2 = hydro::wave_number(2.0 * kStokes.omega(), kDepth);
  const double a = 0.5 * kHeight;
  const double bound = (kStokes.eta(0, 0) - a) / (a * a);  // C [1/m]
  const double m2 = hydro::biesel_piston_transfer(k2 * kDepth);
  const hydro::SecondOrderPistonTheory complete =
      hydro::complete_piston_second_order(kHeight, kPeriod, kDepth);
  const double x2_madsen = hydro::madsen_piston_second_order(kHeight, kStokes.k(), kDepth);
  const double cg2 = hydro::group_velocity(2.0 * kStokes.omega(), k2, kDepth);
  // The three paddles and the linear theory's wave of each one's term, m1(k2 h) X2.
  struct Paddle {
    const char* name;
    hydro::WaveOrder order;
    hydro::SecondOrderTheory theory;
    double term_wave;  // [m]
  };
  const Paddle paddles[3] = {
      {"1st order", hydro::WaveOrder::First, hydro::SecondOrderTheory::Complete, 0.0},
      {"2nd order, Madsen", hydro::WaveOrder::Second, hydro::SecondOrderTheory::Madsen,
       m2 * x2_madsen},
      {"2nd order, complete", hydro::WaveOrder::Second, hydro::SecondOrderTheory::Complete,
       m2 * complete.amplitude()}};
  std::vector<double> xs;
  for (int g = 0; g < 9; ++g)
    xs.push_back(0.5 + 0.25 * g);
  std::vector<std::complex<double>> parts[3];
  double beat[3] = {0, 0, 0};      // largest | |Z2| / bound - 1 | over the gauges
  double beat_rms[3] = {0, 0, 0};  // its rms over the gauges
  for (int p = 0; p < 3; ++p) {
    FlumeRunConfig c = wave_keeping_flume();
    c.order = paddles[p].order;
    c.second_order = paddles[p].theory;
    c.gauges_x = xs;
    c.probes_x = {2.28};
    const double t0 = c.ramp_periods * kPeriod + xs.back() / cg2;
    const double t1 = t0 + 4 * kPeriod;
    c.t_end = t1 + 0.05;
    const auto r = run_flume<2>(c);
    for (std::size_t g = 0; g < xs.size(); ++g) {
      const auto z = hydro::harmonic_fit(r.t, r.eta[g], kStokes.omega(), 3, t0, t1);
      const double local_bound = bound * std::norm(z[1]);
      const std::complex<double> f = z[2] - bound * z[1] * z[1];
      parts[p].push_back(f);
      const double deviation = std::abs(z[2]) / local_bound - 1.0;
      beat[p] = std::max(beat[p], std::abs(deviation));
      beat_rms[p] += deviation * deviation / static_cast<double>(xs.size());
      std::printf("%s, x %.2f m: |Z1| %.4f m, |Z2| %.4f m (bound %.4f), free %.5f %+.5fi m\n",
                  paddles[p].name, xs[g], std::abs(z[1]), std::abs(z[2]), local_bound, f.real(),
                  f.imag());
    }
    beat_rms[p] = std::sqrt(beat_rms[p]);
    std::printf(
        "%s: |Z2| / bound harmonic - 1: largest %.1f %%, rms %.1f %% over the gauges; "
        "%.1f s wall\n",
        paddles[p].name, 100 * beat[p], 100 * beat_rms[p], r.wall_s);
  }
  DecayingFreeWaveFit fit;
  fit.k2 = k2;
  fit.xs = xs;
  fit.parts.assign(std::begin(parts), std::end(parts));
  fit.fit();
  std::printf("free 2nd harmonic decays as e^{-mu x}, mu = %.3f +- %.3f 1/m (%.0f %% over 1 m)\n",
              fit.mu(), std::sqrt(fit.cov(0, 0)), 100 * (1 - std::exp(-fit.mu())));
  double size[3], size_sigma[3];
  for (std::size_t r = 0; r < 3; ++r) {
    size[r] = std::abs(fit.F(r));
    size_sigma[r] = fit.sigma([&](const Eigen::VectorXd& q) { return std::abs(fit.F(q, r)); });
    std::printf("%s: free 2nd harmonic at the paddle %.5f +- %.5f m (%.0f deg)\n", paddles[r].name,
                size[r], size_sigma[r], std::arg(fit.F(r)) * 180 / M_PI);
  }
  std::printf(
      "theory of the 1st-order paddle's free wave: complete %.5f m, Madsen's long-wave "
      "limit %.5f m\n",
      std::abs(complete.free_wave), m2 * x2_madsen);
  for (std::size_t r = 1; r < 3; ++r) {
    auto wave = [&](const Eigen::VectorXd& q) { return std::abs(fit.F(q, r) - fit.F(q, 0)); };
    auto angle = [&](const Eigen::VectorXd& q) {
      return std::abs(std::arg((fit.F(q, r) - fit.F(q, 0)) / fit.F(q, 0)));
    };
    std::printf(
        "%s: X2 term's wave %.5f +- %.5f m (theory m1(k2h) X2 = %.5f m), %.0f +- %.0f deg "
        "from the 1st-order paddle's free wave\n",
        paddles[r].name, wave(fit.p), fit.sigma(wave), paddles[r].term_wave,
        angle(fit.p) * 180 / M_PI, fit.sigma(angle) * 180 / M_PI);
  }
  // The SPH paddle radiates the complete theory's free wave, not Madsen's.
  EXPECT_NEAR(size[0], std::abs(complete.free_wave), 2 * size_sigma[0]);
  EXPECT_GT(std::abs(size[0] - m2 * x2_madsen), 2 * size_sigma[0]);
  // Each 2nd-order term reduces it (the sign); the complete one leaves less than a quarter.
  EXPECT_LT(size[1], size[0]);
  EXPECT_LT(size[2], 0.25 * size[0]);
  // No beating with the complete theory's term: |Z2| stays with the bound harmonic.
  EXPECT_LT(beat_rms[2], 0.10);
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
