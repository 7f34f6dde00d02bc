#pragma once

// The d2p-gateway's wiring: one d2p::Bridge per vehicle, each with its own client UDP socket to its aircraft,
// fed from the bus (twin VehicleState, the twin's ServiceHealth, EngagementCommand) and publishing what the
// bridges produce (ControlSetpoint per datagram, physical VehicleState per telemetry update, re-anchors,
// LinkStatus at a fixed rate and on change, Events).
//
// Threads: a stream thread ticks every bridge at the stream rate against absolute steady-clock deadlines
// (start + tick_phase + k * period on the bridges' shared slot grid, so the period never drifts), a receive
// thread waits on every socket, and the DDS listener threads hand in twin states and commands. With
// setpoint_trigger twin_arrival the listener only leaves the newest twin sample for the stream thread (and
// wakes it when one falls due); the stream thread hands it to the bridge, which sends the setpoint at once.
// Each bridge has its own mutex; bus writes happen after it is released.

#include <atomic>
#include <functional>
#include <memory>
#include <stop_token>
#include <string>
#include <vector>

#include "vdt/bus/participant.hpp"
#include "vdt/d2p_gateway/config.hpp"

namespace vdt::d2p_gateway {

struct GatewayHooks {
  // An Event for the bus (the service passes ServiceContext::event).
  std::function<void(d2p::EventSeverity, const std::string& code, const std::string& text, const std::string& vehicle)> event =
      [](d2p::EventSeverity, const std::string&, const std::string&, const std::string&) {};
  std::function<void(const std::string& what)> log = [](const std::string&) {};
};

struct GatewayStats {
  std::uint64_t ticks = 0;
  // Ticks that finished more than a period after their due time; the ticks then already a period past are
  // skipped (vdt::app::Pacer, skip policy).
  std::uint64_t overruns = 0;
  std::uint64_t send_failures = 0;
};

class Gateway {
 public:
  // Opens the sockets and the bus endpoints; throws on a bad signing key file or a socket error.
  Gateway(bus::Participant& participant, GatewayConfig config, GatewayHooks hooks = {});
  ~Gateway();
  Gateway(const Gateway&) = delete;
  Gateway& operator=(const Gateway&) = delete;

  // Runs until `stop`; then disengages every engaged aircraft with the configured action (waiting up to
  // `drain` for the answers) and returns.
  void run(std::stop_token stop, std::chrono::milliseconds drain = std::chrono::milliseconds(1500));

  // The local address of vehicle i's socket (where the aircraft's telemetry must go).
  [[nodiscard]] std::string local_endpoint(std::size_t i) const;
  [[nodiscard]] GatewayStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vdt::d2p_gateway
