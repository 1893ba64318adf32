// The run driver: turns a validated CaseSpec into a scene (one IDA-integrated chain per stem
// with only the loads the case declares), runs it in dynamic or static (dynamic-relaxation)
// mode, writes the output at every output time and diagnoses failures. The time loop of a
// run lives here, readable in one place.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "casefile/case_spec.hpp"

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
};

struct RunOptions {
  std::string output_dir;
  std::ostream* progress = nullptr;  // progress lines and summary; nullptr = silent
};

// Runs the case. Solver failures do not throw: they end the run with status Failed and a
// diagnosis, after the output written so far has been closed cleanly. Output errors
// (kelp::io::OutputError) propagate.
RunSummary run_case(const casefile::CaseSpec& spec, const RunOptions& options);

}  // namespace kelp::app
