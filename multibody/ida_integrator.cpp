// SUNDIALS IDA behind a small RAII class; see ida_integrator.hpp.
#include "multibody/ida_integrator.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <type_traits>

#include <ida/ida.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunmatrix/sunmatrix_band.h>

namespace kelp::mb {

namespace {

// Relative change of cj tolerated before IDA rebuilds the Jacobian (IDASetDeltaCjLSetup).
constexpr double kJacobianCjTolerance = 0.9;

struct ContextDeleter {
  void operator()(SUNContext ctx) const { SUNContext_Free(&ctx); }
};
struct VectorDeleter {
  void operator()(_generic_N_Vector* v) const { N_VDestroy(v); }
};
struct MatrixDeleter {
  void operator()(_generic_SUNMatrix* m) const { SUNMatDestroy(m); }
};
struct SolverDeleter {
  void operator()(_generic_SUNLinearSolver* s) const { SUNLinSolFree(s); }
};
struct IdaDeleter {
  void operator()(void* mem) const { IDAFree(&mem); }
};
using VectorPtr = std::unique_ptr<_generic_N_Vector, VectorDeleter>;

const char* advice_for(int flag) {
  switch (flag) {
    case IDA_TOO_MUCH_WORK:
      return "IDA took the allowed number of internal steps (<solver max_steps>) without "
             "reaching the target time. The stem moves faster than the tolerances let IDA step; "
             "raise <solver max_steps>, loosen rtol/atol, or shorten the output interval.";
    case IDA_TOO_MUCH_ACC:
      return "the requested accuracy is beyond double precision for this state; loosen "
             "<solver rtol> and <solver atol>.";
    case IDA_ERR_FAIL:
      return "the local error test failed repeatedly or the step size reached its minimum: the "
             "motion changes faster than IDA can follow (a sudden or unbounded load, a stem too "
             "soft or too light for its loads, or a blow-up). Check the loads and material "
             "values; try looser tolerances or more segments.";
    case IDA_CONV_FAIL:
      return "the Newton iteration failed to converge repeatedly: the configuration is near "
             "singular (stem folding onto itself, extreme load or stiffness ratio). Reduce the "
             "load, use more segments, or loosen the tolerances.";
    case IDA_LINIT_FAIL:
    case IDA_LSETUP_FAIL:
    case IDA_LSOLVE_FAIL:
      return "the banded linear solver failed: the Newton matrix is singular (zero mass or "
             "inertia, or a degenerate configuration).";
    case IDA_RES_FAIL:
      return "the residual function reported an unrecoverable failure (see the cause).";
    case IDA_REP_RES_ERR:
      return "the residual kept failing (non-finite state): the solution has blown up.";
    case IDA_FIRST_RES_FAIL:
      return "the residual failed at the very first call: the initial state is not finite.";
    default:
      return "see IDA's message above.";
  }
}

int residual_trampoline(realtype t, N_Vector y, N_Vector yp, N_Vector r, void* user) {
  auto* system = static_cast<DaeSystem*>(user);
  return system->residual(t, N_VGetArrayPointer(y), N_VGetArrayPointer(yp), N_VGetArrayPointer(r));
}

void error_handler(int, const char* module, const char* function, char* msg, void* user) {
  auto* text = static_cast<std::string*>(user);
  *text = std::string(module) + "/" + function + ": " + msg;
}

void check(int flag, const char* call) {
  if (flag < 0) {
    throw std::runtime_error(std::string("SUNDIALS setup call ") + call + " failed with " +
                             IDAGetReturnFlagName(flag));
  }
}

}  // namespace

struct IdaIntegrator::Impl {
  std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter> ctx;
  VectorPtr y, yp, id, atol;
  std::unique_ptr<_generic_SUNMatrix, MatrixDeleter> matrix;
  std::unique_ptr<_generic_SUNLinearSolver, SolverDeleter> solver;
  std::unique_ptr<void, IdaDeleter> mem;
  std::string last_message;  // from IDA's error handler
};

IdaIntegrator::IdaIntegrator(DaeSystem& system, const IntegratorOptions& options)
    : impl_(std::make_unique<Impl>()), system_(system), options_(options) {
  if (!(options.rtol > 0.0))
    throw std::invalid_argument("IDA rtol must be > 0");
  if (options.max_order < 1 || options.max_order > 5) {
    throw std::invalid_argument("IDA max_order must be in 1..5");
  }
  if (options.max_steps < 1)
    throw std::invalid_argument("IDA max_steps must be >= 1");
  SUNContext ctx = nullptr;
  if (SUNContext_Create(nullptr, &ctx) != 0)
    throw std::runtime_error("SUNContext_Create failed");
  impl_->ctx.reset(ctx);
  const sunindextype n = system.size();
  impl_->y.reset(N_VNew_Serial(n, ctx));
  impl_->yp.reset(N_VNew_Serial(n, ctx));
  impl_->id.reset(N_VNew_Serial(n, ctx));
  impl_->atol.reset(N_VNew_Serial(n, ctx));
  if (!impl_->y || !impl_->yp || !impl_->id || !impl_->atol) {
    throw std::runtime_error("could not allocate IDA vectors");
  }
  N_VConst(0.0, impl_->y.get());
  N_VConst(0.0, impl_->yp.get());
  system.differential_ids(N_VGetArrayPointer(impl_->id.get()));
  system.absolute_tolerances(N_VGetArrayPointer(impl_->atol.get()));
  int upper = 0, lower = 0;
  system.bandwidths(&upper, &lower);
  upper = std::min<int>(upper, static_cast<int>(n) - 1);
  lower = std::min<int>(lower, static_cast<int>(n) - 1);
  impl_->matrix.reset(SUNBandMatrix(n, upper, lower, ctx));
  impl_->solver.reset(SUNLinSol_Band(impl_->y.get(), impl_->matrix.get(), ctx));
  if (!impl_->matrix || !impl_->solver)
    throw std::runtime_error("could not allocate band solver");
  impl_->mem.reset(IDACreate(ctx));
  if (!impl_->mem)
    throw std::runtime_error("IDACreate failed");
}

IdaIntegrator::~IdaIntegrator() = default;

void IdaIntegrator::initialize(double t0, const std::vector<double>& y,
                               const std::vector<double>& yp, double initial_step) {
  const auto n = static_cast<std::size_t>(system_.size());
  if (y.size() != n || yp.size() != n)
    throw std::invalid_argument("IDA initial vector size");
  std::copy(y.begin(), y.end(), N_VGetArrayPointer(impl_->y.get()));
  std::copy(yp.begin(), yp.end(), N_VGetArrayPointer(impl_->yp.get()));
  void* mem = impl_->mem.get();
  if (!initialized_) {
    check(IDAInit(mem, residual_trampoline, t0, impl_->y.get(), impl_->yp.get()), "IDAInit");
    check(IDASetUserData(mem, &system_), "IDASetUserData");
    check(IDASetErrHandlerFn(mem, error_handler, &impl_->last_message), "IDASetErrHandlerFn");
    check(IDASVtolerances(mem, options_.rtol, impl_->atol.get()), "IDASVtolerances");
    check(IDASetLinearSolver(mem, impl_->solver.get(), impl_->matrix.get()), "IDASetLinearSolver");
    check(IDASetId(mem, impl_->id.get()), "IDASetId");
    // Index-2 multipliers must not take part in the local error test.
    check(IDASetSuppressAlg(mem, SUNTRUE), "IDASetSuppressAlg");
    check(IDASetMaxOrd(mem, options_.max_order), "IDASetMaxOrd");
    // Keep the banded Jacobian while the BDF coefficient cj = alpha/h stays within a factor
    // 1.9 of the one it was built with (IDA's default 0.25 rebuilt it on nearly every step of
    // a coupling-sized advance; IDA rescales the Newton correction for the cj change).
    // Measured on bench_chain_advance (N = 10, 40): 5x fewer Jacobians, 2-3x faster.
    check(IDASetDeltaCjLSetup(mem, kJacobianCjTolerance), "IDASetDeltaCjLSetup");
    if (options_.max_step > 0.0)
      check(IDASetMaxStep(mem, options_.max_step), "IDASetMaxStep");
    initialized_ = true;
  } else {
    before_restart_ = stats();
    check(IDAReInit(mem, t0, impl_->y.get(), impl_->yp.get()), "IDAReInit");
  }
  check(IDASetInitStep(mem, initial_step > 0.0 ? initial_step : system_.initial_step_hint()),
        "IDASetInitStep");
  time_ = t0;
}

void IdaIntegrator::advance_to(double t) {
  if (!initialized_)
    throw std::logic_error("IdaIntegrator::advance_to before initialize");
  if (t <= time_)
    return;
  void* mem = impl_->mem.get();
  check(IDASetStopTime(mem, t), "IDASetStopTime");
  realtype reached = time_;
  impl_->last_message.clear();
  // One step at a time: IDA clips the step that would pass the stop time but never stretches
  // the one before it, which can leave a sliver of a step, and the index-2 Newton matrix is
  // conditioned like 1/h^2. When the remainder lies between one and two steps, a step cap
  // splits it into two equal halves instead.
  int flag = IDA_SUCCESS;
  bool capped = false;
  long steps = 0;
  while (true) {
    if (++steps > options_.max_steps) {
      flag = IDA_TOO_MUCH_WORK;
      IDAGetCurrentTime(mem, &reached);
      impl_->last_message =
          "more than " + std::to_string(options_.max_steps) + " internal steps in one advance";
      break;
    }
    realtype h = 0.0, tn = 0.0;
    IDAGetCurrentStep(mem, &h);
    IDAGetCurrentTime(mem, &tn);
    const double remaining = t - tn;
    if (h > 0.0 && remaining > h && remaining < 2.0 * h) {
      IDASetMaxStep(mem, 0.5 * remaining * (1.0 + 1e-12));
      capped = true;
    } else if (capped) {
      IDASetMaxStep(mem, options_.max_step);  // 0 restores "no limit"
      capped = false;
    }
    flag = IDASolve(mem, t, &reached, impl_->y.get(), impl_->yp.get(), IDA_ONE_STEP);
    if (flag < 0 || flag == IDA_TSTOP_RETURN || reached >= t)
      break;
  }
  if (capped)
    IDASetMaxStep(mem, options_.max_step);
  if (flag < 0) {
    std::ostringstream msg;
    realtype h = 0.0;
    IDAGetCurrentStep(mem, &h);
    msg << "IDA failed at t = " << reached << " s while advancing from " << time_ << " s to " << t
        << " s: " << IDAGetReturnFlagName(flag) << " (step size " << h << " s). ";
    if (!impl_->last_message.empty()) {
      std::string said = impl_->last_message;
      while (!said.empty() && (said.back() == '.' || said.back() == ' '))
        said.pop_back();
      msg << "IDA says: " << said << ". ";
    }
    const std::string reason = system_.failure_reason();
    if (!reason.empty())
      msg << "Cause: " << reason << ". ";
    if (flag == IDA_ERR_FAIL || flag == IDA_CONV_FAIL || flag == IDA_TOO_MUCH_WORK) {
      // Where: the differential component with the largest weighted local error estimate.
      VectorPtr ele(N_VClone(impl_->y.get())), ewt(N_VClone(impl_->y.get()));
      if (IDAGetEstLocalErrors(mem, ele.get()) == IDA_SUCCESS &&
          IDAGetErrWeights(mem, ewt.get()) == IDA_SUCCESS) {
        const double* e = N_VGetArrayPointer(ele.get());
        const double* w = N_VGetArrayPointer(ewt.get());
        const double* idv = N_VGetArrayPointer(impl_->id.get());
        int worst = -1;
        double worst_value = 0.0;
        for (int i = 0; i < system_.size(); ++i) {
          const double v = std::abs(e[i] * w[i]) * idv[i];
          if (std::isnan(v)) {
            worst = i;
            break;
          }
          if (v > worst_value) {
            worst_value = v;
            worst = i;
          }
        }
        if (worst >= 0)
          msg << "Largest local error: " << system_.describe_component(worst) << ". ";
      }
    }
    msg << "What to try: " << advice_for(flag);
    time_ = reached;
    throw IntegrationError(msg.str(), reached, flag);
  }
  time_ = reached;
}

const double* IdaIntegrator::y() const {
  return N_VGetArrayPointer(impl_->y.get());
}
const double* IdaIntegrator::yp() const {
  return N_VGetArrayPointer(impl_->yp.get());
}

IntegratorStats IdaIntegrator::stats() const {
  IntegratorStats s;
  if (!initialized_)
    return s;
  void* mem = impl_->mem.get();
  IDAGetNumSteps(mem, &s.steps);
  IDAGetNumResEvals(mem, &s.residual_evals);
  long lin_res = 0;
  IDAGetNumLinResEvals(mem, &lin_res);
  s.residual_evals += lin_res;
  IDAGetNumJacEvals(mem, &s.jacobian_evals);
  IDAGetNumNonlinSolvIters(mem, &s.newton_iterations);
  IDAGetNumErrTestFails(mem, &s.error_test_failures);
  IDAGetNumNonlinSolvConvFails(mem, &s.convergence_failures);
  IDAGetLastStep(mem, &s.last_step);
  IDAGetLastOrder(mem, &s.last_order);
  const IntegratorStats& b = before_restart_;
  s.steps += b.steps;
  s.residual_evals += b.residual_evals;
  s.jacobian_evals += b.jacobian_evals;
  s.newton_iterations += b.newton_iterations;
  s.error_test_failures += b.error_test_failures;
  s.convergence_failures += b.convergence_failures;
  return s;
}

}  // namespace kelp::mb
