// Dynamic regression: an undamped, unloaded stem started with the first-mode velocity field
// must swing at the Euler–Bernoulli first natural frequency omega_1 (period within 0.5 % at
// N = 20, converging with N), follow (v_tip / omega_1) sin(omega_1 t) and keep its amplitude.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "support.hpp"

namespace kelp::mb::test {
namespace {

struct SwayResult {
  double period = 0.0;          // from the zero crossings of the tip displacement [s]
  double period_error = 0.0;    // relative to 2 pi / omega_1
  double rms_error = 0.0;       // RMS of tip - (v/omega) sin(omega t), relative to v/omega
  double amplitude_loss = 0.0;  // 1 - (last cycle's peak / first cycle's peak)
  double energy_drift = 0.0;    // max |E - E0| / E0
  double wall = 0.0;            // [s]
};

// Peak of |x| around sample i from a parabola through three samples.
double parabolic_peak(double a, double b, double c) {
  const double den = a - 2.0 * b + c;
  if (den == 0.0)
    return std::abs(b);
  const double s = 0.5 * (a - c) / den;
  return std::abs(b - 0.25 * (a - c) * s);
}

SwayResult sway(int n, double cycles) {
  const RodSpec rod = reference_rod(n);  // undamped: damping would hide the physics
  const double omega = first_omega(rod);
  const double period = 2.0 * kPi / omega;
  const double v_tip = 0.01;
  const double amplitude = v_tip / omega;
  const ChainModel model = discretise(rod);
  ChainSystem chain(model, solver_options(1e-6, 1e-9, 2));
  ChainState state = rest_state(model);
  set_first_mode_velocity(model, v_tip, Eigen::Vector3d::UnitX(), state);
  chain.start(state);
  const double e0 = chain.kinetic_energy() + chain.elastic_energy();

  Stopwatch clock;
  const double dt = period / 200.0;
  const int samples = static_cast<int>(std::lround(cycles * 200.0));
  std::vector<double> t(1, 0.0), x(1, 0.0);
  SwayResult r;
  double sq = 0.0;
  for (int k = 1; k <= samples; ++k) {
    chain.advance_to(k * dt);
    t.push_back(k * dt);
    x.push_back(chain.tip().x());
    const double d = x.back() - amplitude * std::sin(omega * t.back());
    sq += d * d;
    const double e = chain.kinetic_energy() + chain.elastic_energy();
    r.energy_drift = std::max(r.energy_drift, std::abs(e - e0) / e0);
  }
  r.wall = clock.seconds();
  r.rms_error = std::sqrt(sq / samples) / amplitude;

  // Zero crossings by linear interpolation (the sine is nearly linear there).
  std::vector<double> crossings;
  for (std::size_t k = 2; k < x.size(); ++k) {
    if ((x[k - 1] < 0.0) != (x[k] < 0.0)) {
      crossings.push_back(t[k - 1] - x[k - 1] * (t[k] - t[k - 1]) / (x[k] - x[k - 1]));
    }
  }
  EXPECT_GE(crossings.size(), static_cast<std::size_t>(2.0 * cycles - 1.0));
  r.period =
      2.0 * (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
  r.period_error = std::abs(r.period - period) / period;

  // Peaks of the first and the last full cycle.
  const std::size_t per = 200;
  auto cycle_peak = [&](std::size_t begin) {
    double best = 0.0;
    for (std::size_t k = std::max<std::size_t>(begin, 1); k < begin + per && k + 1 < x.size();
         ++k) {
      if (std::abs(x[k]) >= std::abs(x[k - 1]) && std::abs(x[k]) >= std::abs(x[k + 1])) {
        best = std::max(best, parabolic_peak(x[k - 1], x[k], x[k + 1]));
      }
    }
    return best;
  };
  const double first = cycle_peak(0);
  const double last = cycle_peak(x.size() - per - 1);
  r.amplitude_loss = 1.0 - last / first;
  return r;
}

TEST(DynamicFirstMode, PeriodTipHistoryAndAmplitudeAtN20) {
  const SwayResult r = sway(20, 5.0);
  record("sway_N20_period_s", r.period);
  record("sway_N20_period_error", r.period_error);
  record("sway_N20_tip_rms_error", r.rms_error);
  record("sway_N20_amplitude_loss", r.amplitude_loss);
  record("sway_N20_energy_drift", r.energy_drift);
  record("sway_N20_wall_s", r.wall);
  EXPECT_LT(r.period_error, 0.005);
  // A period error eps gives a phase lag up to 2 pi 5 eps after 5 cycles; with the
  // measured eps ~1.4e-3 the RMS misfit is ~2 % of the amplitude.
  EXPECT_LT(r.rms_error, 0.05);
  EXPECT_LT(std::abs(r.amplitude_loss), 0.02);
  EXPECT_LT(r.energy_drift, 1e-3);
}

TEST(DynamicFirstMode, PeriodConvergesWithSegments) {
  const std::vector<int> ns = {5, 10, 20, 40};
  std::vector<double> err;
  for (int n : ns) {
    const SwayResult r = sway(n, 3.0);
    err.push_back(r.period_error);
    record("sway_period_error_N" + std::to_string(n), r.period_error);
  }
  for (std::size_t i = 1; i < ns.size(); ++i)
    EXPECT_LT(err[i], err[i - 1]);
  // Order over N = 5..20. Towards N = 40 the error levels off at ~2.3e-4: the segments carry
  // the rotary inertia of the cross-section, which Euler–Bernoulli neglects (Rayleigh beam:
  // relative frequency shift of order (beta_1 r_g)^2 ~ 3.5e-4 for D/L = 0.04).
  const double order = fitted_order({5, 10, 20}, {err[0], err[1], err[2]});
  record("sway_period_order_N5_20", order);
  EXPECT_GE(order, 1.6);
  EXPECT_LE(order, 2.2);
}

}  // namespace
}  // namespace kelp::mb::test
