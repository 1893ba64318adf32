// Two-level variable resolution benchmark (not a test): a 2D still-water tank `length` long,
// 0.3 m deep, with a full-depth fine box of width `box` in its middle (dp 0.02 / 0.01 m), run
// for t_end: the two-level pair against the uniform fine tank and the uniform coarse tank over
// the same simulated time. Prints per run the particles, steps, fluid-particle-steps per wall
// second (summed over the levels), the wall time, and for the pair the exchanges' share.
//   bench_refinement [length=2.0] [box=0.4] [t_end=0.5]
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "refinement_cases.hpp"

using namespace kelp;
using namespace kelp::sph;

namespace {

constexpr Real kDepth = 0.3, kDpCoarse = 0.02, kDpFine = 0.01;  // [m]

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct Throughput {
  double particle_steps = 0;  // fluid particles x steps, summed over the levels
  double wall = 0;            // [s]
};

void report(const char* name, std::size_t fluid, long steps, const Throughput& t) {
  std::printf("%-22s %9zu fluid %8ld steps %10.3f M fluid-particle-steps/s %8.1f s wall\n", name,
              fluid, steps, t.particle_steps / t.wall * 1e-6, t.wall);
}

Throughput uniform(Real length, Real dp, Real t_end, const char* name) {
  FluidOptions<2> opt;
  opt.dp = dp;
  auto sim = test::open_tank<2>(Vec<2>(length, 0), kDepth, opt);
  const std::size_t fluid = sim.particles().count(ParticleKind::Fluid);
  const auto t0 = std::chrono::steady_clock::now();
  sim.advance_to(t_end);
  Throughput t{static_cast<double>(fluid) * static_cast<double>(sim.steps()), seconds_since(t0)};
  report(name, fluid, sim.steps(), t);
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  const Real length = argc > 1 ? std::atof(argv[1]) : 2.0;
  const Real width = argc > 2 ? std::atof(argv[2]) : 0.4;
  const Real t_end = argc > 3 ? std::atof(argv[3]) : 0.5;
  RefinementBox<2> box;
  box.lo = Vec<2>(0.5 * (length - width), 0);  // the bed
  box.hi = Vec<2>(0.5 * (length + width), 1);
  box.interface = {true, false};
  box.band = 0.04;
  box.coarse_margin = 0.06;
  std::printf(
      "2D still tank %.2f m x %.2f m, fine box %.2f m wide (band %.2f m), dp %.3f / "
      "%.3f m, to t = %.2f s\n",
      length, kDepth, width, box.band, kDpCoarse, kDpFine, t_end);
  FluidOptions<2> opt;
  opt.dp = kDpCoarse;
  FluidOptions<2> fopt = opt;
  fopt.dp = kDpFine;
  Simulation<2> coarse = test::open_tank<2>(Vec<2>(length, 0), kDepth, opt);
  Simulation<2> fine_level = make_fine_level<2>(box, fopt, coarse.domain(), kDepth);
  TwoLevelFluid<2> two(std::move(coarse), std::move(fine_level), box);
  const std::size_t nc = two.coarse().particles().count(ParticleKind::Fluid);
  const std::size_t nf = two.fine().particles().count(ParticleKind::Fluid);
  const auto t0 = std::chrono::steady_clock::now();
  two.advance_to(t_end);
  const Throughput pair{static_cast<double>(nc) * static_cast<double>(two.coarse().steps()) +
                            static_cast<double>(nf) * static_cast<double>(two.fine().steps()),
                        seconds_since(t0)};
  report("two levels", nc + nf, two.fine().steps(), pair);
  std::printf(
      "  coarse %zu fluid x %ld steps, fine %zu fluid x %ld steps; exchanges and band "
      "binding %.2f s (%.1f %% of wall)\n",
      nc, two.coarse().steps(), nf, two.fine().steps(), two.counts().seconds,
      100.0 * two.counts().seconds / pair.wall);
  const Throughput fine = uniform(length, kDpFine, t_end, "uniform fine");
  uniform(length, kDpCoarse, t_end, "uniform coarse");
  std::printf("two levels / uniform fine: wall %.3f, throughput %.3f\n", pair.wall / fine.wall,
              (pair.particle_steps / pair.wall) / (fine.particle_steps / fine.wall));
  return 0;
}
