// The radio link of the scenario as a UDP relay between the gateway and the aircraft: it forwards every
// datagram of the two unchanged (a stranger's are dropped), can be cut (both directions lost) to play a link
// outage or impaired (a share of the datagrams lost at random, alone or in bursts, the rest delayed, with
// jitter that reorders them) to play a poor radio, and reads the MAVLink going through so
// the scenario can say what actually reached the aircraft and what the aircraft did — also while cut,
// because it still hears the aircraft's side (like a ground probe next to the aircraft).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "loss_process.hpp"
#include "vdt/mavlink/mavlink.hpp"
#include "vdt/mavlink_router/udp_socket.hpp"

namespace vdt::scenario {

struct RelayLog {
  struct ModeCommand {
    int64_t wall_ns;
    mavlink::Px4Mode mode;
    bool forwarded;
  };
  struct Ack {
    int64_t wall_ns;
    mavlink::MavCmd command;
    mavlink::MavResult result;
    bool forwarded;
  };
  struct Mode {
    int64_t wall_ns;
    uint32_t custom_mode;
    bool armed;
  };
  struct Text {
    int64_t wall_ns;
    std::string text;
  };
  std::vector<int64_t> setpoints_offered;     // SET_POSITION_TARGET_LOCAL_NED from the gateway, lost or not
  std::vector<int64_t> setpoints_lost;        // those the relay dropped (cut or impaired), when offered
  std::vector<int64_t> setpoints_forwarded;   // those handed on to the aircraft, when (after any added delay)
  uint64_t setpoints_out_of_order = 0;        // handed on after a newer one (time_boot_ms), by the jitter
  std::vector<ModeCommand> mode_commands;     // DO_SET_MODE from the gateway
  std::vector<Ack> acks;                      // COMMAND_ACK from the aircraft
  std::vector<Mode> aircraft_modes;           // each HEARTBEAT whose mode or armed flag changed
  std::vector<Text> status_texts;             // STATUSTEXT from the aircraft
  uint64_t dropped_up = 0, dropped_down = 0;  // datagrams lost (cut, or impaired)
};

// Both directions alike. Each direction draws from its own generator, seeded afresh by every impair(), so the
// n-th datagram after the impairment starts has the same fate in every run, whatever the other direction
// does.
struct LinkImpairment {
  double loss_ratio = 0.0;             // mean share lost, 0..1
  std::optional<double> burst_length;  // mean run of consecutive losses (LossProcess); none: independent
  double delay_s = 0.0;                // added to every datagram that is not lost
  double jitter_s = 0.0;               // plus 0..jitter_s (uniform) each, so they overtake each other
};

class LinkRelay {
 public:
  // Listens for the gateway on 127.0.0.1 (a free port) and talks to the aircraft at 127.0.0.1:aircraft_port.
  explicit LinkRelay(uint16_t aircraft_port);
  uint16_t gateway_port() const { return to_gateway_.local_address().port; }

  void cut();  // also what is still in flight (delayed by an impairment) is lost
  void restore() { cut_ = false; }
  void impair(const LinkImpairment& i);  // throws std::invalid_argument for an impossible loss process
  void clear_impairment() { impair({}); }
  RelayLog log() const;

 private:
  void loop(std::stop_token stop);
  void from_gateway(std::span<const uint8_t> datagram, int64_t at);
  void from_aircraft(std::span<const uint8_t> datagram, int64_t at);
  // False when the datagram is lost; else sent now or queued for its delay (relay thread only). A setpoint's
  // delivery is logged when it actually leaves for the aircraft.
  bool pass(std::span<const uint8_t> datagram, std::mt19937& random, LossProcess& loss,
            mavlink_router::UdpSocket& via, const mavlink_router::Ipv4Address& to,
            std::optional<uint32_t> setpoint_ms);
  void flush_due();
  void new_gateway(const mavlink_router::Ipv4Address& from);
  void delivered(std::optional<uint32_t> setpoint_ms);

  struct Delayed {
    std::vector<uint8_t> bytes;
    mavlink_router::UdpSocket* via;
    mavlink_router::Ipv4Address to;
    std::optional<uint32_t> setpoint_ms;  // a setpoint's time_boot_ms
  };

  mavlink_router::UdpSocket to_gateway_, to_aircraft_;
  mavlink_router::Ipv4Address aircraft_;
  std::optional<mavlink_router::Ipv4Address> gateway_;  // relay thread only
  mavlink::StreamParser up_parser_, down_parser_;
  std::atomic<bool> cut_{false};
  LinkImpairment impairment_;             // under mutex_
  std::mt19937 up_random_, down_random_;  // under mutex_
  LossProcess up_loss_, down_loss_;       // under mutex_; each direction has its own burst state
  std::uniform_real_distribution<double> jitter_{0.0, 0.0};
  std::multimap<std::chrono::steady_clock::time_point, Delayed> delayed_;  // by due time; under mutex_
  std::optional<uint32_t> last_setpoint_ms_;                               // the newest handed on
  mutable std::mutex mutex_;
  RelayLog log_;
  std::optional<std::pair<uint32_t, bool>> last_mode_;
  std::jthread thread_;  // last: stops before the members it uses go
};

}  // namespace vdt::scenario
