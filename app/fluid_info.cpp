// `kelp info` for a fluid scene (app/fluid_run.hpp): the assembled scene's figures before a
// run: particles per kind and part, h, c0, the time step and step count, memory and output
// size estimates, gauges, the flume's wave and paddle.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <ostream>
#include <string>

#include "app/fluid_run.hpp"
#include "app/fluid_scene.hpp"
#include "casefile/parser.hpp"
#include "casefile/schema.hpp"
#include "hydro/wavemaker.hpp"

namespace kelp::app {

namespace {

constexpr double kMiB = 1024.0 * 1024.0;

// The wave flume's figures: the target wave (k, wavelength, kh, Ursell number), the paddle
// stroke, the resolution ratios and the validity warnings.
template <int D>
void print_scene_extras(const casefile::CaseSpec& spec, const sph::Scene<D>& scene,
                        std::ostream& out) {
  const sph::FluidSceneSpec& fs = *spec.fluid;
  const double dp = fs.dp;
  if (fs.wavemaker) {
    const sph::WavemakerSceneSpec& w = *fs.wavemaker;
    out << std::setprecision(5) << "  wavemaker: piston paddle at x = " << w.x << " m, " << w.layers
        << " layers, largest excursion " << scene.paddle_max_excursion << " m -> paddle.csv every "
        << w.record_interval << " s\n";
    if (scene.regular_wave) {
      const hydro::RegularPistonWavemaker& r = *scene.regular_wave;
      const hydro::StokesWave& t = r.target();
      const double h = t.depth();
      out << "    regular wave H = " << t.height() << " m, T = " << t.period() << " s, h = " << h
          << " m, order " << (r.order() == hydro::WaveOrder::Second ? 2 : 1) << ", ramp "
          << r.ramp_time() << " s\n";
      out << "    k = " << t.k() << " 1/m, lambda = " << t.wavelength() << " m, kh = " << t.k() * h
          << ", H/lambda = " << t.height() / t.wavelength() << ", Ursell HL^2/h^3 = " << t.ursell()
          << " (2nd-order limit " << hydro::kUrsellSecondOrderLimit << ")\n";
      out << "    Biesel H/S0 = " << r.transfer() << ", stroke S0 = " << r.stroke()
          << " m (peak to peak)";
      if (r.order() == hydro::WaveOrder::Second) {
        out << ", 2nd-order paddle term (" << word_of(r.second_order_theory())
            << ") X2 = " << r.second_order_sin_amplitude() << " sin 2wt + "
            << r.second_order_cos_amplitude() << " cos 2wt m";
      }
      out << "\n";
      out << "    resolution: H/dp = " << t.height() / dp << ", h/dp = " << h / dp
          << ", lambda/dp = " << t.wavelength() / dp << "\n";
    } else {
      const hydro::JonswapSpec& j = w.jonswap;
      const double h = w.depth ? *w.depth : scene.model.opt.h_swl;
      out << "    JONSWAP sea Hs = " << j.hs << " m, Tp = " << j.tp << " s, gamma = " << j.gamma
          << ", " << j.components << " components, seed " << j.seed << ", h = " << h << " m\n";
      out << "    resolution: Hs/dp = " << j.hs / dp << ", h/dp = " << h / dp << "\n";
    }
    for (const std::string& warning : scene.wave_warnings)
      out << "  warning: <wavemaker>: " << warning << "\n";
  }
  if (fs.wave_window && scene.window_target) {
    const sph::WaveWindowSceneSpec& w = *fs.wave_window;
    const sph::RelaxationZonesSpec& z = *scene.relaxation_zones;
    const hydro::StokesWave* t = scene.window_target->stokes_wave();
    const double h = scene.window_target->depth();
    out << std::setprecision(5) << "  wave window: fluid x from " << z.start << " to " << z.end
        << " m (" << z.end - z.start << " m";
    if (t)
      out << " = " << (z.end - z.start) / t->wavelength() << " lambda";
    out << "), ends " << word_of(w.ends) << ", relaxation zones " << z.zone
        << " m at each end (rate " << z.rate << " 1/s, "
        << (z.density ? "velocity and density" : "velocity") << "), free interior "
        << z.end - z.start - 2 * z.zone << " m\n";
    for (const auto& piston : scene.window_pistons) {
      const auto [lowest, highest] = piston.motion->travel();
      out << "    piston at " << piston.side << " (group " << piston.group << "): travel " << lowest
          << " ... " << highest << " m about its start, X(0) = 0 -> piston_" << piston.side
          << ".csv\n";
    }
    if (t) {
      const auto* stokes = dynamic_cast<const sph::WindowWave*>(scene.window_target.get());
      out << "    target wave H = " << t->height() << " m, T = " << t->period() << " s, h = " << h
          << " m, "
          << (stokes && stokes->order() == sph::WindowWaveOrder::Second ? "2nd-order Stokes"
                                                                        : "linear")
          << ", phase " << w.phase << " rad\n";
      out << "    k = " << t->k() << " 1/m, lambda = " << t->wavelength()
          << " m, kh = " << t->k() * h << ", H/lambda = " << t->steepness()
          << ", Ursell HL^2/h^3 = " << t->ursell() << "\n";
      out << "    resolution: H/dp = " << t->height() / dp << ", h/dp = " << h / dp
          << ", lambda/dp = " << t->wavelength() / dp << "\n";
    } else if (const auto* sea =
                   dynamic_cast<const sph::JonswapWindowTarget*>(scene.window_target.get())) {
      const hydro::JonswapSpec& j = sea->sea().spec();
      out << "    target: a linear JONSWAP sea Hs = " << j.hs << " m, Tp = " << j.tp
          << " s, gamma = " << j.gamma << ", " << j.components << " components, seed " << j.seed
          << ", h = " << h << " m (Hm0 of the components " << 4 * std::sqrt(sea->sea().m0())
          << " m; repeats after " << 1 / sea->sea().df() << " s)\n";
      out << "    resolution: Hs/dp = " << j.hs / dp << ", h/dp = " << h / dp << "\n";
    } else if (const auto* record =
                   dynamic_cast<const sph::RecordedWindowTarget*>(scene.window_target.get())) {
      const sph::WindowRecordSamples& r = record->samples();
      out << "    target: the nesting record " << w.record_path << " (x " << r.x.front() << " ... "
          << r.x.back() << " m in " << r.x.size() << " columns, " << r.z.size() << " levels, "
          << r.t.size() << " samples from " << r.t.front() << " to " << r.t.back()
          << " s; window time 0 = record time " << w.record_start << " s), h = " << h
          << " m; the pistons follow its flux below " << record->piston_cutoff() << " Hz\n";
      out << "    resolution: h/dp = " << h / dp
          << ", record spacing / dp = " << (r.x[1] - r.x[0]) / dp << "\n";
    }
    for (const std::string& warning : scene.wave_warnings)
      out << "  warning: <wave_window>: " << warning << "\n";
  }
  for (const sph::DampingZoneSpec& z : scene.damping_zones) {
    out << std::setprecision(5) << "  damping zone: x from " << z.start << " m to " << z.end
        << " m, beta = " << z.beta << " 1/s\n";
  }
  for (const sph::VegetationZoneSpec& z : scene.vegetation_zones) {
    out << std::setprecision(5) << "  vegetation zone: x from " << z.lo[0] << " m to " << z.hi[0]
        << " m, canopy height " << z.hi.back() - z.lo.back() << " m, a = N D = " << z.frontal_area()
        << " 1/m, phi = " << z.solid_fraction() << ", C_D = " << z.cd << ", C_A = " << z.ca
        << ", K = C_D a/(2(1 - phi)) = " << z.drag_rate() << " 1/m\n";
  }
  for (const std::string& w : coupled_stem_warnings(spec, scene.window_target.get()))
    out << "  warning: " << w << "\n";
}

template <int D>
void fluid_info(const casefile::CaseSpec& spec, std::ostream& out) {
  const sph::FluidSceneSpec& fs = *spec.fluid;
  const FluidAssembly<D> assembly = assemble_fluid<D>(spec);
  const sph::Scene<D>& scene = assembly.scene;
  const sph::FluidModel<D>& model = scene.model;
  const sph::ParticleSet<D>& p = scene.particles;
  const std::size_t n = p.size();
  const std::size_t nf = p.count(sph::ParticleKind::Fluid);
  const std::size_t nb = p.count(sph::ParticleKind::FixedBoundary);
  const std::size_t nm = p.count(sph::ParticleKind::MovingBoundary);
  out << "kelp info: case '" << spec.name << "' (" << spec.file << "): SPH fluid scene, " << D
      << "D\n";
  out << "  particles: " << n << " (fluid " << nf << ", fixed boundary " << nb
      << ", moving boundary " << nm << ")\n";
  for (const sph::ScenePart& part : scene.parts) {
    out << "    <" << part.element << (part.name.empty() ? "" : " name=\"" + part.name + "\"")
        << "> line " << part.line << ": " << part.particles << " " << sph::to_string(part.kind)
        << "\n";
  }
  for (const CaseStem& c : assembly.stems) {
    if (c.morison) {
      out << "    <stem name=\"" << c.stem.name << "\">: no particles (sub-resolution Morison "
          << "stem, C_D = " << c.morison->drag_coefficient() << ") -> " << c.stem.name
          << "_coupling.csv\n";
      continue;
    }
    out << "    <stem name=\"" << c.stem.name << "\">: " << c.parts.geometry.particles.size()
        << " moving boundary (coupled; envelope " << c.parts.geometry.diameter << " m, section "
        << c.parts.geometry.section_area() << " m^2), " << c.fluid_removed
        << " fluid particles carved -> " << c.stem.name << "_coupling.csv\n";
  }
  const double g = model.opt.gravity.norm();
  out << std::setprecision(6) << "  dp = " << model.opt.dp << " m, h = " << model.h << " m (coefh "
      << model.opt.coefh << ", h/dp = " << model.h / model.opt.dp << "), kernel "
      << (model.opt.kernel == sph::Kernel::Wendland ? "wendland" : "cubic_spline") << "\n";
  out << "  c0 = " << model.c0 << " m/s ("
      << (model.opt.c0
              ? "given"
              : "coefsound " + casefile::format_real(model.opt.coefsound) + " x sqrt(|g| h_swl)")
      << "), h_swl = " << model.opt.h_swl << " m" << (fs.h_swl ? "" : " (fluid height at t = 0)")
      << ", rho0 = " << model.opt.rho0 << " kg/m^3, |g| = " << g << " m/s^2\n";
  const double dt_acoustic = model.opt.cfl * model.h / model.c0;
  const double dt_force =
      g > 0 ? model.opt.cfl * std::sqrt(model.h / g) : std::numeric_limits<double>::infinity();
  double dt = std::min(dt_acoustic, dt_force);
  std::string limit = dt_acoustic <= dt_force ? "acoustic" : "force";
  out << "  dt estimate (fluid at rest): acoustic cfl h/c0 = " << dt_acoustic
      << " s, force cfl sqrt(h/|g|) = " << dt_force << " s";
  if (model.opt.viscosity == sph::Viscosity::Laminar && model.opt.nu > 0) {
    const double dt_nu = model.opt.cfl * 0.125 * model.h * model.h / model.opt.nu;
    out << ", laminar cfl 0.125 h^2/nu = " << dt_nu << " s";
    if (dt_nu < dt) {
      dt = dt_nu;
      limit = "laminar";
    }
  }
  const double steps = spec.run.end_time / dt;
  out << "\n    -> dt ~ " << dt << " s (" << limit << "), about " << std::setprecision(3) << steps
      << " steps to end_time " << spec.run.end_time << " s"
      << " (moving water shortens dt: c_max grows with the density, and the viscous term adds)\n";
  const double mem = memory_estimate_bytes<D>(static_cast<double>(n), model.h, model.opt.dp);
  const double interval = fs.output.interval ? *fs.output.interval : spec.run.output_interval;
  const std::size_t written = fs.output.boundary_particles ? n : nf;
  const double frame_bytes = static_cast<double>(written) * 8.0 * 4.0;  // 8 float32 per particle
  const double frames = std::floor(spec.run.end_time / interval + 1e-9) + 1.0;
  out << std::setprecision(4) << "  memory estimate: " << mem / kMiB << " MiB ("
      << mem / static_cast<double>(n) << " bytes per particle)\n";
  out << "  snapshots: every " << interval << " s, " << frames << " frames of "
      << (fs.output.boundary_particles ? "all" : "fluid") << " particles, " << frame_bytes / kMiB
      << " MiB each, fluid.h5 ~ " << frames * frame_bytes / kMiB << " MiB\n";
  for (const sph::GaugeSpec<D>& gs : scene.gauges) {
    const Eigen::Vector3d x = sph::to_world<D>(gs.point);
    out << "  gauge '" << gs.name << "': " << word_of(gs.quantity) << " at (" << x.x() << ", "
        << x.y() << ", " << x.z() << ") m, "
        << (gs.interval > 0 ? "every " + casefile::format_real(gs.interval) + " s"
                            : std::string("every step"))
        << " -> gauge_" << gs.name << ".csv\n";
  }
  print_scene_extras<D>(spec, scene, out);
}

}  // namespace

void print_fluid_info(const casefile::CaseSpec& spec, std::ostream& out) {
  if (!spec.fluid)
    throw casefile::CaseError(spec.file + ": the case has no <fluid> scene");
  if (spec.fluid->dimension == 2)
    fluid_info<2>(spec, out);
  else
    fluid_info<3>(spec, out);
  print_canopy_info(spec, out);
}

void print_canopy_info(const casefile::CaseSpec& spec, std::ostream& out) {
  for (const casefile::CanopySpec& c : spec.canopies) {
    const casefile::CanopyLayoutSpec& l = c.layout;
    const std::string& first = spec.stems.at(c.first_stem).rod.name;
    const std::string& last = spec.stems.at(c.first_stem + c.stems - 1).rod.name;
    const double asked = c.density ? *c.density : 1.0 / (l.spacing * l.spacing);
    out << std::setprecision(6) << "  <canopy name=\"" << c.name << "\"> line " << c.line << ": "
        << c.stems << " stems " << first << " .. " << last << ", " << word_of(l.arrangement)
        << (c.density ? ", spacing 1/sqrt(density) = " : ", spacing ") << l.spacing << " m";
    if (l.arrangement == casefile::CanopyArrangement::Random)
      out << ", seed " << l.seed << ", min_gap " << l.min_gap << " m";
    out << ", region x " << l.lo.x() << " .. " << l.hi.x() << " m, y " << l.lo.y() << " .. "
        << l.hi.y() << " m (" << c.area() << " m^2)\n"
        << "    density asked " << asked << " 1/m^2, realised " << c.realised_density()
        << " 1/m^2 -> " << c.name << ".csv\n";
  }
}

}  // namespace kelp::app
