#pragma once
// Interpolating cubic spline on strictly increasing knots; evaluation is allocation-free.

#include <string>
#include <vector>

namespace vdt::propulsion {

enum class SplineEnd {
  kNatural,   // second derivative zero at both end knots
  kNotAKnot,  // third derivative continuous across the second and the second-to-last knot (MATLAB spline())
};

class CubicSpline {
 public:
  // Throws ParameterError naming `name` (e.g. "thrust_curve.inflow_mps[3]") on a bad table.
  CubicSpline(std::vector<double> x, std::vector<double> y, SplineEnd end, const std::string& name);

  // Outside [front, back] the end segment's cubic is continued; callers that need physical
  // extrapolation (the thrust curve) handle that range themselves.
  double value(double x) const;
  double derivative(double x) const;
  double secondDerivative(double x) const;

  double front() const { return x_.front(); }
  double back() const { return x_.back(); }
  const std::vector<double>& knots() const { return x_; }

  // Largest first derivative over [front, back] (found analytically per segment): lets a caller
  // verify that an interpolated table is monotone between its knots too.
  double maxDerivative() const;

 private:
  std::size_t segment(double x) const;

  std::vector<double> x_;
  // Segment i on [x_i, x_{i+1}]: y = a + b t + c t^2 + d t^3 with t = x - x_i.
  std::vector<double> a_, b_, c_, d_;
};

}  // namespace vdt::propulsion
