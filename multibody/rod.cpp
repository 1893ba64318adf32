// Rod library: section properties and the discretisation of a stem into a segment chain.
#include "multibody/rod.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "multibody/beam_theory.hpp"
#include "multibody/chain_model.hpp"
#include "multibody/rotation.hpp"

namespace kelp::mb {

namespace {
constexpr double kPi = 3.14159265358979323846;

void require_positive(const char* field, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    std::ostringstream msg;
    msg << "stem " << field << " = " << value << " is not allowed; allowed: finite real > 0";
    throw std::invalid_argument(msg.str());
  }
}
}  // namespace

double CircularSection::area() const {
  return kPi * diameter * diameter / 4.0;
}
double CircularSection::second_moment() const {
  return kPi * std::pow(diameter, 4) / 64.0;
}
double CircularSection::polar_moment() const {
  return kPi * std::pow(diameter, 4) / 32.0;
}

Eigen::Vector3d Joint::torque_on_child(const Eigen::Matrix3d& Rp, const Eigen::Matrix3d& Rc,
                                       const Eigen::Vector3d& relative_angular_velocity) const {
  const Eigen::Matrix3d dev = Rp.transpose() * Rc * rest_relative.toRotationMatrix().transpose();
  const Eigen::Vector3d theta = rotation_vector(Eigen::Quaterniond(dev));
  Eigen::Vector3d moment = inverse_left_jacobian(theta).transpose() * stiffness.cwiseProduct(theta);
  moment += damping.cwiseProduct(Rp.transpose() * relative_angular_velocity);
  return -(Rp * moment);
}

double RodSpec::first_mode_omega() const {
  return beam::first_mode_omega(bending_stiffness(), mass_per_length(), length);
}

double ChainModel::total_mass() const {
  double m = 0.0;
  for (const Segment& s : segments)
    m += s.mass;
  return m;
}

void validate(const RodSpec& spec) {
  require_positive("length [m]", spec.length);
  require_positive("diameter [m]", spec.section.diameter);
  require_positive("youngs_modulus [Pa]", spec.youngs_modulus);
  require_positive("shear_modulus [Pa]", spec.shear_modulus);
  require_positive("density [kg/m^3]", spec.density);
  if (spec.segments < 1) {
    throw std::invalid_argument("stem segments = " + std::to_string(spec.segments) +
                                " is not allowed; allowed: integer >= 1");
  }
  if (!(spec.damping_time >= 0.0) || !std::isfinite(spec.damping_time)) {
    throw std::invalid_argument("stem damping_time [s] must be a finite real >= 0");
  }
  if (!(spec.direction.norm() > 0.0) || !spec.direction.allFinite()) {
    throw std::invalid_argument("stem direction must be a finite nonzero vector");
  }
  if (!spec.base.allFinite())
    throw std::invalid_argument("stem base must be finite");
}

ChainModel discretise(const RodSpec& spec) {
  validate(spec);
  ChainModel model;
  model.rod = spec;
  model.rod.direction = spec.direction.normalized();
  const int n = spec.segments;
  const double l = spec.length / n;
  const double radius = 0.5 * spec.section.diameter;
  const double area = spec.section.area();
  const double EI = spec.bending_stiffness();
  const double GJ = spec.torsional_stiffness();

  // Body z along the stem; the rest frame maps z to the stem direction.
  model.rest_orientation =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), model.rod.direction);
  model.ground_orientation = model.rest_orientation;

  Segment seg;
  seg.length = l;
  seg.volume = area * l;
  seg.mass = spec.density * seg.volume;
  const double transverse = seg.mass * (3.0 * radius * radius + l * l) / 12.0;
  seg.inertia = Eigen::Vector3d(transverse, transverse, 0.5 * seg.mass * radius * radius);
  model.segments.assign(n, seg);

  const Eigen::Vector3d k_element(EI / l, EI / l, GJ / l);
  for (int j = 0; j < n; ++j) {
    Joint joint;
    joint.parent = j - 1;
    joint.child = j;
    joint.child_anchor = seg.start();
    if (j == 0) {
      joint.parent_anchor = model.rod.base;  // world point of the clamp
      // Hencky: the clamp spring represents half an element (trapezoidal rule), so 2EI/l.
      joint.stiffness = spec.joints == JointPlacement::Hencky ? 2.0 * k_element : k_element;
    } else {
      joint.parent_anchor = seg.end();
      joint.stiffness = k_element;
    }
    joint.damping = spec.damping_time * joint.stiffness;
    joint.rest_relative = Eigen::Quaterniond::Identity();
    model.joints.push_back(joint);
  }
  return model;
}

ChainState rest_state(const ChainModel& model) {
  ChainState s;
  const int n = model.size();
  double along = 0.0;
  for (int i = 0; i < n; ++i) {
    const double l = model.segments[i].length;
    s.position.push_back(model.rod.base + (along + 0.5 * l) * model.rod.direction);
    along += l;
    s.orientation.push_back(model.rest_orientation);
    s.velocity.push_back(Eigen::Vector3d::Zero());
    s.angular_velocity.push_back(Eigen::Vector3d::Zero());
  }
  return s;
}

std::vector<Eigen::Vector3d> centreline_nodes(const ChainModel& model, const ChainState& state) {
  std::vector<Eigen::Vector3d> nodes;
  const int n = model.size();
  nodes.reserve(n + 1);
  for (int i = 0; i < n; ++i) {
    nodes.push_back(state.position[i] +
                    state.orientation[i].normalized() * model.segments[i].start());
  }
  nodes.push_back(state.position[n - 1] +
                  state.orientation[n - 1].normalized() * model.segments[n - 1].end());
  return nodes;
}

}  // namespace kelp::mb
