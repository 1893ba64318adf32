// Wall time per stage of the SPH time step, summed over a run (Simulation::stage_times): where
// a run's time goes, for `kelp run`'s summary and the benchmarks. Each stage is timed with
// std::chrono::steady_clock around its call (a few tens of ns per stage and step).
#pragma once

#include <array>
#include <chrono>
#include <cstddef>

#include "common/option_words.hpp"

namespace kelp::sph {

// The stages of Simulation::step, in the order a step runs them.
enum class Stage {
  Reorder,      // cell binning and permutation of the particles (when the list is rebuilt)
  ListBuild,    // the pair-once pass's Verlet list (re)builds
  Mdbc,         // mDBC ghost-node densities (and the cell grid they use)
  Interaction,  // the pair pass: accelerations, density rates (list reuse included)
  Sps,          // SPS turbulence stress pass
  TimeStep,     // the CFL choice of dt and its checks
  Integrate,    // the predictor / corrector updates of the particles
  Boundaries,   // imposed motions and boundary drivers (pistons, paddles, coupled stems)
  Modifiers,    // step modifiers: damping and relaxation zones, gauges and records
  Guards,       // state checks and outflow removal
};
constexpr std::size_t kStageCount = 10;

constexpr std::array<OptionWord<Stage>, kStageCount> option_words(Stage) {
  return {{{Stage::Reorder, "reorder"},
           {Stage::ListBuild, "list build"},
           {Stage::Mdbc, "mdbc"},
           {Stage::Interaction, "interaction"},
           {Stage::Sps, "sps"},
           {Stage::TimeStep, "time step"},
           {Stage::Integrate, "integrate"},
           {Stage::Boundaries, "boundaries"},
           {Stage::Modifiers, "modifiers"},
           {Stage::Guards, "guards"}}};
}

// Seconds per stage.
struct StageTimes {
  std::array<double, kStageCount> seconds{};

  double& operator[](Stage s) { return seconds[static_cast<std::size_t>(s)]; }
  double operator[](Stage s) const { return seconds[static_cast<std::size_t>(s)]; }
  double total() const {
    double t = 0;
    for (double s : seconds)
      t += s;
    return t;
  }
  // The times spent since `earlier` (a copy taken then).
  StageTimes since(const StageTimes& earlier) const {
    StageTimes d;
    for (std::size_t k = 0; k < kStageCount; ++k)
      d.seconds[k] = seconds[k] - earlier.seconds[k];
    return d;
  }
};

// Adds the wall time of its scope to one stage.
class ScopedStage {
 public:
  ScopedStage(StageTimes& times, Stage stage)
      : slot_(times[stage]), start_(std::chrono::steady_clock::now()) {}
  ~ScopedStage() {
    slot_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  ScopedStage(const ScopedStage&) = delete;
  ScopedStage& operator=(const ScopedStage&) = delete;

 private:
  double& slot_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace kelp::sph
