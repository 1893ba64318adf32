// Two-way coupling of one flexible stem (an IDA-integrated mb::ChainSystem) with the SPH
// fluid: a BoundaryDriver that sums the fluid force on the stem's boundary particles into
// per-segment wrenches, advances the chain to the fluid time and moves the particles rigidly
// with their segments. One coupled step is described in docs/COUPLING.md.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "coupling/added_mass.hpp"
#include "coupling/stem_particles.hpp"
#include "multibody/chain_system.hpp"
#include "sph/simulation.hpp"

namespace kelp::coupling {

// When the chain is integrated within a symplectic fluid step.
enum class StageCoupling {
  // Predictor (t^n + dt/2): the particles are extrapolated rigidly with the segments'
  // velocities at t^n (as the fluid predictor extrapolates the fluid), the chain does not move;
  // corrector (t^n + dt): the chain is advanced from t^n to t^n + dt under the mid-step fluid
  // wrenches. The stem receives exactly the impulse the fluid's momentum update loses
  // (dt times the mid-step force), and IDA runs once per step.
  CorrectorOnly,
  // The chain is advanced at both stages: to t^n + dt/2 under the wrenches at t^n, then to
  // t^n + dt under the mid-step wrenches. The impulse differs from the fluid's by
  // (F^{n+1/2} - F^n) dt/2 per step (bounded, not accumulated).
  EachStage,
};

// One chain advance as logged (every call that advances the chain).
struct CouplingRecord {
  double time = 0.0;                                 // [s] end of the advance
  double dt = 0.0;                                   // [s] length of the advance
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   // [N] fluid force on the stem
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();  // [N m] about the base (clamp point)
  double power = 0.0;  // [W] sum F_i . v_i over the particles at the evaluation
  double work = 0.0;   // [J] work of the held wrenches over this advance (segment motion)
};

class StemDriver : public sph::BoundaryDriver<3> {
 public:
  // `chain` must be started at the fluid's start time; the particles of `geometry` must have
  // been added with add_stem_particles(..., group, ...), the first with id `first_id`.
  StemDriver(std::shared_ptr<mb::ChainSystem> chain, StemGeometry geometry, std::int64_t first_id,
             int group, sph::TimeScheme scheme,
             StageCoupling stages = StageCoupling::CorrectorOnly);

  void move_to(sph::Real t, const sph::Rates<3>& latest, sph::ParticleSet<3>& p) override;

  const mb::ChainSystem& chain() const { return *chain_; }
  const StemGeometry& geometry() const { return geometry_; }
  const std::vector<CouplingRecord>& records() const { return records_; }
  // Wrenches (about each segment's centre of mass) of the last evaluation summed.
  const std::vector<mb::Wrench>& last_wrenches() const { return wrenches_; }
  Eigen::Vector3d last_force() const;
  Eigen::Vector3d impulse() const { return impulse_; }  // [N s] given to the stem so far
  double work() const { return work_; }                 // [J] done on the stem so far
  // Wall time spent in the chain's advance and in the exchange (summing forces, placing
  // particles), [s], since construction.
  double chain_seconds() const { return chain_seconds_; }
  double exchange_seconds() const { return exchange_seconds_; }
  bool keep_records = true;
  // The chain's artificial added mass (added to the chain before start()); the driver folds
  // each advance's mean segment accelerations into its a*, filtered over filter_time [s].
  void set_added_mass(std::shared_ptr<ArtificialAddedMass> load, double filter_time) {
    added_mass_ = std::move(load);
    added_mass_filter_time_ = filter_time;
  }

 private:
  void sum_wrenches(const sph::Rates<3>& latest, const sph::ParticleSet<3>& p);
  void place(const mb::ChainState& state, sph::ParticleSet<3>& p) const;

  std::shared_ptr<mb::ChainSystem> chain_;
  StemGeometry geometry_;
  std::int64_t first_id_;
  int group_;
  sph::TimeScheme scheme_;
  StageCoupling stages_;
  long calls_ = 0;
  mb::ChainState placed_;             // the state the particles were last placed in
  std::vector<mb::Wrench> wrenches_;  // about the centres in placed_
  Eigen::Vector3d force_sum_ = Eigen::Vector3d::Zero();
  double power_ = 0.0;
  Eigen::Vector3d impulse_ = Eigen::Vector3d::Zero();
  double work_ = 0.0;
  double chain_seconds_ = 0.0;
  double exchange_seconds_ = 0.0;
  std::vector<CouplingRecord> records_;
  std::shared_ptr<ArtificialAddedMass> added_mass_;
  double added_mass_filter_time_ = 0.0;
};

}  // namespace kelp::coupling
