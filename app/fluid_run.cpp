// An SPH fluid case as a RunScene (app/fluid_run.hpp).
#include "app/fluid_run.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <memory>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "app/fluid_scene.hpp"
#include "app/gauge_recorder.hpp"
#include "app/stem_chain.hpp"
#include "casefile/parser.hpp"
#include "casefile/schema.hpp"
#include "io/csv_table.hpp"
#include "io/run_output.hpp"
#include "io/sph_output.hpp"
#include "sph/damping_zone.hpp"
#include "sph/gauges.hpp"
#include "sph/guards.hpp"
#include "sph/simulation.hpp"
#include "sph/vegetation_zone.hpp"
#include "sph/wave_window.hpp"
#include "sph/wavemaker_driver.hpp"

namespace kelp::app {

namespace {

constexpr double kMiB = 1024.0 * 1024.0;
constexpr double kPistonRecordInterval = 0.01;  // [s] piston_<side>.csv of a wave window

// "kelp: time per stage: ..." : each stage that took time, as a share of the run's wall time;
// the rest is output, gauges' files, checkpoints and progress lines.
void print_stage_times(std::ostream& log, const sph::StageTimes& times, double wall) {
  if (wall <= 0)
    return;
  log << "kelp: time per stage (% of wall):" << std::fixed << std::setprecision(1);
  for (std::size_t k = 0; k < sph::kStageCount; ++k) {
    if (times.seconds[k] > 0)
      log << " " << word_of(static_cast<sph::Stage>(k)) << " " << 100.0 * times.seconds[k] / wall
          << ",";
  }
  log << " output and the rest " << 100.0 * std::max(0.0, wall - times.total()) / wall << "\n"
      << std::defaultfloat;
}

// The written particles (all, or fluid only) in id order, and the snapshot of a state.
template <int D>
struct FrameMaker {
  std::vector<std::int64_t> ids;  // written ids, ascending
  std::vector<long> index_of_id;  // id -> row in the frame, -1 when not written

  FrameMaker(const sph::ParticleSet<D>& p, bool boundaries) {
    index_of_id.assign(p.size(), -1);
    std::vector<bool> keep(p.size(), false);
    for (std::size_t i = 0; i < p.size(); ++i)
      keep[static_cast<std::size_t>(p.id[i])] = boundaries || sph::is_fluid(p.kind[i]);
    for (std::size_t id = 0; id < p.size(); ++id) {
      if (keep[id]) {
        index_of_id[id] = static_cast<long>(ids.size());
        ids.push_back(static_cast<std::int64_t>(id));
      }
    }
  }

  io::SphOutputInfo info(const sph::ParticleSet<D>& p) const {
    io::SphOutputInfo out;
    out.dimension = D;
    out.id = ids;
    out.kind.assign(ids.size(), 0);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const long row = index_of_id[static_cast<std::size_t>(p.id[i])];
      if (row >= 0)
        out.kind[static_cast<std::size_t>(row)] = static_cast<std::uint8_t>(p.kind[i]);
    }
    return out;
  }

  io::SphFrame frame(const sph::Simulation<D>& sim) const {
    const sph::ParticleSet<D>& p = sim.particles();
    const std::vector<sph::Real> press = sim.pressures();
    io::SphFrame f;
    const std::size_t n = ids.size();
    f.position.assign(3 * n, 0.0);
    f.velocity.assign(3 * n, 0.0);
    f.density.assign(n, 0.0);
    f.pressure.assign(n, 0.0);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const long row = index_of_id[static_cast<std::size_t>(p.id[i])];
      if (row < 0)
        continue;
      const auto r = static_cast<std::size_t>(row);
      const Eigen::Vector3d x = sph::to_world<D>(p.pos[i]);
      const Eigen::Vector3d v = sph::to_world<D>(p.vel[i]);
      for (int k = 0; k < 3; ++k) {
        f.position[3 * r + static_cast<std::size_t>(k)] = x[k];
        f.velocity[3 * r + static_cast<std::size_t>(k)] = v[k];
      }
      f.density[r] = p.rho[i];
      f.pressure[r] = press[i];
    }
    // outflow="remove": a removed particle keeps its row with its state when it left.
    for (const sph::RemovedParticle<D>& q : sim.removed()) {
      const long row = index_of_id[static_cast<std::size_t>(q.id)];
      if (row < 0)
        continue;
      const auto r = static_cast<std::size_t>(row);
      const Eigen::Vector3d x = sph::to_world<D>(q.pos);
      const Eigen::Vector3d v = sph::to_world<D>(q.vel);
      for (int k = 0; k < 3; ++k) {
        f.position[3 * r + static_cast<std::size_t>(k)] = x[k];
        f.velocity[3 * r + static_cast<std::size_t>(k)] = v[k];
      }
      f.density[r] = q.rho;
      f.pressure[r] = sim.model().eos.pressure(q.rho);
    }
    return f;
  }

  // Per written row: when the particle was removed (NaN: never).
  std::vector<double> removal_times(const sph::Simulation<D>& sim) const {
    std::vector<double> t(ids.size(), std::numeric_limits<double>::quiet_NaN());
    for (const sph::RemovedParticle<D>& q : sim.removed()) {
      const long row = index_of_id[static_cast<std::size_t>(q.id)];
      if (row >= 0)
        t[static_cast<std::size_t>(row)] = q.time;
    }
    return t;
  }
};

// The columns of <stem>_coupling.csv (docs/OUTPUT.md), one row per chain advance.
const std::vector<std::string> kCouplingColumns = {
    "time_s",     "dt_s",         "Fx_N",         "Fy_N",         "Fz_N",       "Mx_base_Nm",
    "My_base_Nm", "Mz_base_Nm",   "power_W",      "work_J",       "Rx_clamp_N", "Ry_clamp_N",
    "Rz_clamp_N", "MRx_clamp_Nm", "MRy_clamp_Nm", "MRz_clamp_Nm", "ida_steps"};

constexpr int kCouplingDigits = 10;  // significant digits of <stem>_coupling.csv
constexpr int kPaddleDigits = 9;     // of paddle.csv

// paddle.csv (docs/OUTPUT.md): the paddle's motion and force record, world axes; a 2D flume
// lies in x-z and its force is per metre of width.
void write_paddle_csv(const std::string& path, const std::vector<sph::PaddleSample<2>>& record) {
  io::CsvTable csv(path,
                   {"time_s", "X_m", "velocity_m_s", "force_time_s", "force_x_N_per_m",
                    "force_z_N_per_m", "absorption_X_m", "absorption_eta_error_m"},
                   kPaddleDigits);
  for (const auto& s : record) {
    csv.row({s.t, s.displacement, s.velocity, s.force_time, s.force[0], s.force[1], s.correction,
             s.eta_error});
  }
  csv.flush();
}
void write_paddle_csv(const std::string& path, const std::vector<sph::PaddleSample<3>>& record) {
  io::CsvTable csv(path,
                   {"time_s", "X_m", "velocity_m_s", "force_time_s", "force_x_N", "force_y_N",
                    "force_z_N", "absorption_X_m", "absorption_eta_error_m"},
                   kPaddleDigits);
  for (const auto& s : record) {
    csv.row({s.t, s.displacement, s.velocity, s.force_time, s.force[0], s.force[1], s.force[2],
             s.correction, s.eta_error});
  }
  csv.flush();
}

std::vector<double> coupling_row(const coupling::CouplingRecord& r) {
  return {r.time,
          r.dt,
          r.force.x(),
          r.force.y(),
          r.force.z(),
          r.moment.x(),
          r.moment.y(),
          r.moment.z(),
          r.power,
          r.work,
          r.base_force.x(),
          r.base_force.y(),
          r.base_force.z(),
          r.base_moment.x(),
          r.base_moment.y(),
          r.base_moment.z(),
          static_cast<double>(r.ida_steps)};
}

// Runs after every fluid step: samples the due gauges.
template <int D>
class AfterStep : public sph::StepModifier<D> {
 public:
  explicit AfterStep(GaugeRecorder<D>& gauges) : gauges_(gauges) {}
  void after_step(sph::Real t_new, sph::Real /*dt*/, sph::ParticleSet<D>& p) override {
    gauges_.record(t_new, p);
  }

 private:
  GaugeRecorder<D>& gauges_;
};

// Most grid points of one nesting record (columns x levels): 16 bytes per point and sample on
// disk, and the sampling time stays a small part of the run's.
constexpr std::size_t kMaxRecordPoints = 200000;

// The case's nesting records on the scene: columns from start to end, levels from the first
// tank's bed to the domain's top, `spacing` apart; checked against the domain.
template <int D>
std::vector<NestingRecordPlan> plan_nesting_records(const casefile::CaseSpec& spec,
                                                    const sph::Domain<D>& domain,
                                                    const sph::FluidModel<D>& model) {
  const sph::FluidSceneSpec& fs = *spec.fluid;
  std::vector<NestingRecordPlan> plans;
  for (const sph::NestingRecordSceneSpec& r : fs.nesting_records) {
    const std::string where =
        spec.file + ":" + std::to_string(r.line) + ": <nesting_record name=\"" + r.name + "\">: ";
    const auto fmt = [](double v) { return casefile::format_real(v); };
    if (fs.tanks.empty()) {
      throw casefile::CaseError(where +
                                "the record's levels start at the bed of the first "
                                "<tank>, and the scene has none; allowed: a scene with a <tank>");
    }
    if (r.start < domain.lo[0] || r.end > domain.hi[0]) {
      throw casefile::CaseError(where + "the columns from " + fmt(r.start) + " to " + fmt(r.end) +
                                " m leave the <domain>'s x range [" + fmt(domain.lo[0]) + ", " +
                                fmt(domain.hi[0]) + "] m; allowed: start and end inside it");
    }
    NestingRecordPlan plan;
    plan.name = r.name;
    plan.interval = r.interval;
    io::NestingRecordInfo& info = plan.info;
    info.dimension = D;
    info.dp = model.opt.dp;
    info.depth = model.opt.h_swl;
    info.case_file = spec.file;
    info.bed = fs.tanks.front().lo.z();
    if constexpr (D == 3) {
      info.y = r.y ? *r.y : 0.5 * (domain.lo[1] + domain.hi[1]);
      if (info.y < domain.lo[1] || info.y > domain.hi[1]) {
        throw casefile::CaseError(where + "attribute 'y' = " + fmt(info.y) +
                                  " m is outside the <domain>'s y range [" + fmt(domain.lo[1]) +
                                  ", " + fmt(domain.hi[1]) + "] m; allowed: a y inside it");
      }
    }
    const double columns = std::floor((r.end - r.start) / r.spacing + 1e-9) + 1;
    const double top = std::min<double>(domain.hi[D - 1], fs.tanks.front().hi.z());
    const double levels = std::floor((top - info.bed) / r.spacing + 1e-9) + 1;
    if (!(columns * levels <= kMaxRecordPoints) || levels < 2) {
      throw casefile::CaseError(
          where + "attribute 'spacing' = " + fmt(r.spacing) + " m gives " + fmt(columns) +
          " columns x " + fmt(levels) + " levels (bed to the tank's top); allowed: at least 2 " +
          "levels and at most " + std::to_string(kMaxRecordPoints) + " points");
    }
    for (int i = 0; i < static_cast<int>(columns); ++i)
      info.x.push_back(r.start + i * r.spacing);
    for (int j = 0; j < static_cast<int>(levels); ++j)
      info.z.push_back(j * r.spacing);
    plans.push_back(std::move(plan));
  }
  return plans;
}

// Checkpoint entries of the scene's pieces.
constexpr const char* kFluidState = "fluid";
constexpr const char* kPaddleState = "paddle";
constexpr const char* kGaugeState = "gauges";
constexpr const char* kFluidOutputState = "output/fluid";
constexpr const char* kStemOutputState = "output/stems";
constexpr const char* kCouplingOutputState = "output/coupling";
constexpr const char* kCanopyOutputState = "output/canopies";
std::string piston_state(const std::string& side) {
  return "piston_" + side;
}
std::string stem_state(const std::string& name) {
  return "stems/" + name;
}

template <int D>
class FluidScene : public RunScene {
 public:
  FluidScene(const casefile::CaseSpec& spec, const RunOptions& options)
      : spec_(spec), options_(options), assembly_(assemble_fluid<D>(spec)) {
    sph::Scene<D>& scene = assembly_.scene;
    const sph::FluidSceneSpec& fs = *spec.fluid;
    try {
      sim_ = std::make_unique<sph::Simulation<D>>(std::move(scene.particles), scene.model,
                                                  scene.domain);
    } catch (const std::invalid_argument& e) {
      throw casefile::CaseError(fs.file + ":" + std::to_string(fs.domain_line) +
                                ": <domain>: " + e.what());
    }
    if constexpr (D == 3) {
      for (const CaseStem& c : assembly_.stems) {
        if (c.driver)
          sim_->add_driver(c.driver);
        else
          sim_->add_modifier(c.morison);
      }
    }
    // Wave flume: the piston paddle (paddle.csv) and the damping zones.
    if (scene.paddle_motion) {
      paddle_ = std::make_shared<sph::PistonWavemakerDriver<D>>(
          scene.paddle_group, scene.paddle_motion, scene.paddle_record_interval);
      if (scene.absorption)
        paddle_->enable_absorption(*scene.absorption, sim_->model(), sim_->domain());
      if (scene.paddle_wall_ghosts)
        paddle_->follow_wall_ghosts(*scene.paddle_wall_ghosts);
      sim_->add_driver(paddle_);
    }
    const StateReader* resume = options.resume;
    if (resume && paddle_)
      paddle_->restore_state(*resume, kPaddleState);
    for (const sph::DampingZoneSpec& z : scene.damping_zones)
      sim_->add_modifier(std::make_shared<sph::DampingZone<D>>(z));
    for (const sph::VegetationZoneSpec& z : scene.vegetation_zones)
      sim_->add_modifier(std::make_shared<sph::VegetationZone<D>>(z));
    for (const auto& w : scene.window_pistons) {
      window_pistons_.push_back({w.side, std::make_shared<sph::PistonWavemakerDriver<D>>(
                                             w.group, w.motion, kPistonRecordInterval)});
      if (resume)
        window_pistons_.back().driver->restore_state(*resume, piston_state(w.side));
      sim_->add_driver(window_pistons_.back().driver);
    }
    if (scene.relaxation_zones) {
      sim_->add_modifier(std::make_shared<sph::RelaxationZones<D>>(
          *scene.relaxation_zones, scene.window_target, scene.model.eos,
          scene.model.opt.gravity.norm()));
    }

    const sph::FluidModel<D>& model = sim_->model();
    frames_ = std::make_unique<FrameMaker<D>>(sim_->particles(), fs.output.boundary_particles);
    io::SphOutputInfo info = frames_->info(sim_->particles());
    info.attributes = {{"dp", model.opt.dp},       {"h", model.h},
                       {"c0", model.c0},           {"rho0", model.opt.rho0},
                       {"gamma", model.opt.gamma}, {"h_swl", model.opt.h_swl},
                       {"cfl", model.opt.cfl}};
    info.text_attributes = {{"kernel", word_of(model.opt.kernel)},
                            {"scheme", word_of(model.opt.scheme)},
                            {"viscosity", word_of(model.opt.viscosity)},
                            {"turbulence", word_of(model.opt.turbulence)},
                            {"diffusion", word_of(model.opt.diffusion)},
                            {"outflow", word_of(model.opt.outflow)},
                            {"case_file", spec.file}};
    // Resuming: the state of the checkpoint, and every file cut to its length then.
    if (resume) {
      sim_->restore_state(*resume, kFluidState);
      if constexpr (D == 3) {
        for (const CaseStem& c : assembly_.stems) {
          if (c.driver)
            c.driver->restore_state(*resume, stem_state(c.stem.name));
          else
            c.morison->restore_state(*resume, stem_state(c.stem.name));
        }
      }
      output_ = std::make_unique<io::SphOutput>(options.output_dir, spec.name, info,
                                                resume_point(*resume, kFluidOutputState));
    } else {
      output_ = std::make_unique<io::SphOutput>(options.output_dir, spec.name, info);
    }
    gauges_ = std::make_unique<GaugeRecorder<D>>(
        options.output_dir, scene.gauges, model, sim_->domain(), resume, kGaugeState,
        plan_nesting_records<D>(spec, sim_->domain(), model));
    // Coupled stems: results.h5 / <stem>_tip.csv (io/RunOutput) and <stem>_coupling.csv.
    if (!assembly_.stems.empty()) {
      std::vector<io::StemOutputInfo> infos;
      for (const casefile::StemCaseSpec& stem : spec.stems)
        infos.push_back(stem_output_info(stem));
      const io::ResumePoint coupling =
          resume ? resume_point(*resume, kCouplingOutputState) : io::ResumePoint{};
      stem_output_ = resume
                         ? std::make_unique<io::RunOutput>(options.output_dir, spec.name, infos,
                                                           resume_point(*resume, kStemOutputState))
                         : std::make_unique<io::RunOutput>(options.output_dir, spec.name, infos);
      for (std::size_t k = 0; k < assembly_.stems.size(); ++k) {
        const std::string path =
            options.output_dir + "/" + assembly_.stems[k].stem.name + "_coupling.csv";
        if (resume) {
          if (coupling.csv_bytes.size() != assembly_.stems.size())
            resume->expect_size(std::string(kCouplingOutputState) + "/csv_bytes",
                                coupling.csv_bytes.size(), assembly_.stems.size());
          coupling_csv_.push_back(std::make_unique<io::CsvTable>(
              path, kCouplingColumns, kCouplingDigits, io::AppendAt{coupling.csv_bytes[k]}));
        } else {
          coupling_csv_.push_back(
              std::make_unique<io::CsvTable>(path, kCouplingColumns, kCouplingDigits));
        }
        written_records_.push_back(0);
      }
      canopy_output_ = open_canopy_output(spec, options.output_dir, resume, kCanopyOutputState);
    }
    after_step_ = std::make_shared<AfterStep<D>>(*gauges_);
    sim_->add_modifier(after_step_);
    if (!resume)
      record_gauges(0.0);
  }

  void save_state(StateWriter& w) override {
    write_coupling_rows();
    sim_->save_state(w, kFluidState);
    if (paddle_)
      paddle_->save_state(w, kPaddleState);
    for (const WindowPistonDriver& p : window_pistons_)
      p.driver->save_state(w, piston_state(p.side));
    for (const CaseStem& c : assembly_.stems) {
      if (c.driver)
        c.driver->save_state(w, stem_state(c.stem.name));
      else
        c.morison->save_state(w, stem_state(c.stem.name));
    }
    gauges_->save_state(w, kGaugeState);
    save_resume_point(w, kFluidOutputState, output_->resume_point());
    if (stem_output_) {
      save_resume_point(w, kStemOutputState, stem_output_->resume_point());
      io::ResumePoint coupling;
      for (const auto& csv : coupling_csv_)
        coupling.csv_bytes.push_back(csv->bytes());
      save_resume_point(w, kCouplingOutputState, coupling);
    }
    if (canopy_output_)
      save_resume_point(w, kCanopyOutputState, canopy_output_->resume_point());
  }

  void print_header(std::ostream& log) const {
    const sph::FluidModel<D>& model = sim_->model();
    log << "kelp: case '" << spec_.name << "' (" << spec_.file << "), SPH fluid " << D << "D, "
        << sim_->particles().size() << " particles ("
        << sim_->particles().count(sph::ParticleKind::Fluid) << " fluid), h = " << model.h
        << " m, c0 = " << model.c0 << " m/s, end time " << spec_.run.end_time
        << " s, snapshots every " << interval() << " s, " << omp_get_max_threads()
        << " thread(s)\n";
    const char* wave_element = fs_wave_element();
    for (const std::string& w : assembly_.scene.wave_warnings)
      log << "kelp: warning: " << wave_element << ": " << w << "\n";
    for (const CaseStem& c : assembly_.stems) {
      if (c.morison) {
        log << "  stem '" << c.stem.name << "' coupled as a sub-resolution Morison stem (no "
            << "particles), C_D = " << c.morison->drag_coefficient() << "\n";
        continue;
      }
      log << "  stem '" << c.stem.name << "' coupled: " << c.parts.geometry.particles.size()
          << " particles (envelope " << c.parts.geometry.diameter << " m, section "
          << c.parts.geometry.section_area() << " m^2), " << c.fluid_removed
          << " fluid particles carved\n";
    }
    for (const std::string& w : coupled_stem_warnings(spec_, assembly_.scene.window_target.get()))
      log << "kelp: warning: " << w << "\n";
    log << std::flush;
  }

  const char* fs_wave_element() const {
    return spec_.fluid->wave_window ? "<wave_window>" : "<wavemaker>";
  }

  double interval() const {
    const sph::FluidSceneSpec& fs = *spec_.fluid;
    return fs.output.interval ? *fs.output.interval : spec_.run.output_interval;
  }

  double time() const override { return sim_->time(); }

  void advance_to(double t, Progress& progress) override {
    try {
      sim_->advance_to(t, [&] { progress.step(sim_->time(), *this); });
    } catch (const sph::SphError& e) {
      throw RunFailure(e.what());
    } catch (const mb::IntegrationError& e) {
      throw RunFailure(std::string("coupled stem: ") + e.what());
    }
  }

  void write_frame() override {
    output_->write_frame(sim_->time(), frames_->frame(*sim_));
    record_removed();
    if (!stem_output_)
      return;
    std::vector<io::StemFrame> stem_frames;
    for (const CaseStem& c : assembly_.stems)
      stem_frames.push_back(stem_frame(*c.stem.chain));
    write_coupling_rows();
    stem_output_->write_frame(sim_->time(), stem_frames);
    if (canopy_output_)
      canopy_output_->write_frame(sim_->time(), stem_frames);
    for (const CaseStem& c : assembly_.stems) {
      const std::string bad = non_finite_state(c.stem, sim_->time());
      if (!bad.empty())
        throw RunFailure("coupled stem: " + bad);
    }
  }

  std::string progress_detail() const override {
    std::ostringstream o;
    o << std::scientific << std::setprecision(2) << "   dt " << sim_->last_dt().dt << " s"
      << std::defaultfloat << "   step " << sim_->steps() << std::setprecision(4);
    for (const CaseStem& c : assembly_.stems) {
      const Eigen::Vector3d tip = c.stem.chain->tip();
      const Eigen::Vector3d f = c.last_force();
      o << "   " << c.stem.name << ": tip (" << tip.x() << ", " << tip.y() << ", " << tip.z()
        << ") m, F (" << f.x() << ", " << f.y() << ", " << f.z() << ") N";
    }
    return o.str();
  }

  void write_failure_state(const std::string& diagnosis) override {
    output_->write_diagnostic(sim_->time(), frames_->frame(*sim_), diagnosis);
  }

  void close(const std::string& status) override {
    record_removed();
    if (removes())
      output_->write_removal_times(frames_->removal_times(*sim_));
    if (paddle_)
      write_paddle_csv(options_.output_dir + "/paddle.csv", paddle_->record());
    for (const WindowPistonDriver& w : window_pistons_)
      write_paddle_csv(options_.output_dir + "/piston_" + w.side + ".csv", w.driver->record());
    output_->set_status(status);
    output_->close();
    gauges_->close(status);
    if (stem_output_) {
      stem_output_->set_status(status);
      stem_output_->close();
    }
    if (canopy_output_)
      canopy_output_->close();
  }

  void summarise(RunSummary& summary) const override {
    summary.removed_particles = sim_->removed().size();
    summary.removed_mass = sim_->removed_mass();
    summary.removed_fraction = removed_fraction();
    for (const CaseStem& c : assembly_.stems)
      summary.stems.push_back(stem_summary(c.stem));
  }

  void print_summary(std::ostream& log, const RunSummary& s) const override {
    const double steps = static_cast<double>(sim_->steps());
    const double steps_per_s = s.wall_seconds > 0 ? steps / s.wall_seconds : 0;
    const double n = static_cast<double>(sim_->particles().size());
    if (s.status == RunStatus::Completed) {
      log << std::setprecision(6) << "kelp: completed at t = " << s.end_time << " s in "
          << std::setprecision(3) << s.wall_seconds << " s wall, " << sim_->steps() << " steps ("
          << steps_per_s << " steps/s, " << n * steps_per_s << " particle-steps/s), " << s.frames
          << " snapshots, peak memory " << std::setprecision(4) << peak_memory_bytes() / kMiB
          << " MiB\n";
    } else {
      log << "kelp: " << s.frames << " complete snapshot(s) up to t = " << s.end_time
          << " s are kept"
          << (s.status == RunStatus::Failed
                  ? "; the state at the failure is in /diagnostic (fluid_diagnostic.xmf)"
                  : "")
          << "\n";
    }
    print_stage_times(log, sim_->stage_times(), s.wall_seconds);
    if (removes()) {
      log << std::setprecision(4) << "kelp: outflow: " << s.removed_particles
          << " fluid particles left the domain and were removed, mass " << s.removed_mass
          << (D == 2 ? " kg/m" : " kg") << " = " << 100.0 * s.removed_fraction
          << " % of the initial fluid mass (limit "
          << 100.0 * sim_->model().opt.max_removed_fraction << " %)\n";
    }
    for (std::size_t k = 0; k < assembly_.stems.size(); ++k) {
      print_stem_summary(log, s.stems[k]);
      const CaseStem& c = assembly_.stems[k];
      const Eigen::Vector3d f = c.last_force(), j = c.impulse();
      log << std::setprecision(6) << "    fluid force (" << f.x() << ", " << f.y() << ", " << f.z()
          << ") N (last step), impulse (" << j.x() << ", " << j.y() << ", " << j.z()
          << ") N s, work " << c.work() << " J";
      if (c.driver) {
        log << "; coupling " << std::setprecision(3)
            << c.driver->chain_seconds() + c.driver->exchange_seconds() << " s wall (chain "
            << c.driver->chain_seconds() << " s)";
      }
      log << "\n";
    }
    log << "kelp: results in " << options_.output_dir << "/ (fluid.h5, fluid.xmf";
    for (const sph::GaugeSpec<D>& g : gauges_->gauges())
      log << ", gauge_" << g.name << ".csv";
    for (const sph::NestingRecordSceneSpec& r : spec_.fluid->nesting_records)
      log << ", " << r.name << ".h5";
    if (paddle_)
      log << ", paddle.csv";
    for (const WindowPistonDriver& w : window_pistons_)
      log << ", piston_" << w.side << ".csv";
    if (!assembly_.stems.empty())
      log << ", results.h5, results.xmf";
    for (const CaseStem& c : assembly_.stems)
      log << ", " << c.stem.name << "_tip.csv, " << c.stem.name << "_coupling.csv";
    for (const casefile::CanopySpec& c : spec_.canopies)
      log << ", " << c.name << ".csv";
    log << ")\n";
  }

 private:
  void record_gauges(double t) { gauges_->record(t, sim_->particles()); }
  // The chain advances logged since the last call, to <stem>_coupling.csv, flushed.
  void write_coupling_rows() {
    for (std::size_t k = 0; k < assembly_.stems.size(); ++k) {
      const auto& records = assembly_.stems[k].records();
      for (; written_records_[k] < records.size(); ++written_records_[k])
        coupling_csv_[k]->row(coupling_row(records[written_records_[k]]));
      coupling_csv_[k]->flush();
    }
  }
  bool removes() const { return sim_->model().opt.outflow == sph::Outflow::Remove; }
  double removed_fraction() const {
    const double m0 = sim_->initial_fluid_mass();
    return m0 > 0 ? sim_->removed_mass() / m0 : 0.0;
  }
  // outflow="remove": the removed count, mass and fraction as fluid.h5 attributes.
  void record_removed() {
    if (!removes())
      return;
    output_->set_attribute("max_removed_fraction", sim_->model().opt.max_removed_fraction);
    output_->set_attribute("removed_particles", static_cast<double>(sim_->removed().size()));
    output_->set_attribute("removed_mass", sim_->removed_mass());
    output_->set_attribute("removed_mass_fraction", removed_fraction());
  }

  const casefile::CaseSpec& spec_;
  const RunOptions& options_;
  FluidAssembly<D> assembly_;
  std::unique_ptr<sph::Simulation<D>> sim_;
  std::shared_ptr<sph::PistonWavemakerDriver<D>> paddle_;
  struct WindowPistonDriver {
    std::string side;
    std::shared_ptr<sph::PistonWavemakerDriver<D>> driver;
  };
  std::vector<WindowPistonDriver> window_pistons_;  // <wave_window ends="pistons">
  std::unique_ptr<FrameMaker<D>> frames_;
  std::unique_ptr<io::SphOutput> output_;
  std::unique_ptr<GaugeRecorder<D>> gauges_;
  std::unique_ptr<io::RunOutput> stem_output_;
  std::unique_ptr<io::CanopyOutput> canopy_output_;  // <canopy>.csv; null without canopies
  std::vector<std::unique_ptr<io::CsvTable>> coupling_csv_;
  std::vector<std::size_t> written_records_;
  std::shared_ptr<AfterStep<D>> after_step_;
};

template <int D>
RunSummary run_fluid(const casefile::CaseSpec& spec, const RunOptions& options) {
  check_open_file_limit(spec, 2);
  FluidScene<D> scene(spec, options);
  if (options.progress)
    scene.print_header(*options.progress);
  CheckpointSettings checkpoints = checkpoint_settings(spec, options.output_dir);
  checkpoints.resume = options.resume;
  return run_loop(scene, spec.run.end_time, scene.interval(), options.progress, checkpoints);
}

}  // namespace

RunSummary run_fluid_case(const casefile::CaseSpec& spec, const RunOptions& options) {
  if (!spec.fluid)
    throw casefile::CaseError(spec.file + ": the case has no <fluid> scene");
  return spec.fluid->dimension == 2 ? run_fluid<2>(spec, options) : run_fluid<3>(spec, options);
}

void set_threads(int n) {
  omp_set_num_threads(std::max(1, n));
}

}  // namespace kelp::app
