// Shared by the flume tests and bench/sph_flume: runs the 2D (or narrow 3D) piston flume for
// the reference wave and records free-surface elevation at a set of x positions and the
// horizontal velocity at one probe, sampled at a fixed interval with the SPH gauges.
#pragma once

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "hydro/wavemaker.hpp"
#include "sph/gauges.hpp"
#include "sph/refinement.hpp"
#include "sph/wave_flume.hpp"

namespace kelp::flume {

using sph::Real;

// The reference wave of the study (H 0.09 m, T 1.40 s, h 0.35 m; L = 2.282 m).
constexpr Real kHeight = 0.09, kPeriod = 1.4, kDepth = 0.35;

struct FlumeRunConfig {
  Real dp = 0.0175;
  Real coefsound = 10;
  Real coefh = 1.0;   // h = coefh sqrt(D) dp
  Real alpha = 0.01;  // artificial viscosity
  sph::BoundaryMethod boundary = sph::BoundaryMethod::Dbc;
  sph::Viscosity viscosity = sph::Viscosity::Artificial;  // Laminar: nu = 1e-6 m^2/s
  sph::TimeScheme scheme = sph::TimeScheme::Verlet;
  hydro::WaveOrder order = hydro::WaveOrder::Second;
  hydro::SecondOrderTheory second_order = hydro::SecondOrderTheory::Complete;
  Real ramp_periods = 2;
  Real length = 5.25;                   // paddle -> far wall [m]
  Real beach_start = 2.8;               // damping zone start [m] (f = 0)
  Real beach_end = 5.25;                // full damping from here to the wall [m]
  Real beta = 10;                       // [1/s]
  std::vector<Real> gauges_x = {2.28};  // elevation gauges [m]
  std::vector<Real> probes_x = {2.28};  // velocity probes at z = probe_z [m]
  Real probe_z = 0.175;                 // mid-depth [m]
  Real t_end = 12.0;                    // [s]
  Real sample_dt = 0.01;                // [s]
  Real width = 0;                       // 3D only
  bool verbose = false;
  // A full-depth fine box from refine_x0 to refine_x1 at dp refine_dp (sph/refinement.hpp) when
  // refine_dp > 0: band 2 h_fine rounded up to a fine dp, coarse margin 2 h_coarse likewise.
  Real refine_x0 = 0, refine_x1 = 0, refine_dp = 0;  // [m]
};

struct FlumeRecord {
  std::vector<Real> t;
  std::vector<std::vector<Real>> eta;  // per gauge: surface - depth [m]
  std::vector<std::vector<Real>> u;    // per probe: horizontal velocity [m/s]
  // Fluid particles at the end that are not in the water-tight tank: behind the paddle's face,
  // below the bed (z = 0) or beyond the far wall (a leak through a boundary).
  std::size_t fluid_outside = 0;
  std::size_t particles = 0;
  long steps = 0;
  double wall_s = 0;
  std::vector<sph::PaddleSample<2>> paddle;  // 2D runs only
  long fine_steps = 0;                       // refined runs: the fine level's steps
  sph::LevelExchangeCounts exchange;         // refined runs
};

// The CI-size 2D flume with the settings that keep the wave (xmlcases/flume2d_regular.xml).
inline FlumeRunConfig wave_keeping_flume() {
  FlumeRunConfig c;
  c.dp = 0.025;
  c.coefh = 1.2;
  c.viscosity = sph::Viscosity::Laminar;
  c.boundary = sph::BoundaryMethod::Mdbc;
  c.scheme = sph::TimeScheme::Symplectic;
  return c;
}

template <int D>
FlumeRecord run_flume(const FlumeRunConfig& c) {
  const hydro::RegularPistonWavemaker wm(kHeight, kPeriod, kDepth, c.order, c.ramp_periods,
                                         hydro::kStandardGravity, 0.0, c.second_order);
  auto motion = std::make_shared<hydro::RegularPistonWavemaker>(wm);
  sph::WaveFlumeSpec<D> spec;
  spec.depth = kDepth;
  spec.length = c.length;
  spec.width = c.width;
  spec.beach = {c.beach_start, c.beach_end, c.beta, 0};
  spec.fluid.dp = c.dp;
  spec.fluid.coefsound = c.coefsound;
  spec.fluid.coefh = c.coefh;
  spec.fluid.alpha = c.alpha;
  spec.fluid.boundary = c.boundary;
  spec.fluid.viscosity = c.viscosity;
  spec.fluid.scheme = c.scheme;
  auto flume = sph::make_wave_flume<D>(spec, motion, wm.max_excursion());
  std::unique_ptr<sph::TwoLevelFluid<D>> two;
  if (c.refine_dp > 0) {
    sph::RefinementBox<D> box;
    box.lo = sph::Vec<D>::Constant(-1);
    box.hi = sph::Vec<D>::Constant(1);
    box.lo[D - 1] = 0;  // the bed
    box.lo[0] = c.refine_x0;
    box.hi[0] = c.refine_x1;
    box.interface[0] = true;
    auto round_up = [](Real x, Real dp) { return std::ceil(x / dp - 1e-9) * dp; };
    box.band = round_up(2.0 * sph::smoothing_length<D>(c.coefh, c.refine_dp), c.refine_dp);
    box.coarse_margin = round_up(2.0 * flume.sim->model().h, c.dp);
    sph::FluidOptions<D> fine = flume.sim->model().opt;
    fine.dp = c.refine_dp;
    auto fine_level = sph::make_fine_level<D>(box, fine, flume.sim->domain(), kDepth);
    two =
        std::make_unique<sph::TwoLevelFluid<D>>(std::move(*flume.sim), std::move(fine_level), box);
  }
  const sph::Simulation<D>& sim = two ? two->coarse() : *flume.sim;
  // Gauges in the fine box read the fine level (its particles inside the box), the others the
  // coarse level.
  sph::GaugeSampler<D> gauge(sim.model(), sim.domain());
  std::unique_ptr<sph::GaugeSampler<D>> fine_gauge;
  if (two)
    fine_gauge = std::make_unique<sph::GaugeSampler<D>>(two->fine().model(), two->fine().domain());
  auto gauge_at = [&](const sph::Vec<D>& x) -> const sph::GaugeSampler<D>& {
    return two && two->in_box(x) ? *fine_gauge : gauge;
  };
  FlumeRecord r;
  r.eta.resize(c.gauges_x.size());
  r.u.resize(c.probes_x.size());
  r.particles = sim.particles().size() + (two ? two->fine().particles().size() : 0);
  sph::ParticleSet<D> active;  // the fine level's particles inside the box (its gauge's)
  const auto start = std::chrono::steady_clock::now();
  const int n = static_cast<int>(std::lround(c.t_end / c.sample_dt));
  for (int k = 0; k <= n; ++k) {
    const Real t = k * c.sample_dt;
    if (t > 0) {
      if (two)
        two->advance_to(t);
      else
        flume.sim->advance_to(t);
    }
    gauge.bind(sim.particles());
    if (two) {
      active = two->fine().particles();
      std::vector<std::size_t> keep;
      for (std::size_t i = 0; i < active.size(); ++i) {
        if (!sph::is_fluid(active.kind[i]) || two->in_box(active.pos[i]))
          keep.push_back(i);
      }
      active.permute(keep);
      fine_gauge->bind(active);
    }
    r.t.push_back(t);
    for (std::size_t g = 0; g < c.gauges_x.size(); ++g) {
      sph::Vec<D> x = sph::Vec<D>::Zero();
      x[0] = c.gauges_x[g];
      if (D == 3)
        x[1] = 0.5 * c.width;
      r.eta[g].push_back(gauge_at(x).elevation(x) - kDepth);
    }
    for (std::size_t g = 0; g < c.probes_x.size(); ++g) {
      sph::Vec<D> x = sph::Vec<D>::Zero();
      x[0] = c.probes_x[g];
      x[D - 1] = c.probe_z;
      if (D == 3)
        x[1] = 0.5 * c.width;
      r.u[g].push_back(gauge_at(x).velocity(x)[0]);
    }
    if (c.verbose && k % 100 == 0) {
      std::printf("t = %.2f s, steps %ld, eta0 = %.4f m, %.1f s wall\n", t, sim.steps(),
                  r.eta[0].back(),
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      std::fflush(stdout);
    }
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.steps = sim.steps();
  if (two) {
    r.fine_steps = two->fine().steps();
    r.exchange = two->counts();
  }
  const auto& p = sim.particles();
  const Real face = motion->displacement(sim.time());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto& x = p.pos[i];
    if (sph::is_fluid(p.kind[i]) && (x[0] < face || x[D - 1] < 0 || x[0] > c.length))
      ++r.fluid_outside;
  }
  if constexpr (D == 2)
    r.paddle = flume.paddle->record();
  return r;
}

}  // namespace kelp::flume
