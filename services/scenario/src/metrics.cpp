#include "metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vdt::scenario {

void Metrics::add_twin(const StateSample& s) {
  std::lock_guard lock(mutex_);
  twin_.push_back(s);
}
void Metrics::add_physical(const StateSample& s) {
  std::lock_guard lock(mutex_);
  physical_.push_back(s);
}
void Metrics::add_setpoint(const SetpointSample& s) {
  std::lock_guard lock(mutex_);
  setpoints_.push_back(s);
}
void Metrics::add_window(int64_t begin_ns, int64_t end_ns) {
  std::lock_guard lock(mutex_);
  if (end_ns > begin_ns) windows_.emplace_back(begin_ns, end_ns);
}
Metrics::Delivered Metrics::delivered(int64_t begin_ns, int64_t end_ns) const {
  std::lock_guard lock(mutex_);
  Delivered d;
  std::vector<int64_t> stamps;
  for (const auto& s : twin_)
    if (s.stamp_ns >= begin_ns && s.stamp_ns <= end_ns) stamps.push_back(s.stamp_ns);
  std::sort(stamps.begin(), stamps.end());  // arrival order may differ from stamp order after a repair
  d.twin_samples = stamps.size();
  int64_t previous = begin_ns, longest = 0;
  for (int64_t t : stamps) {
    longest = std::max(longest, t - previous);
    previous = t;
  }
  longest = std::max(longest, end_ns - previous);
  d.longest_twin_gap_s = static_cast<double>(longest) * 1e-9;
  for (const auto& sp : setpoints_) {
    if (sp.stamp_ns < begin_ns || sp.stamp_ns > end_ns) continue;
    ++d.setpoints;
    d.max_setpoint_age_s = std::max(d.max_setpoint_age_s, static_cast<double>(sp.stamp_ns - sp.twin_stamp_ns) * 1e-9);
  }
  return d;
}

bool Metrics::in_window(int64_t t) const {
  return std::any_of(windows_.begin(), windows_.end(), [t](const auto& w) { return t >= w.first && t <= w.second; });
}

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double pos = q * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<size_t>(std::floor(pos));
  const auto hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (pos - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

namespace {
double norm3(const double* a, const double* b, double t, const double* c) {
  // |a + t (b - a) - c|
  double s = 0;
  for (int i = 0; i < 3; ++i) {
    const double d = a[i] + t * (b[i] - a[i]) - c[i];
    s += d * d;
  }
  return std::sqrt(s);
}
double or_null(double x) { return std::isfinite(x) ? x : -1.0; }
}  // namespace

// Each engaged physical sample against the twin `lag_ns` earlier (linearly interpolated), skipping gaps in the
// twin longer than 0.2 s.
Metrics::SyncError Metrics::sync_error(const std::vector<StateSample>& twin, int64_t lag_ns) const {
  SyncError e;
  for (const auto& ph : physical_) {
    if (!in_window(ph.stamp_ns)) continue;
    const int64_t at = ph.stamp_ns - lag_ns;
    auto it = std::lower_bound(twin.begin(), twin.end(), at, [](const StateSample& s, int64_t t) { return s.stamp_ns < t; });
    if (it == twin.begin() || it == twin.end()) continue;
    const auto& a = *(it - 1);
    const auto& b = *it;
    if (b.stamp_ns - a.stamp_ns > 200'000'000) continue;  // a gap in the twin: nothing to align with
    const double t = static_cast<double>(at - a.stamp_ns) / static_cast<double>(b.stamp_ns - a.stamp_ns);
    const double ep = norm3(a.p, b.p, t, ph.p), ev = norm3(a.v, b.v, t, ph.v);
    e.sum_p2 += ep * ep;
    e.sum_v2 += ev * ev;
    e.max_p = std::max(e.max_p, ep);
    e.max_v = std::max(e.max_v, ev);
    ++e.samples;
  }
  return e;
}

nlohmann::json Metrics::summary() const {
  std::lock_guard lock(mutex_);
  nlohmann::json j;
  double window_s = 0;
  for (const auto& [b, e] : windows_) window_s += static_cast<double>(e - b) * 1e-9;
  j["engaged_window_s"] = window_s;
  j["engaged_windows"] = windows_.size();
  std::vector<double> latency_ms;
  std::vector<int64_t> stamps;
  for (const auto& s : setpoints_)
    if (in_window(s.stamp_ns)) {
      stamps.push_back(s.stamp_ns);
      latency_ms.push_back(static_cast<double>(s.stamp_ns - s.twin_stamp_ns) * 1e-6);
    }
  std::sort(stamps.begin(), stamps.end());
  j["setpoints"] = stamps.size();
  j["setpoint_rate_hz"] = window_s > 0 ? static_cast<double>(stamps.size()) / window_s : 0.0;
  // Per whole second of the window: the rate the aircraft saw second by second.
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  for (const auto& [begin, end] : windows_) {
    for (int64_t t = begin; t + 1'000'000'000 <= end; t += 1'000'000'000) {
      const auto n = std::lower_bound(stamps.begin(), stamps.end(), t + 1'000'000'000) -
                     std::lower_bound(stamps.begin(), stamps.end(), t);
      lo = std::min(lo, static_cast<double>(n));
      hi = std::max(hi, static_cast<double>(n));
    }
  }
  j["setpoint_rate_min_1s_hz"] = or_null(lo);
  j["setpoint_rate_max_1s_hz"] = hi;
  j["twin_to_setpoint_latency_ms"] = {{"p50", or_null(percentile(latency_ms, 0.5))},
                                      {"p95", or_null(percentile(latency_ms, 0.95))},
                                      {"p99", or_null(percentile(latency_ms, 0.99))},
                                      {"max", or_null(percentile(latency_ms, 1.0))}};
  // Synchronization: each physical sample against the twin interpolated to its stamp.
  auto twin = twin_;
  std::sort(twin.begin(), twin.end(), [](auto& a, auto& b) { return a.stamp_ns < b.stamp_ns; });
  const SyncError now = sync_error(twin, 0);
  j["sync_samples"] = now.samples;
  j["sync_position_error_m"] = {{"rms", now.rms_or_null(now.sum_p2)}, {"max", now.samples ? now.max_p : -1.0}};
  j["sync_velocity_error_mps"] = {{"rms", now.rms_or_null(now.sum_v2)}, {"max", now.samples ? now.max_v : -1.0}};
  // How far behind the aircraft flies: the lag that best lines its velocity up with the twin's (PX4's
  // velocity loop and the 30 Hz stream both add to it). Searched over 0..1.5 s in 10 ms steps.
  double best_lag_s = -1.0, best_rms = std::numeric_limits<double>::infinity();
  for (int lag_ms = 0; lag_ms <= 1500 && now.samples > 0; lag_ms += 10) {
    const SyncError e = sync_error(twin, int64_t{lag_ms} * 1'000'000);
    if (e.samples * 2 < now.samples) break;  // too few overlap to judge
    const double rms = std::sqrt(e.sum_v2 / static_cast<double>(e.samples));
    if (rms < best_rms) {
      best_rms = rms;
      best_lag_s = lag_ms * 1e-3;
    }
  }
  j["aircraft_response_lag_s"] = best_lag_s;
  j["sync_velocity_error_at_lag_mps"] = std::isfinite(best_rms) ? best_rms : -1.0;
  j["twin_states"] = twin_.size();
  j["physical_states"] = physical_.size();
  return j;
}

}  // namespace vdt::scenario
