// Stability guards: non-finite values, particles leaving the domain, time step below its
// floor. A failure throws SphError carrying a diagnosis (what, where, when, limiting criterion).
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "sph/interaction.hpp"
#include "sph/neighbour_grid.hpp"
#include "sph/time_step.hpp"

namespace kelp::sph {

struct Diagnosis {
  std::string what;               // e.g. "non-finite velocity", "left the domain"
  std::int64_t particle_id = -1;  // stable id, -1 when no particle is concerned
  std::string particle_kind;      // "fluid", "fixed boundary", ...
  std::vector<Real> position;     // [m]
  Real time = 0;                  // [s] simulated time of the failing step's start
  long step = 0;                  // index of the failing step
  Real dt = 0;                    // [s] time step of the failing step
  bool dt_previous = false;       // dt is the previous step's (failure before the dt choice)
  std::string dt_limit;           // the criterion that limited dt
  std::string detail;             // values that explain the failure
};

class SphError : public std::runtime_error {
 public:
  explicit SphError(Diagnosis d);
  const Diagnosis& diagnosis() const { return diag_; }

 private:
  Diagnosis diag_;
};

// Context of the step being checked.
struct StepContext {
  Real time;
  long step;
  const DtChoice* dt;        // null before the first dt choice
  bool dt_previous = false;  // dt belongs to the previous step
};

template <int D>
void check_rates(const ParticleSet<D>& p, const Rates<D>& r, const StepContext& ctx);
template <int D>
void check_dt(const ParticleSet<D>& p, const Rates<D>& r, const FluidModel<D>& m,
              const StepContext& ctx);
template <int D>
void check_state(const ParticleSet<D>& p, const Domain<D>& domain, const StepContext& ctx);

// Outflow::Remove past its limit: throws SphError "removed fluid mass above the limit" naming
// the particle in `slot` (one that left in this step) with `detail`.
template <int D>
[[noreturn]] void throw_outflow_limit(const ParticleSet<D>& p, std::size_t slot,
                                      const StepContext& ctx, const std::string& detail);

}  // namespace kelp::sph
