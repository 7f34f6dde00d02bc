#pragma once
// Full-throttle thrust of one propulsion unit against axial inflow, at the table's reference
// conditions (reference rotor speed, supply voltage and air density; see PropellerParams).

#include <vector>

#include "vdt/propulsion/cubic_spline.hpp"

namespace vdt::propulsion {

// Wind-tunnel table of the KP-2 unit (seed paper, Table "Wind Tunnel Test data").
struct ThrustTableParams {
  std::vector<double> inflow_mps{0.0, 5.0, 10.0, 15.0, 20.0};
  std::vector<double> max_thrust_n{67.3, 65.5, 60.9, 55.3, 48.8};
  // Natural by default: the not-a-knot spline of this table rises by ~0.012 N just above 0 m/s
  // (slope +0.068 N per m/s at the static point), which the monotonicity check rejects.
  SplineEnd spline_end = SplineEnd::kNatural;
};

class MaxThrustCurve {
 public:
  // zero_thrust_inflow_mps: inflow at which full-throttle thrust reaches zero (from the propeller's
  // zero-thrust advance ratio). Throws ParameterError if the table is not monotone non-increasing,
  // does not start at 0 m/s, or cannot be continued monotonically to zero at that inflow.
  MaxThrustCurve(const ThrustTableParams& table, double zero_thrust_inflow_mps);

  // Inflow < 0 (descent into the rotor's own wake, reverse flow): held at the static value.
  // Table range: the spline. Above: quadratic matching value and slope at the last point and
  // reaching zero at zeroThrustInflow(); beyond that, zero (windmilling drag is not a thrust).
  double thrust(double inflow_mps) const;
  double slope(double inflow_mps) const;

  double staticThrust() const { return static_thrust_; }
  double tableEnd() const { return spline_.back(); }
  double zeroThrustInflow() const { return zero_inflow_; }
  const CubicSpline& spline() const { return spline_; }

 private:
  CubicSpline spline_;
  double static_thrust_;
  double end_thrust_;
  double end_slope_;
  double extrapolation_curvature_;  // c in T_end + s (v - v_end) + c (v - v_end)^2
  double zero_inflow_;
};

}  // namespace vdt::propulsion
