// Artificial added mass: (m + M_a) a = F + M_a a*, transverse to each segment.
#include "coupling/added_mass.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace kelp::coupling {

namespace {
Eigen::Matrix3d transverse_projector(const mb::BodyKinematics& body) {
  const Eigen::Vector3d axis = body.rotation.col(2);
  return Eigen::Matrix3d::Identity() - axis * axis.transpose();
}
}  // namespace

ArtificialAddedMass::ArtificialAddedMass(std::vector<double> transverse_mass)
    : mass_(std::move(transverse_mass)), predicted_(mass_.size(), Eigen::Vector3d::Zero()) {
  for (std::size_t j = 0; j < mass_.size(); ++j) {
    if (!(mass_[j] >= 0.0) || !std::isfinite(mass_[j])) {
      throw std::invalid_argument("artificial added mass of segment " + std::to_string(j) + " = " +
                                  std::to_string(mass_[j]) +
                                  " kg is not allowed; it must be finite and >= 0");
    }
  }
}

void ArtificialAddedMass::set_predicted_accelerations(const std::vector<Eigen::Vector3d>& a) {
  if (a.size() != mass_.size())
    throw std::invalid_argument("artificial added mass: one acceleration per segment needed");
  for (const auto& x : a) {
    if (!x.allFinite())
      throw std::invalid_argument("artificial added mass: non-finite predicted acceleration");
  }
  predicted_ = a;
}

void ArtificialAddedMass::filter_accelerations(const std::vector<Eigen::Vector3d>& a, double dt,
                                               double tau) {
  if (!(dt > 0.0) || !(tau >= 0.0))
    throw std::invalid_argument("artificial added mass: filter needs dt > 0 and tau >= 0");
  std::vector<Eigen::Vector3d> next = predicted_;
  const double weight = dt / (tau + dt);
  for (std::size_t j = 0; j < next.size() && j < a.size(); ++j)
    next[j] += weight * (a[j] - next[j]);
  set_predicted_accelerations(next);
}

void ArtificialAddedMass::add_to(double, const mb::ChainModel&,
                                 const std::vector<mb::BodyKinematics>& bodies,
                                 std::vector<mb::Wrench>& out) const {
  for (std::size_t j = 0; j < mass_.size(); ++j)
    out[j].force += mass_[j] * (transverse_projector(bodies[j]) * predicted_[j]);
}

void ArtificialAddedMass::add_added_mass(double, const mb::ChainModel&,
                                         const std::vector<mb::BodyKinematics>& bodies,
                                         std::vector<Eigen::Matrix3d>& translational) const {
  for (std::size_t j = 0; j < mass_.size(); ++j)
    translational[j] += mass_[j] * transverse_projector(bodies[j]);
}

}  // namespace kelp::coupling
