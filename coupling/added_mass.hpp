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
// M_a/(m + M_a) ~ 1).
#pragma once

#include <vector>

#include <Eigen/Core>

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
  // a* per segment [m/s^2], world frame, held until set again.
  void set_predicted_accelerations(const std::vector<Eigen::Vector3d>& a);
  // Folds one coupled step's mean accelerations into a*: a* += dt/(tau + dt) (a - a*).
  void filter_accelerations(const std::vector<Eigen::Vector3d>& a, double dt, double tau);
  const std::vector<Eigen::Vector3d>& predicted_accelerations() const { return predicted_; }
  const std::vector<double>& transverse_mass() const { return mass_; }

 private:
  std::vector<double> mass_;
  std::vector<Eigen::Vector3d> predicted_;
};

}  // namespace kelp::coupling
