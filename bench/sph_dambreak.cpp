// Benchmark (not a test): the DualSPHysics 3D dam break built with the kelp_sph API; runs a
// fixed number of steps with 1 and 2 OpenMP threads and prints throughput figures.
// Usage: bench_sph_dambreak [dp=0.0085] [steps=10] [cubic|wendland] [verlet|symplectic]
//                           [default|deterministic] [neighbour_skin=0.1]
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>

#include "sph/geometry.hpp"
#include "sph/guards.hpp"
#include "sph/interaction.hpp"
#include "sph/simulation.hpp"
#include "sph/time_step.hpp"

using namespace kelp::sph;

namespace {

// Tank 1.6 x 0.67 x 0.4 m, water 0.4 x 0.67 x 0.3 m at the origin, obstacle 0.12 x 0.12 x
// 0.45 m at (0.9, 0.24, 0) (DualSPHysics examples/main/01_DamBreak geometry).
ParticleSet<3> build(Real dp, Real rho0) {
  ParticleSet<3> p;
  add_box<3>(p, ParticleKind::Fluid, {Vec<3>(0, 0, 0), Vec<3>(0.4, 0.67, 0.3)}, dp, rho0);
  add_tank<3>(p, {Vec<3>(0, 0, 0), Vec<3>(1.6, 0.67, 0.4)}, dp, rho0, 3);
  add_box<3>(p, ParticleKind::FixedBoundary, {Vec<3>(0.9, 0.24, 0), Vec<3>(1.02, 0.36, 0.45)}, dp,
             rho0);
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  const Real dp = argc > 1 ? std::atof(argv[1]) : 0.0085;
  const int steps = argc > 2 ? std::atoi(argv[2]) : 10;
  FluidOptions<3> opt;
  opt.dp = dp;
  opt.h_swl = 0.3;
  opt.alpha = 0.1;  // artificial viscosity of the DualSPHysics 5.4 example (bench/dambreak3d.xml)
  opt.kernel =
      (argc > 3 && std::strcmp(argv[3], "wendland") == 0) ? Kernel::Wendland : Kernel::CubicSpline;
  opt.scheme = (argc > 4 && std::strcmp(argv[4], "symplectic") == 0) ? TimeScheme::Symplectic
                                                                     : TimeScheme::Verlet;
  opt.deterministic = argc > 5 && std::strcmp(argv[5], "deterministic") == 0;
  if (argc > 6)
    opt.neighbour_skin = std::atof(argv[6]);
  if (!(dp > 0) || steps < 1 || !(opt.neighbour_skin >= 0 && opt.neighbour_skin <= 1)) {
    std::fprintf(stderr,
                 "usage: %s [dp>0] [steps>=1] [cubic|wendland] [verlet|symplectic] "
                 "[default|deterministic] [neighbour_skin in [0, 1]]\n",
                 argv[0]);
    return 1;
  }
  Domain<3> dom;
  dom.lo = Vec<3>(-4 * dp, -4 * dp, -4 * dp);
  dom.hi = Vec<3>(1.6 + 4 * dp, 0.67 + 4 * dp, 1.0);
  std::printf(
      "kelp SPH 3D dam break: dp = %g m, kernel %s, scheme %s, %d steps, %s pass, neighbour "
      "skin %g (x 2h)\n",
      dp, to_string(opt.kernel), to_string(opt.scheme), steps,
      opt.deterministic ? "deterministic" : "default (pair-once)", opt.neighbour_skin);
  const int max_threads = omp_get_max_threads();
  for (int threads : {1, 2}) {
    if (threads > max_threads && threads > 1)
      break;
    omp_set_num_threads(threads);
    auto t_build = std::chrono::steady_clock::now();
    Simulation<3> sim(build(dp, opt.rho0), opt, dom);
    const std::size_t n = sim.particles().size();
    const std::size_t nf = sim.particles().count(ParticleKind::Fluid);
    sim.step();  // warm-up (first touch, allocations), not timed
    const long inter0 = sim.interactions();
    const long builds0 = sim.rates().list.builds;
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < steps; ++k)
      sim.step();
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double setup = std::chrono::duration<double>(t0 - t_build).count();
    const double inter = static_cast<double>(sim.interactions() - inter0);
    std::printf(
        "threads %d: particles %zu (fluid %zu), steps %d, wall %.3f s (setup+warm-up %.2f s), "
        "%.3g particle-steps/s, %.3g interactions/s (%.1f per particle per evaluation), "
        "dt %.3g s, %ld neighbour-list builds\n",
        threads, n, nf, steps, wall, setup, static_cast<double>(n) * steps / wall, inter / wall,
        inter / (static_cast<double>(n) * steps * (opt.scheme == TimeScheme::Verlet ? 1 : 2)),
        sim.last_dt().dt, sim.rates().list.builds - builds0);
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
