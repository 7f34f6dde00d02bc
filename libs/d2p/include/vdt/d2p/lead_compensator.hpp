#pragma once

// Setpoint lead: the aircraft follows its setpoints some time behind (PX4's position and velocity loops, the
// stream's sampling, the radio link), so an aircraft fed the twin's present state flies where the twin was a
// moment ago. The compensator sends the twin's state predicted that far ahead instead (position and velocity
// extrapolated with the twin's own acceleration), so that the aircraft arrives where the twin is.
//
// How far ahead (LeadMode):
//  - off: the twin's state as it is (the aircraft lags by its response time);
//  - fixed: a configured lead;
//  - adaptive: the aircraft's response lag estimated online from the telemetry: the delay that best lines up
//    the aircraft's velocity with the velocity setpoints sent to it over a sliding window, less the downlink's
//    share of the round trip (the telemetry arrives that much late, the aircraft itself is not behind by it).
//    A window whose setpoints hardly change says nothing about a lag and is not used.
// The lead is bounded by max_lead_s, and the led setpoint still goes through the SetpointShaper, so it never
// asks for more than the firmware limits. A twin on the ground is never led (no prediction into the ground).

#include <cstdint>
#include <deque>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "vdt/d2p/types.hpp"

namespace vdt::d2p {

enum class LeadMode : std::uint8_t { off, fixed, adaptive };

// "off" / "fixed" / "adaptive", the configuration's spelling.
std::string to_string(LeadMode m);

struct LeadConfig {
  LeadMode mode = LeadMode::off;
  double lead_s = 0.3;                 // fixed: the lead; adaptive: the lead until the first estimate
  double max_lead_s = 0.6;             // no lead (fixed or estimated) beyond this
  double window_s = 4.0;               // the history a response-lag estimate is made from
  double min_excitation_mps = 0.5;     // a velocity setpoint component must change this much in the window
  double max_acceleration_mps2 = 5.0;  // the twin acceleration used in the prediction is clamped to this
  double estimate_period_s = 1.0;      // how often the adaptive estimate is renewed

  void validate() const;  // throws D2pError naming the parameter
};

class LeadCompensator {
 public:
  explicit LeadCompensator(LeadConfig config);

  // Every twin sample (its velocity history gives the twin's acceleration).
  void observe_twin(const TwinSample& twin);
  // While the aircraft is flown: each velocity setpoint as it went out, and each aircraft velocity as its
  // telemetry arrived, both in the aircraft's NED frame, stamped with the same (the gateway's) wall clock.
  void observe_setpoint(std::int64_t wall_ns, const Eigen::Vector3d& velocity_ned_mps);
  void observe_aircraft(std::int64_t wall_ns, const Eigen::Vector3d& velocity_ned_mps);
  // Forget the histories (a new engagement: the aircraft did not follow what was sent before). The lead
  // estimated so far is kept.
  void restart();

  // adaptive: renews the estimate when estimate_period_s has passed since the last; `round_trip_s` (negative
  // when unknown) gives the downlink's share. True when the lead changed.
  bool update(std::int64_t now_wall_ns, double round_trip_s);

  // The twin's state `lead_s()` ahead (stamp and sequence unchanged: the setpoint still names the state it
  // was made from).
  [[nodiscard]] TwinSample lead(const TwinSample& twin) const;

  [[nodiscard]] double lead_s() const noexcept { return config_.mode == LeadMode::off ? 0.0 : lead_s_; }
  // adaptive: the newest response lag estimated from the telemetry (before the downlink share is removed).
  [[nodiscard]] std::optional<double> response_lag_s() const noexcept { return response_lag_s_; }
  [[nodiscard]] std::uint64_t estimates() const noexcept { return estimates_; }
  [[nodiscard]] const LeadConfig& config() const noexcept { return config_; }

 private:
  struct Stamped {
    std::int64_t t_ns;
    Eigen::Vector3d v;
  };
  [[nodiscard]] std::optional<double> estimate_lag() const;
  [[nodiscard]] Eigen::Vector3d twin_acceleration() const;
  [[nodiscard]] std::optional<Eigen::Vector3d> setpoint_at(std::int64_t t_ns) const;
  void trim(std::deque<Stamped>& history, std::int64_t newest_ns, double keep_s) const;

  LeadConfig config_;
  double lead_s_;
  std::optional<double> response_lag_s_;
  std::uint64_t estimates_ = 0;
  std::int64_t next_estimate_ns_ = 0;
  std::deque<Stamped> twin_;       // the last ~0.2 s of twin velocities
  std::deque<Stamped> setpoints_;  // window_s plus max_lead_s of sent velocity setpoints
  std::deque<Stamped> aircraft_;   // window_s of aircraft velocities
};

}  // namespace vdt::d2p
