#pragma once

#include <Eigen/Core>
#include <functional>

namespace vdt::dynamics {

// Views handed to the derivative callback: they alias the integrator's own buffers, so a callback
// that neither allocates nor copies keeps the whole step allocation-free.
using ConstStateView = Eigen::Map<const Eigen::VectorXd>;
using StateView = Eigen::Map<Eigen::VectorXd>;

// x_dot = f(t, x). The callback must write every element of xdot. The size N is fixed when the
// integrator is built, so vehicle models can append actuator, motor and battery states after the
// 13 rigid-body states. Inputs that change between advance_to() calls (commands, contact anchors)
// are held constant by the caller over each call (zero-order hold).
using Derivative = std::function<void(double t, ConstStateView x, StateView xdot)>;

// Common interface of CvodeIntegrator and Rk4Integrator.
class Integrator {
 public:
  virtual ~Integrator() = default;
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  // Integrates from time() to t exactly (never past it, so a changed input takes effect at t).
  // t < time() throws InvalidParameter; t == time() does nothing.
  virtual void advance_to(double t) = 0;
  // Restarts from a new state at the current time (after a discontinuity: touchdown, re-anchoring).
  virtual void reinit(const Eigen::VectorXd& x) = 0;
  // Restarts from a new state and time.
  virtual void reinit(double t, const Eigen::VectorXd& x) = 0;

  virtual double time() const = 0;
  virtual ConstStateView state() const = 0;
  virtual Eigen::Index size() const = 0;
  // Right-hand-side evaluations since construction (for benchmarks and cost estimates).
  virtual long rhs_evaluations() const = 0;

 protected:
  Integrator() = default;
};

}  // namespace vdt::dynamics
