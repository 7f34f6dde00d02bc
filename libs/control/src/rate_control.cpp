#include "vdt/control/rate_control.hpp"

#include <algorithm>

#include "vdt/control/control_math.hpp"
#include "vdt/control/param_table.hpp"

namespace vdt::control {

const ParamSet<AxisGains>& AxisGains::table() {
  using P = AxisGains;
  using units::si;
  static const ParamSet<P> set{
      "",
      "",
      {
          {"p", &P::p, si("1/(rad/s)"), 0.0, 50.0, "rate error to normalised torque"},
          {"i", &P::i, si("1/rad"), 0.0, 50.0, "integral of the rate error"},
          {"d", &P::d, si("1/(rad/s^2)"), 0.0, 5.0, "on the filtered angular acceleration"},
          {"ff", &P::ff, si("1/(rad/s)"), 0.0, 50.0, "rate setpoint feed-forward"},
          {"integral_limit", &P::integral_limit, si("-"), 0.0, 1.0,
           "limit of |integral| (normalised torque)"},
      }};
  return set;
}

const ParamSet<RateControlParams>& RateControlParams::table() {
  using P = RateControlParams;
  using units::si;
  static const ParamSet<P> set{
      "",
      "Body-rate PID; normalised torque 1 = torque_scale_nm on that axis.",
      {
          {"torque_scale_nm", &P::torque_scale_nm, si("N m"), 1e-3, 1e3,
           "torque of normalised torque 1 (roll, pitch, yaw)"},
          {"derivative_cutoff_hz", &P::derivative_cutoff_hz, si("Hz"), 0.0, 500.0,
           "low-pass on the angular acceleration used by D"},
      },
      {},
      {},
      {section("roll", &P::roll, &AxisGains::table), section("pitch", &P::pitch, &AxisGains::table),
       section("yaw", &P::yaw, &AxisGains::table)}};
  return set;
}

void RateControlParams::validate(const std::string& prefix) const {
  check_params(table(), *this, prefix);
}

RateControl::RateControl(const RateControlParams& p, const std::string& prefix) : p_(p) { p_.validate(prefix); }

void RateControl::reset() {
  integral_.setZero();
  rate_dot_.setZero();
  has_last_ = false;
}

Eigen::Vector3d RateControl::update(const Eigen::Vector3d& rate_sp, const Eigen::Vector3d& rate, double dt,
                                    const AxisSaturation& sat, bool integrate) {
  if (has_last_ && dt > 0.0) {
    rate_dot_ += lowpass_alpha(dt, p_.derivative_cutoff_hz) * ((rate - last_rate_) / dt - rate_dot_);
  }
  last_rate_ = rate;
  has_last_ = true;
  const AxisGains* g[3] = {&p_.roll, &p_.pitch, &p_.yaw};
  const Eigen::Vector3d e = rate_sp - rate;
  Eigen::Vector3d out;
  for (int k = 0; k < 3; ++k) {
    out[k] = g[k]->p * e[k] + integral_[k] - g[k]->d * rate_dot_[k] + g[k]->ff * rate_sp[k];
    if (!integrate) continue;
    double ek = e[k];
    if ((sat.positive[static_cast<std::size_t>(k)] && ek > 0.0) ||
        (sat.negative[static_cast<std::size_t>(k)] && ek < 0.0)) {
      ek = 0.0;
    }
    // PX4 attenuates the integration for large errors: fast manoeuvres should not wind it up.
    const double r = ek / 6.981317007977318;  // 400 deg/s
    const double attenuation = std::max(0.0, 1.0 - r * r);
    integral_[k] = std::clamp(integral_[k] + g[k]->i * ek * attenuation * dt, -g[k]->integral_limit,
                              g[k]->integral_limit);
  }
  return out;
}

}  // namespace vdt::control
