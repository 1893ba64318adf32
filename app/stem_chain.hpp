// A case's stem as a running chain: the one place that turns a <stem> of a CaseSpec into an
// mb::ChainSystem with exactly the loads its case declares, for a stem-only run (app/stem_run)
// and for a stem coupled to a fluid (app/fluid_scene); and the stem's output frame and summary.
#pragma once

#include <functional>
#include <iosfwd>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "app/run_loop.hpp"
#include "casefile/case_spec.hpp"
#include "hydro/flow_field.hpp"
#include "io/canopy_output.hpp"
#include "io/run_output.hpp"
#include "multibody/chain_system.hpp"

namespace kelp::app {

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

// The case's canopy tables (DIR/<canopy>.csv, io/canopy_output.hpp); null when it has no
// <canopy>. Resuming (`resume` not null): cut to the lengths its checkpoint entry `state` holds.
std::unique_ptr<io::CanopyOutput> open_canopy_output(const casefile::CaseSpec& spec,
                                                     const std::string& dir,
                                                     const StateReader* resume,
                                                     const std::string& state);

// What results.h5 records about a stem, and one output frame of its chain.
io::StemOutputInfo stem_output_info(const casefile::StemCaseSpec& stem);
io::StemFrame stem_frame(const mb::ChainSystem& chain);
// The final figures of a stem, and their summary line.
StemSummary stem_summary(const StemChain& stem);
void print_stem_summary(std::ostream& out, const StemSummary& stem);
// A message when a chain's state is not finite (a blow-up IDA did not notice), else "".
std::string non_finite_state(const StemChain& stem, double t);

// The prescribed flow of a case's <hydrodynamics>. Throws casefile::CaseError for a velocity
// record that cannot be read or does not cover the run.
std::shared_ptr<const hydro::FlowField> make_flow(const casefile::CaseSpec& spec);

}  // namespace kelp::app
