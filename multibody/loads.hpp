// Forcing elements for a chain, kept apart from the chain and its integrator (PyElastica
// style): each load adds a force (at the segment's centre of mass) and a torque (about it),
// world frame, for every segment. A scene adds only the loads it declares.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "multibody/chain_model.hpp"

namespace kelp::mb {

// Pose and velocity of one segment as the residual sees it (rotation already normalised).
struct BodyKinematics {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // body -> world
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // world
};

struct Wrench {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   // [N], at the centre of mass
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();  // [N m], about the centre of mass
};

class Load {
 public:
  virtual ~Load() = default;
  virtual std::string name() const = 0;
  // Adds this load to out[i] for every segment i.
  virtual void add_to(double time, const ChainModel& model,
                      const std::vector<BodyKinematics>& bodies,
                      std::vector<Wrench>& out) const = 0;
  // Potential energy of a conservative load [J] (0 for non-conservative ones).
  virtual double potential_energy(const ChainModel& /*model*/,
                                  const std::vector<BodyKinematics>& /*bodies*/) const {
    return 0.0;
  }
  // True for numerical devices (relaxation drag) that are not physical loads: they are left
  // out of the applied loads reported in the output.
  virtual bool is_numerical() const { return false; }
  // Loads whose force contains a term -M_add a (the added mass of the surrounding fluid) return
  // true and add M_add [kg] (world frame, per segment, acting on the centre-of-mass
  // acceleration) in add_added_mass(); the chain then integrates (m I + sum M_add) v' = f.
  // Chains without such a load keep the plain m v' rows.
  virtual bool adds_mass() const { return false; }
  virtual void add_added_mass(double /*time*/, const ChainModel& /*model*/,
                              const std::vector<BodyKinematics>& /*bodies*/,
                              std::vector<Eigen::Matrix3d>& /*translational*/) const {}
};

// The stem's own weight m g on every segment.
class GravityLoad : public Load {
 public:
  explicit GravityLoad(const Eigen::Vector3d& g) : g_(g) {}
  std::string name() const override { return "gravity"; }
  void add_to(double, const ChainModel&, const std::vector<BodyKinematics>&,
              std::vector<Wrench>&) const override;
  double potential_energy(const ChainModel&, const std::vector<BodyKinematics>&) const override;

 private:
  Eigen::Vector3d g_;
};

// Buoyancy of a fully submerged stem: -rho_fluid V g on every segment.
class BuoyancyLoad : public Load {
 public:
  BuoyancyLoad(double fluid_density, const Eigen::Vector3d& g) : rho_(fluid_density), g_(g) {}
  std::string name() const override { return "buoyancy"; }
  void add_to(double, const ChainModel&, const std::vector<BodyKinematics>&,
              std::vector<Wrench>&) const override;
  double potential_energy(const ChainModel&, const std::vector<BodyKinematics>&) const override;

 private:
  double rho_;
  Eigen::Vector3d g_;
};

// Uniform dead line load q [N/m] along a fixed world direction: q l on each segment's centre.
class UniformLineLoad : public Load {
 public:
  UniformLineLoad(double q, const Eigen::Vector3d& direction)
      : q_(q), dir_(direction.normalized()) {}
  std::string name() const override { return "line_load"; }
  void add_to(double, const ChainModel&, const std::vector<BodyKinematics>&,
              std::vector<Wrench>&) const override;
  double potential_energy(const ChainModel&, const std::vector<BodyKinematics>&) const override;

 private:
  double q_;
  Eigen::Vector3d dir_;
};

// Dead point force at the tip (the far end of the last segment).
class TipPointLoad : public Load {
 public:
  explicit TipPointLoad(const Eigen::Vector3d& force) : force_(force) {}
  std::string name() const override { return "tip_load"; }
  void add_to(double, const ChainModel&, const std::vector<BodyKinematics>&,
              std::vector<Wrench>&) const override;
  double potential_energy(const ChainModel&, const std::vector<BodyKinematics>&) const override;

 private:
  Eigen::Vector3d force_;
};

// Per-segment wrenches set from outside between advances (the fluid coupling), held
// constant over an advance.
class ExternalWrenches : public Load {
 public:
  explicit ExternalWrenches(int segments) : wrenches_(segments) {}
  std::string name() const override { return "external"; }
  void set(const std::vector<Wrench>& wrenches);  // throws std::invalid_argument if non-finite
  const std::vector<Wrench>& get() const { return wrenches_; }
  void add_to(double, const ChainModel&, const std::vector<BodyKinematics>&,
              std::vector<Wrench>& out) const override;

 private:
  std::vector<Wrench> wrenches_;
};

// Mass-proportional damping -alpha m v, -alpha I omega: the dynamic-relaxation drag used to
// reach static equilibrium (it changes the path, never the equilibrium).
class MassProportionalDamping : public Load {
 public:
  explicit MassProportionalDamping(double alpha) : alpha_(alpha) {}
  std::string name() const override { return "relaxation_damping"; }
  bool is_numerical() const override { return true; }
  void add_to(double, const ChainModel&, const std::vector<BodyKinematics>&,
              std::vector<Wrench>&) const override;

 private:
  double alpha_;  // [1/s]
};

}  // namespace kelp::mb
