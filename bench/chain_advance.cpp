// Benchmark (not a test): cost of one coupling-sized advance (dt = 1e-4 s, as the SPH
// coupling will call it) of the reference stem swaying in its first mode under a steady
// uniform coupling wrench, for N = 10, 40, 100, 200. Prints wall time and IDA work per advance;
// the figures are recorded in bench/RESULTS.md.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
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
};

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
  const auto t1 = std::chrono::steady_clock::now();
  const kelp::mb::IntegratorStats after = chain.stats();
  Figures f;
  f.us_per_advance = std::chrono::duration<double, std::micro>(t1 - t0).count() / advances;
  f.steps = static_cast<double>(after.steps - before.steps) / advances;
  f.residuals = static_cast<double>(after.residual_evals - before.residual_evals) / advances;
  f.jacobians = static_cast<double>(after.jacobian_evals - before.jacobian_evals) / advances;
  return f;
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
  return 0;
}
