// The SPH fluid run driver: builds the scene of a case's <fluid> (sph/scene.hpp), runs it to
// the end time with snapshots (io/sph_output.hpp), gauges (sph/gauges.hpp) and a progress line,
// and diagnoses failures (sph::SphError: diagnostic snapshot, status "failed: ...").
// `kelp info` figures come from here too.
#pragma once

#include <iosfwd>

#include "casefile/case_spec.hpp"
#include "tools/run_driver.hpp"

namespace kelp::app {

// Runs spec.fluid. Scene errors throw casefile::CaseError (naming element and line); a failed
// step ends the run with status Failed and the diagnosis, the output so far kept and closed;
// output errors throw kelp::io::OutputError.
RunSummary run_fluid_case(const casefile::CaseSpec& spec, const RunOptions& options);

// Prints what `kelp info CASE.xml` shows for a fluid scene: particle counts per kind and per
// part, h, c0, the estimated time step (acoustic and force criteria) and step count, the
// memory and output size estimates, the gauges. Throws casefile::CaseError.
void print_fluid_info(const casefile::CaseSpec& spec, std::ostream& out);

// OpenMP threads for the fluid (n >= 1); without a call, OMP_NUM_THREADS decides.
void set_threads(int n);

}  // namespace kelp::app
