#pragma once

// The quality of one D2P link: setpoint rate achieved over the last second, telemetry loss from MAVLink
// sequence gaps, round-trip time from TIMESYNC (our request's ts1 echoed back), link up/down from the
// telemetry timeout, and how far the aircraft is from where the twin says it should be.

#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>

#include "vdt/d2p/types.hpp"

namespace vdt::d2p {

class LinkMonitor {
 public:
  explicit LinkMonitor(std::chrono::nanoseconds telemetry_timeout = std::chrono::milliseconds(1500));

  // A setpoint datagram left at `t`.
  void setpoint_sent(SteadyClock::time_point t);
  // Setpoints sent within (now - 1 s, now].
  [[nodiscard]] double setpoint_rate_hz(SteadyClock::time_point now);

  // A telemetry frame from the aircraft, with its MAVLink sequence number (per sysid/compid stream).
  void telemetry_frame(std::uint8_t sysid, std::uint8_t compid, std::uint8_t seq, SteadyClock::time_point t);
  // Frames missing from the sequences / frames expected, 0..1 (0 before the second frame of a stream). A frame
  // that comes late (reordered, up to 64 behind) is not lost; a duplicate is neither lost nor received twice.
  [[nodiscard]] double telemetry_loss_ratio() const noexcept;
  [[nodiscard]] std::uint64_t telemetry_received() const noexcept { return received_; }
  [[nodiscard]] std::uint64_t telemetry_lost() const noexcept { return lost_; }
  [[nodiscard]] bool link_up(SteadyClock::time_point now) const noexcept;

  // TIMESYNC: the ts1 of a request we send (our steady clock in ns), and answers with tc1 != 0.
  [[nodiscard]] std::int64_t timesync_request(SteadyClock::time_point now);
  // True when ts1 answered an outstanding request; the RTT is then updated.
  bool timesync_answer(std::int64_t ts1, SteadyClock::time_point now);
  [[nodiscard]] std::optional<double> round_trip_time_s() const noexcept { return rtt_s_; }

  // Synchronisation error between the twin (mapped into the aircraft's frame) and the aircraft.
  void sync(const Eigen::Vector3d& twin_position, const Eigen::Vector3d& twin_velocity,
            const Eigen::Vector3d& aircraft_position, const Eigen::Vector3d& aircraft_velocity);
  [[nodiscard]] double sync_position_error_m() const noexcept { return sync_position_m_; }
  [[nodiscard]] double sync_velocity_error_mps() const noexcept { return sync_velocity_mps_; }

  static std::int64_t steady_ns(SteadyClock::time_point t) noexcept {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
  }

 private:
  std::chrono::nanoseconds telemetry_timeout_;
  std::deque<SteadyClock::time_point> sends_;
  // Per stream (key sysid << 8 | compid): the newest sequence number and which of the 64 before it arrived, so
  // a late frame fills the hole it left instead of opening a new one, and a duplicate is not counted twice.
  struct SequenceWindow {
    std::uint8_t newest = 0;
    std::uint64_t seen = 1;  // bit i: frame newest - i arrived
  };
  std::map<std::uint16_t, SequenceWindow> sequences_;
  std::uint64_t received_ = 0;
  std::uint64_t lost_ = 0;
  std::optional<SteadyClock::time_point> last_telemetry_;
  std::deque<std::int64_t> outstanding_;  // ts1 of unanswered requests, oldest first
  std::optional<double> rtt_s_;
  double sync_position_m_ = 0.0;
  double sync_velocity_mps_ = 0.0;
};

}  // namespace vdt::d2p
