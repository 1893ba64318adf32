// Forcing elements: gravity, buoyancy, line and tip loads, coupling wrenches, relaxation drag.
#include "multibody/loads.hpp"

#include <stdexcept>

namespace kelp::mb {

void GravityLoad::add_to(double, const ChainModel& model, const std::vector<BodyKinematics>&,
                         std::vector<Wrench>& out) const {
  for (int i = 0; i < model.size(); ++i)
    out[i].force += model.segments[i].mass * g_;
}

double GravityLoad::potential_energy(const ChainModel& model,
                                     const std::vector<BodyKinematics>& bodies) const {
  double e = 0.0;
  for (int i = 0; i < model.size(); ++i)
    e -= model.segments[i].mass * g_.dot(bodies[i].position);
  return e;
}

void BuoyancyLoad::add_to(double, const ChainModel& model, const std::vector<BodyKinematics>&,
                          std::vector<Wrench>& out) const {
  for (int i = 0; i < model.size(); ++i)
    out[i].force -= rho_ * model.segments[i].volume * g_;
}

double BuoyancyLoad::potential_energy(const ChainModel& model,
                                      const std::vector<BodyKinematics>& bodies) const {
  double e = 0.0;
  for (int i = 0; i < model.size(); ++i) {
    e += rho_ * model.segments[i].volume * g_.dot(bodies[i].position);
  }
  return e;
}

void UniformLineLoad::add_to(double, const ChainModel& model, const std::vector<BodyKinematics>&,
                             std::vector<Wrench>& out) const {
  for (int i = 0; i < model.size(); ++i)
    out[i].force += q_ * model.segments[i].length * dir_;
}

double UniformLineLoad::potential_energy(const ChainModel& model,
                                         const std::vector<BodyKinematics>& bodies) const {
  double e = 0.0;
  for (int i = 0; i < model.size(); ++i) {
    e -= q_ * model.segments[i].length * dir_.dot(bodies[i].position);
  }
  return e;
}

void TipPointLoad::add_to(double, const ChainModel& model,
                          const std::vector<BodyKinematics>& bodies,
                          std::vector<Wrench>& out) const {
  const int last = model.size() - 1;
  const Eigen::Vector3d arm = bodies[last].rotation * model.segments[last].end();
  out[last].force += force_;
  out[last].torque += arm.cross(force_);
}

double TipPointLoad::potential_energy(const ChainModel& model,
                                      const std::vector<BodyKinematics>& bodies) const {
  const int last = model.size() - 1;
  const Eigen::Vector3d tip =
      bodies[last].position + bodies[last].rotation * model.segments[last].end();
  return -force_.dot(tip);
}

void ExternalWrenches::set(const std::vector<Wrench>& wrenches) {
  if (wrenches.size() != wrenches_.size()) {
    throw std::invalid_argument("external wrenches: got " + std::to_string(wrenches.size()) +
                                " segments, the chain has " + std::to_string(wrenches_.size()));
  }
  for (std::size_t i = 0; i < wrenches.size(); ++i) {
    if (!wrenches[i].force.allFinite() || !wrenches[i].torque.allFinite()) {
      throw std::invalid_argument("external wrench on segment " + std::to_string(i) +
                                  " is not finite (NaN or inf): the fluid force is broken");
    }
  }
  wrenches_ = wrenches;
}

void ExternalWrenches::add_to(double, const ChainModel& model, const std::vector<BodyKinematics>&,
                              std::vector<Wrench>& out) const {
  for (int i = 0; i < model.size(); ++i) {
    out[i].force += wrenches_[i].force;
    out[i].torque += wrenches_[i].torque;
  }
}

void MassProportionalDamping::add_to(double, const ChainModel& model,
                                     const std::vector<BodyKinematics>& bodies,
                                     std::vector<Wrench>& out) const {
  for (int i = 0; i < model.size(); ++i) {
    const Segment& s = model.segments[i];
    const Eigen::Matrix3d& R = bodies[i].rotation;
    out[i].force -= alpha_ * s.mass * bodies[i].velocity;
    out[i].torque -=
        alpha_ * (R * s.inertia.asDiagonal() * R.transpose()) * bodies[i].angular_velocity;
  }
}

}  // namespace kelp::mb
