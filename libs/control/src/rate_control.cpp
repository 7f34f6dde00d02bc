#include "vdt/control/rate_control.hpp"

#include <algorithm>

#include "vdt/control/control_math.hpp"
#include "vdt/control/errors.hpp"

namespace vdt::control {

void RateControlParams::validate(const std::string& prefix) const {
  const char* names[3] = {"roll", "pitch", "yaw"};
  const AxisGains* axes[3] = {&roll, &pitch, &yaw};
  for (int k = 0; k < 3; ++k) {
    const std::string base = prefix + "." + names[k] + ".";
    require_in(base + "p", axes[k]->p, 0.0, 50.0);
    require_in(base + "i", axes[k]->i, 0.0, 50.0);
    require_in(base + "d", axes[k]->d, 0.0, 5.0);
    require_in(base + "ff", axes[k]->ff, 0.0, 50.0);
    require_in(base + "integral_limit", axes[k]->integral_limit, 0.0, 1.0);
    require_in(prefix + ".torque_scale_nm[" + std::to_string(k) + "]", torque_scale_nm[k], 1e-3, 1e3);
  }
  require_in(prefix + ".derivative_cutoff_hz", derivative_cutoff_hz, 0.0, 500.0);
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
