// Benchmark (not a test): an SPH case file (default bench/dambreak3d.xml, DualSPHysics 5.4's 3D
// dam break) run for a fixed number of steps with 1 and 2 OpenMP threads, from rest or from the
// developed flow at a time T (reached once, untimed, then stepped from a copy at each thread
// count); prints throughput figures, the steps' time per stage (list rebuilds included) and
// where one evaluation's time goes.
// Usage: bench_sph_dambreak [CASE.xml] [steps=10] [--developed T] [--set KEY=VALUE ...]
//   e.g. --set fluid.kernel=wendland --set fluid.scheme=symplectic
//        --set fluid.deterministic=true --set fluid.neighbour_skin=0 --set fluid.dp=0.012
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <exception>
#include <optional>
#include <string>
#include <vector>

#include "casefile/parser.hpp"
#include "sph/guards.hpp"
#include "sph/interaction.hpp"
#include "sph/scene.hpp"
#include "sph/simulation.hpp"
#include "sph/time_step.hpp"

using namespace kelp::sph;

int main(int argc, char** argv) {
  std::string case_path = KELP_BENCH_DEFAULT_CASE;
  int steps = 10;
  std::vector<std::string> overrides;
  double developed_time = 0;  // [s] 0: from rest
  int positional = 0;
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--set") == 0 && a + 1 < argc) {
      overrides.emplace_back(argv[++a]);
    } else if (std::strcmp(argv[a], "--developed") == 0 && a + 1 < argc) {
      developed_time = std::atof(argv[++a]);
    } else if (positional == 0 && std::strstr(argv[a], ".xml") != nullptr) {
      case_path = argv[a];
      ++positional;
    } else {
      steps = std::atoi(argv[a]);
      positional = 2;
    }
  }
  if (steps < 1 || developed_time < 0) {
    std::fprintf(stderr,
                 "usage: %s [CASE.xml] [steps>=1] [--developed T>=0] [--set KEY=VALUE ...]\n",
                 argv[0]);
    return 1;
  }
  Scene<3> scene;
  try {
    const kelp::casefile::CaseSpec spec = kelp::casefile::parse_case_file(case_path, overrides);
    if (!spec.fluid || spec.fluid->dimension != 3) {
      std::fprintf(stderr, "%s: the benchmark needs a 3D <fluid> case\n", case_path.c_str());
      return 1;
    }
    scene = build_scene<3>(*spec.fluid);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  const FluidOptions<3>& opt = scene.model.opt;
  const Domain<3>& dom = scene.domain;
  std::printf(
      "kelp SPH benchmark %s: dp = %g m, kernel %s, scheme %s, %d steps, %s pass, neighbour "
      "skin %g (x 2h)\n",
      case_path.c_str(), opt.dp, kelp::word_of(opt.kernel), kelp::word_of(opt.scheme), steps,
      opt.deterministic ? "deterministic" : "default (pair-once)", opt.neighbour_skin);
  const int max_threads = omp_get_max_threads();
  std::optional<Simulation<3>> developed;
  if (developed_time > 0) {
    const auto w0 = std::chrono::steady_clock::now();
    developed.emplace(scene.particles, scene.model, dom);
    try {
      developed->advance_to(developed_time);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "the run to t = %g s failed: %s\n", developed_time, e.what());
      return 1;
    }
    std::printf("developed flow: t = %g s after %ld steps (%.1f s wall, %d threads)\n",
                developed->time(), developed->steps(),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count(),
                max_threads);
  }
  for (int threads : {1, 2}) {
    if (threads > max_threads && threads > 1)
      break;
    omp_set_num_threads(threads);
    auto t_build = std::chrono::steady_clock::now();
    Simulation<3> sim =
        developed ? Simulation<3>(*developed) : Simulation<3>(scene.particles, scene.model, dom);
    const std::size_t n = sim.particles().size();
    const std::size_t nf = sim.particles().count(ParticleKind::Fluid);
    sim.step();  // warm-up (first touch, allocations), not timed
    const long inter0 = sim.interactions();
    const long builds0 = sim.rates().list.builds;
    const StageTimes times0 = sim.stage_times();
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < steps; ++k)
      sim.step();
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double setup = std::chrono::duration<double>(t0 - t_build).count();
    const double inter = static_cast<double>(sim.interactions() - inter0);
    std::printf(
        "threads %d: particles %zu (fluid %zu), t = %.4g s, steps %d, wall %.3f s (setup+warm-up "
        "%.2f s), %.3g particle-steps/s, %.3g fluid-particle-steps/s, %.3g interactions/s "
        "(%.1f per particle per evaluation), dt %.3g s, %ld neighbour-list builds\n",
        threads, n, nf, sim.time(), steps, wall, setup, static_cast<double>(n) * steps / wall,
        static_cast<double>(nf) * steps / wall, inter / wall,
        inter / (static_cast<double>(n) * steps * (opt.scheme == TimeScheme::Verlet ? 1 : 2)),
        sim.last_dt().dt, sim.rates().list.builds - builds0);
    const StageTimes spent = sim.stage_times().since(times0);
    std::printf("  time per stage of the %d steps (%% of wall):", steps);
    for (std::size_t k = 0; k < kStageCount; ++k) {
      if (spent.seconds[k] > 0)
        std::printf(" %s %.1f,", kelp::word_of(static_cast<Stage>(k)),
                    100.0 * spent.seconds[k] / wall);
    }
    std::printf(" rest %.1f\n", 100.0 * std::max(0.0, wall - spent.total()) / wall);
    // Where the time goes: the stages of one evaluation, timed separately on the same state.
    const auto& p = sim.particles();
    CellGrid<3> grid(dom, 2.0 * sim.model().h, 2);
    Rates<3> rates;
    auto clock = [] { return std::chrono::steady_clock::now(); };
    auto secs = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
    const auto a0 = clock();
    grid.build(p.pos);
    const auto a1 = clock();
    compute_rates(p, grid, sim.model(), rates);  // fresh scratch: builds the neighbour list
    const auto a1b = clock();
    compute_rates(p, grid, sim.model(), rates);  // list reused (default pass)
    const auto a2 = clock();
    // CPU time of the evaluating thread (robust on a loaded machine), list reused, best of 5.
    double cpu_best = 1e30;
    for (int rep = 0; rep < 5; ++rep) {
      timespec c0{}, c1{};
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c0);
      compute_rates(p, grid, sim.model(), rates);
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c1);
      cpu_best = std::min(cpu_best, static_cast<double>(c1.tv_sec - c0.tv_sec) +
                                        1e-9 * static_cast<double>(c1.tv_nsec - c0.tv_nsec));
    }
    if (threads == 1)
      std::printf("  interaction, list reused: %.4f s CPU time (1 thread, best of 5)\n", cpu_best);
    const auto a2c = clock();
    const DtChoice dtc = choose_dt(p, rates, sim.model());
    const auto a3 = clock();
    check_state(p, dom, StepContext{sim.time(), sim.steps(), &dtc});
    const auto a4 = clock();
    ParticleSet<3> copy = p;
    copy.permute(grid.order());
    const auto a5 = clock();
    std::printf(
        "  stages (s): cell binning %.4f, interaction %.4f (first call on fresh scratch, "
        "with list build and allocations: %.4f), dt choice %.4f, guards %.4f, reorder %.4f\n",
        secs(a0, a1), secs(a1b, a2), secs(a1, a1b), secs(a2c, a3), secs(a3, a4), secs(a4, a5));
    // Candidates the stencil visits per pair within 2h (all particles, all kinds): the classic
    // 3^3 stencil of 2h cells (sub 1) and the 5^3 stencil of h cells the solver uses (sub 2).
    if (threads == 1) {
      const Real h = sim.model().h;
      for (int sub : {1, 2}) {
        CellGrid<3> g(dom, 2.0 * h, sub);
        g.build(p.pos);
        long cand = 0, real = 0;
        for (std::size_t i = 0; i < n; ++i) {
          g.for_each_candidate(i, p.pos, [&](std::size_t j, const Vec<3>&, Real r2) {
            ++cand;
            real += (j != i && r2 < 4.0 * h * h) ? 1 : 0;
          });
        }
        std::printf(
            "  stencil sub %d: %.1f candidates per particle, %.1f within 2h, %.2f "
            "candidates per real pair\n",
            sub, static_cast<double>(cand) / static_cast<double>(n),
            static_cast<double>(real) / static_cast<double>(n),
            static_cast<double>(cand) / static_cast<double>(real));
      }
    }
  }
  return 0;
}
