// A case's stem as a running chain (app/stem_chain.hpp).
#include "app/stem_chain.hpp"

#include <algorithm>
#include <iomanip>
#include <memory>
#include <ostream>
#include <sstream>

#include "casefile/parser.hpp"
#include "hydro/morison_load.hpp"
#include "hydro/wave_theory.hpp"

namespace kelp::app {

namespace {

mb::ChainOptions chain_options(const casefile::SolverSpec& solver) {
  mb::ChainOptions o;
  o.integrator.rtol = solver.rtol;
  o.integrator.max_order = solver.max_order;
  o.integrator.max_steps = solver.max_steps;
  o.atol_position = solver.atol;
  return o;
}

}  // namespace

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

std::unique_ptr<io::CanopyOutput> open_canopy_output(const casefile::CaseSpec& spec,
                                                     const std::string& dir,
                                                     const StateReader* resume,
                                                     const std::string& state) {
  if (spec.canopies.empty())
    return nullptr;
  std::vector<io::CanopyOutputInfo> infos;
  for (const casefile::CanopySpec& c : spec.canopies)
    infos.push_back({c.name, c.first_stem, c.stems});
  if (resume)
    return std::make_unique<io::CanopyOutput>(dir, infos, resume_point(*resume, state));
  return std::make_unique<io::CanopyOutput>(dir, infos);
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

}  // namespace kelp::app
