#include "vdt/d2p/link_monitor.hpp"

#include <algorithm>

namespace vdt::d2p {
namespace {
constexpr std::size_t kMaxOutstandingTimesync = 8;  // older requests are given up (their answers lost)
constexpr auto kRateWindow = std::chrono::seconds(1);
}  // namespace

LinkMonitor::LinkMonitor(std::chrono::nanoseconds telemetry_timeout) : telemetry_timeout_(telemetry_timeout) {
  if (telemetry_timeout_ <= std::chrono::nanoseconds::zero()) {
    throw D2pError("telemetry timeout " + std::to_string(telemetry_timeout_.count()) + " ns: must be > 0");
  }
}

void LinkMonitor::setpoint_sent(SteadyClock::time_point t) {
  sends_.push_back(t);
  while (!sends_.empty() && sends_.front() <= t - kRateWindow) sends_.pop_front();
}

double LinkMonitor::setpoint_rate_hz(SteadyClock::time_point now) {
  while (!sends_.empty() && sends_.front() <= now - kRateWindow) sends_.pop_front();
  return static_cast<double>(std::count_if(sends_.begin(), sends_.end(), [&](auto t) { return t <= now; }));
}

void LinkMonitor::telemetry_frame(std::uint8_t sysid, std::uint8_t compid, std::uint8_t seq,
                                  SteadyClock::time_point t) {
  last_telemetry_ = t;
  const auto key = static_cast<std::uint16_t>((sysid << 8U) | compid);
  const auto [it, first] = sequences_.try_emplace(key, SequenceWindow{seq, 1});
  if (first) {
    ++received_;
    return;
  }
  SequenceWindow& w = it->second;
  const auto ahead = static_cast<std::uint8_t>(seq - w.newest);  // modulo 256
  if (ahead == 0) return;                                        // a duplicate of the newest
  if (ahead < 128U) {
    lost_ += ahead - 1U;  // the frames skipped, until one of them comes late
    w.seen = ahead >= 64U ? 1U : (w.seen << ahead) | 1U;
    w.newest = seq;
    ++received_;
    return;
  }
  const unsigned behind = 256U - ahead;  // PX4 over UDP does reorder
  if (behind >= 64U) return;             // too old to tell from a duplicate: ignored
  const std::uint64_t bit = std::uint64_t{1} << behind;
  if (w.seen & bit) return;  // a duplicate
  w.seen |= bit;
  ++received_;
  if (lost_ > 0) --lost_;  // it was counted lost when a newer frame overtook it
}

double LinkMonitor::telemetry_loss_ratio() const noexcept {
  const std::uint64_t expected = received_ + lost_;
  return expected == 0 ? 0.0 : static_cast<double>(lost_) / static_cast<double>(expected);
}

bool LinkMonitor::link_up(SteadyClock::time_point now) const noexcept {
  return last_telemetry_ && now - *last_telemetry_ <= telemetry_timeout_;
}

std::int64_t LinkMonitor::timesync_request(SteadyClock::time_point now) {
  const std::int64_t ts1 = steady_ns(now);
  outstanding_.push_back(ts1);
  while (outstanding_.size() > kMaxOutstandingTimesync) outstanding_.pop_front();
  return ts1;
}

bool LinkMonitor::timesync_answer(std::int64_t ts1, SteadyClock::time_point now) {
  const auto it = std::find(outstanding_.begin(), outstanding_.end(), ts1);
  if (it == outstanding_.end()) return false;
  const std::int64_t rtt_ns = steady_ns(now) - ts1;
  outstanding_.erase(outstanding_.begin(), it + 1);  // older ones will not be answered any more
  if (rtt_ns < 0) return false;
  rtt_s_ = static_cast<double>(rtt_ns) * 1e-9;
  return true;
}

void LinkMonitor::sync(const Eigen::Vector3d& twin_position, const Eigen::Vector3d& twin_velocity,
                       const Eigen::Vector3d& aircraft_position, const Eigen::Vector3d& aircraft_velocity) {
  sync_position_m_ = (twin_position - aircraft_position).norm();
  sync_velocity_mps_ = (twin_velocity - aircraft_velocity).norm();
}

}  // namespace vdt::d2p
