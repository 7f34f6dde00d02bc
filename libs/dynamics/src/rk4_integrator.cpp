#include "vdt/dynamics/rk4_integrator.hpp"

#include <cmath>

#include "vdt/dynamics/errors.hpp"

namespace vdt::dynamics {

Rk4Integrator::Rk4Integrator(Derivative f, double t0, const Eigen::VectorXd& x0, double step)
    : f_(std::move(f)), t_(t0), h_(step), x_(x0) {
  constexpr const char* kWhere = "Rk4Integrator";
  require(static_cast<bool>(f_), kWhere, "derivative callback", 0.0, "must not be empty");
  require(x0.size() > 0, kWhere, "state size", static_cast<double>(x0.size()), "must be > 0");
  require(x0.allFinite(), kWhere, "initial state norm", x0.norm(), "must be finite");
  require(std::isfinite(t0), kWhere, "t0 [s]", t0, "must be finite");
  require(std::isfinite(step) && step > 0.0, kWhere, "step [s]", step, "must be finite and > 0");
  const Eigen::Index n = x0.size();
  k1_.resize(n);
  k2_.resize(n);
  k3_.resize(n);
  k4_.resize(n);
  tmp_.resize(n);
}

void Rk4Integrator::single_step(double h) {
  const Eigen::Index n = x_.size();
  f_(t_, ConstStateView(x_.data(), n), StateView(k1_.data(), n));
  tmp_ = x_ + 0.5 * h * k1_;
  f_(t_ + 0.5 * h, ConstStateView(tmp_.data(), n), StateView(k2_.data(), n));
  tmp_ = x_ + 0.5 * h * k2_;
  f_(t_ + 0.5 * h, ConstStateView(tmp_.data(), n), StateView(k3_.data(), n));
  tmp_ = x_ + h * k3_;
  f_(t_ + h, ConstStateView(tmp_.data(), n), StateView(k4_.data(), n));
  x_ += (h / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
  rhs_evaluations_ += 4;
}

void Rk4Integrator::advance_to(double t) {
  require(std::isfinite(t) && t >= t_, "Rk4Integrator::advance_to", "t [s]", t,
          "must be finite and >= the current time");
  // Counting steps from the start of the call keeps rounding from accumulating into the grid, and
  // a remainder below 1e-9 of a step is absorbed instead of producing a tiny step.
  const double t_start = t_;
  const double span = t - t_start;
  const auto whole = static_cast<long>(std::floor(span / h_ + 1e-9));
  for (long i = 0; i < whole; ++i) {
    single_step(h_);
    t_ = t_start + static_cast<double>(i + 1) * h_;
  }
  const double rest = t - t_;
  if (rest > 1e-9 * h_) single_step(rest);
  t_ = t;
  if (!x_.allFinite())
    throw IntegratorError("Rk4Integrator: state became non-finite before t = " + std::to_string(t) +
                          " s (step " + std::to_string(h_) + " s too large for the model?)");
}

void Rk4Integrator::reinit(const Eigen::VectorXd& x) {
  reinit(t_, x);
}

void Rk4Integrator::reinit(double t, const Eigen::VectorXd& x) {
  require(x.size() == x_.size(), "Rk4Integrator::reinit", "state size", static_cast<double>(x.size()),
          "must equal the size fixed at construction");
  require(x.allFinite(), "Rk4Integrator::reinit", "state norm", x.norm(), "must be finite");
  require(std::isfinite(t), "Rk4Integrator::reinit", "t [s]", t, "must be finite");
  x_ = x;
  t_ = t;
}

}  // namespace vdt::dynamics
