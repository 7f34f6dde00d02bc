#include "vdt/propulsion/battery.hpp"

#include <algorithm>
#include <cmath>

#include "validation.hpp"

namespace vdt::propulsion {

void BatteryParams::validate() const {
  if (cells_in_series < 1) {
    throw ParameterError("battery.cells_in_series", cells_in_series, "must be >= 1");
  }
  if (packs_in_parallel < 1) {
    throw ParameterError("battery.packs_in_parallel", packs_in_parallel, "must be >= 1");
  }
  detail::requirePositive("battery.pack_capacity_ah", pack_capacity_ah);
  if (ocv_soc.size() != ocv_cell_v.size() || ocv_soc.size() < 2) {
    throw ParameterError(
        "battery.ocv_soc.size", static_cast<double>(ocv_soc.size()),
        "needs >= 2 points and as many as battery.ocv_cell_v (" + std::to_string(ocv_cell_v.size()) + ")");
  }
  if (ocv_soc.front() != 0.0) throw ParameterError("battery.ocv_soc[0]", ocv_soc.front(), "must be 0");
  if (ocv_soc.back() != 1.0) {
    throw ParameterError(detail::indexed("battery.ocv_soc", ocv_soc.size() - 1), ocv_soc.back(), "must be 1");
  }
  for (std::size_t i = 0; i < ocv_soc.size(); ++i) {
    detail::requireFinite(detail::indexed("battery.ocv_soc", i), ocv_soc[i]);
    detail::requirePositive(detail::indexed("battery.ocv_cell_v", i), ocv_cell_v[i]);
    if (i == 0) continue;
    if (!(ocv_soc[i] > ocv_soc[i - 1])) {
      throw ParameterError(detail::indexed("battery.ocv_soc", i), ocv_soc[i], "must be strictly increasing");
    }
    // A falling OCV would make SOC ambiguous from voltage and is not a LiPo.
    if (!(ocv_cell_v[i] > ocv_cell_v[i - 1])) {
      throw ParameterError(detail::indexed("battery.ocv_cell_v", i), ocv_cell_v[i],
                           "must be strictly increasing with SOC (table is non-monotonic)");
    }
  }
  detail::requireNonNegative("battery.cell_r0_ohm", cell_r0_ohm);
  detail::requireNonNegative("battery.cell_r1_ohm", cell_r1_ohm);
  detail::requirePositive("battery.rc_time_constant_s", rc_time_constant_s);
  detail::requireInRange("battery.cutoff_cell_v", cutoff_cell_v, ocv_cell_v.front(), ocv_cell_v.back(),
                         "must lie within the OCV table");
}

Battery::Battery(const BatteryParams& params) : params_(params) {
  params_.validate();
  const double s = params_.cells_in_series;
  const double p = params_.packs_in_parallel;
  capacity_ah_ = params_.pack_capacity_ah * p;
  r0_ = params_.cell_r0_ohm * s / p;
  r1_ = params_.cell_r1_ohm * s / p;
  // R1 = 0 leaves no RC branch; a finite C keeps the state equation well defined.
  c1_ = r1_ > 0.0 ? params_.rc_time_constant_s / r1_ : 1.0;
  cutoff_v_ = params_.cutoff_cell_v * s;
}

double Battery::openCircuitVoltage(double soc) const {
  const auto& xs = params_.ocv_soc;
  const auto& vs = params_.ocv_cell_v;
  const double cells = params_.cells_in_series;
  if (soc <= xs.front()) return vs.front() * cells;
  if (soc >= xs.back()) return vs.back() * cells;
  const auto it = std::upper_bound(xs.begin(), xs.end(), soc);
  const auto i = static_cast<std::size_t>(it - xs.begin()) - 1;
  const double f = (soc - xs[i]) / (xs[i + 1] - xs[i]);
  return (vs[i] + f * (vs[i + 1] - vs[i])) * cells;
}

BatteryOutput Battery::output(std::span<const double, kStates> x, double power_w) const {
  BatteryOutput o;
  o.open_circuit_v = openCircuitVoltage(x[kSoc]);
  const double e = o.open_circuit_v - x[kRcVoltage];
  if (!(e > 0.0)) {
    o.power_limited = power_w > 0.0;
  } else if (r0_ == 0.0) {
    o.terminal_v = e;
    o.current_a = power_w / e;
  } else {
    const double disc = e * e - 4.0 * r0_ * power_w;
    if (disc >= 0.0) {
      o.terminal_v = 0.5 * (e + std::sqrt(disc));
      o.current_a = power_w / o.terminal_v;  // not (e - V_t)/R0: that cancels badly at low power
    } else {
      // Beyond the maximum-power point E^2/(4 R0): deliver that maximum; the motors see E/2.
      o.terminal_v = 0.5 * e;
      o.current_a = 0.5 * e / r0_;
      o.power_limited = true;
    }
  }
  o.below_cutoff = o.terminal_v < cutoff_v_;
  return o;
}

void Battery::derivatives(std::span<const double, kStates> x, double current_a,
                          std::span<double, kStates> xdot) const {
  xdot[kSoc] = -current_a / (capacity_ah_ * 3600.0);
  xdot[kRcVoltage] = r1_ > 0.0 ? current_a / c1_ - x[kRcVoltage] / (r1_ * c1_) : -x[kRcVoltage];
}

}  // namespace vdt::propulsion
