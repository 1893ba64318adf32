// `kelp sweep`: runs a case over a product (or a zip) of --set values, each run a child process
// of the same kelp binary in DIR/<key=value,...>/ with its own log, and records per run its
// wall time, CPU time, peak memory, particles, steps, exit code and metrics
// (tools/sweep_metrics.hpp) in DIR/sweep.csv as the runs finish; a rerun resumes.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace kelp::app {

struct SweepOptions {
  std::string case_file, out_dir;
  std::vector<std::pair<std::string, std::vector<std::string>>> vary;  // key, values
  bool zip = false;
  std::vector<std::string> overrides;  // --set KEY=VALUE, applied to every run
  int threads = 0;                     // passed to each run; 0: not passed
  int repeat = 1;
  std::string reference;  // --reference RUN_DIR_OR_CSV; empty: the sweep's last run
  std::vector<std::string> metrics;
  int periods = 5;    // K of "the last K periods"
  std::string gauge;  // elevation gauge of the `waves` metric; empty: the case's first
  bool quiet = false;
};

// One run of the sweep: its --set assignments and its directory name.
struct SweepRun {
  std::vector<std::string> sets;  // "KEY=VALUE" for the varied keys, in --vary order
  std::vector<std::string> values;
  std::string name;  // key=value,key=value (characters other than [A-Za-z0-9._+-=,[]] -> _)
};

// The runs of a sweep: the product of the value lists (the last --vary varies fastest), or with
// zip the lists paired element by element. Throws std::invalid_argument when zipped lists differ
// in length.
std::vector<SweepRun> sweep_runs(const SweepOptions& options);

// `kelp sweep ...` (argv[1] == "sweep"): returns the exit code (0 every run ok, 1 usage,
// 2 invalid case or --vary/--set value, 3 some run failed, 4 output error).
int sweep_main(int argc, char** argv);

}  // namespace kelp::app
