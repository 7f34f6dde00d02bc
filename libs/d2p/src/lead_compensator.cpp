#include "vdt/d2p/lead_compensator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vdt::d2p {

namespace {

constexpr double kLagStepS = 0.01;         // the response-lag search grid
constexpr double kSearchBeyondS = 0.3;     // lags are searched past max_lead_s, so a long one is seen as long
constexpr double kTwinHistoryS = 0.2;
constexpr double kAccelerationBaseS = 0.05;  // the twin acceleration is a difference over at least this
constexpr std::int64_t kMaxSetpointGapNs = 200'000'000;
constexpr std::size_t kMinPairs = 20;
// An estimate counts only if the lagged setpoints explain the aircraft's velocity: the residual RMS below this
// share of the velocity change seen in the window.
constexpr double kMaxResidualShare = 0.5;
constexpr double kSmoothing = 0.5;  // weight of a new estimate against the previous one

double seconds(std::int64_t ns) { return static_cast<double>(ns) * 1e-9; }
std::int64_t nanos(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

void require(bool ok, const std::string& what) {
  if (!ok) throw D2pError("lead." + what);
}

}  // namespace

std::string to_string(LeadMode m) {
  switch (m) {
    case LeadMode::off: return "off";
    case LeadMode::fixed: return "fixed";
    case LeadMode::adaptive: return "adaptive";
  }
  return "unknown";
}

void LeadConfig::validate() const {
  const auto finite = [](double x) { return std::isfinite(x); };
  require(mode == LeadMode::off || mode == LeadMode::fixed || mode == LeadMode::adaptive,
          "mode: must be off, fixed or adaptive");
  require(finite(max_lead_s) && max_lead_s > 0.0 && max_lead_s <= 2.0,
          "max_lead_s = " + std::to_string(max_lead_s) + ": must lie in (0, 2] s");
  require(finite(lead_s) && lead_s >= 0.0 && lead_s <= max_lead_s,
          "lead_s = " + std::to_string(lead_s) + ": must lie in [0, max_lead_s = " + std::to_string(max_lead_s) + "] s");
  require(finite(window_s) && window_s >= 1.0 && window_s <= 60.0,
          "window_s = " + std::to_string(window_s) + ": must lie in [1, 60] s");
  require(finite(min_excitation_mps) && min_excitation_mps > 0.0 && min_excitation_mps <= 20.0,
          "min_excitation_mps = " + std::to_string(min_excitation_mps) + ": must lie in (0, 20] m/s");
  require(finite(max_acceleration_mps2) && max_acceleration_mps2 >= 0.0 && max_acceleration_mps2 <= 50.0,
          "max_acceleration_mps2 = " + std::to_string(max_acceleration_mps2) + ": must lie in [0, 50] m/s^2");
  require(finite(estimate_period_s) && estimate_period_s >= 0.1 && estimate_period_s <= 60.0,
          "estimate_period_s = " + std::to_string(estimate_period_s) + ": must lie in [0.1, 60] s");
}

LeadCompensator::LeadCompensator(LeadConfig config) : config_((config.validate(), config)), lead_s_(config_.lead_s) {}

void LeadCompensator::trim(std::deque<Stamped>& history, std::int64_t newest_ns, double keep_s) const {
  const std::int64_t oldest = newest_ns - nanos(keep_s);
  while (!history.empty() && history.front().t_ns < oldest) history.pop_front();
}

void LeadCompensator::observe_twin(const TwinSample& twin) {
  if (!twin_.empty() && twin.stamp_ns <= twin_.back().t_ns) return;
  if (!twin.velocity_ned_mps.allFinite()) return;
  twin_.push_back({twin.stamp_ns, twin.velocity_ned_mps});
  trim(twin_, twin.stamp_ns, kTwinHistoryS);
}

void LeadCompensator::observe_setpoint(std::int64_t wall_ns, const Eigen::Vector3d& v) {
  if (config_.mode != LeadMode::adaptive || !v.allFinite()) return;
  if (!setpoints_.empty() && wall_ns <= setpoints_.back().t_ns) return;
  setpoints_.push_back({wall_ns, v});
  trim(setpoints_, wall_ns, config_.window_s + config_.max_lead_s + kSearchBeyondS);
}

void LeadCompensator::observe_aircraft(std::int64_t wall_ns, const Eigen::Vector3d& v) {
  if (config_.mode != LeadMode::adaptive || !v.allFinite()) return;
  if (!aircraft_.empty() && wall_ns <= aircraft_.back().t_ns) return;
  aircraft_.push_back({wall_ns, v});
  trim(aircraft_, wall_ns, config_.window_s);
}

void LeadCompensator::restart() {
  setpoints_.clear();
  aircraft_.clear();
  twin_.clear();
}

std::optional<Eigen::Vector3d> LeadCompensator::setpoint_at(std::int64_t t_ns) const {
  auto it = std::lower_bound(setpoints_.begin(), setpoints_.end(), t_ns,
                             [](const Stamped& s, std::int64_t t) { return s.t_ns < t; });
  if (it == setpoints_.end()) return std::nullopt;
  if (it->t_ns == t_ns) return it->v;
  if (it == setpoints_.begin()) return std::nullopt;
  const Stamped& b = *it;
  const Stamped& a = *(it - 1);
  if (b.t_ns - a.t_ns > kMaxSetpointGapNs) return std::nullopt;  // a gap in the stream: nothing to line up with
  const double f = static_cast<double>(t_ns - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  return a.v + f * (b.v - a.v);
}

std::optional<double> LeadCompensator::estimate_lag() const {
  if (aircraft_.size() < kMinPairs || setpoints_.size() < 2) return std::nullopt;
  // Excitation: a lag shows only where the setpoints change.
  const std::int64_t window_start = aircraft_.front().t_ns;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const auto& s : setpoints_) {
    if (s.t_ns < window_start) continue;
    lo = lo.cwiseMin(s.v);
    hi = hi.cwiseMax(s.v);
  }
  if (!lo.allFinite()) return std::nullopt;
  const double excitation = (hi - lo).maxCoeff();
  if (excitation < config_.min_excitation_mps) return std::nullopt;

  const double search_s = config_.max_lead_s + kSearchBeyondS;
  double best_lag = -1.0;
  double best_mse = std::numeric_limits<double>::infinity();
  for (double lag = 0.0; lag <= search_s + 1e-9; lag += kLagStepS) {
    const std::int64_t lag_ns = nanos(lag);
    double sum = 0.0;
    std::size_t n = 0;
    for (const auto& a : aircraft_) {
      const auto sp = setpoint_at(a.t_ns - lag_ns);
      if (!sp) continue;
      sum += (a.v - *sp).squaredNorm();
      ++n;
    }
    // Every lag is judged on most of the window, or the longest lags would win on a few easy samples.
    if (n < kMinPairs || n * 2 < aircraft_.size()) continue;
    const double mse = sum / static_cast<double>(n);
    if (mse < best_mse) {
      best_mse = mse;
      best_lag = lag;
    }
  }
  if (best_lag < 0.0 || std::sqrt(best_mse) > kMaxResidualShare * excitation) return std::nullopt;
  return best_lag;
}

bool LeadCompensator::update(std::int64_t now_wall_ns, double round_trip_s) {
  if (config_.mode != LeadMode::adaptive) return false;
  if (now_wall_ns < next_estimate_ns_) return false;
  next_estimate_ns_ = now_wall_ns + nanos(config_.estimate_period_s);
  const auto lag = estimate_lag();
  if (!lag) return false;
  response_lag_s_ = response_lag_s_ ? (1.0 - kSmoothing) * *response_lag_s_ + kSmoothing * *lag : *lag;
  ++estimates_;
  const double downlink = std::isfinite(round_trip_s) && round_trip_s > 0.0 ? round_trip_s / 2.0 : 0.0;
  const double lead = std::clamp(*response_lag_s_ - downlink, 0.0, config_.max_lead_s);
  const bool changed = std::abs(lead - lead_s_) > 1e-3;
  lead_s_ = lead;
  return changed;
}

Eigen::Vector3d LeadCompensator::twin_acceleration() const {
  if (twin_.size() < 2) return Eigen::Vector3d::Zero();
  const Stamped& newest = twin_.back();
  const Stamped* base = &twin_.front();
  for (const auto& s : twin_) {
    if (newest.t_ns - s.t_ns < nanos(kAccelerationBaseS)) break;
    base = &s;
  }
  const double dt = seconds(newest.t_ns - base->t_ns);
  if (dt < kAccelerationBaseS / 2.0) return Eigen::Vector3d::Zero();
  Eigen::Vector3d a = (newest.v - base->v) / dt;
  const double norm = a.norm();
  if (!std::isfinite(norm)) return Eigen::Vector3d::Zero();
  if (norm > config_.max_acceleration_mps2) a *= config_.max_acceleration_mps2 / norm;
  return a;
}

TwinSample LeadCompensator::lead(const TwinSample& twin) const {
  const double tau = lead_s();
  if (tau <= 0.0 || twin.on_ground) return twin;
  const Eigen::Vector3d a = twin_acceleration();
  TwinSample led = twin;
  led.position_ned_m = twin.position_ned_m + twin.velocity_ned_mps * tau + 0.5 * a * tau * tau;
  led.velocity_ned_mps = twin.velocity_ned_mps + a * tau;
  return led;
}

}  // namespace vdt::d2p
