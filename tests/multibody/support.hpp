// Shared helpers of the multibody tests: the reference stem, solver options, dynamic
// relaxation to static equilibrium, and small utilities for measured numbers.
#pragma once

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "multibody/beam_theory.hpp"
#include "multibody/chain_model.hpp"
#include "multibody/chain_system.hpp"
#include "multibody/loads.hpp"
#include "multibody/reference_stem.hpp"
#include "multibody/rod.hpp"

namespace kelp::mb::test {

constexpr double kPi = 3.14159265358979323846;

// The reference stem: L = 0.25 m, D = 0.01 m, E = 0.82 MPa, nu = 0.5, rho_s = 290 kg/m^3,
// along +z from the origin. Loads in the tests act along +x.
inline RodSpec reference_rod(int segments, JointPlacement joints = JointPlacement::Hencky,
                             double damping_time = 0.0) {
  return reference_stem::rod(segments, joints, damping_time);
}

inline double bending_stiffness(const RodSpec& rod) {
  return rod.youngs_modulus * rod.section.second_moment();
}

inline double first_omega(const RodSpec& rod) {
  return beam::first_mode_omega(bending_stiffness(rod), rod.density * rod.section.area(),
                                rod.length);
}

inline ChainOptions solver_options(double rtol, double atol_position, int max_order = 5) {
  ChainOptions o;
  o.integrator.rtol = rtol;
  o.integrator.max_order = max_order;
  o.atol_position = atol_position;
  return o;
}

// Wall-clock stopwatch [s].
class Stopwatch {
 public:
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// Dynamic relaxation: adds the critical first-mode drag, starts from the straight rest state
// and advances in chunks of `interval` until motion_measure() < tol. Returns the simulated
// time needed; fails the test (returns a negative time) if t_max is reached first.
inline double relax_to_equilibrium(ChainSystem& chain, double tol, double t_max,
                                   double interval_periods = 0.1) {
  chain.add_load(std::make_shared<MassProportionalDamping>(relaxation_damping_rate(chain.model())));
  chain.start(rest_state(chain.model()));
  const double interval = interval_periods * 2.0 * kPi * chain.time_scale();
  double t = 0.0;
  while (t < t_max) {
    t += interval;
    chain.advance_to(t);
    if (chain.motion_measure() < tol)
      return t;
  }
  ADD_FAILURE() << "no equilibrium within " << t_max << " s (motion " << chain.motion_measure()
                << ")";
  return -1.0;
}

// Records a measured number both as a gtest property (XML report) and on stdout.
inline void record(const std::string& key, double value) {
  ::testing::Test::RecordProperty(key, std::to_string(value));
  std::printf("[ measured ] %s = %.6g\n", key.c_str(), value);
}

// Least-squares slope of log(error) against log(1/N): the observed convergence order.
inline double fitted_order(const std::vector<int>& n, const std::vector<double>& error) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double m = static_cast<double>(n.size());
  for (std::size_t i = 0; i < n.size(); ++i) {
    const double x = std::log(static_cast<double>(n[i]));
    const double y = std::log(error[i]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return -(m * sxy - sx * sy) / (m * sxx - sx * sx);
}

}  // namespace kelp::mb::test
