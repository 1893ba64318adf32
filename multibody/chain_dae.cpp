// Residual, consistent initialisation and diagnostics of the GGL-stabilised chain DAE.
#include "multibody/chain_dae.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <Eigen/Sparse>
#include <Eigen/SparseLU>

#include "multibody/beam_theory.hpp"
#include "multibody/rotation.hpp"

namespace kelp::mb {

using Eigen::Map;
using Eigen::Matrix3d;
using Eigen::Vector3d;
using Eigen::Vector4d;
using namespace layout;

namespace {
Vector3d v3(const double* p) {
  return Vector3d(p[0], p[1], p[2]);
}
void put3(double* p, const Vector3d& v) {
  p[0] = v.x();
  p[1] = v.y();
  p[2] = v.z();
}
Matrix3d world_inertia(const Segment& s, const Matrix3d& R) {
  return R * s.inertia.asDiagonal() * R.transpose();
}
}  // namespace

ChainDae::ChainDae(const ChainModel& model, double atol_position)
    : model_(model), atol_position_(atol_position) {
  if (model_.size() < 1)
    throw std::invalid_argument("chain has no segments");
  const RodSpec& rod = model_.rod;
  force_scale_ = rod.bending_stiffness() / (rod.length * rod.length);
  time_scale_ = 1.0 / rod.first_mode_omega();
  bodies_.resize(model_.size());
  wrenches_.resize(model_.size());
  initial_value_lu_ = std::make_shared<InitialValueLu>();
}

void ChainDae::differential_ids(double* id) const {
  for (int j = 0; j < model_.size(); ++j) {
    double* b = id + kBlock * j;
    for (int k = 0; k < kBlock; ++k)
      b[k] = 1.0;
    for (int k = 0; k < 3; ++k)
      b[kLambda + k] = b[kMu + k] = 0.0;
    b[kNorm] = 0.0;
  }
}

void ChainDae::absolute_tolerances(double* atol) const {
  const double L = model_.rod.length;
  const double a = atol_position_;
  const double T = time_scale_;
  // The multipliers are excluded from the error test; they enter only IDA's Newton
  // convergence test, where their corrections carry round-off amplified by 1/h (index 2).
  // Tying their tolerance to atol makes Newton fail at small steps, so lambda and nu are tied
  // to round-off instead: sqrt(machine epsilon) of their natural scale. The GGL multiplier mu
  // is zero on the exact solution but O(local error / h) on the discrete one and noisy from
  // step to step; a tolerance of 1e-4 of the velocity scale L/T keeps Newton from chasing
  // that noise (measured: tighter values cause repeated convergence failures).
  const double alg = std::sqrt(std::numeric_limits<double>::epsilon());
  constexpr double kStabilisationTolerance = 1e-4;
  for (int j = 0; j < model_.size(); ++j) {
    double* b = atol + kBlock * j;
    for (int k = 0; k < 3; ++k) {
      b[kLambda + k] = alg * force_scale_;
      b[kMu + k] = kStabilisationTolerance * L / T;
      b[kPosition + k] = a;
      b[kVelocity + k] = a / T;
      b[kOmega + k] = a / (L * T);
    }
    for (int k = 0; k < 4; ++k)
      b[kQuaternion + k] = a / L;
    b[kNorm] = alg / T;
  }
}

void ChainDae::bandwidths(int* upper, int* lower) const {
  // Row dependencies reach at most one block either side (tests/multibody probes this):
  // upper: the angular momentum rows (offset 16) on omega of the next block (20 + 18);
  // lower: the same rows on q of the previous block (-20 + 9).
  *upper = (kBlock + kOmega + 2) - kOmega;         // 22
  *lower = (kOmega + 2) - (kQuaternion - kBlock);  // 29
}

double ChainDae::initial_step_hint() const {
  // BDF1 local error h^2/2 |r''| within atol, with |r''| ~ L / T^2 (first-mode scale).
  return 0.1 * time_scale_ * std::sqrt(2.0 * atol_position_ / model_.rod.length);
}

std::string ChainDae::describe_component(int i) const {
  const int j = i / kBlock;
  const int k = i % kBlock;
  static const char* axes[] = {"x", "y", "z"};
  static const char* quat[] = {"w", "x", "y", "z"};
  std::ostringstream s;
  if (k < kMu) {
    s << "joint " << j << " reaction multiplier " << axes[k - kLambda];
  } else if (k < kPosition) {
    s << "joint " << j << " stabilisation multiplier " << axes[k - kMu];
  } else if (k < kQuaternion) {
    s << "segment " << j << " position " << axes[k - kPosition];
  } else if (k < kVelocity) {
    s << "segment " << j << " quaternion " << quat[k - kQuaternion];
  } else if (k < kOmega) {
    s << "segment " << j << " velocity " << axes[k - kVelocity];
  } else if (k < kNorm) {
    s << "segment " << j << " angular velocity " << axes[k - kOmega];
  } else {
    s << "segment " << j << " quaternion-norm multiplier";
  }
  return s.str();
}

void ChainDae::gather(const ChainState& state, double* y) const {
  for (int j = 0; j < model_.size(); ++j) {
    double* b = y + kBlock * j;
    put3(b + kPosition, state.position[j]);
    const Eigen::Quaterniond q = state.orientation[j].normalized();
    b[kQuaternion + 0] = q.w();
    b[kQuaternion + 1] = q.x();
    b[kQuaternion + 2] = q.y();
    b[kQuaternion + 3] = q.z();
    put3(b + kVelocity, state.velocity[j]);
    put3(b + kOmega, state.angular_velocity[j]);
  }
}

ChainState ChainDae::scatter(const double* y) const {
  ChainState s;
  for (int j = 0; j < model_.size(); ++j) {
    const double* b = y + kBlock * j;
    s.position.push_back(v3(b + kPosition));
    s.orientation.push_back(Eigen::Quaterniond(b[kQuaternion], b[kQuaternion + 1],
                                               b[kQuaternion + 2], b[kQuaternion + 3]));
    s.velocity.push_back(v3(b + kVelocity));
    s.angular_velocity.push_back(v3(b + kOmega));
  }
  return s;
}

void ChainDae::kinematics(const double* y, std::vector<BodyKinematics>& bodies) const {
  for (int j = 0; j < model_.size(); ++j) {
    const double* b = y + kBlock * j;
    BodyKinematics& k = bodies[j];
    k.position = v3(b + kPosition);
    Eigen::Quaterniond q(b[kQuaternion], b[kQuaternion + 1], b[kQuaternion + 2],
                         b[kQuaternion + 3]);
    const double n = q.norm();
    if (n > 0.0 && std::isfinite(n))
      q.coeffs() /= n;
    k.rotation = q.toRotationMatrix();
    k.velocity = v3(b + kVelocity);
    k.angular_velocity = v3(b + kOmega);
  }
}

std::vector<BodyKinematics> ChainDae::kinematics_of(const double* y) const {
  std::vector<BodyKinematics> bodies(model_.size());
  kinematics(y, bodies);
  return bodies;
}

Matrix3d ChainDae::parent_rotation(int joint, const std::vector<BodyKinematics>& bodies) const {
  const int p = model_.joints[joint].parent;
  return p < 0 ? model_.ground_orientation.toRotationMatrix() : bodies[p].rotation;
}

void ChainDae::add_joint_torques(const std::vector<BodyKinematics>& bodies,
                                 std::vector<Wrench>& w) const {
  for (int j = 0; j < model_.size(); ++j) {
    const Joint& joint = model_.joints[j];
    const Matrix3d Rp = parent_rotation(j, bodies);
    const Vector3d omega_parent =
        joint.parent < 0 ? Vector3d::Zero() : bodies[joint.parent].angular_velocity;
    const Vector3d torque_on_child = joint.torque_on_child(
        Rp, bodies[joint.child].rotation, bodies[joint.child].angular_velocity - omega_parent);
    w[joint.child].torque += torque_on_child;
    if (joint.parent >= 0)
      w[joint.parent].torque -= torque_on_child;
  }
}

bool ChainDae::added_mass(double t, const std::vector<BodyKinematics>& bodies,
                          std::vector<Matrix3d>& out) const {
  if (mass_loads_ == 0)
    return false;
  out.assign(model_.size(), Matrix3d::Zero());
  for (const auto& load : loads_) {
    if (load->adds_mass())
      load->add_added_mass(t, model_, bodies, out);
  }
  return true;
}

int ChainDae::residual(double t, const double* y, const double* yp, double* F) {
  const int n = model_.size();
  kinematics(y, bodies_);
  for (Wrench& w : wrenches_)
    w = Wrench{};
  add_joint_torques(bodies_, wrenches_);
  for (const auto& load : loads_)
    load->add_to(t, model_, bodies_, wrenches_);
  const bool has_added_mass = added_mass(t, bodies_, added_mass_);
  for (int j = 0; j < n; ++j) {
    if (!wrenches_[j].force.allFinite() || !wrenches_[j].torque.allFinite()) {
      if (!bodies_[j].rotation.allFinite() || !bodies_[j].position.allFinite())
        return 1;
      std::ostringstream s;
      s << "non-finite load on segment " << j << " at t = " << t << " s";
      failure_ = s.str();
      return -1;
    }
  }

  for (int j = 0; j < n; ++j) {
    const Joint& joint = model_.joints[j];
    const BodyKinematics& c = bodies_[j];
    const double* yb = y + kBlock * j;
    const double* ypb = yp + kBlock * j;
    double* Fb = F + kBlock * j;

    // Joint j: the parent's anchor point coincides with the child's.
    const Vector3d sc = c.rotation * joint.child_anchor;
    Vector3d anchor, anchor_velocity;
    if (joint.parent < 0) {
      anchor = joint.parent_anchor;
      anchor_velocity = Vector3d::Zero();
    } else {
      const BodyKinematics& p = bodies_[joint.parent];
      const Vector3d sp = p.rotation * joint.parent_anchor;
      anchor = p.position + sp;
      anchor_velocity = p.velocity + p.angular_velocity.cross(sp);
    }
    put3(Fb + kLambda, anchor - (c.position + sc));
    put3(Fb + kMu, anchor_velocity - (c.velocity + c.angular_velocity.cross(sc)));

    // Segment j. Multipliers of joint j (j is its child) and joint j+1 (j is its parent).
    const Vector3d lambda = v3(yb + kLambda);
    const Vector3d mu = v3(yb + kMu);
    Vector3d lambda_next = Vector3d::Zero(), mu_next = Vector3d::Zero(), sa = Vector3d::Zero();
    if (j + 1 < n) {
      lambda_next = v3(yb + kBlock + kLambda);
      mu_next = v3(yb + kBlock + kMu);
      sa = c.rotation * model_.joints[j + 1].parent_anchor;
    }
    const Segment& seg = model_.segments[j];
    put3(Fb + kPosition, v3(ypb + kPosition) - c.velocity - mu + mu_next);

    const Vector4d q(yb[kQuaternion], yb[kQuaternion + 1], yb[kQuaternion + 2],
                     yb[kQuaternion + 3]);
    const Vector4d qdot(ypb[kQuaternion], ypb[kQuaternion + 1], ypb[kQuaternion + 2],
                        ypb[kQuaternion + 3]);
    const Vector3d omega_stab = c.angular_velocity + sc.cross(mu) - sa.cross(mu_next);
    const Vector4d rq = qdot - 0.5 * omega_times_quaternion(omega_stab, q) + yb[kNorm] * q;
    for (int k = 0; k < 4; ++k)
      Fb[kQuaternion + k] = rq[k];

    const Vector3d momentum_rate =
        has_added_mass
            ? Vector3d(seg.mass * v3(ypb + kVelocity) + added_mass_[j] * v3(ypb + kVelocity))
            : Vector3d(seg.mass * v3(ypb + kVelocity));
    put3(Fb + kVelocity, momentum_rate - wrenches_[j].force + lambda - lambda_next);
    const Matrix3d Iw = world_inertia(seg, c.rotation);
    const Vector3d& w = c.angular_velocity;
    put3(Fb + kOmega, Iw * v3(ypb + kOmega) + w.cross(Iw * w) - wrenches_[j].torque +
                          sc.cross(lambda) - sa.cross(lambda_next));
    Fb[kNorm] = q.squaredNorm() - 1.0;
  }
  return 0;
}

void ChainDae::consistent_initial_values(double t, double* y, double* yp) {
  const int n = model_.size();
  std::vector<BodyKinematics> bodies(n);
  kinematics(y, bodies);
  std::vector<Wrench> w(n);
  add_joint_torques(bodies, w);
  for (const auto& load : loads_)
    load->add_to(t, model_, bodies, w);
  std::vector<Matrix3d> added(n, Matrix3d::Zero());
  added_mass(t, bodies, added);

  // Unknowns: accelerations (v'_j, w'_j) at 6j, reactions lambda_j at 6n + 3j.
  const int size = 9 * n;
  std::vector<Eigen::Triplet<double>> trip;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(size);
  // Every block entry, zeros included: the pattern is then the same at every call, and the
  // LU's symbolic analysis is done once (a restart at every fluid step calls this each time).
  trip.reserve(static_cast<std::size_t>(n) * 9 * 13);
  auto add_block = [&trip](int r0, int c0, const Matrix3d& m) {
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        trip.emplace_back(r0 + a, c0 + b, m(a, b));
  };
  const Matrix3d I3 = Matrix3d::Identity();
  for (int j = 0; j < n; ++j) {
    const Segment& seg = model_.segments[j];
    const Matrix3d& R = bodies[j].rotation;
    const Vector3d& om = bodies[j].angular_velocity;
    const Matrix3d Iw = world_inertia(seg, R);
    const Vector3d sc = R * model_.joints[j].child_anchor;
    const int row = 6 * j;
    add_block(row, 6 * j, seg.mass * I3 + added[j]);
    add_block(row + 3, 6 * j + 3, Iw);
    add_block(row, 6 * n + 3 * j, I3);
    add_block(row + 3, 6 * n + 3 * j, skew(sc));
    if (j + 1 < n) {
      const Vector3d sa = R * model_.joints[j + 1].parent_anchor;
      add_block(row, 6 * n + 3 * (j + 1), -I3);
      add_block(row + 3, 6 * n + 3 * (j + 1), -skew(sa));
    }
    rhs.segment<3>(row) = w[j].force;
    rhs.segment<3>(row + 3) = w[j].torque - om.cross(Iw * om);

    // Joint j at acceleration level: a_anchor(parent) - a_anchor(child) = 0.
    const int jr = 6 * n + 3 * j;
    add_block(jr, 6 * j, -I3);
    add_block(jr, 6 * j + 3, skew(sc));
    Vector3d centripetal = om.cross(om.cross(sc));
    if (model_.joints[j].parent >= 0) {
      const int p = model_.joints[j].parent;
      const Vector3d sp = bodies[p].rotation * model_.joints[j].parent_anchor;
      const Vector3d& op = bodies[p].angular_velocity;
      add_block(jr, 6 * p, I3);
      add_block(jr, 6 * p + 3, -skew(sp));
      centripetal -= op.cross(op.cross(sp));
    }
    rhs.segment<3>(jr) = centripetal;
  }
  Eigen::SparseMatrix<double> A(size, size);
  A.setFromTriplets(trip.begin(), trip.end());
  auto& lu = *initial_value_lu_;
  if (!initial_value_pattern_ready_) {
    lu.analyzePattern(A);
    initial_value_pattern_ready_ = true;
  }
  lu.factorize(A);
  if (lu.info() != Eigen::Success) {
    throw std::runtime_error(
        "consistent initial conditions: the chain's acceleration system is "
        "singular (check masses and inertias)");
  }
  const Eigen::VectorXd x = lu.solve(rhs);
  for (int j = 0; j < n; ++j) {
    double* b = y + kBlock * j;
    double* bp = yp + kBlock * j;
    for (int k = 0; k < kBlock; ++k)
      bp[k] = 0.0;
    put3(b + kLambda, x.segment<3>(6 * n + 3 * j));
    put3(b + kMu, Vector3d::Zero());
    b[kNorm] = 0.0;
    put3(bp + kPosition, bodies[j].velocity);
    const Vector4d q(b[kQuaternion], b[kQuaternion + 1], b[kQuaternion + 2], b[kQuaternion + 3]);
    const Vector4d qdot = 0.5 * omega_times_quaternion(bodies[j].angular_velocity, q);
    for (int k = 0; k < 4; ++k)
      bp[kQuaternion + k] = qdot[k];
    put3(bp + kVelocity, x.segment<3>(6 * j));
    put3(bp + kOmega, x.segment<3>(6 * j + 3));
  }
}

std::vector<Wrench> ChainDae::external_wrenches(double t, const double* y, const double* yp) const {
  const std::vector<BodyKinematics> bodies = kinematics_of(y);
  std::vector<Wrench> w(model_.size());
  for (const auto& load : loads_) {
    if (!load->is_numerical())
      load->add_to(t, model_, bodies, w);
  }
  std::vector<Matrix3d> added;
  if (yp != nullptr && added_mass(t, bodies, added)) {
    for (int j = 0; j < model_.size(); ++j) {
      w[j].force -= added[j] * v3(yp + kBlock * j + kVelocity);
    }
  }
  return w;
}

double ChainDae::kinetic_energy(const double* y) const {
  const std::vector<BodyKinematics> bodies = kinematics_of(y);
  double e = 0.0;
  for (int j = 0; j < model_.size(); ++j) {
    const Segment& s = model_.segments[j];
    const Vector3d& om = bodies[j].angular_velocity;
    e += 0.5 * s.mass * bodies[j].velocity.squaredNorm() +
         0.5 * om.dot(world_inertia(s, bodies[j].rotation) * om);
  }
  return e;
}

double ChainDae::elastic_energy(const double* y) const {
  const std::vector<BodyKinematics> bodies = kinematics_of(y);
  double e = 0.0;
  for (int j = 0; j < model_.size(); ++j) {
    const Joint& joint = model_.joints[j];
    const Matrix3d dev = parent_rotation(j, bodies).transpose() * bodies[j].rotation *
                         joint.rest_relative.toRotationMatrix().transpose();
    const Vector3d theta = rotation_vector(Eigen::Quaterniond(dev));
    e += 0.5 * theta.dot(joint.stiffness.cwiseProduct(theta));
  }
  return e;
}

double ChainDae::load_potential_energy(const double* y) const {
  const std::vector<BodyKinematics> bodies = kinematics_of(y);
  double e = 0.0;
  for (const auto& load : loads_)
    e += load->potential_energy(model_, bodies);
  return e;
}

double ChainDae::max_joint_gap(const double* y) const {
  const std::vector<BodyKinematics> bodies = kinematics_of(y);
  double gap = 0.0;
  for (int j = 0; j < model_.size(); ++j) {
    const Joint& joint = model_.joints[j];
    const Vector3d child = bodies[j].position + bodies[j].rotation * joint.child_anchor;
    const Vector3d anchor = joint.parent < 0
                                ? joint.parent_anchor
                                : Vector3d(bodies[joint.parent].position +
                                           bodies[joint.parent].rotation * joint.parent_anchor);
    gap = std::max(gap, (anchor - child).norm());
  }
  return gap;
}

double ChainDae::max_quaternion_norm_error(const double* y) const {
  double e = 0.0;
  for (int j = 0; j < model_.size(); ++j) {
    const double* b = y + kBlock * j + kQuaternion;
    const double n = std::sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2] + b[3] * b[3]);
    e = std::max(e, std::abs(n - 1.0));
  }
  return e;
}

Eigen::Vector3d ChainDae::base_reaction_force(const double* y) const {
  // Segment 0 feels J_v^T lambda_0 = -lambda_0 from the clamp.
  return -v3(y + kLambda);
}

}  // namespace kelp::mb
