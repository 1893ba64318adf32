// Benchmark (not a test): cost of one coupling-sized advance (dt = 1e-4 s, as the SPH
// coupling will call it) of the reference stem swaying in its first mode under a steady
// uniform coupling wrench, for N = 10, 40, 100, 200. Prints wall time and IDA work per advance;
// the figures are recorded in bench/RESULTS.md.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "multibody/chain_system.hpp"
#include "multibody/reference_stem.hpp"
#include "multibody/rod.hpp"

namespace {

using kelp::mb::ChainOptions;
using kelp::mb::ChainState;
using kelp::mb::ChainSystem;
using kelp::mb::RodSpec;
using kelp::mb::Wrench;

RodSpec reference_rod(int segments, double damping_time) {
  return kelp::mb::reference_stem::rod(segments, kelp::mb::JointPlacement::Hencky, damping_time);
}

struct Figures {
  double us_per_advance = 0.0;
  double steps = 0.0, residuals = 0.0, jacobians = 0.0;  // per advance
  double reuses = 0.0;  // restarts' first Newton matrices served by the kept factors, per advance
};

// Per-advance figures of `advances` advances between two stats snapshots and wall times.
Figures per_advance(const kelp::mb::IntegratorStats& before, const kelp::mb::IntegratorStats& after,
                    std::chrono::steady_clock::time_point t0,
                    std::chrono::steady_clock::time_point t1, int advances) {
  Figures f;
  f.us_per_advance = std::chrono::duration<double, std::micro>(t1 - t0).count() / advances;
  f.steps = static_cast<double>(after.steps - before.steps) / advances;
  f.residuals = static_cast<double>(after.residual_evals - before.residual_evals) / advances;
  f.jacobians = static_cast<double>(after.jacobian_evals - before.jacobian_evals) / advances;
  f.reuses = static_cast<double>(after.jacobian_reuses - before.jacobian_reuses) / advances;
  return f;
}

Figures run(int segments, double damping_time, int warmup, int advances,
            const ChainOptions& options) {
  const kelp::mb::ChainModel model = kelp::mb::discretise(reference_rod(segments, damping_time));
  ChainSystem chain(model, options);
  ChainState state = kelp::mb::rest_state(model);
  kelp::mb::set_first_mode_velocity(model, 0.01, Eigen::Vector3d::UnitX(), state);
  // Steady coupling wrench: q = 0.002 N/m along x, q l per segment.
  std::vector<Wrench> wrenches(segments);
  for (int i = 0; i < segments; ++i)
    wrenches[i].force.x() = 0.002 * model.segments[i].length;
  chain.set_segment_wrenches(wrenches);
  chain.start(state);
  const double dt = 1e-4;
  int k = 0;
  for (; k < warmup; ++k)
    chain.advance_to((k + 1) * dt);
  const kelp::mb::IntegratorStats before = chain.stats();
  const auto t0 = std::chrono::steady_clock::now();
  for (; k < warmup + advances; ++k) {
    chain.set_segment_wrenches(wrenches);  // as the coupling does before every advance
    chain.advance_to((k + 1) * dt);
  }
  return per_advance(before, chain.stats(), t0, std::chrono::steady_clock::now(), advances);
}

// The coupled stem's advance as the coarse waves case sees it: N = 5, dt = 4.5e-4 s, the
// envelope's added mass folded into the density (rho_s + rho_w (D_env/D)^2 with D_env = 5 D),
// and per-segment wrenches that jump at every advance: a 0.05 N swing at the wave period plus
// seeded Gaussian noise of `noise` N (torques 0.025 m x that), as the SPH force jitters.
// `restart`: ChainSystem::restart() at each advance, as StemDriver does, or one BDF history.
Figures run_coupled(double noise, bool restart, int advances, const ChainOptions& options) {
  constexpr int kSegments = 5;
  constexpr double kDt = 4.5e-4;            // [s] fluid step of stem_in_waves_short.xml
  constexpr double kWaterDensity = 1000.0;  // [kg/m^3]
  constexpr double kEnvelopeRatio = 5.0;    // D_env / D
  constexpr double kWavePeriod = 1.4;       // [s]
  constexpr double kSwing = 0.05;           // [N] per segment
  constexpr double kLever = 0.025;          // [m] torque = lever x force noise
  kelp::mb::RodSpec spec = reference_rod(kSegments, 0.0);
  spec.density += kWaterDensity * kEnvelopeRatio * kEnvelopeRatio;
  const kelp::mb::ChainModel model = kelp::mb::discretise(spec);
  ChainSystem chain(model, options);
  chain.start(kelp::mb::rest_state(model));
  std::mt19937 rng(1);
  std::normal_distribution<double> gauss;
  std::vector<Wrench> wrenches(kSegments);
  const kelp::mb::IntegratorStats before = chain.stats();
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < advances; ++k) {
    const double t = k * kDt;
    for (auto& w : wrenches) {
      w.force =
          Eigen::Vector3d(kSwing * std::sin(2.0 * M_PI * t / kWavePeriod) + noise * gauss(rng),
                          noise * gauss(rng), 0.0);
      w.torque = Eigen::Vector3d(kLever * noise * gauss(rng), kLever * noise * gauss(rng), 0.0);
    }
    chain.set_segment_wrenches(wrenches);
    if (restart)
      chain.restart_for_advance_to((k + 1) * kDt);
    chain.advance_to((k + 1) * kDt);
  }
  return per_advance(before, chain.stats(), t0, std::chrono::steady_clock::now(), advances);
}

}  // namespace

// Usage: bench_chain_advance [advances = 2000] [damping_time = 0 s (undamped)]
int main(int argc, char** argv) {
  const int advances = argc > 1 ? std::atoi(argv[1]) : 2000;
  const double damping_time = argc > 2 ? std::atof(argv[2]) : 0.0;
  const int warmup = 200;
  ChainOptions options;
  options.integrator.rtol = 1e-6;
  options.atol_position = 1e-9;
  std::printf(
      "chain_advance: dt = 1e-4 s, %d advances after %d warm-up, rtol %.0e, "
      "atol_position %.0e m, max_order %d\n",
      advances, warmup, options.integrator.rtol, options.atol_position,
      options.integrator.max_order);
  std::printf("%5s %14s %12s %12s %12s %10s\n", "N", "us/advance", "steps/adv", "res/adv",
              "jac/adv", "vs N=10");
  double base = 0.0;
  for (int n : {10, 40, 100, 200}) {
    const Figures f = run(n, damping_time, warmup, advances, options);
    if (n == 10)
      base = f.us_per_advance;
    std::printf("%5d %14.1f %12.2f %12.1f %12.3f %10.2f\n", n, f.us_per_advance, f.steps,
                f.residuals, f.jacobians, f.us_per_advance / base);
    std::fflush(stdout);
  }

  ChainOptions coupled;  // the waves case's <solver rtol="1e-4" atol="1e-9"/>
  coupled.integrator.rtol = 1e-4;
  coupled.atol_position = 1e-9;
  std::printf(
      "\ncoupled stem (N = 5, dt = 4.5e-4 s, added mass in the density), wrenches jumping at "
      "every advance, %d advances, rtol %.0e, atol_position %.0e m\n",
      advances, coupled.integrator.rtol, coupled.atol_position);
  std::printf("%9s %9s %14s %12s %12s %12s %12s %12s\n", "noise [N]", "BDF", "us/advance",
              "steps/adv", "res/adv", "jac/adv", "reuse/adv", "restart gain");
  for (double noise : {0.0, 0.005, 0.05}) {
    const Figures kept = run_coupled(noise, false, advances, coupled);
    const Figures restarted = run_coupled(noise, true, advances, coupled);
    for (const Figures* f : {&kept, &restarted}) {
      std::printf("%9.3g %9s %14.1f %12.2f %12.1f %12.3f %12.3f", noise,
                  f == &kept ? "kept" : "restarted", f->us_per_advance, f->steps, f->residuals,
                  f->jacobians, f->reuses);
      if (f == &restarted)
        std::printf(" %12.2f", kept.us_per_advance / restarted.us_per_advance);
      std::printf("\n");
    }
    std::fflush(stdout);
  }
  return 0;
}
