// The immutable multibody model of one stem: rigid segments and the spherical joints with
// rotational spring-dampers that connect them (joint j joins segment j-1, or the ground for
// j = 0, to segment j). Built from a RodSpec by discretise() in rod.hpp; never changed by a run.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "multibody/rod.hpp"

namespace kelp::mb {

// A rigid segment. Body frame: origin at the centre of mass, z along the segment axis
// (base -> tip); the segment spans z in [-length/2, +length/2].
struct Segment {
  double mass = 0.0;                                  // [kg]
  Eigen::Vector3d inertia = Eigen::Vector3d::Zero();  // principal moments (x, y, z) [kg m^2]
  double length = 0.0;                                // [m]
  double volume = 0.0;                                // [m^3]
  Eigen::Vector3d start() const { return {0.0, 0.0, -0.5 * length}; }  // body frame
  Eigen::Vector3d end() const { return {0.0, 0.0, 0.5 * length}; }
};

// A spherical joint with a linear rotational spring-damper (a Chrono-style RSDA link).
// The spring acts on the rotation vector theta of the child relative to the parent, in the
// parent frame: bending about x and y, torsion about z. Energy 1/2 theta^T K theta.
struct Joint {
  int parent = -1;  // segment index, or -1 for the ground (the clamp)
  int child = 0;
  Eigen::Vector3d parent_anchor = Eigen::Vector3d::Zero();  // parent body frame (world if ground)
  Eigen::Vector3d child_anchor = Eigen::Vector3d::Zero();   // child body frame
  Eigen::Vector3d stiffness = Eigen::Vector3d::Zero();      // (k_bx, k_by, k_t) [N m/rad]
  Eigen::Vector3d damping = Eigen::Vector3d::Zero();        // [N m s/rad]
  Eigen::Quaterniond rest_relative = Eigen::Quaterniond::Identity();  // q_parent^-1 q_child at rest

  // The spring-damper's torque on the child [N m], world frame, for the parent's rotation Rp,
  // the child's Rc and the child's angular velocity relative to the parent (world frame); the
  // parent receives its opposite. The one formula the DAE's residual and the clamp's reaction
  // (coupling) use: M = -Rp (J_l^-T(theta) K theta + C Rp^T omega_rel), exp([theta]) =
  // Rp^T Rc R0^T.
  Eigen::Vector3d torque_on_child(const Eigen::Matrix3d& Rp, const Eigen::Matrix3d& Rc,
                                  const Eigen::Vector3d& relative_angular_velocity) const;
};

struct ChainModel {
  RodSpec rod;                    // the description it was built from
  std::vector<Segment> segments;  // base to tip
  std::vector<Joint> joints;      // joints[j].child == j
  Eigen::Quaterniond ground_orientation = Eigen::Quaterniond::Identity();  // clamp frame
  Eigen::Quaterniond rest_orientation = Eigen::Quaterniond::Identity();    // every segment at rest
  int size() const { return static_cast<int>(segments.size()); }
  double total_mass() const;
};

// Mutable kinematic state of one chain (world frame).
struct ChainState {
  std::vector<Eigen::Vector3d> position;          // centres of mass [m]
  std::vector<Eigen::Quaterniond> orientation;    // body -> world
  std::vector<Eigen::Vector3d> velocity;          // [m/s]
  std::vector<Eigen::Vector3d> angular_velocity;  // world frame [rad/s]
};

// The straight rest configuration, at rest.
ChainState rest_state(const ChainModel& model);

// Centreline nodes (base, the N-1 joints between segments, tip) of a state, world frame.
std::vector<Eigen::Vector3d> centreline_nodes(const ChainModel& model, const ChainState& state);

}  // namespace kelp::mb
