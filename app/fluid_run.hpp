// An SPH fluid case as a RunScene: the assembled scene (app/fluid_scene.hpp) in an
// sph::Simulation with the flume's paddle and damping zones and the stems' drivers, its
// snapshots (fluid.h5 / fluid.xmf), gauges after every step, paddle.csv, and the coupled
// stems' output (results.h5, <stem>_tip.csv, <stem>_coupling.csv); plus `kelp info`.
#pragma once

#include <iosfwd>

#include "app/run_loop.hpp"
#include "casefile/case_spec.hpp"

namespace kelp::app {

// Runs spec.fluid. Scene errors throw casefile::CaseError (naming element and line); a failed
// step ends the run with status Failed and the diagnosis, the output so far kept and closed;
// output errors throw kelp::io::OutputError.
RunSummary run_fluid_case(const casefile::CaseSpec& spec, const RunOptions& options);

// Prints what `kelp info CASE.xml` shows for a fluid scene: particle counts per kind and per
// part, h, c0, the estimated time step (acoustic and force criteria) and step count, the
// memory and output size estimates, the gauges. Throws casefile::CaseError.
void print_fluid_info(const casefile::CaseSpec& spec, std::ostream& out);

// Prints what `kelp info CASE.xml` shows for each <canopy> (any scene): the stems generated and
// their names, the arrangement, the spacing, the region, the density asked and realised.
void print_canopy_info(const casefile::CaseSpec& spec, std::ostream& out);

// OpenMP threads for the fluid (n >= 1); without a call, OMP_NUM_THREADS decides.
void set_threads(int n);

}  // namespace kelp::app
