#include "aircraft_group.hpp"

#include <array>
#include <chrono>

#include "vdt/app/pacer.hpp"
#include "vdt/mavlink/error.hpp"

namespace vdt::vehicle_sim {

namespace mr = mavlink_router;
using Clock = std::chrono::steady_clock;

namespace {
mr::UdpLink open_link(std::string name, const mr::Ipv4Address& bind, double peer_timeout_s) {
  mr::EndpointConfig c;
  c.name = std::move(name);
  c.mode = mr::EndpointMode::server;
  c.address = bind;
  c.allow_remote = !bind.is_loopback();
  c.peer_timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(peer_timeout_s));
  return mr::UdpLink(std::move(c));
}
}  // namespace

AircraftGroup::AircraftGroup(std::vector<AircraftSpec> specs, bool shared_link, const vehicle::Kp2Parameters& params,
                             const control::ControlGains& gains, std::shared_ptr<const aero::AeroDb> aerodb,
                             const app::Logger& log)
    : log_(log),
      physics_rate_hz_(specs.at(0).config.physics_rate_hz),
      speed_(specs.at(0).config.speed) {
  for (auto& spec : specs) {
    const VehicleSimConfig& c = spec.config;
    Aircraft a;
    const std::size_t links = c.gcs_bind ? 2 : 1;
    a.loop = std::make_unique<VehicleLoop>(c, params, gains, spec.signing, links, aerodb);
    const std::size_t me = aircraft_.size();
    for (std::size_t l = 0; l < links; ++l) {
      const std::string name = l == 0 ? "offboard" : "gcs";
      std::size_t socket = sockets_.size();
      if (shared_link && me > 0) {
        socket = aircraft_.front().socket_of_link.at(l);  // the first aircraft opened it
      } else {
        sockets_.push_back(
            std::make_unique<mr::UdpLink>(open_link(name, l == 0 ? c.bind : *c.gcs_bind, c.peer_timeout_s)));
        listeners_.emplace_back();
        const auto local = sockets_.back()->local_address();
        log_.info("link.open", {{"link", name}, {"instance", spec.instance}, {"sysid", static_cast<int>(c.px4.sysid)},
                                {"local", mr::to_string(local)}, {"port", static_cast<int>(local.port)},
                                {"shared", shared_link}});
      }
      a.socket_of_link.push_back(socket);
      listeners_.at(socket).emplace_back(me, l);
    }
    a.last_mode = a.loop->commander().nav_state();
    a.spec = std::move(spec);
    aircraft_.push_back(std::move(a));
  }
}

double AircraftGroup::sim_time() const { return aircraft_.empty() ? 0.0 : aircraft_.front().loop->time(); }

void AircraftGroup::receive_all() {
  // Up to 1024 datagrams per link and physics frame: a shared link carries every aircraft's setpoints and
  // commands (100 vehicles at 30 Hz are ~35 per 10 ms frame), and a flooding sender still leaves the physics
  // its frame.
  constexpr std::size_t kMaxPerFrame = 1024;
  std::array<std::uint8_t, 65536> buffer{};
  for (std::size_t s = 0; s < sockets_.size(); ++s) {
    mr::UdpLink& l = *sockets_[s];
    l.drain(buffer, Clock::now(), [&](const mr::LinkDatagram& d) {
      if (d.peer_locked) {
        log_.info("link.peer", {{"link", l.name()}, {"instance", aircraft_.at(listeners_[s].front().first).spec.instance},
                                {"peer", mr::to_string(d.from)}, {"replaced", d.peer_replaced}});
      }
      // On a shared link every aircraft parses the datagram and keeps what is addressed to it (PX4 drops
      // commands and setpoints for other system ids, and so does Px4Node).
      for (const auto& [a, link] : listeners_[s]) aircraft_[a].loop->receive(link, d.bytes);
    }, kMaxPerFrame);
  }
}

void AircraftGroup::send_all() {
  for (Aircraft& a : aircraft_) {
    for (std::size_t link = 0; link < a.socket_of_link.size(); ++link) {
      mr::UdpLink& l = *sockets_[a.socket_of_link[link]];
      for (const auto& f : a.loop->take_outgoing(link)) {
        if (l.send(f) == mr::SendOutcome::no_peer) break;  // nobody to talk to yet: PX4 drops too
      }
    }
  }
}

void AircraftGroup::log_modes() {
  for (Aircraft& a : aircraft_) {
    const auto& c = a.loop->commander();
    if (c.nav_state() == a.last_mode && c.armed() == a.last_armed) continue;
    log_.info("vehicle.mode", {{"instance", a.spec.instance}, {"sysid", static_cast<int>(a.spec.config.px4.sysid)},
                               {"mode", std::string(px4sim::name(c.nav_state()))}, {"armed", c.armed()},
                               {"t", a.loop->time()}});
    a.last_mode = c.nav_state();
    a.last_armed = c.armed();
  }
}

void AircraftGroup::run(const app::StopSignal& stop) {
  // Every frame steps the models by 1 / physics_rate_hz; frames due at that period / speed of wall time. A
  // model that falls behind catches up frame by frame (simulated time never jumps); a frame more than 50 ms
  // late is an overrun.
  app::PacerConfig pace;
  pace.period = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(1.0 / physics_rate_hz_ / speed_));
  pace.policy = app::OverrunPolicy::catch_up;
  pace.late_after = std::chrono::milliseconds(50);
  app::Pacer pacer(Clock::now(), pace);
  while (!stop.stop_requested()) {
    receive_all();
    for (Aircraft& a : aircraft_) a.loop->step();
    send_all();
    log_modes();
    pacer.advance(Clock::now());
    overruns_ = pacer.counts().overruns;
    pacer.sleep();
  }
  log_counters();
}

void AircraftGroup::log_counters() const {
  for (const Aircraft& a : aircraft_) {
    for (std::size_t i = 0; i < a.socket_of_link.size(); ++i) {
      const mr::UdpLink& l = *sockets_[a.socket_of_link[i]];
      const auto& ps = a.loop->node(i).parser_stats();
      const auto& nc = a.loop->node(i).counters();
      const auto& pc = a.loop->node(i).param_counters();
      const auto& mc = a.loop->node(i).mission_counters();
      // The socket's own counts (foreign senders, frames out) are the link's, shared on a shared link.
      log_.info("vehicle_sim.link",
                {{"link", l.name()}, {"instance", a.spec.instance}, {"sysid", static_cast<int>(a.spec.config.px4.sysid)},
                 {"frames_in", ps.frames}, {"parser_errors", ps.errors()},
                 {"unsigned_rejected", ps.unsigned_rejected}, {"replay", ps.replay}, {"bad_signature", ps.bad_signature},
                 {"signing_rejected", px4sim::signing_rejections(ps, nc)},
                 {"setup_signing_accepted", nc.setup_signing_accepted}, {"setup_signing_refused", nc.setup_signing_refused},
                 {"commands", nc.commands}, {"ignored_target", nc.ignored_target},
                 {"setpoints_accepted", nc.setpoints_accepted}, {"setpoints_rejected", nc.setpoints_rejected},
                 {"param_sets", pc.sets_accepted}, {"param_sets_refused", pc.sets_refused},
                 {"mission_uploads", mc.uploads}, {"mission_uploads_failed", mc.uploads_failed},
                 {"foreign_refused", l.stats().rx_foreign}, {"frames_out", l.stats().tx_frames},
                 {"send_errors", l.stats().drop_would_block + l.stats().tx_errors}});
    }
  }
}

}  // namespace vdt::vehicle_sim
