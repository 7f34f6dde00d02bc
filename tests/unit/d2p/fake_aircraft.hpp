#pragma once

// A scripted PX4 stand-in for the bridge's unit tests: it parses what the bridge sends, answers commands
// (ACCEPTED unless told otherwise, or not at all for the first N), switches mode and arms as PX4 does, answers
// TIMESYNC, and streams HEARTBEAT and LOCAL_POSITION_NED on demand. Everything runs on the test's fake clock.

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "vdt/d2p/bridge.hpp"
#include "vdt/mavlink/mavlink.hpp"

namespace vdt::d2p::testing {

namespace mav = vdt::mavlink;

struct Received {
  mav::Frame frame;
  Instant at;
};

struct SetpointRecord {
  Setpoint sp;
  std::uint32_t sequence;
  Instant at;
};

struct EventRecord {
  EventSeverity severity;
  std::string code;
  std::string text;
};

// Collects what the bridge asks for; frames go to the aircraft's inbox.
class RecordingOutput : public BridgeOutput {
 public:
  void send(const mav::Frame& frame) override { frames.push_back({frame, now}); }
  void setpoint_sent(const Setpoint& sp, std::uint32_t sequence, const Instant& at) override {
    setpoints.push_back({sp, sequence, at});
  }
  void aircraft_state(const AircraftState& s) override { states.push_back(s); }
  void reanchor(const AircraftState& s) override { reanchors.push_back(s); }
  void event(EventSeverity severity, const std::string& code, const std::string& text) override {
    events.push_back({severity, code, text});
  }
  [[nodiscard]] bool has_event(const std::string& code) const {
    for (const auto& e : events)
      if (e.code == code) return true;
    return false;
  }

  Instant now{};
  std::vector<Received> frames;
  std::vector<SetpointRecord> setpoints;
  std::vector<AircraftState> states;
  std::vector<AircraftState> reanchors;
  std::vector<EventRecord> events;
};

class FakeAircraft {
 public:
  FakeAircraft() : sender_(1, 1) {}

  // Script.
  mav::MavResult mode_result = mav::MavResult::accepted;
  mav::MavResult arm_result = mav::MavResult::accepted;
  int drop_mode_commands = 0;  // the first N DO_SET_MODE are not answered
  bool answer_timesync = true;
  bool apply_mode = true;      // an accepted mode shows up in the next HEARTBEAT

  // State.
  std::uint32_t custom_mode = mav::encode_px4_custom_mode(mav::px4_mode::posctl);
  bool armed = false;
  Eigen::Vector3f position{5.0F, -2.0F, 0.0F};

  // Everything the bridge sent, in order; the aircraft's replies are queued for the bridge.
  void take(const std::vector<Received>& sent, std::size_t& cursor) {
    for (; cursor < sent.size(); ++cursor) {
      const Received& r = sent[cursor];
      log.push_back(r);
      if (auto c = mav::decode<mav::CommandLong>(r.frame)) answer(*c, r.frame.sysid(), r.frame.compid());
      if (auto ts = mav::decode<mav::Timesync>(r.frame); ts && ts->tc1 == 0 && answer_timesync) {
        mav::Timesync a;
        a.tc1 = 123456789;
        a.ts1 = ts->ts1;
        a.target_system = r.frame.sysid();
        a.target_component = r.frame.compid();
        queue(a);
      }
    }
  }

  void heartbeat() {
    mav::Heartbeat hb;
    hb.type = mav::MavType::vtol_tiltrotor;
    hb.autopilot = mav::MavAutopilot::px4;
    hb.base_mode = static_cast<std::uint8_t>(mav::mode_flag::custom_mode_enabled | (armed ? mav::mode_flag::safety_armed : 0));
    hb.custom_mode = custom_mode;
    hb.system_status = armed ? mav::MavState::active : mav::MavState::standby;
    queue(hb);
  }
  void local_position() {
    mav::LocalPositionNed p;
    p.x = position.x();
    p.y = position.y();
    p.z = position.z();
    queue(p);
  }
  template <class M>
  void queue(const M& m) {
    outbox.push_back(sender_.encode(m));
  }
  // Hands the queued replies to the bridge, one datagram each.
  void deliver(Bridge& bridge, RecordingOutput& out) {
    while (!outbox.empty()) {
      const mav::Frame f = outbox.front();
      outbox.pop_front();
      bridge.on_datagram(f.bytes(), out.now, out);
    }
  }

  template <class M>
  [[nodiscard]] std::vector<std::pair<M, Instant>> received() const {
    std::vector<std::pair<M, Instant>> r;
    for (const auto& x : log)
      if (auto m = mav::decode<M>(x.frame)) r.emplace_back(*m, x.at);
    return r;
  }

  std::vector<Received> log;
  std::deque<mav::Frame> outbox;
  std::vector<mav::CommandLong> commands;

 private:
  // As PX4: the acknowledgement goes to the system and component that sent the command.
  void answer(const mav::CommandLong& c, std::uint8_t from_system, std::uint8_t from_component) {
    commands.push_back(c);
    mav::CommandAck ack;
    ack.command = c.command;
    ack.target_system = from_system;
    ack.target_component = from_component;
    if (c.command == mav::MavCmd::do_set_mode) {
      if (drop_mode_commands > 0) {
        --drop_mode_commands;
        return;
      }
      ack.result = mode_result;
      if (mode_result == mav::MavResult::accepted && apply_mode) {
        if (auto m = mav::px4_mode_from_command(c)) custom_mode = mav::encode_px4_custom_mode(*m);
      }
    } else if (c.command == mav::MavCmd::component_arm_disarm) {
      ack.result = arm_result;
      if (arm_result == mav::MavResult::accepted) armed = c.param1 == 1.0F;
    }
    queue(ack);
  }

  mav::Sender sender_;
};

}  // namespace vdt::d2p::testing
