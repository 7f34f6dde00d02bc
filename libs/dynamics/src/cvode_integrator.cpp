#include "vdt/dynamics/cvode_integrator.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <type_traits>

#include "fast_serial_ops.hpp"
#include "vdt/dynamics/errors.hpp"

namespace vdt::dynamics {
namespace {

constexpr double kFarStopTime = 1e9;  // s beyond the target: "no stop time"

struct ContextDeleter {
  void operator()(SUNContext c) const { SUNContext_Free(&c); }
};
struct VectorDeleter {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
struct CvodeMemDeleter {
  void operator()(void* m) const { CVodeFree(&m); }
};
struct NonlinearSolverDeleter {
  void operator()(SUNNonlinearSolver s) const { SUNNonlinSolFree(s); }
};
struct LinearSolverDeleter {
  void operator()(SUNLinearSolver s) const { SUNLinSolFree(s); }
};
struct MatrixDeleter {
  void operator()(SUNMatrix m) const { SUNMatDestroy(m); }
};

void copy_into(N_Vector v, const Eigen::VectorXd& x) {
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(v), x.size()) = x;
}

}  // namespace

// Members are destroyed in reverse order: the CVODE memory first, then the solvers and vectors it
// referenced, and the context that everything was created in last.
struct CvodeIntegrator::Sundials {
  std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter> context;
  std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter> y;
  std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter> abstol;
  std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter> matrix;
  std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, LinearSolverDeleter> linear;
  std::unique_ptr<std::remove_pointer_t<SUNNonlinearSolver>, NonlinearSolverDeleter> nonlinear;
  std::unique_ptr<void, CvodeMemDeleter> cvode;
};

struct CvodeCallbacks {
  static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) {
    auto* self = static_cast<CvodeIntegrator*>(user_data);
    try {
      self->f_(t, ConstStateView(N_VGetArrayPointer(y), self->n_),
               StateView(N_VGetArrayPointer(ydot), self->n_));
    } catch (...) {
      // Exceptions must not cross the C library; advance_to() rethrows after CVODE returns.
      self->callback_error_ = std::current_exception();
      return -1;
    }
    return 0;
  }
  static void error(int /*code*/, const char* module, const char* function, char* msg, void* user_data) {
    auto* self = static_cast<CvodeIntegrator*>(user_data);
    self->last_message_ = std::string(module) + "::" + function + ": " + msg;
  }
};

CvodeIntegrator::CvodeIntegrator(Derivative f, double t0, const Eigen::VectorXd& x0, CvodeOptions options)
    : f_(std::move(f)),
      n_(x0.size()),
      t_(t0),
      options_(std::move(options)),
      s_(std::make_unique<Sundials>()) {
  constexpr const char* kWhere = "CvodeIntegrator";
  require(static_cast<bool>(f_), kWhere, "derivative callback", 0.0, "must not be empty");
  require(n_ > 0, kWhere, "state size", static_cast<double>(n_), "must be > 0");
  require(x0.allFinite(), kWhere, "initial state norm", x0.norm(), "must be finite");
  require(std::isfinite(t0), kWhere, "t0 [s]", t0, "must be finite");
  require(options_.relative_tolerance > 0.0, kWhere, "relative_tolerance", options_.relative_tolerance,
          "must be > 0");
  require(options_.absolute_tolerance > 0.0, kWhere, "absolute_tolerance", options_.absolute_tolerance,
          "must be > 0");
  require(options_.absolute_tolerances.size() == 0 || options_.absolute_tolerances.size() == n_, kWhere,
          "absolute_tolerances size", static_cast<double>(options_.absolute_tolerances.size()),
          "must be empty or equal the state size");
  require(options_.absolute_tolerances.size() == 0 || options_.absolute_tolerances.minCoeff() > 0.0, kWhere,
          "smallest absolute_tolerances entry",
          options_.absolute_tolerances.size() ? options_.absolute_tolerances.minCoeff() : 0.0, "must be > 0");
  require(options_.max_step >= 0.0, kWhere, "max_step [s]", options_.max_step, "must be >= 0");
  require(options_.initial_step >= 0.0, kWhere, "initial_step [s]", options_.initial_step, "must be >= 0");
  require(options_.max_steps_per_call > 0, kWhere, "max_steps_per_call",
          static_cast<double>(options_.max_steps_per_call), "must be > 0");
  require(options_.max_order >= 0, kWhere, "max_order", options_.max_order, "must be >= 0");

  SUNContext ctx = nullptr;
  if (SUNContext_Create(nullptr, &ctx) != 0 || ctx == nullptr)
    throw IntegratorError("CvodeIntegrator: SUNContext_Create failed");
  s_->context.reset(ctx);

  s_->y.reset(N_VNew_Serial(static_cast<sunindextype>(n_), ctx));
  if (!s_->y) throw IntegratorError("CvodeIntegrator: N_VNew_Serial failed");
  // Fused vector operations cut the number of N_Vector calls per step; for a 13-state body the
  // per-call overhead, not the arithmetic, dominates CVODE's cost.
  check(N_VEnableFusedOps_Serial(s_->y.get(), SUNTRUE), "N_VEnableFusedOps_Serial");
  // Before anything clones y: every vector CVODE and the nonlinear solver make inherits the table.
  detail::install_fast_serial_ops(s_->y.get());
  copy_into(s_->y.get(), x0);

  const bool adams = options_.method == CvodeMethod::kAdamsFixedPoint;
  s_->cvode.reset(CVodeCreate(adams ? CV_ADAMS : CV_BDF, ctx));
  if (!s_->cvode) throw IntegratorError("CvodeIntegrator: CVodeCreate failed");
  void* mem = s_->cvode.get();
  check(CVodeSetErrHandlerFn(mem, &CvodeCallbacks::error, this), "CVodeSetErrHandlerFn");
  check(CVodeInit(mem, &CvodeCallbacks::rhs, t0, s_->y.get()), "CVodeInit");
  check(CVodeSetUserData(mem, this), "CVodeSetUserData");

  if (options_.absolute_tolerances.size() == n_) {
    s_->abstol.reset(N_VNew_Serial(static_cast<sunindextype>(n_), ctx));
    if (!s_->abstol) throw IntegratorError("CvodeIntegrator: N_VNew_Serial (abstol) failed");
    copy_into(s_->abstol.get(), options_.absolute_tolerances);
    check(CVodeSVtolerances(mem, options_.relative_tolerance, s_->abstol.get()), "CVodeSVtolerances");
  } else {
    check(CVodeSStolerances(mem, options_.relative_tolerance, options_.absolute_tolerance),
          "CVodeSStolerances");
  }

  if (adams) {
    s_->nonlinear.reset(SUNNonlinSol_FixedPoint(s_->y.get(), 0, ctx));
    if (!s_->nonlinear) throw IntegratorError("CvodeIntegrator: SUNNonlinSol_FixedPoint failed");
    check(CVodeSetNonlinearSolver(mem, s_->nonlinear.get()), "CVodeSetNonlinearSolver");
  } else {
    s_->matrix.reset(SUNDenseMatrix(static_cast<sunindextype>(n_), static_cast<sunindextype>(n_), ctx));
    if (!s_->matrix) throw IntegratorError("CvodeIntegrator: SUNDenseMatrix failed");
    s_->linear.reset(SUNLinSol_Dense(s_->y.get(), s_->matrix.get(), ctx));
    if (!s_->linear) throw IntegratorError("CvodeIntegrator: SUNLinSol_Dense failed");
    check(CVodeSetLinearSolver(mem, s_->linear.get(), s_->matrix.get()), "CVodeSetLinearSolver");
  }
  check(CVodeSetMaxStep(mem, options_.max_step), "CVodeSetMaxStep");
  check(CVodeSetInitStep(mem, options_.initial_step), "CVodeSetInitStep");
  check(CVodeSetMaxNumSteps(mem, options_.max_steps_per_call), "CVodeSetMaxNumSteps");
  if (options_.max_order > 0) check(CVodeSetMaxOrd(mem, options_.max_order), "CVodeSetMaxOrd");
}

CvodeIntegrator::~CvodeIntegrator() = default;

void CvodeIntegrator::check(int flag, const char* function) {
  if (flag >= 0) return;
  if (callback_error_) {
    auto error = callback_error_;
    callback_error_ = nullptr;
    std::rethrow_exception(error);
  }
  // CVodeGetReturnFlagName hands back a malloc'd string.
  const std::unique_ptr<char, decltype(&std::free)> name(CVodeGetReturnFlagName(flag), &std::free);
  throw IntegratorError("CvodeIntegrator: " + std::string(function) + " failed with flag " +
                        std::to_string(flag) + " (" + (name ? name.get() : "?") + ") at t = " +
                        std::to_string(t_) + (last_message_.empty() ? std::string() : ": " + last_message_));
}

void CvodeIntegrator::advance_to(double t) {
  require(std::isfinite(t) && t >= t_, "CvodeIntegrator::advance_to", "t [s]", t,
          "must be finite and >= the current time");
  if (t == t_) return;
  void* mem = s_->cvode.get();
  // SUNDIALS 6.4 has no CVodeClearStopTime and a stop time it has not yet returned at stays armed; without
  // stop times a far one replaces any earlier one, so CVODE never halts short of t.
  check(CVodeSetStopTime(mem, options_.stop_at_target ? t : t + kFarStopTime), "CVodeSetStopTime");
  double reached = t_;
  int flag = CV_SUCCESS;
  do {
    // A CV_TSTOP_RETURN short of t (a stop time left from an earlier call) just means: go on.
    flag = CVode(mem, t, s_->y.get(), &reached, CV_NORMAL);
    check(flag, "CVode");
  } while (flag == CV_TSTOP_RETURN && reached < t - 1e-12 * std::max(1.0, std::fabs(t)));
  // CVODE returns at t up to rounding; snap so callers can compare times exactly.
  t_ = t;
}

void CvodeIntegrator::set_max_step(double max_step) {
  require(std::isfinite(max_step) && max_step >= 0.0, "CvodeIntegrator::set_max_step", "max_step [s]",
          max_step, "must be finite and >= 0");
  check(CVodeSetMaxStep(s_->cvode.get(), max_step), "CVodeSetMaxStep");
  options_.max_step = max_step;
  // CVODE only applies the limit when it next changes the step size, and it ignores small changes;
  // restarting from the current output makes the new limit hold from now on.
  restart(t_);
}

void CvodeIntegrator::set_stop_at_target(bool stop) {
  options_.stop_at_target = stop;
}

bool CvodeIntegrator::solver_ahead() const {
  double tcur = t_;
  if (CVodeGetCurrentTime(s_->cvode.get(), &tcur) != CV_SUCCESS) return false;
  return tcur > t_;
}

void CvodeIntegrator::restart_at_current_time() {
  restart(t_);
}

void CvodeIntegrator::reinit(const Eigen::VectorXd& x) {
  reinit(t_, x);
}

void CvodeIntegrator::reinit(double t, const Eigen::VectorXd& x) {
  require(x.size() == n_, "CvodeIntegrator::reinit", "state size", static_cast<double>(x.size()),
          "must equal the size fixed at construction");
  require(x.allFinite(), "CvodeIntegrator::reinit", "state norm", x.norm(), "must be finite");
  require(std::isfinite(t), "CvodeIntegrator::reinit", "t [s]", t, "must be finite");
  copy_into(s_->y.get(), x);
  restart(t);
}

void CvodeIntegrator::restart(double t) {
  // CVodeReInit zeroes CVODE's counters; keep the totals since construction.
  const CvodeStats now = stats();
  carried_steps_ = now.steps;
  carried_rhs_ = now.rhs_evaluations;
  carried_error_test_failures_ = now.error_test_failures;
  carried_convergence_failures_ = now.nonlinear_convergence_failures;
  check(CVodeReInit(s_->cvode.get(), t, s_->y.get()), "CVodeReInit");
  t_ = t;
}

ConstStateView CvodeIntegrator::state() const {
  return ConstStateView(N_VGetArrayPointer(s_->y.get()), n_);
}

long CvodeIntegrator::rhs_evaluations() const {
  return stats().rhs_evaluations;
}

CvodeStats CvodeIntegrator::stats() const {
  CvodeStats st;
  void* mem = s_->cvode.get();
  long v = 0;
  if (CVodeGetNumSteps(mem, &v) == CV_SUCCESS) st.steps = carried_steps_ + v;
  if (CVodeGetNumRhsEvals(mem, &v) == CV_SUCCESS) st.rhs_evaluations = carried_rhs_ + v;
  if (CVodeGetNumErrTestFails(mem, &v) == CV_SUCCESS)
    st.error_test_failures = carried_error_test_failures_ + v;
  if (CVodeGetNumNonlinSolvConvFails(mem, &v) == CV_SUCCESS)
    st.nonlinear_convergence_failures = carried_convergence_failures_ + v;
  int order = 0;
  if (CVodeGetLastOrder(mem, &order) == CV_SUCCESS) st.last_order = order;
  double h = 0.0;
  if (CVodeGetLastStep(mem, &h) == CV_SUCCESS) st.last_step = h;
  return st;
}

}  // namespace vdt::dynamics
