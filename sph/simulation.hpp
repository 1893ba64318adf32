// A running SPH fluid: immutable model + particle state + the time loop (one step readable in
// Simulation::step). Stages are free functions (interaction, time step, guards).
#pragma once

#include <functional>
#include <map>
#include <vector>

#include "sph/guards.hpp"
#include "sph/interaction.hpp"
#include "sph/model.hpp"
#include "sph/neighbour_grid.hpp"
#include "sph/particles.hpp"
#include "sph/time_step.hpp"

namespace kelp::sph {

// Imposed kinematics of a moving-boundary group: x(t) = x_ref + displacement(t),
// v(t) = velocity(t) (translation; rotation is not implemented yet).
template <int D>
struct ImposedMotion {
  std::function<Vec<D>(Real t)> displacement;
  std::function<Vec<D>(Real t)> velocity;
};

template <int D>
class Simulation {
 public:
  Simulation(ParticleSet<D> particles, const FluidOptions<D>& options, const Domain<D>& domain);

  void set_motion(int group, ImposedMotion<D> motion);

  // One time step (dt chosen by the CFL condition, capped at dt_cap). Throws SphError.
  void step(Real dt_cap = 0);
  // Steps until time() reaches t_end exactly (the last step is shortened).
  void advance_to(Real t_end);

  Real time() const { return time_; }
  long steps() const { return steps_; }
  const DtChoice& last_dt() const { return dt_; }
  long interactions() const { return interactions_; }  // summed pair evaluations so far
  const FluidModel<D>& model() const { return model_; }
  const ParticleSet<D>& particles() const { return p_; }
  ParticleSet<D>& mutable_particles() { return p_; }  // tests / coupling: edit between steps
  const Domain<D>& domain() const { return grid_.domain(); }
  // EOS pressure of every slot.
  std::vector<Real> pressures() const;
  Real total_mass() const;

 private:
  void reorder();
  void evaluate(Real t);  // rates at the current state, t for the guards
  void impose_motion(Real t);
  void wrap_periodic();
  void clamp_boundary_density(std::size_t i);
  void symplectic_step(Real dt);
  void verlet_step(Real dt);

  FluidModel<D> model_;
  ParticleSet<D> p_;
  CellGrid<D> grid_;
  Rates<D> rates_;
  DtChoice dt_;
  std::map<int, ImposedMotion<D>> motions_;
  // Verlet: velocity and density at the previous step (slots follow p_).
  std::vector<Vec<D>> vel_prev_;
  std::vector<Real> rho_prev_;
  int verlet_count_ = 0;
  Real time_ = 0;
  long steps_ = 0;
  long interactions_ = 0;
};

}  // namespace kelp::sph
