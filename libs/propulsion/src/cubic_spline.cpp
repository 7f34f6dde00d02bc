#include "vdt/propulsion/cubic_spline.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "validation.hpp"

namespace vdt::propulsion {

CubicSpline::CubicSpline(std::vector<double> x, std::vector<double> y, SplineEnd end, const std::string& name)
    : x_(std::move(x)) {
  const std::size_t n = x_.size();
  if (y.size() != n) {
    throw ParameterError(name + ".size", static_cast<double>(y.size()),
                         "value count differs from knot count " + std::to_string(n));
  }
  const std::size_t min_points = end == SplineEnd::kNotAKnot ? 4 : 3;
  if (n < min_points) {
    throw ParameterError(name + ".size", static_cast<double>(n),
                         "needs at least " + std::to_string(min_points) + " points for this end condition");
  }
  for (std::size_t i = 0; i < n; ++i) {
    detail::requireFinite(detail::indexed(name + ".x", i), x_[i]);
    detail::requireFinite(detail::indexed(name + ".y", i), y[i]);
    if (i > 0 && !(x_[i] > x_[i - 1])) {
      throw ParameterError(detail::indexed(name + ".x", i), x_[i], "knots must be strictly increasing");
    }
  }

  // Unknowns: second derivatives M_i. A dense solve is fine: tables are a handful of points and
  // this runs once at construction.
  std::vector<double> h(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) h[i] = x_[i + 1] - x_[i];
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
  const auto at = [](std::size_t i) { return static_cast<Eigen::Index>(i); };
  for (std::size_t i = 1; i + 1 < n; ++i) {
    A(at(i), at(i - 1)) = h[i - 1];
    A(at(i), at(i)) = 2.0 * (h[i - 1] + h[i]);
    A(at(i), at(i + 1)) = h[i];
    rhs(at(i)) = 6.0 * ((y[i + 1] - y[i]) / h[i] - (y[i] - y[i - 1]) / h[i - 1]);
  }
  if (end == SplineEnd::kNatural) {
    A(0, 0) = 1.0;
    A(at(n - 1), at(n - 1)) = 1.0;
  } else {
    // Equal third derivative on the first two segments: (M1 - M0)/h0 = (M2 - M1)/h1.
    A(0, 0) = -1.0 / h[0];
    A(0, 1) = 1.0 / h[0] + 1.0 / h[1];
    A(0, 2) = -1.0 / h[1];
    A(at(n - 1), at(n - 3)) = -1.0 / h[n - 3];
    A(at(n - 1), at(n - 2)) = 1.0 / h[n - 3] + 1.0 / h[n - 2];
    A(at(n - 1), at(n - 1)) = -1.0 / h[n - 2];
  }
  const Eigen::VectorXd M = A.fullPivLu().solve(rhs);

  a_.resize(n - 1);
  b_.resize(n - 1);
  c_.resize(n - 1);
  d_.resize(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    a_[i] = y[i];
    b_[i] = (y[i + 1] - y[i]) / h[i] - h[i] * (2.0 * M(at(i)) + M(at(i + 1))) / 6.0;
    c_[i] = M(at(i)) / 2.0;
    d_[i] = (M(at(i + 1)) - M(at(i))) / (6.0 * h[i]);
  }
}

std::size_t CubicSpline::segment(double x) const {
  // upper_bound over the interior knots keeps x == back() in the last segment.
  const auto it = std::upper_bound(x_.begin() + 1, x_.end() - 1, x);
  return static_cast<std::size_t>(it - (x_.begin() + 1));
}

double CubicSpline::value(double x) const {
  const std::size_t i = segment(x);
  const double t = x - x_[i];
  return a_[i] + t * (b_[i] + t * (c_[i] + t * d_[i]));
}

double CubicSpline::derivative(double x) const {
  const std::size_t i = segment(x);
  const double t = x - x_[i];
  return b_[i] + t * (2.0 * c_[i] + 3.0 * t * d_[i]);
}

double CubicSpline::secondDerivative(double x) const {
  const std::size_t i = segment(x);
  const double t = x - x_[i];
  return 2.0 * c_[i] + 6.0 * d_[i] * t;
}

double CubicSpline::maxDerivative() const {
  double best = -INFINITY;
  for (std::size_t i = 0; i < a_.size(); ++i) {
    const double h = x_[i + 1] - x_[i];
    const auto slope = [&](double t) { return b_[i] + t * (2.0 * c_[i] + 3.0 * t * d_[i]); };
    best = std::max({best, slope(0.0), slope(h)});
    // The derivative is a parabola in t; its vertex is the only interior extremum.
    if (d_[i] != 0.0) {
      const double tv = -c_[i] / (3.0 * d_[i]);
      if (tv > 0.0 && tv < h) best = std::max(best, slope(tv));
    }
  }
  return best;
}

}  // namespace vdt::propulsion
