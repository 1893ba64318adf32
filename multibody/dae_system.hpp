// The only view the IDA integrator has of a mechanical system (Chrono style): a fully
// implicit residual F(t, y, y') = 0 with its variable layout, which components are
// algebraic, their tolerance scales and the band structure of the Jacobian.
#pragma once

#include <string>

namespace kelp::mb {

class DaeSystem {
 public:
  virtual ~DaeSystem() = default;
  virtual int size() const = 0;
  // Returns 0 on success, > 0 for a recoverable failure (IDA retries with a smaller step),
  // < 0 for an unrecoverable one (failure_reason() then says why).
  virtual int residual(double t, const double* y, const double* yp, double* F) = 0;
  virtual void differential_ids(double* id) const = 0;        // 1 differential, 0 algebraic
  virtual void absolute_tolerances(double* atol) const = 0;   // per component
  virtual void bandwidths(int* upper, int* lower) const = 0;  // Jacobian half-bandwidths
  virtual std::string describe_component(int i) const = 0;    // e.g. "segment 3 velocity z"
  virtual std::string failure_reason() const { return {}; }
  // A safe first step [s]: IDA's own guess scales with atol and can be so small that the
  // index-2 Newton matrix (conditioned like 1/h^2) loses all accuracy.
  virtual double initial_step_hint() const = 0;
};

}  // namespace kelp::mb
