#include "vdt/propulsion/thrust_curve.hpp"

#include "validation.hpp"

namespace vdt::propulsion {
namespace {

const ThrustTableParams& checked(const ThrustTableParams& t) {
  const std::string x = "thrust_table.inflow_mps";
  const std::string y = "thrust_table.max_thrust_n";
  if (t.inflow_mps.empty()) throw ParameterError(x + ".size", 0.0, "table is empty");
  // The static point anchors CT0 and the negative-inflow branch.
  if (t.inflow_mps.front() != 0.0) {
    throw ParameterError(detail::indexed(x, 0), t.inflow_mps.front(),
                         "first inflow must be 0 (static thrust)");
  }
  for (std::size_t i = 1; i < t.inflow_mps.size(); ++i) {
    detail::requireFinite(detail::indexed(x, i), t.inflow_mps[i]);
    if (!(t.inflow_mps[i] > t.inflow_mps[i - 1])) {
      throw ParameterError(detail::indexed(x, i), t.inflow_mps[i], "inflow must be strictly increasing");
    }
  }
  for (std::size_t i = 0; i < t.max_thrust_n.size(); ++i) {
    detail::requirePositive(detail::indexed(y, i), t.max_thrust_n[i]);
    if (i > 0 && t.max_thrust_n[i] > t.max_thrust_n[i - 1]) {
      throw ParameterError(detail::indexed(y, i), t.max_thrust_n[i],
                           "maximum thrust must not increase with inflow (table is non-monotonic)");
    }
  }
  return t;
}

}  // namespace

MaxThrustCurve::MaxThrustCurve(const ThrustTableParams& table, double zero_thrust_inflow_mps)
    : spline_(checked(table).inflow_mps, table.max_thrust_n, table.spline_end, "thrust_table"),
      static_thrust_(table.max_thrust_n.front()),
      end_thrust_(table.max_thrust_n.back()),
      end_slope_(spline_.derivative(spline_.back())),
      extrapolation_curvature_(0.0),
      zero_inflow_(zero_thrust_inflow_mps) {
  const double rise = spline_.maxDerivative();
  if (rise > 1e-12) {
    throw ParameterError("thrust_table.spline_end", static_cast<double>(static_cast<int>(table.spline_end)),
                         "the spline through the table rises between knots (max slope " +
                             std::to_string(rise) +
                             " N per m/s); use another end condition or check the table");
  }
  detail::requireFinite("propeller.zero_thrust_inflow_mps", zero_inflow_);
  const double span = zero_inflow_ - spline_.back();
  if (!(span > 0.0)) {
    throw ParameterError("propeller.zero_thrust_inflow_mps", zero_inflow_,
                         "must lie beyond the last table inflow " + std::to_string(spline_.back()) + " m/s");
  }
  // T(v_end + L) = 0 fixes the curvature; the quadratic is monotone on [v_end, v0] iff its slope
  // at v0 stays <= 0, i.e. end_slope >= -2 T_end / L.
  extrapolation_curvature_ = (-end_thrust_ - end_slope_ * span) / (span * span);
  if (end_slope_ < -2.0 * end_thrust_ / span) {
    throw ParameterError("propeller.zero_thrust_inflow_mps", zero_inflow_,
                         "the table's end slope " + std::to_string(end_slope_) +
                             " N per m/s would make the extrapolation turn upward before reaching zero");
  }
}

double MaxThrustCurve::thrust(double v) const {
  if (v <= 0.0) return static_thrust_;
  if (v <= spline_.back()) return spline_.value(v);
  if (v >= zero_inflow_) return 0.0;
  const double t = v - spline_.back();
  return end_thrust_ + t * (end_slope_ + t * extrapolation_curvature_);
}

double MaxThrustCurve::slope(double v) const {
  if (v <= 0.0) return 0.0;
  if (v <= spline_.back()) return spline_.derivative(v);
  if (v >= zero_inflow_) return 0.0;
  return end_slope_ + 2.0 * extrapolation_curvature_ * (v - spline_.back());
}

}  // namespace vdt::propulsion
