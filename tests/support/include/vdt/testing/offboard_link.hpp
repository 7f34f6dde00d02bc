// The ground end of an offboard link to vehicle-sim over real loopback UDP, for the tests that fly it: a GCS
// heartbeat at 1 Hz, an optional setpoint stream at 20 Hz, and every frame it hears parsed (verified, when the
// parser has a key) and handed to on_frame(). Each test's client derives from it and records what it needs.
// Header-only: the tests that use it link vdt::mavlink and vdt::mavlink_router already.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <span>

#include "vdt/mavlink/mavlink.hpp"
#include "vdt/mavlink_router/udp_socket.hpp"

namespace vdt::testing {

class OffboardLink {
 public:
  using Clock = std::chrono::steady_clock;

  OffboardLink(mavlink_router::Ipv4Address vehicle, mavlink::Sender sender, mavlink::StreamParser parser)
      : socket_(mavlink_router::loopback(0)),
        vehicle_(vehicle),
        sender_(std::move(sender)),
        parser_(std::move(parser)) {}
  virtual ~OffboardLink() = default;
  OffboardLink(const OffboardLink&) = delete;
  OffboardLink& operator=(const OffboardLink&) = delete;

  template <class M>
  mavlink::Frame send(const M& msg) {
    const mavlink::Frame f = sender_.encode(msg);
    send_frame(f);
    return f;
  }
  // Any frame, as it is: also one made by somebody else's sender (a stranger on the same radio).
  void send_frame(const mavlink::Frame& f) { socket_.send_to(f.bytes(), vehicle_); }

  // Keeps the link going for up to `timeout` (at least one round); true as soon as `until` returned true for a
  // frame. Every frame goes to on_frame() first.
  bool pump(std::chrono::milliseconds timeout, const std::function<bool(const mavlink::Frame&)>& until = {}) {
    const auto end = Clock::now() + timeout;
    do {
      const auto now = Clock::now();
      if (now >= next_heartbeat_) {
        mavlink::Heartbeat hb;
        hb.type = mavlink::MavType::gcs;
        hb.autopilot = mavlink::MavAutopilot::invalid;
        send(hb);
        next_heartbeat_ = now + std::chrono::seconds(1);
      }
      if (stream && now >= next_setpoint_) {
        send(setpoint);
        next_setpoint_ = now + std::chrono::milliseconds(50);
      }
      if (every_tick) every_tick();
      if (!socket_.wait_readable(poll)) continue;
      for (;;) {
        const auto r = socket_.receive(buffer_);
        if (r.status != mavlink_router::IoStatus::done) break;
        bool hit = false;
        parser_.feed_datagram(std::span<const std::uint8_t>(buffer_.data(), r.size), [&](const mavlink::Frame& f) {
          on_frame(f);
          if (!hit && until && until(f)) hit = true;
        });
        if (hit) return true;
      }
    } while (Clock::now() < end);
    return false;
  }

  [[nodiscard]] const mavlink::StreamParser& parser() const { return parser_; }

  bool stream = false;
  mavlink::SetPositionTargetLocalNed setpoint;
  std::function<void()> every_tick;               // once per round, before waiting for frames
  std::chrono::milliseconds poll{5};              // how long one round waits for a datagram

 protected:
  virtual void on_frame(const mavlink::Frame& /*frame*/) {}

 private:
  mavlink_router::UdpSocket socket_;
  mavlink_router::Ipv4Address vehicle_;
  mavlink::Sender sender_;
  mavlink::StreamParser parser_;
  std::array<std::uint8_t, 65536> buffer_{};
  Clock::time_point next_heartbeat_{};
  Clock::time_point next_setpoint_{};
};

}  // namespace vdt::testing
