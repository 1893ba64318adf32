// Stems without a fluid: each <stem> of a case a chain (app/stem_chain.hpp) in a prescribed
// flow or in still air, run by the run loop (app/run_loop.hpp) in dynamic mode or to static
// equilibrium by dynamic relaxation, with results.h5 / results.xmf / <stem>_tip.csv.
#pragma once

#include "app/run_loop.hpp"
#include "casefile/case_spec.hpp"

namespace kelp::app {

// Runs a case without a <fluid>. Solver failures do not throw: they end the run with status
// Failed and a diagnosis, after the output written so far has been closed cleanly. Output
// errors (kelp::io::OutputError) and case errors (an unreadable velocity record) propagate.
RunSummary run_case(const casefile::CaseSpec& spec, const RunOptions& options);

}  // namespace kelp::app
