#include "link_relay.hpp"

#include <poll.h>

#include <array>
#include <chrono>

#include "vdt/runtime/health.hpp"

namespace vdt::scenario {
namespace {
namespace mav = vdt::mavlink;
namespace mr = vdt::mavlink_router;
using vdt::runtime::wall_clock_ns;
constexpr std::mt19937::result_type up_seed = 20261213, down_seed = 20261214;
}  // namespace

LinkRelay::LinkRelay(uint16_t aircraft_port)
    : to_gateway_(mr::loopback(0)),
      to_aircraft_(mr::loopback(0)),
      aircraft_(mr::loopback(aircraft_port)),
      thread_([this](std::stop_token s) { loop(s); }) {}

void LinkRelay::cut() {
  std::lock_guard lock(mutex_);
  cut_ = true;
  for (const auto& [due, d] : delayed_) {
    if (d.via == &to_aircraft_) {
      ++log_.dropped_up;
      if (d.setpoint_ms) log_.setpoints_lost.push_back(wall_clock_ns());
    } else {
      ++log_.dropped_down;
    }
  }
  delayed_.clear();
}

void LinkRelay::impair(const LinkImpairment& i) {
  std::lock_guard lock(mutex_);
  const LossProcess loss(i.loss_ratio, i.burst_length);  // before anything changes, in case it throws
  up_loss_ = loss;
  down_loss_ = loss;
  impairment_ = i;
  jitter_ = std::uniform_real_distribution<double>(0.0, i.jitter_s);
  up_random_.seed(up_seed);
  down_random_.seed(down_seed);
}

bool LinkRelay::pass(std::span<const uint8_t> datagram, std::mt19937& random, LossProcess& loss,
                     mr::UdpSocket& via, const mr::Ipv4Address& to, std::optional<uint32_t> setpoint_ms) {
  if (loss.lose(random)) return false;
  const double delay_s = impairment_.delay_s + (impairment_.jitter_s > 0.0 ? jitter_(random) : 0.0);
  if (delay_s > 0.0) {
    const auto due = std::chrono::steady_clock::now() +
                     std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(delay_s));
    delayed_.emplace(due, Delayed{{datagram.begin(), datagram.end()}, &via, to, setpoint_ms});
  } else {
    (void)via.send_to(datagram, to);
    delivered(setpoint_ms);
  }
  return true;
}

void LinkRelay::delivered(std::optional<uint32_t> setpoint_ms) {
  if (!setpoint_ms) return;
  log_.setpoints_forwarded.push_back(wall_clock_ns());
  if (last_setpoint_ms_ && *setpoint_ms < *last_setpoint_ms_) {
    ++log_.setpoints_out_of_order;
    return;
  }
  last_setpoint_ms_ = setpoint_ms;
}

void LinkRelay::flush_due() {
  std::lock_guard lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  while (!delayed_.empty() && delayed_.begin()->first <= now) {
    const Delayed& d = delayed_.begin()->second;
    (void)d.via->send_to(d.bytes, d.to);
    delivered(d.setpoint_ms);
    delayed_.erase(delayed_.begin());
  }
}

void LinkRelay::new_gateway(const mr::Ipv4Address& from) {
  std::lock_guard lock(mutex_);
  gateway_ = from;
  last_setpoint_ms_.reset();  // its time_boot_ms starts again
}

RelayLog LinkRelay::log() const {
  std::lock_guard lock(mutex_);
  return log_;
}

void LinkRelay::loop(std::stop_token stop) {
  std::vector<uint8_t> buf(65536);
  std::array<pollfd, 2> fds{pollfd{to_gateway_.fd(), POLLIN, 0}, pollfd{to_aircraft_.fd(), POLLIN, 0}};
  while (!stop.stop_requested()) {
    bool waiting;
    {
      std::lock_guard lock(mutex_);
      waiting = !delayed_.empty();
    }
    const int ready = ::poll(fds.data(), fds.size(), waiting ? 1 : 20);
    flush_due();
    if (ready <= 0) continue;
    for (;;) {
      const auto r = to_gateway_.receive(buf);
      if (r.status != mr::IoStatus::done) break;
      const std::span<const uint8_t> datagram(buf.data(), r.size);
      if (gateway_ != r.from) {
        // Its client socket: a restarted gateway has a new one. A sender that does not speak MAVLink (DDS
        // discovery reaching this ephemeral port) is not the gateway and is not passed on.
        if (!mav::holds_checked_frame(datagram)) continue;
        new_gateway(r.from);
      }
      from_gateway(datagram, wall_clock_ns());
    }
    for (;;) {
      const auto r = to_aircraft_.receive(buf);
      if (r.status != mr::IoStatus::done) break;
      if (r.from != aircraft_) continue;  // like the gateway: only the aircraft's address is heard
      from_aircraft({buf.data(), r.size}, wall_clock_ns());
    }
  }
}

void LinkRelay::from_gateway(std::span<const uint8_t> datagram, int64_t at) {
  std::lock_guard lock(mutex_);
  std::optional<uint32_t> setpoint_ms;
  std::vector<mav::Px4Mode> modes;
  up_parser_.feed_datagram(datagram, [&](const mav::Frame& f) {
    if (auto sp = mav::decode<mav::SetPositionTargetLocalNed>(f)) {
      setpoint_ms = sp->time_boot_ms;
    } else if (auto c = mav::decode<mav::CommandLong>(f)) {
      if (auto m = mav::px4_mode_from_command(*c)) modes.push_back(*m);
    }
  });
  if (setpoint_ms) log_.setpoints_offered.push_back(at);
  const bool forward = !cut_ && pass(datagram, up_random_, up_loss_, to_aircraft_, aircraft_, setpoint_ms);
  if (!forward) {
    ++log_.dropped_up;
    if (setpoint_ms) log_.setpoints_lost.push_back(at);
  }
  for (const auto m : modes) log_.mode_commands.push_back({at, m, forward});
}

void LinkRelay::from_aircraft(std::span<const uint8_t> datagram, int64_t at) {
  std::lock_guard lock(mutex_);
  const bool forward = !cut_ && gateway_.has_value() &&
                       pass(datagram, down_random_, down_loss_, to_gateway_, *gateway_, std::nullopt);
  if (!forward) ++log_.dropped_down;
  down_parser_.feed_datagram(datagram, [&](const mav::Frame& f) {
    if (auto hb = mav::decode<mav::Heartbeat>(f)) {
      const bool armed = (hb->base_mode & mav::mode_flag::safety_armed) != 0;
      const std::pair<uint32_t, bool> now{hb->custom_mode, armed};
      if (!last_mode_ || *last_mode_ != now) log_.aircraft_modes.push_back({at, hb->custom_mode, armed});
      last_mode_ = now;
    } else if (auto a = mav::decode<mav::CommandAck>(f)) {
      log_.acks.push_back({at, a->command, a->result, forward});
    } else if (auto t = mav::decode<mav::Statustext>(f)) {
      log_.status_texts.push_back({at, std::string(t->text_view())});
    }
  });
}

}  // namespace vdt::scenario
