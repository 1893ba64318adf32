// Artificial added mass for the partitioned fluid-stem coupling: the chain integrates
// (m + M_a) a = F_fluid + M_a a*, with M_a a transverse added mass per segment and a* the
// segment's acceleration low-pass filtered over a time tau (exponential average of the
// coupled steps' mean accelerations). Slow motion (waves, the stem's modes: omega tau << 1)
// sees a* = a, i.e. the plain m a = F_fluid up to a lag ~ tau; fast motion (the
// particle-scale acoustic coupling, omega dt ~ 1) sees the heavier m + M_a. Without it the
// explicit exchange is unstable for a light segment: its boundary particles feel the stiffness
// of the fluid's pressure like fluid particles, but the segment weighs less than one fluid
// particle, so its acoustic frequency exceeds the fluid's CFL limit (docs/COUPLING.md).
// An unfiltered a* (the previous step's) destabilises it again (delayed feedback of gain
// M_a/(m + M_a) ~ 1); the filter's lag is itself a negative damping M_a w^2 tau/(1 + w^2 tau^2)
// that the fluid's dissipation must beat (tau = 0.05-0.1 s for light, stiff and coarse stems;
// the reference stem in the wave window at dp = D needs 0.1 s, docs/WAVES.md).
// The rocking of the segments needs the same for their rotation: a rotational added inertia
// I_a in the model's segment inertia, compensated by I_a alpha* (docs/COUPLING.md).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "common/state_archive.hpp"
#include "multibody/loads.hpp"

namespace kelp::coupling {

class ArtificialAddedMass : public mb::Load {
 public:
  // transverse_mass[j]: M_a of segment j [kg], acting normal to the segment's axis.
  explicit ArtificialAddedMass(std::vector<double> transverse_mass);
  std::string name() const override { return "artificial_added_mass"; }
  bool is_numerical() const override { return true; }
  bool adds_mass() const override { return true; }
  void add_to(double time, const mb::ChainModel& model,
              const std::vector<mb::BodyKinematics>& bodies,
              std::vector<mb::Wrench>& out) const override;
  void add_added_mass(double time, const mb::ChainModel& model,
                      const std::vector<mb::BodyKinematics>& bodies,
                      std::vector<Eigen::Matrix3d>& translational) const override;
  // Rotational added inertia: I_a[j] (principal moments about the body axes of segment j,
  // [kg m^2]) must also have been added to the chain model's segment inertia (so that the chain
  // integrates (I + I_a) w' = tau_fluid + I_a alpha*); this load supplies I_a alpha*, with
  // alpha* the filtered angular acceleration (filter_angular_accelerations). Empty: none.
  void set_rotational_inertia(std::vector<Eigen::Vector3d> inertia);
  const std::vector<Eigen::Vector3d>& rotational_inertia() const { return rotational_; }
  // Folds one coupled step's mean angular accelerations (world) into alpha*, as for a*.
  void filter_angular_accelerations(const std::vector<Eigen::Vector3d>& alpha, double dt,
                                    double tau);
  // a* per segment [m/s^2], world frame, held until set again.
  void set_predicted_accelerations(const std::vector<Eigen::Vector3d>& a);
  // Folds one coupled step's mean accelerations into a*: a* += dt/(tau + dt) (a - a*).
  void filter_accelerations(const std::vector<Eigen::Vector3d>& a, double dt, double tau);
  const std::vector<Eigen::Vector3d>& predicted_accelerations() const { return predicted_; }
  const std::vector<double>& transverse_mass() const { return mass_; }
  // Checkpoint (common/state_archive.hpp): the filtered a* and alpha*, under `prefix`.
  void save_state(StateWriter& w, const std::string& prefix) const;
  void restore_state(const StateReader& r, const std::string& prefix);

 private:
  std::vector<double> mass_;
  std::vector<Eigen::Vector3d> predicted_;
  std::vector<Eigen::Vector3d> rotational_;         // body-frame principal I_a [kg m^2]
  std::vector<Eigen::Vector3d> predicted_angular_;  // alpha* [1/s^2], world
};

// Rotational added inertia of each segment's envelope: I_a = C rho0 A l (l^2/12 + R^2/4) about
// the transverse body axes and C rho0 A l R^2/2 about the axis (a solid cylinder of the fluid
// the envelope displaces, A its realised section, R = envelope diameter / 2).
std::vector<Eigen::Vector3d> envelope_rotational_inertia(const mb::ChainModel& model,
                                                         double coefficient, double rho0,
                                                         double section_area,
                                                         double envelope_diameter);
// Adds I_a to the model's segment inertias (before the chain is built from it).
void add_rotational_inertia(mb::ChainModel& model, const std::vector<Eigen::Vector3d>& inertia);

}  // namespace kelp::coupling
