// The stem chain written as an index-2 DAE in maximal coordinates with Gear–Gupta–Leimkuhler
// stabilisation, for SUNDIALS IDA. Variables, one block of 20 per segment j (joint j joins
// segment j-1, or the ground, to segment j):
//   lambda_j (3)  joint reaction multipliers          [algebraic]
//   mu_j (3)      GGL multipliers of joint j          [algebraic, zero on the exact solution]
//   r_j (3)       centre of mass                      [differential]
//   q_j (4)       orientation quaternion (w, x, y, z) [differential]
//   v_j (3)       centre-of-mass velocity             [differential]
//   w_j (3)       angular velocity, world frame       [differential]
//   nu_j (1)      multiplier of |q_j| = 1              [algebraic, zero on the exact solution]
// Equations (same order): position constraint Phi_j = 0, velocity constraint dPhi_j/dt = 0,
// r' = v - J_v^T mu, q' = 1/2 (w - J_w^T mu) * q - nu q, (m + M_add) v' = f + J_v^T lambda,
// I w' + w x I w = tau + J_w^T lambda, |q|^2 - 1 = 0 (M_add: fluid added mass of loads that
// declare one, Load::adds_mass; absent, the rows are m v'). See docs/ROD_MODEL.md.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include "multibody/chain_model.hpp"
#include "multibody/dae_system.hpp"
#include "multibody/loads.hpp"

namespace kelp::mb {

namespace layout {
constexpr int kBlock = 20;
constexpr int kLambda = 0;
constexpr int kMu = 3;
constexpr int kPosition = 6;
constexpr int kQuaternion = 9;
constexpr int kVelocity = 13;
constexpr int kOmega = 16;
constexpr int kNorm = 19;
}  // namespace layout

class ChainDae : public DaeSystem {
 public:
  // atol_position [m] sets every absolute tolerance through the chain's length, force and
  // time scales (see absolute_tolerances()).
  ChainDae(const ChainModel& model, double atol_position);

  int size() const override { return layout::kBlock * model_.size(); }
  int residual(double t, const double* y, const double* yp, double* F) override;
  void differential_ids(double* id) const override;
  void absolute_tolerances(double* atol) const override;
  void bandwidths(int* upper, int* lower) const override;
  std::string describe_component(int i) const override;
  std::string failure_reason() const override { return failure_; }
  double initial_step_hint() const override;

  void add_load(std::shared_ptr<const Load> load) {
    if (load->adds_mass())
      ++mass_loads_;
    loads_.push_back(std::move(load));
  }
  void clear_loads() {
    loads_.clear();
    mass_loads_ = 0;
  }
  const std::vector<std::shared_ptr<const Load>>& loads() const { return loads_; }
  const ChainModel& model() const { return model_; }

  // Gather / scatter between a ChainState and the y vector (multipliers untouched by gather).
  void gather(const ChainState& state, double* y) const;
  ChainState scatter(const double* y) const;

  // Consistent initial values: given r, q, v, w in y (satisfying the joint constraints),
  // solves the acceleration-level (index-1) problem for lambda and v', w', sets mu = nu = 0
  // and r' = v, q' = 1/2 w * q. Throws std::runtime_error if the system is singular.
  void consistent_initial_values(double t, double* y, double* yp);

  // Applied external wrenches: every physical load, no joint springs, no relaxation drag.
  // With yp given, the added-mass reaction -M_add v' of loads that add mass is included (the
  // whole fluid force); without, or when no load adds mass, it is not.
  std::vector<Wrench> external_wrenches(double t, const double* y,
                                        const double* yp = nullptr) const;
  // Energies [J] of the state in y.
  double kinetic_energy(const double* y) const;
  double elastic_energy(const double* y) const;
  double load_potential_energy(const double* y) const;
  double max_joint_gap(const double* y) const;                 // [m]
  double max_quaternion_norm_error(const double* y) const;     // | |q| - 1 |
  Eigen::Vector3d base_reaction_force(const double* y) const;  // force the clamp exerts on the stem

  double force_scale() const { return force_scale_; }
  double time_scale() const { return time_scale_; }

 private:
  void kinematics(const double* y, std::vector<BodyKinematics>& bodies) const;
  std::vector<BodyKinematics> kinematics_of(const double* y) const;
  // Joint spring-damper torques added to wrench.torque (internal, action = reaction).
  void add_joint_torques(const std::vector<BodyKinematics>& bodies, std::vector<Wrench>& w) const;
  Eigen::Matrix3d parent_rotation(int joint, const std::vector<BodyKinematics>& bodies) const;
  // Sum of the loads' added masses per segment into `out` (zeroed first); false, and `out`
  // untouched, when no load adds mass.
  bool added_mass(double t, const std::vector<BodyKinematics>& bodies,
                  std::vector<Eigen::Matrix3d>& out) const;

  ChainModel model_;
  double atol_position_;
  double force_scale_;  // EI / L^2 [N]
  double time_scale_;   // 1 / omega_1 [s]
  std::vector<std::shared_ptr<const Load>> loads_;
  int mass_loads_ = 0;  // loads with adds_mass()
  mutable std::vector<Eigen::Matrix3d> added_mass_;
  mutable std::vector<BodyKinematics> bodies_;
  mutable std::vector<Wrench> wrenches_;
  // consistent_initial_values' sparse LU, its symbolic analysis kept between calls (the
  // pattern depends only on the chain's topology).
  using InitialValueLu = Eigen::SparseLU<Eigen::SparseMatrix<double>>;
  std::shared_ptr<InitialValueLu> initial_value_lu_;
  bool initial_value_pattern_ready_ = false;
  std::string failure_;
};

}  // namespace kelp::mb
