#pragma once

#include <Eigen/Core>
#include <exception>
#include <memory>
#include <string>

#include "vdt/dynamics/integrator.hpp"

namespace vdt::dynamics {

enum class CvodeMethod {
  kAdamsFixedPoint,  // Adams-Moulton with functional iteration: no Jacobian, cheapest for non-stiff
  kBdfNewtonDense,   // BDF with Newton and a dense difference-quotient Jacobian: for stiff models
};

struct CvodeOptions {
  CvodeMethod method = CvodeMethod::kAdamsFixedPoint;
  double relative_tolerance = 1e-6;
  // Scalar absolute tolerance, used unless absolute_tolerances has one entry per state.
  double absolute_tolerance = 1e-8;
  Eigen::VectorXd absolute_tolerances;
  // Largest internal step [s]; 0 lets CVODE choose. 10 ms keeps ground-contact modes (<= 40 rad/s)
  // inside the explicit stability region of the Adams corrector.
  double max_step = 0.01;
  double initial_step = 0.0;  // 0: CVODE's own estimate
  long max_steps_per_call = 100000;
  int max_order = 0;  // 0: CVODE default (12 Adams, 5 BDF)
  // true: each advance_to(t) makes t CVODE's stop time, so no step crosses t and an input changed
  // at t is never seen earlier. false: CVODE steps past t and interpolates back, which is much
  // cheaper when frames are shorter than the natural step (1 ms frames, 10 ms steps) but lets the
  // step that straddles t use the old inputs slightly beyond t.
  bool stop_at_target = true;
};

// Totals since construction (kept across reinit()).
struct CvodeStats {
  long steps = 0;
  long rhs_evaluations = 0;
  long error_test_failures = 0;
  long nonlinear_convergence_failures = 0;
  int last_order = 0;
  double last_step = 0.0;
};

// SUNDIALS CVODE 6.4 on a serial N_Vector, owning its SUNContext, CVODE memory, vectors and solvers
// (released in reverse order by the destructor). By default every advance_to(t) sets t as CVODE's
// stop time, so the solver keeps its step size and history across calls but never integrates past t.
class CvodeIntegrator final : public Integrator {
 public:
  CvodeIntegrator(Derivative f, double t0, const Eigen::VectorXd& x0, CvodeOptions options = {});
  ~CvodeIntegrator() override;

  void advance_to(double t) override;
  void reinit(const Eigen::VectorXd& x) override;
  void reinit(double t, const Eigen::VectorXd& x) override;

  double time() const override { return t_; }
  ConstStateView state() const override;
  Eigen::Index size() const override { return n_; }
  long rhs_evaluations() const override;

  // Changes the largest internal step (e.g. small on the ground for stiff contact, larger in flight)
  // and restarts the solver from the current state, as reinit() does, so the limit holds at once.
  void set_max_step(double max_step);

  // Per call: whether the next advance_to(t) makes t a stop time (CvodeOptions::stop_at_target).
  void set_stop_at_target(bool stop);
  // True when CVODE's internal time has run past time() (the last call interpolated back to its target).
  bool solver_ahead() const;
  // Discards the solver history and restarts from the current output state at time(), as reinit() does but
  // without copying a state in: what a caller does when the held inputs change after a call that stepped
  // past its target, so that the change takes effect exactly at time().
  void restart_at_current_time();

  CvodeStats stats() const;
  const CvodeOptions& options() const { return options_; }

 private:
  struct Sundials;  // RAII handles; the SUNDIALS headers stay out of this header.

  friend struct CvodeCallbacks;  // C callbacks reach f_ and the error slots through this.
  void check(int flag, const char* function);
  void restart(double t);  // CVodeReInit from the state in y, keeping the statistics totals

  Derivative f_;
  Eigen::Index n_;
  double t_;
  CvodeOptions options_;
  std::unique_ptr<Sundials> s_;
  long carried_steps_ = 0, carried_rhs_ = 0, carried_error_test_failures_ = 0,
       carried_convergence_failures_ = 0;
  std::exception_ptr callback_error_;
  std::string last_message_;
};

}  // namespace vdt::dynamics
