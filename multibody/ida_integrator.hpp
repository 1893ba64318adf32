// RAII wrapper around SUNDIALS IDA (v6) for any DaeSystem: variable-order BDF with a banded
// difference-quotient Jacobian (cost independent of the chain's length per column group),
// algebraic variables excluded from the error test, and IDA's failure flags turned into
// plain-language diagnoses (what failed, when, where, what to try).
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "multibody/dae_system.hpp"

namespace kelp::mb {

struct IntegratorOptions {
  double rtol = 1e-8;       // relative tolerance [-]
  int max_order = 5;        // BDF order cap (1..5)
  long max_steps = 500000;  // internal steps allowed per advance
  double max_step = 0.0;    // [s], 0 = no limit
};

struct IntegratorStats {
  long steps = 0, residual_evals = 0, jacobian_evals = 0, newton_iterations = 0;
  long error_test_failures = 0, convergence_failures = 0;
  double last_step = 0.0;
  int last_order = 0;
};

// Thrown when IDA cannot continue; what() is the full diagnosis.
class IntegrationError : public std::runtime_error {
 public:
  IntegrationError(const std::string& message, double time, int flag)
      : std::runtime_error(message), time_(time), flag_(flag) {}
  double time() const { return time_; }  // [s] where the integrator stopped
  int flag() const { return flag_; }     // IDA return flag

 private:
  double time_;
  int flag_;
};

class IdaIntegrator {
 public:
  IdaIntegrator(DaeSystem& system, const IntegratorOptions& options);
  ~IdaIntegrator();
  IdaIntegrator(const IdaIntegrator&) = delete;
  IdaIntegrator& operator=(const IdaIntegrator&) = delete;

  // Starts (or restarts, discarding the BDF history) from consistent y, y' at t0. The first
  // step tried is `initial_step` [s] when > 0, else the system's initial_step_hint().
  void initialize(double t0, const std::vector<double>& y, const std::vector<double>& yp,
                  double initial_step = 0.0);
  // Integrates exactly to t (IDA stop time: no step goes past t). Throws IntegrationError.
  void advance_to(double t);

  double time() const { return time_; }
  const double* y() const;
  const double* yp() const;
  // Work since the first initialize(), summed over restarts (IDAReInit zeroes IDA's own
  // counters); last_step and last_order are the current run's.
  IntegratorStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  DaeSystem& system_;
  IntegratorOptions options_;
  IntegratorStats before_restart_;  // counters of the runs before the latest restart
  double time_ = 0.0;
  bool initialized_ = false;
};

}  // namespace kelp::mb
