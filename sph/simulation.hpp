// A running SPH fluid: immutable model + particle state + the time loop (one step readable in
// Simulation::step). Stages are free functions (interaction, time step, guards).
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <vector>

#include "common/state_archive.hpp"
#include "sph/guards.hpp"
#include "sph/interaction.hpp"
#include "sph/model.hpp"
#include "sph/neighbour_grid.hpp"
#include "sph/particles.hpp"
#include "sph/sps.hpp"
#include "sph/stage_times.hpp"
#include "sph/time_step.hpp"

namespace kelp::sph {

// Imposed kinematics of a moving-boundary group: x(t) = x_ref + displacement(t),
// v(t) = velocity(t) (translation only; rotating bodies use a BoundaryDriver).
template <int D>
struct ImposedMotion {
  std::function<Vec<D>(Real t)> displacement;
  std::function<Vec<D>(Real t)> velocity;
};

// The stage of a step at which boundaries are moved: the symplectic scheme moves them at
// t^n + dt/2 (Predictor: after the predictor, before the mid-step evaluation) and at t^n + dt
// (Corrector); Verlet once per step, at t^n + dt (Whole).
enum class StepStage { Predictor, Corrector, Whole };

// Moves boundary particles at each stage of a step (StepStage). `latest` are the rates of the
// evaluation just before the call (at t^n for the first call of a step, at t^n + dt/2 for the
// second), so the fluid's force on a MovingBoundary particle i is p.mass[i] * latest.acc[i]
// (pressure and viscous terms, no gravity). Drivers find their particles by kind and group (slots
// are reordered between steps; p.id is stable) and set pos and vel; they must not touch fluid.
// Implementations: ImposedMotion (pistons), the coupled stem.
template <int D>
class BoundaryDriver {
 public:
  virtual ~BoundaryDriver() = default;
  virtual void move_to(Real t, StepStage stage, const Rates<D>& latest, ParticleSet<D>& p) = 0;
};

// Applied once after every complete step, before the guards (damping zones, sponge layers):
// may change fluid velocities and densities, never positions of boundaries. before_step sees
// the state at the start of the step, after the reorder: slots stay the same until after_step.
template <int D>
class StepModifier {
 public:
  virtual ~StepModifier() = default;
  virtual void before_step(Real /*t*/, const ParticleSet<D>& /*p*/) {}
  virtual void after_step(Real t_new, Real dt, ParticleSet<D>& p) = 0;
};

// A fluid particle taken out of the simulation by Outflow::Remove: its state when it left.
template <int D>
struct RemovedParticle {
  std::int64_t id = -1;
  Real time = 0;  // [s] end of the step in which it left
  Vec<D> pos = Vec<D>::Zero();
  Vec<D> vel = Vec<D>::Zero();
  Real rho = 0;
  Real mass = 0;
};

template <int D>
class Simulation {
 public:
  // `model` from make_fluid_model (a scene's, sph/scene.hpp); the options form compiles it.
  Simulation(ParticleSet<D> particles, const FluidModel<D>& model, const Domain<D>& domain);
  Simulation(ParticleSet<D> particles, const FluidOptions<D>& options, const Domain<D>& domain)
      : Simulation(std::move(particles), make_fluid_model(options), domain) {}

  // Imposed translation of moving-boundary group `group` (a built-in BoundaryDriver).
  void set_motion(int group, ImposedMotion<D> motion);
  // Drivers and modifiers run in the order they were added, after the imposed motions.
  void add_driver(std::shared_ptr<BoundaryDriver<D>> driver);
  void add_modifier(std::shared_ptr<StepModifier<D>> modifier);

  // One time step (dt chosen by the CFL condition, capped at dt_cap). Throws SphError.
  void step(Real dt_cap = 0);
  // Steps until time() reaches t_end exactly (the last step is shortened). `after_step`, when
  // given, is called after every complete step (the state consistent: a checkpoint or a clean
  // stop may be taken there; an exception it throws ends the advance there).
  void advance_to(Real t_end, const std::function<void()>& after_step = {});

  Real time() const { return time_; }
  long steps() const { return steps_; }
  const DtChoice& last_dt() const { return dt_; }
  long interactions() const { return interactions_; }  // summed pair evaluations so far
  // Wall time of each stage of the steps so far (sph/stage_times.hpp; not checkpointed).
  const StageTimes& stage_times() const { return times_; }
  const FluidModel<D>& model() const { return model_; }
  const ParticleSet<D>& particles() const { return p_; }
  // Rates of the latest evaluation (slots as in particles() at that evaluation).
  const Rates<D>& rates() const { return rates_; }
  // SPS state of the latest evaluation (turbulence = Sps; empty otherwise).
  const SpsFields<D>& sps() const { return sps_; }
  ParticleSet<D>& mutable_particles() { return p_; }  // tests / coupling: edit between steps
  // Variable resolution (sph/refinement.hpp), between steps only: insert_fluid appends the
  // fluid particles of `add` (ids continue after the largest id so far); erase_fluid_if
  // removes the fluid slots for which drop(slot) is true, the others keeping their order. Every
  // per-slot array follows; the neighbour list is rebuilt at the next step. A state changed so
  // has other ids than its scene's: restore_state refuses its checkpoint. insert_fluid returns
  // the first new id (the others follow it), erase_fluid_if the count erased.
  std::int64_t insert_fluid(const ParticleSet<D>& add);
  std::size_t erase_fluid_if(const std::function<bool(std::size_t)>& drop);
  const Domain<D>& domain() const { return grid_.domain(); }
  // EOS pressure of every slot.
  std::vector<Real> pressures() const;
  Real total_mass() const;
  // Outflow::Remove: the fluid particles removed so far (in the order they left), their mass,
  // and the fluid mass at the start that the limit max_removed_fraction refers to.
  const std::vector<RemovedParticle<D>>& removed() const { return removed_; }
  Real removed_mass() const { return removed_mass_; }
  Real initial_fluid_mass() const { return initial_fluid_mass_; }

  // Checkpoint (common/state_archive.hpp), under `prefix`: everything the next steps depend
  // on, the particles in their slots, the time, the step count, the latest time-step choice,
  // Verlet's previous velocities and densities, the removed fluid. restore_state() on a
  // Simulation built from the same scene (same particles, drivers and modifiers added) then
  // steps as the saved one would have: bitwise with the deterministic pass; with the default
  // pass its neighbour list (not saved) is rebuilt at the next step, which changes the
  // summation order (round-off). Throws StateError for a state of other particles.
  void save_state(StateWriter& w, const std::string& prefix) const;
  void restore_state(const StateReader& r, const std::string& prefix);

 private:
  void reorder();
  void evaluate(Real t);  // rates at the current state, t for the guards
  void impose_motion(Real t, StepStage stage);
  void wrap_periodic();
  void clamp_boundary_density(std::size_t i);
  bool keeps_mdbc_density(std::size_t i) const;
  void remove_outflow(const StepContext& ctx, Real t_new);
  void symplectic_step(Real dt);
  void verlet_step(Real dt);

  FluidModel<D> model_;
  ParticleSet<D> p_;
  CellGrid<D> grid_;
  Rates<D> rates_;
  SpsFields<D> sps_;  // turbulence = Sps: the SPS pass's fields (scratch between evaluations)
  DtChoice dt_;
  std::map<int, ImposedMotion<D>> motions_;
  std::vector<std::shared_ptr<BoundaryDriver<D>>> drivers_;
  std::vector<std::shared_ptr<StepModifier<D>>> modifiers_;
  // Verlet: velocity and density at the previous step (slots follow p_).
  std::vector<Vec<D>> vel_prev_;
  std::vector<Real> rho_prev_;
  // Symplectic: position, velocity and density at the start of the step (scratch).
  std::vector<Vec<D>> step_start_pos_, step_start_vel_;
  std::vector<Real> step_start_rho_;
  int verlet_count_ = 0;
  Real time_ = 0;
  long steps_ = 0;
  long interactions_ = 0;
  StageTimes times_;
  std::vector<RemovedParticle<D>> removed_;
  Real removed_mass_ = 0;
  Real initial_fluid_mass_ = 0;
};

}  // namespace kelp::sph
