// The run driver: scene assembly, the time loop, output and failure diagnosis.
#include "tools/run_driver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <memory>
#include <ostream>
#include <sstream>

#include "casefile/parser.hpp"
#include "hydro/flow_field.hpp"
#include "hydro/morison_load.hpp"
#include "hydro/wave_theory.hpp"
#include "io/run_output.hpp"
#include "multibody/chain_system.hpp"

namespace kelp::app {

namespace {

using Clock = std::chrono::steady_clock;

mb::ChainOptions chain_options(const casefile::SolverSpec& solver) {
  mb::ChainOptions o;
  o.integrator.rtol = solver.rtol;
  o.integrator.max_order = solver.max_order;
  o.integrator.max_steps = solver.max_steps;
  o.atol_position = solver.atol;
  return o;
}

// The prescribed flow of a case's <hydrodynamics>. Throws casefile::CaseError for a velocity
// record that cannot be read or does not cover the run.
std::shared_ptr<const hydro::FlowField> make_flow(const casefile::CaseSpec& spec) {
  const casefile::HydrodynamicsSpec& h = *spec.hydrodynamics;
  if (h.waves) {
    const double g = spec.gravity ? spec.gravity->acceleration.norm() : hydro::kStandardGravity;
    return std::make_shared<hydro::StokesWaves>(hydro::StokesWave(
        h.waves->height, h.waves->period, h.waves->depth, g > 0.0 ? g : hydro::kStandardGravity,
        h.waves->phase_at, h.waves->phase));
  }
  if (h.current) {
    const casefile::CurrentSpec& c = *h.current;
    hydro::CurrentParams p;
    p.depth = c.depth;
    p.speed = c.speed;
    p.amplitude = c.amplitude;
    p.period = c.period;
    p.phase = c.phase;
    p.direction = c.direction;
    p.profile = c.profile == casefile::CurrentSpec::Profile::Power
                    ? hydro::CurrentParams::Profile::Power
                    : hydro::CurrentParams::Profile::Uniform;
    p.exponent = c.exponent;
    try {
      return std::make_shared<hydro::UniformCurrent>(p);
    } catch (const std::invalid_argument& e) {
      throw casefile::CaseError(spec.file + ": <current>: " + e.what());
    }
  }
  const casefile::VelocityRecordSpec& r = *h.velocity_record;
  const std::string where = spec.file + ":" + std::to_string(r.line) + ": <velocity_record>: ";
  try {
    auto record = std::make_shared<hydro::MeasuredRecord>(
        hydro::MeasuredRecord::from_file(r.path, r.depth, r.direction));
    if (record->start_time() > 0.0 || record->end_time() < spec.run.end_time) {
      std::ostringstream m;
      m << where << "file '" << r.file << "' covers t = " << record->start_time() << " to "
        << record->end_time() << " s; the run needs 0 to " << spec.run.end_time << " s";
      throw casefile::CaseError(m.str());
    }
    return record;
  } catch (const std::runtime_error& e) {
    if (dynamic_cast<const casefile::CaseError*>(&e))
      throw;
    throw casefile::CaseError(where + e.what());
  }
}

void print_progress(std::ostream& out, double t, double end, double wall) {
  const double eta = t > 0.0 ? wall * (end - t) / t : 0.0;
  out << std::fixed << std::setprecision(4) << "  t = " << t << " / " << end << " s   wall "
      << std::setprecision(1) << wall << " s   ETA " << eta << " s\n"
      << std::defaultfloat << std::flush;
}

void print_relaxation(std::ostream& out, double t, double motion, double tolerance, double wall) {
  out << std::fixed << std::setprecision(4) << "  t = " << t << " s   motion " << std::scientific
      << std::setprecision(2) << motion << " (converged below " << tolerance << ")   wall "
      << std::fixed << std::setprecision(1) << wall << " s\n"
      << std::defaultfloat << std::flush;
}

}  // namespace

StemChain build_stem_chain(const casefile::CaseSpec& spec, const casefile::StemCaseSpec& stem,
                           const std::shared_ptr<const hydro::FlowField>& flow,
                           const std::function<void(mb::ChainSystem&)>& extra_loads,
                           const std::function<void(mb::ChainModel&)>& adjust_model) {
  StemChain run;
  run.name = stem.rod.name;
  const bool is_static = spec.run.mode == casefile::RunSpec::Mode::Static;
  mb::RodSpec rod = stem.rod;
  if (is_static)
    rod.damping_time = std::max(rod.damping_time, mb::relaxation_damping_time(rod));
  mb::ChainModel model = mb::discretise(rod);
  if (adjust_model)
    adjust_model(model);
  run.chain = std::make_shared<mb::ChainSystem>(model, chain_options(spec.solver));
  mb::ChainSystem& chain = *run.chain;
  if (spec.gravity) {
    chain.add_load(std::make_shared<mb::GravityLoad>(spec.gravity->acceleration));
    if (spec.buoyancy) {
      chain.add_load(std::make_shared<mb::BuoyancyLoad>(spec.buoyancy->fluid_density,
                                                        spec.gravity->acceleration));
    }
  }
  if (flow) {
    // Morison forces and the buoyancy of the submerged part (so no plain BuoyancyLoad: the
    // schema refuses <buoyancy> with <hydrodynamics>).
    const casefile::HydrodynamicsSpec& h = *spec.hydrodynamics;
    hydro::MorisonParams p;
    p.fluid_density = h.fluid_density;
    p.drag_law = h.drag == casefile::HydrodynamicsSpec::DragLaw::Constant
                     ? hydro::MorisonParams::DragLaw::Constant
                     : hydro::MorisonParams::DragLaw::LuharNepf;
    p.cd = h.cd;
    p.cf = h.cf;
    p.ca = h.ca;
    p.gravity = spec.gravity ? spec.gravity->acceleration : Eigen::Vector3d::Zero();
    chain.add_load(std::make_shared<hydro::MorisonLoad>(flow, p));
  }
  if (stem.line_load) {
    chain.add_load(
        std::make_shared<mb::UniformLineLoad>(stem.line_load->q, stem.line_load->direction));
  }
  if (stem.tip_load)
    chain.add_load(std::make_shared<mb::TipPointLoad>(stem.tip_load->force));
  if (is_static) {
    chain.add_load(
        std::make_shared<mb::MassProportionalDamping>(mb::relaxation_damping_rate(chain.model())));
  }
  if (extra_loads)
    extra_loads(chain);
  mb::ChainState state = mb::rest_state(chain.model());
  run.rest_tip = mb::centreline_nodes(chain.model(), state).back();
  if (stem.initial_velocity) {
    mb::set_first_mode_velocity(chain.model(), stem.initial_velocity->tip_speed,
                                stem.initial_velocity->direction, state);
  }
  chain.start(state, 0.0);
  return run;
}

io::StemOutputInfo stem_output_info(const casefile::StemCaseSpec& stem) {
  io::StemOutputInfo info;
  info.name = stem.rod.name;
  info.segments = stem.rod.segments;
  info.length = stem.rod.length;
  info.diameter = stem.rod.section.diameter;
  info.youngs_modulus = stem.rod.youngs_modulus;
  info.density = stem.rod.density;
  return info;
}

StemSummary stem_summary(const StemChain& s) {
  StemSummary st;
  st.name = s.name;
  st.tip = s.chain->tip();
  st.tip_displacement = st.tip - s.rest_tip;
  st.base_reaction = s.chain->base_reaction_force();
  st.ida_steps = s.chain->stats().steps;
  st.max_joint_gap = s.chain->max_joint_gap();
  return st;
}

void print_stem_summary(std::ostream& out, const StemSummary& st) {
  out << std::setprecision(6) << "  stem '" << st.name << "': tip (" << st.tip.x() << ", "
      << st.tip.y() << ", " << st.tip.z() << ") m, displacement (" << st.tip_displacement.x()
      << ", " << st.tip_displacement.y() << ", " << st.tip_displacement.z()
      << ") m, base reaction (" << st.base_reaction.x() << ", " << st.base_reaction.y() << ", "
      << st.base_reaction.z() << ") N, " << st.ida_steps << " IDA steps, max joint gap "
      << st.max_joint_gap << " m\n";
}

io::StemFrame stem_frame(const mb::ChainSystem& chain) {
  io::StemFrame f;
  const mb::ChainState s = chain.state();
  f.nodes = mb::centreline_nodes(chain.model(), s);
  f.position = s.position;
  f.velocity = s.velocity;
  f.angular_velocity = s.angular_velocity;
  for (const Eigen::Quaterniond& q : s.orientation) {
    const Eigen::Quaterniond u = q.normalized();
    f.quaternion.emplace_back(u.w(), u.x(), u.y(), u.z());
  }
  for (const mb::Wrench& w : chain.applied_wrenches()) {
    f.force.push_back(w.force);
    f.torque.push_back(w.torque);
  }
  return f;
}

// A state that is not finite is a blow-up even if IDA did not notice.
std::string non_finite_state(const StemChain& stem, double t) {
  const mb::ChainState s = stem.chain->state();
  for (std::size_t i = 0; i < s.position.size(); ++i) {
    if (!s.position[i].allFinite() || !s.velocity[i].allFinite() ||
        !s.angular_velocity[i].allFinite() || !s.orientation[i].coeffs().allFinite()) {
      std::ostringstream m;
      m << "stem '" << stem.name << "': non-finite state of segment " << i << " at t = " << t
        << " s (the solution blew up; check loads and material values)";
      return m.str();
    }
  }
  return {};
}

RunSummary run_case(const casefile::CaseSpec& spec, const RunOptions& options) {
  const auto wall_start = Clock::now();
  auto wall = [&] { return std::chrono::duration<double>(Clock::now() - wall_start).count(); };
  std::ostream* log = options.progress;
  const bool is_static = spec.run.mode == casefile::RunSpec::Mode::Static;

  RunSummary summary;
  std::vector<StemChain> stems;
  std::vector<io::StemOutputInfo> infos;
  const std::shared_ptr<const hydro::FlowField> flow =
      spec.hydrodynamics ? make_flow(spec) : nullptr;
  for (const casefile::StemCaseSpec& stem : spec.stems) {
    stems.push_back(build_stem_chain(spec, stem, flow));
    infos.push_back(stem_output_info(stem));
  }

  io::RunOutput output(options.output_dir, spec.name, infos);
  auto write = [&](double t) {
    std::vector<io::StemFrame> frames;
    for (const StemChain& s : stems)
      frames.push_back(stem_frame(*s.chain));
    output.write_frame(t, frames);
    ++summary.frames;
  };
  if (log) {
    *log << "kelp: case '" << spec.name << "' (" << spec.file << "), "
         << (is_static ? "static equilibrium by dynamic relaxation" : "dynamic") << ", "
         << stems.size() << " stem(s), end time " << spec.run.end_time << " s\n";
  }
  write(0.0);

  double t = 0.0;
  double last_print = -1.0;
  int step = 0;
  try {
    while (t < spec.run.end_time * (1.0 - 1e-12)) {
      ++step;
      const double next = std::min(spec.run.end_time, step * spec.run.output_interval);
      for (StemChain& s : stems)
        s.chain->advance_to(next);
      t = next;
      for (const StemChain& s : stems) {
        const std::string bad = non_finite_state(s, t);
        if (!bad.empty())
          throw mb::IntegrationError(bad, t, 0);
      }
      write(t);
      const bool print = log && wall() - last_print >= 1.0;
      if (print)
        last_print = wall();
      if (is_static) {
        double worst = 0.0;
        for (const StemChain& s : stems)
          worst = std::max(worst, s.chain->motion_measure());
        if (print)
          print_relaxation(*log, t, worst, spec.run.static_tolerance, wall());
        if (worst < spec.run.static_tolerance) {
          summary.static_converged = true;
          break;
        }
      } else if (print) {
        print_progress(*log, t, spec.run.end_time, wall());
      }
    }
    if (is_static && !summary.static_converged) {
      double worst = 0.0;
      for (const StemChain& s : stems)
        worst = std::max(worst, s.chain->motion_measure());
      std::ostringstream m;
      m << "static run did not reach equilibrium by end_time = " << spec.run.end_time
        << " s: motion measure " << worst << " > tolerance " << spec.run.static_tolerance
        << ". Raise <run end_time>, or check that the loads admit an equilibrium.";
      summary.status = RunStatus::Failed;
      summary.diagnosis = m.str();
    }
  } catch (const mb::IntegrationError& e) {
    summary.status = RunStatus::Failed;
    summary.diagnosis = e.what();
  } catch (const std::invalid_argument& e) {
    summary.status = RunStatus::Failed;
    summary.diagnosis = e.what();
  }

  summary.end_time = t;
  for (const StemChain& s : stems)
    summary.stems.push_back(stem_summary(s));
  output.set_status(summary.status == RunStatus::Completed ? "completed"
                                                           : "failed: " + summary.diagnosis);
  output.close();
  summary.wall_seconds = wall();

  if (log) {
    if (summary.status == RunStatus::Completed) {
      *log << std::setprecision(6) << "kelp: completed at t = " << t << " s"
           << (is_static ? " (static equilibrium reached)" : "") << " in " << std::setprecision(3)
           << summary.wall_seconds << " s wall, " << summary.frames << " frames\n";
    } else {
      *log << std::setprecision(6) << "kelp: FAILED after the last complete output (t = " << t
           << " s): " << summary.diagnosis << "\n"
           << "kelp: the output up to t = " << t << " s is complete and readable.\n";
    }
    for (const StemSummary& st : summary.stems)
      print_stem_summary(*log, st);
    *log << "kelp: results in " << options.output_dir
         << "/ (results.h5, results.xmf, <stem>_tip.csv)\n";
  }
  return summary;
}

}  // namespace kelp::app
