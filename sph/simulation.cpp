// The SPH time loop: symplectic predictor-corrector (default) and Verlet, DBC or mDBC boundaries.
#include "sph/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "sph/mdbc.hpp"

namespace kelp::sph {

template <int D>
Simulation<D>::Simulation(ParticleSet<D> particles, const FluidModel<D>& model,
                          const Domain<D>& domain)
    : model_(model), p_(std::move(particles)), grid_(domain, 2.0 * model_.h, 2) {
  vel_prev_ = p_.vel;
  rho_prev_ = p_.rho;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    if (is_fluid(p_.kind[i]))
      initial_fluid_mass_ += p_.mass[i];
  }
  reorder();
}

template <int D>
void Simulation<D>::set_motion(int group, ImposedMotion<D> motion) {
  if (!motion.displacement || !motion.velocity) {
    throw std::invalid_argument("Simulation::set_motion: displacement and velocity are needed");
  }
  motions_[group] = std::move(motion);
}

template <int D>
void Simulation<D>::add_driver(std::shared_ptr<BoundaryDriver<D>> driver) {
  if (!driver)
    throw std::invalid_argument("Simulation::add_driver: null driver");
  drivers_.push_back(std::move(driver));
}

template <int D>
void Simulation<D>::add_modifier(std::shared_ptr<StepModifier<D>> modifier) {
  if (!modifier)
    throw std::invalid_argument("Simulation::add_modifier: null modifier");
  modifiers_.push_back(std::move(modifier));
}

template <int D>
std::vector<Real> Simulation<D>::pressures() const {
  std::vector<Real> out(p_.size());
  for (std::size_t i = 0; i < p_.size(); ++i)
    out[i] = model_.eos.pressure(p_.rho[i]);
  return out;
}

template <int D>
Real Simulation<D>::total_mass() const {
  Real m = 0;
  for (Real x : p_.mass)
    m += x;
  return m;
}

template <int D>
std::int64_t Simulation<D>::insert_fluid(const ParticleSet<D>& add) {
  std::int64_t next_id = 0;
  for (std::int64_t id : p_.id)
    next_id = std::max(next_id, id + 1);
  for (const RemovedParticle<D>& q : removed_)
    next_id = std::max(next_id, q.id + 1);
  const std::int64_t first = next_id;
  for (std::size_t k = 0; k < add.size(); ++k) {
    p_.add(ParticleKind::Fluid, add.pos[k], add.vel[k], add.rho[k], add.mass[k]);
    p_.id.back() = next_id++;
    vel_prev_.push_back(add.vel[k]);
    rho_prev_.push_back(add.rho[k]);
  }
  return first;
}

template <int D>
std::size_t Simulation<D>::erase_fluid_if(const std::function<bool(std::size_t)>& drop) {
  std::vector<std::size_t> keep;
  keep.reserve(p_.size());
  for (std::size_t i = 0; i < p_.size(); ++i) {
    if (!is_fluid(p_.kind[i]) || !drop(i))
      keep.push_back(i);
  }
  const std::size_t erased = p_.size() - keep.size();
  if (erased > 0) {
    p_.permute(keep);
    apply_permutation(vel_prev_, keep);
    apply_permutation(rho_prev_, keep);
  }
  return erased;
}

template <int D>
void Simulation<D>::reorder() {
  // While the neighbour list stays valid its order is kept; reordered when it is rebuilt.
  if (neighbour_list_reusable(p_, model_, rates_))
    return;
  const ScopedStage timed(times_, Stage::Reorder);
  grid_.build(p_.pos);
  const std::vector<std::size_t> order = grid_.order();
  p_.permute(order);
  apply_permutation(vel_prev_, order);
  apply_permutation(rho_prev_, order);
}

template <int D>
void Simulation<D>::evaluate(Real t) {
  // The default pass bins with its own list; the grid is for mDBC, the deterministic pass and
  // the SPS pass.
  const bool sps = model_.opt.turbulence == Turbulence::Sps;
  const bool mdbc = model_.opt.boundary == BoundaryMethod::Mdbc;
  if (model_.opt.deterministic || mdbc || sps) {
    const ScopedStage timed(times_, mdbc ? Stage::Mdbc : Stage::Interaction);
    grid_.build(p_.pos);
  }
  // mDBC: boundary densities from their ghost nodes at the current positions (the
  // integrators leave these boundary densities alone, see keeps_mdbc_density).
  if (mdbc) {
    const ScopedStage timed(times_, Stage::Mdbc);
    update_mdbc_density(p_, grid_, model_);
  }
  const double built_before = rates_.list.build_seconds;
  {
    const ScopedStage timed(times_, Stage::Interaction);
    compute_rates(p_, grid_, model_, rates_);
  }
  const double built = rates_.list.build_seconds - built_before;
  times_[Stage::Interaction] -= built;
  times_[Stage::ListBuild] += built;
  // SPS turbulence: velocity gradients -> SPS stress -> its divergence added to rates_.acc.
  if (sps) {
    const ScopedStage timed(times_, Stage::Sps);
    apply_sps(p_, grid_, model_, sps_, rates_);
  }
  interactions_ += rates_.interactions;
  const ScopedStage timed(times_, Stage::Guards);
  check_rates(p_, rates_, StepContext{t, steps_, steps_ > 0 ? &dt_ : nullptr, true});
}

template <int D>
void Simulation<D>::impose_motion(Real t, StepStage stage) {
  const ScopedStage timed(times_, Stage::Boundaries);
  if (!motions_.empty()) {
    for (std::size_t i = 0; i < p_.size(); ++i) {
      if (p_.kind[i] != ParticleKind::MovingBoundary)
        continue;
      auto it = motions_.find(p_.group[i]);
      if (it == motions_.end())
        continue;
      p_.pos[i] = p_.pos0[i] + it->second.displacement(t);
      p_.vel[i] = it->second.velocity(t);
    }
  }
  for (auto& driver : drivers_)
    driver->move_to(t, stage, rates_, p_);
}

template <int D>
void Simulation<D>::wrap_periodic() {
  const ScopedStage timed(times_, Stage::Integrate);
  for (auto& x : p_.pos)
    grid_.wrap(x);
}

// mDBC boundary particles (non-zero ghost offset) take their density from the ghost-node pass
// of each evaluation; the time integration does not update it (their DBC continuity rate is
// ignored), so the density after a step is that of the latest evaluation.
template <int D>
bool Simulation<D>::keeps_mdbc_density(std::size_t i) const {
  return model_.opt.boundary == BoundaryMethod::Mdbc && !is_fluid(p_.kind[i]) &&
         p_.ghost[i].squaredNorm() > 0;
}

// DBC: boundary density is kept >= rho0 so that boundaries never attract fluid (DualSPHysics).
template <int D>
void Simulation<D>::clamp_boundary_density(std::size_t i) {
  if (p_.rho[i] < model_.eos.rho0)
    p_.rho[i] = model_.eos.rho0;
}

// Symplectic position-Verlet predictor-corrector (Leimkuhler 1996, as in DualSPHysics):
//   predictor (dt/2): rho, v, x from the rates at t^n
//   corrector (dt):   v^{n+1} = v^n + dt a^{n+1/2}, x^{n+1} = x^n + dt (v^n + v^{n+1})/2,
//                     rho^{n+1} = rho^n (2 - eps)/(2 + eps), eps = -(drho/rho)^{n+1/2} dt
template <int D>
void Simulation<D>::symplectic_step(Real dt) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p_.size());
  const Real half = 0.5 * dt;
  std::optional<ScopedStage> timed(std::in_place, times_, Stage::Integrate);
  step_start_pos_ = p_.pos;  // copies into kept storage: no allocation per step
  step_start_vel_ = p_.vel;
  step_start_rho_ = p_.rho;
  const std::vector<Vec<D>>& x0 = step_start_pos_;
  const std::vector<Vec<D>>& v0 = step_start_vel_;
  const std::vector<Real>& r0 = step_start_rho_;
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    if (!keeps_mdbc_density(static_cast<std::size_t>(i)))
      p_.rho[i] = r0[i] + half * rates_.drho[i];
    if (is_fluid(p_.kind[i])) {
      p_.vel[i] = v0[i] + half * rates_.acc[i];
      p_.pos[i] = x0[i] + half * v0[i];
    } else {
      clamp_boundary_density(static_cast<std::size_t>(i));
    }
  }
  timed.reset();
  impose_motion(time_ + half, StepStage::Predictor);
  wrap_periodic();
  evaluate(time_ + half);
  timed.emplace(times_, Stage::Integrate);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const Real eps = -rates_.drho[i] / p_.rho[i] * dt;
    if (!keeps_mdbc_density(static_cast<std::size_t>(i)))
      p_.rho[i] = r0[i] * (2.0 - eps) / (2.0 + eps);
    if (is_fluid(p_.kind[i])) {
      p_.vel[i] = v0[i] + dt * rates_.acc[i];
      p_.pos[i] = x0[i] + half * (v0[i] + p_.vel[i]);
    } else {
      clamp_boundary_density(static_cast<std::size_t>(i));
    }
  }
  timed.reset();
  impose_motion(time_ + dt, StepStage::Corrector);
  wrap_periodic();
}

// Verlet (Verlet 1967, as in DualSPHysics): x^{n+1} = x^n + dt v^n + dt^2/2 a^n,
// v^{n+1} = v^{n-1} + 2 dt a^n, rho^{n+1} = rho^{n-1} + 2 dt drho^n; every
// verlet_euler_every-th step uses v^n + dt a^n and rho^n + dt drho^n to decouple the two
// leapfrog sequences.
template <int D>
void Simulation<D>::verlet_step(Real dt) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p_.size());
  ++verlet_count_;
  const bool euler = verlet_count_ >= model_.opt.verlet_euler_every;
  if (euler)
    verlet_count_ = 0;
  const Real dt2 = 0.5 * dt * dt;
  std::optional<ScopedStage> timed(std::in_place, times_, Stage::Integrate);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const Vec<D> v = p_.vel[i];
    const Real rho = p_.rho[i];
    if (!keeps_mdbc_density(static_cast<std::size_t>(i)))
      p_.rho[i] = euler ? rho + dt * rates_.drho[i] : rho_prev_[i] + 2.0 * dt * rates_.drho[i];
    if (is_fluid(p_.kind[i])) {
      p_.pos[i] += dt * v + dt2 * rates_.acc[i];
      p_.vel[i] =
          euler ? Vec<D>(v + dt * rates_.acc[i]) : Vec<D>(vel_prev_[i] + 2.0 * dt * rates_.acc[i]);
    } else {
      clamp_boundary_density(static_cast<std::size_t>(i));
    }
    vel_prev_[i] = v;
    rho_prev_[i] = rho;
  }
  timed.reset();
  impose_motion(time_ + dt, StepStage::Whole);
  wrap_periodic();
}

// Outflow::Remove: fluid particles (finite state) outside the domain on a non-periodic axis are
// taken out of every array, keeping the order of the others; the neighbour list notices the
// new size and is rebuilt. Past the removed-mass limit the run stops with a diagnosis.
template <int D>
void Simulation<D>::remove_outflow(const StepContext& ctx, Real t_new) {
  const Domain<D>& dom = grid_.domain();
  auto outside = [&](std::size_t i) {
    if (!is_fluid(p_.kind[i]) || !p_.pos[i].allFinite() || !p_.vel[i].allFinite() ||
        !std::isfinite(p_.rho[i]))
      return false;
    for (int k = 0; k < D; ++k) {
      if (!dom.periodic[k] && (p_.pos[i][k] < dom.lo[k] || p_.pos[i][k] > dom.hi[k]))
        return true;
    }
    return false;
  };
  std::vector<std::size_t> keep;
  keep.reserve(p_.size());
  std::size_t first_out = p_.size();
  for (std::size_t i = 0; i < p_.size(); ++i) {
    if (!outside(i)) {
      keep.push_back(i);
      continue;
    }
    if (first_out == p_.size())
      first_out = i;
    removed_.push_back({p_.id[i], t_new, p_.pos[i], p_.vel[i], p_.rho[i], p_.mass[i]});
    removed_mass_ += p_.mass[i];
  }
  if (keep.size() == p_.size())
    return;
  const Real limit = model_.opt.max_removed_fraction * initial_fluid_mass_;
  if (removed_mass_ > limit) {
    std::ostringstream s;
    s.precision(6);
    s << removed_.size() << " fluid particles removed, mass " << removed_mass_ << " = "
      << 100.0 * removed_mass_ / initial_fluid_mass_ << " % of the initial fluid mass "
      << initial_fluid_mass_
      << ", above the limit max_removed_fraction = " << model_.opt.max_removed_fraction;
    throw_outflow_limit(p_, first_out, ctx, s.str());
  }
  p_.permute(keep);
  apply_permutation(vel_prev_, keep);
  apply_permutation(rho_prev_, keep);
}

// One time step: reorder by cell, rates at t^n, dt from the CFL condition, advance, guards.
template <int D>
void Simulation<D>::step(Real dt_cap) {
  if (steps_ % model_.opt.reorder_every == 0)
    reorder();
  {
    const ScopedStage timed(times_, Stage::Modifiers);
    for (auto& modifier : modifiers_)
      modifier->before_step(time_, p_);
  }
  evaluate(time_);
  std::optional<ScopedStage> timed(std::in_place, times_, Stage::TimeStep);
  dt_ = choose_dt(p_, rates_, model_);
  const StepContext ctx{time_, steps_, &dt_};
  check_dt(p_, rates_, model_, ctx);
  timed.reset();
  const Real dt = dt_cap > 0 ? std::min(dt_.dt, dt_cap) : dt_.dt;
  if (model_.opt.scheme == TimeScheme::Symplectic) {
    symplectic_step(dt);
  } else {
    verlet_step(dt);
  }
  timed.emplace(times_, Stage::Modifiers);
  for (auto& modifier : modifiers_)
    modifier->after_step(time_ + dt, dt, p_);
  timed.emplace(times_, Stage::Guards);
  if (model_.opt.outflow == Outflow::Remove)
    remove_outflow(ctx, time_ + dt);
  check_state(p_, grid_.domain(), ctx);
  timed.reset();
  time_ += dt;
  ++steps_;
}

template <int D>
void Simulation<D>::advance_to(Real t_end, const std::function<void()>& after_step) {
  while (time_ < t_end) {
    const Real left = t_end - time_;
    // Avoid a last sliver step: split the remainder when it is under 1.5 dt.
    Real cap = left;
    if (dt_.dt > 0 && left < 1.5 * dt_.dt && left > dt_.dt)
      cap = 0.5 * left;
    step(cap);
    if (t_end - time_ < 1e-12 * std::max(Real(1), t_end))
      time_ = t_end;
    if (after_step)
      after_step();
  }
}

namespace {
template <class T>
std::vector<std::int64_t> as_integers(const std::vector<T>& v) {
  std::vector<std::int64_t> out(v.size());
  for (std::size_t k = 0; k < v.size(); ++k)
    out[k] = static_cast<std::int64_t>(v[k]);
  return out;
}
template <class T>
std::vector<T> from_integers(const std::vector<std::int64_t>& v) {
  std::vector<T> out(v.size());
  for (std::size_t k = 0; k < v.size(); ++k)
    out[k] = static_cast<T>(v[k]);
  return out;
}
}  // namespace

template <int D>
void Simulation<D>::save_state(StateWriter& w, const std::string& prefix) const {
  const std::string at = prefix + "/particles/";
  w.vectors(at + "pos", p_.pos);
  w.vectors(at + "vel", p_.vel);
  w.reals(at + "rho", p_.rho);
  w.reals(at + "mass", p_.mass);
  w.integers(at + "kind", as_integers(p_.kind));
  w.integers(at + "id", p_.id);
  w.integers(at + "group", as_integers(p_.group));
  w.vectors(at + "pos0", p_.pos0);
  w.vectors(at + "ghost", p_.ghost);
  w.vectors(prefix + "/vel_prev", vel_prev_);
  w.reals(prefix + "/rho_prev", rho_prev_);
  w.integer(prefix + "/verlet_count", verlet_count_);
  w.real(prefix + "/time", time_);
  w.integer(prefix + "/steps", steps_);
  w.integer(prefix + "/interactions", interactions_);
  w.reals(prefix + "/dt", {dt_.dt, dt_.dt_force, dt_.dt_cv, dt_.dt_laminar});
  w.integers(prefix + "/dt_limit",
             {static_cast<std::int64_t>(dt_.limit), static_cast<std::int64_t>(dt_.slot)});
  // Removed particles: id; time, density, mass; position; velocity.
  std::vector<std::int64_t> removed_id;
  std::vector<Real> removed_scalars;
  std::vector<Vec<D>> removed_pos, removed_vel;
  for (const RemovedParticle<D>& q : removed_) {
    removed_id.push_back(q.id);
    removed_scalars.insert(removed_scalars.end(), {q.time, q.rho, q.mass});
    removed_pos.push_back(q.pos);
    removed_vel.push_back(q.vel);
  }
  w.integers(prefix + "/removed/id", removed_id);
  w.reals(prefix + "/removed/scalars", removed_scalars);
  w.vectors(prefix + "/removed/pos", removed_pos);
  w.vectors(prefix + "/removed/vel", removed_vel);
  w.real(prefix + "/removed_mass", removed_mass_);
  w.real(prefix + "/initial_fluid_mass", initial_fluid_mass_);
}

template <int D>
void Simulation<D>::restore_state(const StateReader& r, const std::string& prefix) {
  const std::string at = prefix + "/particles/";
  const std::vector<std::int64_t> removed_id = r.integers(prefix + "/removed/id");
  const auto nr = static_cast<long>(removed_id.size());
  const std::size_t n = r.integers(at + "id").size();
  if (n + removed_id.size() != p_.size()) {
    throw StateError(r.source() + ": " + std::to_string(n) + " particles and " +
                     std::to_string(nr) + " removed, for a scene of " + std::to_string(p_.size()) +
                     " particles");
  }
  const auto count = static_cast<long>(n);
  ParticleSet<D> p;
  p.pos = r.vectors<Vec<D>>(at + "pos", count);
  p.vel = r.vectors<Vec<D>>(at + "vel", count);
  p.rho = r.reals(at + "rho", n);
  p.mass = r.reals(at + "mass", n);
  p.kind = from_integers<ParticleKind>(r.integers(at + "kind", n));
  p.id = r.integers(at + "id", n);
  p.group = from_integers<int>(r.integers(at + "group", n));
  p.pos0 = r.vectors<Vec<D>>(at + "pos0", count);
  p.ghost = r.vectors<Vec<D>>(at + "ghost", count);
  std::vector<bool> seen(p_.size(), false);
  for (std::int64_t id : p.id) {
    if (id < 0 || static_cast<std::size_t>(id) >= seen.size() || seen[static_cast<std::size_t>(id)])
      throw StateError(r.source() + ": particle ids are not those of this scene");
    seen[static_cast<std::size_t>(id)] = true;
  }
  std::vector<Vec<D>> vel_prev = r.vectors<Vec<D>>(prefix + "/vel_prev", count);
  std::vector<Real> rho_prev = r.reals(prefix + "/rho_prev", n);
  const std::vector<Real> dt = r.reals(prefix + "/dt", 4);
  const std::vector<std::int64_t> limit = r.integers(prefix + "/dt_limit", 2);
  const std::vector<Real> removed_scalars =
      r.reals(prefix + "/removed/scalars", 3 * removed_id.size());
  const std::vector<Vec<D>> removed_pos = r.vectors<Vec<D>>(prefix + "/removed/pos", nr);
  const std::vector<Vec<D>> removed_vel = r.vectors<Vec<D>>(prefix + "/removed/vel", nr);
  std::vector<RemovedParticle<D>> removed(removed_id.size());
  for (std::size_t k = 0; k < removed.size(); ++k) {
    const Real* v = &removed_scalars[3 * k];
    removed[k] = {removed_id[k], v[0], removed_pos[k], removed_vel[k], v[1], v[2]};
  }
  p_ = std::move(p);
  vel_prev_ = std::move(vel_prev);
  rho_prev_ = std::move(rho_prev);
  verlet_count_ = static_cast<int>(r.integer(prefix + "/verlet_count"));
  time_ = r.real(prefix + "/time");
  steps_ = static_cast<long>(r.integer(prefix + "/steps"));
  interactions_ = static_cast<long>(r.integer(prefix + "/interactions"));
  dt_.dt = dt[0];
  dt_.dt_force = dt[1];
  dt_.dt_cv = dt[2];
  dt_.dt_laminar = dt[3];
  dt_.limit = static_cast<DtCriterion>(limit[0]);
  dt_.slot = static_cast<std::size_t>(limit[1]);
  removed_ = std::move(removed);
  removed_mass_ = r.real(prefix + "/removed_mass");
  initial_fluid_mass_ = r.real(prefix + "/initial_fluid_mass");
  // The neighbour list and every scratch of the passes start afresh.
  rates_ = Rates<D>{};
  sps_ = SpsFields<D>{};
}

template class Simulation<2>;
template class Simulation<3>;

}  // namespace kelp::sph
