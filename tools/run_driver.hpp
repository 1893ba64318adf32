// The run driver: turns a validated CaseSpec into a scene (one IDA-integrated chain per stem
// with only the loads the case declares), runs it in dynamic or static (dynamic-relaxation)
// mode, writes the output at every output time and diagnoses failures. The time loop of a
// run lives here, readable in one place.
#pragma once

#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "casefile/case_spec.hpp"
#include "hydro/flow_field.hpp"
#include "io/run_output.hpp"
#include "multibody/chain_system.hpp"

namespace kelp::app {

enum class RunStatus { Completed, Failed };

struct StemSummary {
  std::string name;
  Eigen::Vector3d tip = Eigen::Vector3d::Zero();               // final tip position [m]
  Eigen::Vector3d tip_displacement = Eigen::Vector3d::Zero();  // from the rest position [m]
  Eigen::Vector3d base_reaction = Eigen::Vector3d::Zero();     // clamp force on the stem [N]
  long ida_steps = 0;
  double max_joint_gap = 0.0;  // [m]
};

struct RunSummary {
  RunStatus status = RunStatus::Completed;
  std::string diagnosis;  // empty when completed
  double end_time = 0.0;  // simulated time reached [s]
  double wall_seconds = 0.0;
  int frames = 0;
  bool static_converged = false;
  std::vector<StemSummary> stems;
  // Fluid with outflow="remove": particles removed, their mass and its fraction of the initial
  // fluid mass.
  std::size_t removed_particles = 0;
  double removed_mass = 0.0;      // [kg] (2D: kg/m)
  double removed_fraction = 0.0;  // [-]
};

struct RunOptions {
  std::string output_dir;
  std::ostream* progress = nullptr;  // progress lines and summary; nullptr = silent
};

// --- Stems, shared by the multibody run and the coupled fluid run (tools/sph_driver.cpp) ---

// One stem's chain with exactly the loads its case declares (gravity, buoyancy, Morison forces
// in `flow` when not null, line and tip loads, relaxation damping in a static run), plus what
// `extra_loads` adds to the chain (e.g. the coupling's added mass), started at t = 0 in its
// initial state (rest, or the <initial_velocity>).
struct StemChain {
  std::string name;
  std::shared_ptr<mb::ChainSystem> chain;
  Eigen::Vector3d rest_tip = Eigen::Vector3d::Zero();
};
// `adjust_model` (optional) may change the discretised model before the chain is built from
// it (a coupled stem's rotational added inertia, coupling/added_mass.hpp).
StemChain build_stem_chain(const casefile::CaseSpec& spec, const casefile::StemCaseSpec& stem,
                           const std::shared_ptr<const hydro::FlowField>& flow,
                           const std::function<void(mb::ChainSystem&)>& extra_loads = {},
                           const std::function<void(mb::ChainModel&)>& adjust_model = {});

// What results.h5 records about a stem, and one output frame of its chain.
io::StemOutputInfo stem_output_info(const casefile::StemCaseSpec& stem);
io::StemFrame stem_frame(const mb::ChainSystem& chain);
// The final figures of a stem, and their summary line.
StemSummary stem_summary(const StemChain& stem);
void print_stem_summary(std::ostream& out, const StemSummary& stem);
// A message when a chain's state is not finite (a blow-up IDA did not notice), else "".
std::string non_finite_state(const StemChain& stem, double t);

// Runs the case. Solver failures do not throw: they end the run with status Failed and a
// diagnosis, after the output written so far has been closed cleanly. Output errors
// (kelp::io::OutputError) propagate.
RunSummary run_case(const casefile::CaseSpec& spec, const RunOptions& options);

}  // namespace kelp::app
