#pragma once

#include <Eigen/Core>

#include "vdt/dynamics/integrator.hpp"

namespace vdt::dynamics {

// Classic fixed-step fourth-order Runge-Kutta. advance_to(t) takes whole steps of `step` and one
// shorter final step when t is not on the grid, so it lands on t exactly like CvodeIntegrator.
class Rk4Integrator final : public Integrator {
 public:
  Rk4Integrator(Derivative f, double t0, const Eigen::VectorXd& x0, double step);

  void advance_to(double t) override;
  void reinit(const Eigen::VectorXd& x) override;
  void reinit(double t, const Eigen::VectorXd& x) override;

  double time() const override { return t_; }
  ConstStateView state() const override { return ConstStateView(x_.data(), x_.size()); }
  Eigen::Index size() const override { return x_.size(); }
  long rhs_evaluations() const override { return rhs_evaluations_; }
  double step() const { return h_; }

 private:
  void single_step(double h);

  Derivative f_;
  double t_;
  double h_;
  Eigen::VectorXd x_, k1_, k2_, k3_, k4_, tmp_;
  long rhs_evaluations_ = 0;
};

}  // namespace vdt::dynamics
