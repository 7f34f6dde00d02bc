#pragma once

// One twin coupled to one aircraft: the D2P bridge's logic without DDS and without sockets. The owner feeds
// it twin states, the twin's health, engagement requests and the datagrams from the aircraft, calls tick()
// at the stream rate (at start + k * period + tick_phase()), and carries out what it asks through a
// BridgeOutput (datagrams to send, records to publish). Time is always passed in, so tests drive it with a
// fake clock and a scripted aircraft.
//
// When a setpoint goes out (SetpointTrigger):
//  - timer: every tick sends one, made from the newest twin state. A 30 Hz timer sampling a 100 Hz twin
//    sends a state up to one twin period (10 ms) old.
//  - twin_arrival: the stream keeps the timer's slots (due at start + k * period), but a slot's setpoint is
//    sent by the twin sample that falls due: the first one to arrive inside the slot's window
//    [due - period / 2, due + grace), at once, from within on_twin_state(). Only if none has arrived by
//    due + grace does the tick send one from the newest state (the timer fallback), so a late or missing
//    twin sample never stops the stream. Each slot gives exactly one attempt, so the mean rate is the stream
//    rate; a slot whose window has passed while the bridge could not act (a stalled process) is skipped, never
//    made up in a burst. The stale-twin, health and link checks are the same for both triggers.
//
// Engagement follows PX4's order: setpoints stream for at least `pre_stream` at the stream rate, then
// DO_SET_MODE Offboard (done when the ACK is ACCEPTED and the HEARTBEAT shows OFFBOARD), then
// COMPONENT_ARM_DISARM (done when ACCEPTED and the HEARTBEAT shows armed), then ENGAGED. Take-off is the
// twin's: PX4 takes off in Offboard when the setpoint points up.
//
// Safety: whenever setpoints flow, each tick checks that the newest twin state is younger than the stale
// threshold and that the twin is healthy; if not, nothing is sent, the aircraft is commanded to Hold and the
// bridge is HOLDING until an explicit ENGAGE.

#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "vdt/d2p/command_client.hpp"
#include "vdt/d2p/lead_compensator.hpp"
#include "vdt/d2p/link_monitor.hpp"
#include "vdt/d2p/setpoint_shaper.hpp"
#include "vdt/d2p/telemetry.hpp"
#include "vdt/d2p/types.hpp"
#include "vdt/mavlink/parser.hpp"
#include "vdt/mavlink/px4_mode.hpp"
#include "vdt/mavlink/sender.hpp"

namespace vdt::d2p {

enum class DisengageAction : std::uint8_t { hold, land };
enum class EngagementRequest : std::uint8_t { engage, disengage_hold, disengage_land };
enum class EventSeverity : std::uint8_t { info, warning, error, critical };
enum class SetpointTrigger : std::uint8_t { timer, twin_arrival };

// "timer" / "twin_arrival", the configuration's spelling.
std::string to_string(SetpointTrigger t);

struct BridgeConfig {
  std::string vehicle_id = "kp2-1";
  std::uint8_t own_system = 245;  // the gateway's MAVLink identity (a GCS; not QGroundControl's 255)
  std::uint8_t own_component = 190;
  std::uint8_t aircraft_system = 1;
  std::uint8_t aircraft_component = 1;
  double stream_rate_hz = 30.0;
  SetpointTrigger setpoint_trigger = SetpointTrigger::twin_arrival;
  // twin_arrival: how long after a slot's due time the timer fallback sends, as a fraction of the stream
  // period (0.3: 10 ms at 30 Hz, one period of a 100 Hz twin). Below one half, so that a fallback and the next
  // slot's window never overlap.
  double twin_arrival_grace = 0.3;
  std::uint16_t type_mask = masks::position_velocity_yaw;
  FirmwareLimits limits;
  std::chrono::nanoseconds stale_threshold = std::chrono::milliseconds(300);
  std::chrono::nanoseconds telemetry_timeout = std::chrono::milliseconds(1500);
  std::chrono::nanoseconds pre_stream = std::chrono::seconds(1);
  // After an ACCEPTED mode or arm command, how long the HEARTBEAT may take to show it.
  std::chrono::nanoseconds confirm_timeout = std::chrono::seconds(3);
  // ENGAGED but the HEARTBEAT shows the aircraft out of Offboard or disarmed this long: the engagement is lost.
  std::chrono::nanoseconds engagement_loss_grace = std::chrono::seconds(3);
  CommandPolicy commands;
  bool auto_engage = false;       // engage once, as soon as twin and aircraft are ready
  bool require_twin_health = true;
  // When the engaged twin touches down, the aircraft is handed to AUTO.LAND: PX4's land detector (and its
  // disarm) works in Land, not while it holds an Offboard position setpoint at ground level.
  bool land_with_twin = true;
  // While the aircraft is flown, send the twin's state this far ahead (lead_compensator.hpp).
  LeadConfig lead;

  void validate() const;  // throws D2pError naming the parameter
};

// What the bridge asks its owner to do. Called synchronously from the bridge's entry points.
class BridgeOutput {
 public:
  virtual ~BridgeOutput() = default;
  virtual void send(const mavlink::Frame& frame) = 0;  // one datagram to the aircraft
  // A setpoint datagram was just handed to send(); `sequence` counts setpoints of this bridge.
  virtual void setpoint_sent(const Setpoint& sp, std::uint32_t sequence, const Instant& at) = 0;
  virtual void aircraft_state(const AircraftState& state) = 0;  // telemetry changed the aircraft's state
  virtual void reanchor(const AircraftState& state) = 0;        // the twin should jump to this state
  virtual void event(EventSeverity severity, const std::string& code, const std::string& text) = 0;
};

// The numbers of vdt::msg::LinkStatus.
struct LinkReport {
  bool link_up = false;
  EngagementState engagement = EngagementState::disengaged;
  std::uint32_t aircraft_custom_mode = 0;
  bool aircraft_armed = false;
  double setpoint_rate_hz = 0.0;
  std::uint64_t setpoints_sent = 0;
  std::uint64_t setpoints_withheld = 0;
  double telemetry_loss_ratio = 0.0;
  double round_trip_time_s = -1.0;  // -1 until a TIMESYNC answer came back
  double twin_state_age_s = 0.0;    // of the newest twin state when the last setpoint was made
  double lead_s = 0.0;              // how far ahead of the twin the setpoints are made (LeadConfig)
  double response_lag_s = -1.0;     // adaptive lead: the aircraft's estimated response lag; -1 until known
  std::uint64_t twin_clock_steps = 0;  // the twin's stamps stepped back with its sequence going on
  std::uint64_t setpoints_by_fallback = 0;  // twin_arrival: sent by the timer because no twin sample came
  std::uint64_t slots_skipped = 0;          // twin_arrival: slots whose window passed unserved (a stall)
  double sync_position_error_m = 0.0;
  double sync_velocity_error_mps = 0.0;
  std::uint64_t mavlink_errors = 0;
  std::uint64_t commands_sent = 0;
};

class Bridge {
 public:
  // Throws D2pError for a bad configuration. `signer` signs every outgoing frame; `verifier` checks incoming.
  explicit Bridge(BridgeConfig config, const Instant& start, std::optional<mavlink::Signer> signer = std::nullopt,
                  std::optional<mavlink::SignatureVerifier> verifier = std::nullopt);

  // A twin state from the bus. With SetpointTrigger::twin_arrival, the sample that falls due is sent to the
  // aircraft from within this call.
  void on_twin_state(const TwinSample& twin, const Instant& now, BridgeOutput& out);
  // A twin state that is never sent on arrival: one that arrived before its slot's window opened and is
  // handed over later (the gateway's listener tells). It still counts as the newest state for the checks and
  // for the timer fallback.
  void note_twin_state(const TwinSample& twin, const Instant& now);
  // The twin's health changed; an unhealthy twin stops the flow at once (not at the next tick).
  void on_twin_health(bool healthy, const std::string& detail, const Instant& now, BridgeOutput& out);
  void on_request(EngagementRequest request, const Instant& now, BridgeOutput& out);
  void on_datagram(std::span<const std::uint8_t> datagram, const Instant& now, BridgeOutput& out);
  // At the stream rate: safety check, one setpoint (timer trigger; with twin_arrival only the fallback of a
  // slot no twin sample has served), engagement progress, command retries, heartbeat, TIMESYNC.
  void tick(const Instant& now, BridgeOutput& out);
  // Where in the period the owner should tick: 0 for the timer trigger, the grace after each slot's due
  // time for twin_arrival (so that the tick finds the fallback due).
  [[nodiscard]] std::chrono::nanoseconds tick_phase() const noexcept;
  [[nodiscard]] std::chrono::nanoseconds stream_period() const noexcept { return period_; }
  // twin_arrival while setpoints flow: from when on the next twin sample is sent on arrival (an owner may
  // hand samples that arrive earlier over lazily). nullopt: no twin sample is sent on arrival now.
  [[nodiscard]] std::optional<SteadyClock::time_point> arrival_window_opens() const noexcept;

  [[nodiscard]] LinkReport report(const Instant& now);
  // The parser's counters, the signing rejections among them (LinkStatus signing_*), and whether this
  // bridge signs and verifies.
  [[nodiscard]] const mavlink::ParserStats& parser_stats() const noexcept { return parser_.stats(); }
  [[nodiscard]] bool signing() const noexcept { return parser_.verifier().has_value(); }
  [[nodiscard]] EngagementState engagement() const noexcept { return state_; }
  [[nodiscard]] const AircraftState& aircraft() const noexcept { return telemetry_.state(); }
  [[nodiscard]] const BridgeConfig& config() const noexcept { return config_; }
  [[nodiscard]] const Eigen::Vector3d& frame_offset() const noexcept { return offset_; }
  [[nodiscard]] std::optional<TwinSample> newest_twin() const { return twin_; }

 private:
  [[nodiscard]] bool streaming_state() const noexcept;
  [[nodiscard]] std::optional<std::string> twin_problem(const Instant& now) const;
  [[nodiscard]] std::optional<std::string> engage_problem(const Instant& now) const;
  [[nodiscard]] std::chrono::nanoseconds twin_age(const Instant& now) const;
  void set_state(EngagementState s, const Instant& now, BridgeOutput& out, const std::string& why);
  void engage(const Instant& now, BridgeOutput& out);
  void safety_stop(const std::string& reason, const Instant& now, BridgeOutput& out);
  void fail_engagement(const std::string& reason, const Instant& now, BridgeOutput& out);
  void command_mode(const mavlink::Px4Mode& mode, const Instant& now, BridgeOutput& out);
  void command_arm(const Instant& now, BridgeOutput& out);
  void flush_commands(const Instant& now, BridgeOutput& out);
  bool stream_setpoint(const Instant& now, BridgeOutput& out);  // true when a setpoint went out
  bool store_twin(const TwinSample& twin, const Instant& now);  // false for an older sample
  void align_slot(const Instant& now);
  // twin_arrival: one attempt for the current slot (sent, withheld or a safety stop), then the next slot.
  void serve_slot(const Instant& now, BridgeOutput& out);
  void watch_link(const Instant& now, BridgeOutput& out);
  [[nodiscard]] bool flown() const noexcept;  // the aircraft follows the setpoints: the lead applies
  void update_lead(const Instant& now, BridgeOutput& out);
  void advance(const Instant& now, BridgeOutput& out);
  void handle_outcome(const CommandOutcome& o, const Instant& now, BridgeOutput& out);
  void handle_frame(const mavlink::Frame& frame, const Instant& now, BridgeOutput& out);
  void periodic(const Instant& now, BridgeOutput& out);
  template <class M>
  void send(const M& msg, BridgeOutput& out);
  [[nodiscard]] std::uint32_t boot_ms(const Instant& now) const;

  BridgeConfig config_;
  SetpointShaper shaper_;
  LeadCompensator lead_;
  CommandClient commands_;
  LinkMonitor monitor_;
  TelemetryDecoder telemetry_;
  mavlink::Sender sender_;
  mavlink::StreamParser parser_;
  mavlink::Frame frame_;  // reused for every encode
  Instant start_;

  EngagementState state_ = EngagementState::disengaged;
  std::optional<TwinSample> twin_;
  SteadyClock::time_point twin_received_{};
  bool twin_healthy_ = false;
  std::string twin_health_detail_ = "no health report from the twin yet";
  bool auto_engaged_ = false;
  bool twin_flew_while_engaged_ = false;  // land_with_twin acts on a touchdown, not on a twin still on the ground
  bool link_was_up_ = false;   // for link.lost / link.restored
  bool link_ever_up_ = false;

  Eigen::Vector3d offset_ = Eigen::Vector3d::Zero();
  SteadyClock::time_point stream_start_{};
  std::uint64_t streamed_since_start_ = 0;
  bool ack_accepted_ = false;
  SteadyClock::time_point confirm_deadline_{};
  std::optional<SteadyClock::time_point> engagement_lost_since_;

  std::uint32_t setpoint_sequence_ = 0;
  std::uint64_t setpoints_sent_ = 0;
  std::uint64_t setpoints_withheld_ = 0;
  double last_twin_age_s_ = 0.0;
  std::chrono::nanoseconds period_;
  std::chrono::nanoseconds grace_;
  SteadyClock::time_point slot_due_{};  // twin_arrival: the due time of the next slot not yet served
  std::uint64_t setpoints_by_fallback_ = 0;
  std::uint64_t slots_skipped_ = 0;
  double announced_lead_s_ = -1.0;
  // A stamp stepping back with the sequence going on by fewer than this many samples is a clock step.
  static constexpr std::uint32_t kClockStepSequenceWindow = 1000;
  std::uint64_t twin_clock_steps_ = 0;
  std::optional<double> pending_clock_step_s_;  // reported at the next tick
  SteadyClock::time_point next_heartbeat_{};
  SteadyClock::time_point next_timesync_{};
};

}  // namespace vdt::d2p
