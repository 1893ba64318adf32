// Benchmark: wall time of a coupled SPH + stem step in the hydrostatic tank and the share of
// the coupling (chain advance + force/kinematics exchange). Also prints the time-averaged
// fluid force on the stem against the hydrostatic references (bench/RESULTS.md).
//   bench_coupled_step [dp=0.005] [width=0.06] [depth=0.35] [t_end=0.2] [average_from=0.1]
//                      [segments=10] [corrector_only|each_stage] [rtol=1e-4]
//                      [damping_time=0]
// Environment: KELP_BENCH_ADDED_MASS, KELP_BENCH_FILTER, KELP_BENCH_TIP_SPEED, KELP_BENCH_RHO_S,
// KELP_BENCH_E (stem overrides), KELP_BENCH_KEEP_BDF=1 (no IDA restart per advance),
// KELP_BENCH_NO_REUSE=1 (a new Newton matrix at every restart, IntegratorOptions).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "coupling/stem_tank.hpp"

using namespace kelp;

int main(int argc, char** argv) {
  const double dp = argc > 1 ? std::atof(argv[1]) : 0.005;
  const double width = argc > 2 ? std::atof(argv[2]) : 0.06;
  const double depth = argc > 3 ? std::atof(argv[3]) : 0.35;
  const double t_end = argc > 4 ? std::atof(argv[4]) : 0.2;
  const double avg_from = argc > 5 ? std::atof(argv[5]) : 0.5 * t_end;
  const int segments = argc > 6 ? std::atoi(argv[6]) : 10;
  const bool each_stage = argc > 7 && std::strcmp(argv[7], "each_stage") == 0;
  const double rtol = argc > 8 ? std::atof(argv[8]) : 1e-4;
  const double damping_time = argc > 9 ? std::atof(argv[9]) : 0.0;

  coupling::StemTankSpec spec = coupling::reference_stem_tank(dp, segments);
  spec.width = width;
  spec.chain.integrator.rtol = rtol;
  if (const char* no_reuse = std::getenv("KELP_BENCH_NO_REUSE"))
    spec.chain.integrator.reuse_newton_matrix = std::atoi(no_reuse) == 0;
  spec.rod.damping_time = damping_time;
  if (const char* ca = std::getenv("KELP_BENCH_ADDED_MASS"))
    spec.added_mass_coefficient = std::atof(ca);
  if (const char* tau = std::getenv("KELP_BENCH_FILTER"))
    spec.added_mass_filter_time = std::atof(tau);
  if (const char* v = std::getenv("KELP_BENCH_TIP_SPEED"))
    spec.initial_tip_speed = std::atof(v);
  if (const char* rho_s = std::getenv("KELP_BENCH_RHO_S"))
    spec.rod.density = std::atof(rho_s);
  if (const char* e = std::getenv("KELP_BENCH_E")) {
    spec.rod.youngs_modulus = std::atof(e);
    spec.rod.shear_modulus = spec.rod.youngs_modulus / 3.0;
  }
  spec.depth = depth;
  spec.stages =
      each_stage ? coupling::StageCoupling::EachStage : coupling::StageCoupling::CorrectorOnly;
  coupling::StemTank tank = coupling::make_stem_tank(spec);
  // KELP_BENCH_KEEP_BDF=1: one BDF history across the advances
  // (StemDriver::restart_chain_each_advance = false) instead of restarting the chain's IDA at
  // each advance.
  if (const char* keep = std::getenv("KELP_BENCH_KEEP_BDF"))
    tank.driver->restart_chain_each_advance = std::atoi(keep) == 0;
  const auto& p = tank.sim->particles();
  const auto& geo = tank.driver->geometry();
  std::printf(
      "dp %.4g m, tank %.3g m, depth %.3g m, stem envelope %.4g m, %zu stem particles "
      "(%d layers x %d rings), %zu fluid (%zu carved), %zu total, N = %d, %s\n",
      dp, width, depth, geo.diameter, geo.particles.size(), geo.layers, geo.rings,
      p.count(sph::ParticleKind::Fluid), tank.fluid_removed, p.size(), segments,
      each_stage ? "each_stage" : "corrector_only");

  const auto t0 = std::chrono::steady_clock::now();
  Eigen::Vector3d f_sum = Eigen::Vector3d::Zero();
  double w_sum = 0.0;
  const bool series = std::getenv("KELP_BENCH_SERIES") != nullptr;
  while (tank.sim->time() < t_end) {
    tank.sim->step();
    const auto& rec = tank.driver->records().back();
    if (series && tank.sim->steps() % 40 == 0) {
      double vmax = 0.0;
      const auto& q = tank.sim->particles();
      for (std::size_t i = 0; i < q.size(); ++i) {
        if (q.kind[i] == sph::ParticleKind::Fluid)
          vmax = std::max(vmax, q.vel[i].norm());
      }
      const mb::ChainState cs = tank.chain->state();
      double v_side = 0.0, spin = 0.0, tilt = 0.0;
      for (std::size_t j = 0; j < cs.velocity.size(); ++j) {
        v_side = std::max(v_side, cs.velocity[j].head<2>().norm());
        spin = std::max(spin, std::abs(cs.angular_velocity[j].z()));
        tilt = std::max(tilt, cs.angular_velocity[j].head<2>().norm());
      }
      std::printf(
          "  t %.4f F (%.4g, %.4g, %.4g) N, max fluid |v| %.3g m/s, stem max |v_xy| "
          "%.3g m/s, |omega_xy| %.3g, |omega_z| %.3g rad/s\n",
          rec.time, rec.force.x(), rec.force.y(), rec.force.z(), vmax, v_side, tilt, spin);
      std::fflush(stdout);
    }
    if (rec.time >= avg_from) {
      f_sum += rec.dt * rec.force;
      w_sum += rec.dt;
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double chain = tank.driver->chain_seconds();
  const double exch = tank.driver->exchange_seconds();
  const long steps = tank.sim->steps();
  std::printf(
      "%ld steps to t = %.4g s, dt %.3g s, wall %.2f s (%.2f ms/step); chain %.3f s "
      "(%.2f %%), exchange %.3f s (%.2f %%), coupling total %.2f %%\n",
      steps, tank.sim->time(), tank.sim->last_dt().dt, wall,
      1e3 * wall / static_cast<double>(steps), chain, 100 * chain / wall, exch, 100 * exch / wall,
      100 * (chain + exch) / wall);
  const mb::IntegratorStats st = tank.chain->stats();
  const double adv = static_cast<double>(tank.driver->records().size());
  std::printf(
      "IDA per advance: %.2f steps, %.1f residuals, %.3f Jacobians, %.3f reused factorisations, "
      "%.3f error-test failures, %.3f convergence failures (%zu advances)\n",
      static_cast<double>(st.steps) / adv, static_cast<double>(st.residual_evals) / adv,
      static_cast<double>(st.jacobian_evals) / adv, static_cast<double>(st.jacobian_reuses) / adv,
      static_cast<double>(st.error_test_failures) / adv,
      static_cast<double>(st.convergence_failures) / adv, tank.driver->records().size());
  std::printf("stem energy (kinetic + elastic) at the end %.3g J, work by the fluid %.3g J\n",
              tank.chain->kinetic_energy() + tank.chain->elastic_energy(), tank.driver->work());
  const double rho = spec.fluid.rho0, g = tank.g, L = spec.rod.length;
  const double a = geo.section_area();
  const double sealed = -rho * g * (depth - L) * a;
  const double archimedes = rho * g * a * L;
  const Eigen::Vector3d f = f_sum / w_sum;
  const Eigen::Vector3d tip = tank.chain->tip();
  std::printf(
      "mean force over [%.3g, %.3g] s: (%.5g, %.5g, %.5g) N; sealed-base reference "
      "%.5g N (error %.2f %%), Archimedes %.5g N; tip moved %.3g m (%.3g %% of L)\n",
      avg_from, t_end, f.x(), f.y(), f.z(), sealed, 100 * (f.z() - sealed) / std::abs(sealed),
      archimedes, (tip - Eigen::Vector3d(0, 0, L)).norm(),
      100 * (tip - Eigen::Vector3d(0, 0, L)).norm() / L);
  return 0;
}
