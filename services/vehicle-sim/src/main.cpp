// vehicle-sim: the aircraft stand-in. It speaks only MAVLink over UDP, on PX4 SITL's offboard/API link
// (server 127.0.0.1:14580, locked onto the first sender) and optionally its ground-station link (18570), so a
// bridge or a ground station that works against it also works against a real PX4. Inside: the KP-2 model with the "real aircraft" parameter set, the libs/control
// autopilot and PX4's commander rules (vdt::px4sim). No DDS (docs/VEHICLE_SIM.md).
#include <chrono>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

#include "sim_config.hpp"
#include "vdt/app/logger.hpp"
#include "vdt/app/program.hpp"
#include "vdt/app/stop_signal.hpp"
#include "vdt/control/gains.hpp"
#include "vdt/mavlink/error.hpp"
#include "vdt/mavlink_router/peer_lock.hpp"
#include "vdt/mavlink_router/udp_socket.hpp"
#include "vdt/vehicle/load_parameters.hpp"
#include "vehicle_loop.hpp"

namespace {

namespace mr = vdt::mavlink_router;
namespace vs = vdt::vehicle_sim;

vdt::mavlink::SigningKey read_key(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw vdt::config::ConfigError(file.string(), 0, 0, "vehicle_sim.signing.key_file", "cannot be read");
  std::string hex;
  in >> hex;  // the first word: 64 hex digits
  try {
    return vdt::mavlink::SigningKey::from_hex(hex);
  } catch (const vdt::mavlink::MavlinkError& e) {
    throw vdt::config::ConfigError(file.string(), 1, 0, "vehicle_sim.signing.key_file", e.what());
  }
}

// One UDP link of the vehicle: its socket, the peer it locked onto and what it counted.
struct LinkIo {
  LinkIo(std::string link_name, const mr::Ipv4Address& bind, double peer_timeout_s)
      : name(std::move(link_name)),
        socket(bind),
        peer(std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(peer_timeout_s))) {}
  std::string name;
  mr::UdpSocket socket;
  mr::PeerLock peer;
  std::uint64_t refused = 0, sent = 0, send_errors = 0;
};

}  // namespace

int main(int argc, char** argv) {
  vdt::app::StopSignal stop;  // before any other thread
  const std::string name = "vehicle-sim";
  CLI::App cli{"vehicle-sim: a KP-2 that speaks MAVLink over UDP like PX4 SITL (offboard link, server on "
               "127.0.0.1:14580 locked onto the first sender)",
               name};
  vdt::app::CommonOptions common;
  vdt::app::add_common_options(cli, common);
  bool check_config = false;
  std::optional<int> port;
  std::optional<int> gcs_port;
  std::optional<double> speed;
  cli.add_flag("--check-config", check_config, "validate the configuration and exit");
  cli.add_option("--port", port, "UDP port to listen on (0: any free port, logged in link.open)")
      ->check(CLI::Range(0, 65535));
  cli.add_option("--gcs-port", gcs_port,
                 "enable the ground-station link (PX4 SITL's 18570) on this UDP port (0: any free port)")
      ->check(CLI::Range(0, 65535));
  cli.add_option("--speed", speed, "simulated seconds per wall-clock second (0.1..50)")->check(CLI::Range(0.1, 50.0));
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e) == 0 ? vdt::app::kExitOk : vdt::app::kExitUsage;
  }

  return vdt::app::run_guarded(name, [&]() -> int {
    auto doc = vdt::app::load_config(common);
    vs::VehicleSimConfig config = vs::read_vehicle_sim_config(doc.root());
    doc.reject_unknown_keys();
    const vdt::vehicle::Kp2Parameters params =
        config.vehicle_file ? vdt::vehicle::load_kp2_parameters_file(*config.vehicle_file) : vdt::vehicle::Kp2Parameters{};
    const vdt::control::ControlGains gains =
        config.gains_file ? vdt::control::load_control_gains_file(*config.gains_file) : vdt::control::ControlGains{};
    std::optional<vdt::px4sim::SigningOptions> signing;
    if (config.signing_key_file) {
      signing = vdt::px4sim::SigningOptions{read_key(*config.signing_key_file), config.signing_required,
                                            config.signing_link_id, vdt::mavlink::system_unix_us};
    }
    if (port) config.bind.port = static_cast<std::uint16_t>(*port);
    if (gcs_port) {
      config.gcs_bind = config.gcs_bind.value_or(mr::loopback(18570));
      config.gcs_bind->port = static_cast<std::uint16_t>(*gcs_port);
    }
    if (speed) config.speed = *speed;
    if (check_config) {
      std::cout << doc.source() << ": configuration is valid\n";
      return vdt::app::kExitOk;
    }
    vdt::app::Logger log(name, vdt::app::parse_log_level(common.log_level),
                         vdt::app::parse_log_format(common.log_format));

    std::vector<std::unique_ptr<LinkIo>> links;
    links.push_back(std::make_unique<LinkIo>("offboard", config.bind, config.peer_timeout_s));
    if (config.gcs_bind) links.push_back(std::make_unique<LinkIo>("gcs", *config.gcs_bind, config.peer_timeout_s));
    vs::VehicleLoop loop(config, params, gains, signing, links.size());
    for (const auto& l : links) {
      const auto local = l->socket.local_address();
      log.info("link.open", {{"link", l->name}, {"local", mr::to_string(local)}, {"port", static_cast<int>(local.port)}});
    }
    log.info("vehicle_sim.ready",
             {{"config", doc.source()}, {"sysid", static_cast<int>(config.px4.sysid)},
              {"physics_hz", config.physics_rate_hz}, {"speed", config.speed},
              {"signing", !config.signing_key_file ? std::string("off")
                                                   : config.signing_required ? "required" : "optional"},
              {"links", static_cast<int>(links.size())}, {"version", std::string(vdt::app::version())}});
    log.flush();

    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    std::array<std::uint8_t, 65536> buffer{};
    std::uint64_t overruns = 0;
    auto last_mode = loop.commander().nav_state();
    bool last_armed = false;
    while (!stop.stop_requested()) {
      for (std::size_t i = 0; i < links.size(); ++i) {
        LinkIo& l = *links[i];
        for (;;) {  // drain every datagram waiting
          const mr::ReceiveResult r = l.socket.receive(buffer);
          if (r.status != mr::IoStatus::done) break;
          const std::span<const std::uint8_t> datagram(buffer.data(), r.size);
          const auto admit =
              l.peer.admit(r.from, Clock::now(), [&] { return vdt::mavlink::holds_checked_frame(datagram); });
          if (admit == mr::PeerLock::Admit::refused) {
            ++l.refused;
            continue;
          }
          if (admit == mr::PeerLock::Admit::locked) {
            log.info("link.peer", {{"link", l.name}, {"peer", mr::to_string(r.from)}, {"replaced", l.peer.replaced()}});
          }
          loop.receive(i, datagram);
        }
      }
      loop.step();
      for (std::size_t i = 0; i < links.size(); ++i) {
        LinkIo& l = *links[i];
        for (const auto& f : loop.take_outgoing(i)) {
          if (!l.peer.peer()) break;  // nobody to talk to yet: PX4 drops too
          if (l.socket.send_to(f.bytes(), *l.peer.peer()).status == mr::IoStatus::done) {
            ++l.sent;
          } else {
            ++l.send_errors;
          }
        }
      }
      const auto& c = loop.commander();
      if (c.nav_state() != last_mode || c.armed() != last_armed) {
        log.info("vehicle.mode", {{"mode", std::string(vdt::px4sim::name(c.nav_state()))},
                                  {"armed", c.armed()}, {"t", loop.time()}});
        last_mode = c.nav_state();
        last_armed = c.armed();
      }
      const auto deadline =
          start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(loop.time() / config.speed));
      if (Clock::now() > deadline + std::chrono::milliseconds(50)) {
        ++overruns;  // the model could not keep up; time stretches rather than jumping
      } else {
        std::this_thread::sleep_until(deadline);
      }
    }
    for (std::size_t i = 0; i < links.size(); ++i) {
      const LinkIo& l = *links[i];
      const auto& ps = loop.node(i).parser_stats();
      const auto& nc = loop.node(i).counters();
      const auto& pc = loop.node(i).param_counters();
      const auto& mc = loop.node(i).mission_counters();
      log.info("vehicle_sim.link",
               {{"link", l.name}, {"frames_in", ps.frames}, {"parser_errors", ps.errors()},
                {"unsigned_rejected", ps.unsigned_rejected}, {"replay", ps.replay}, {"bad_signature", ps.bad_signature},
                {"commands", nc.commands}, {"setpoints_accepted", nc.setpoints_accepted},
                {"setpoints_rejected", nc.setpoints_rejected}, {"param_sets", pc.sets_accepted},
                {"param_sets_refused", pc.sets_refused}, {"mission_uploads", mc.uploads},
                {"mission_uploads_failed", mc.uploads_failed}, {"foreign_refused", l.refused}, {"frames_out", l.sent},
                {"send_errors", l.send_errors}});
    }
    const auto& ps = loop.node(0).parser_stats();
    const auto& nc = loop.node(0).counters();
    log.info("vehicle_sim.stop",
             {{"signal", stop.signal_number()}, {"sim_time_s", loop.time()}, {"frames_in", ps.frames},
              {"parser_errors", ps.errors()}, {"unsigned_rejected", ps.unsigned_rejected}, {"replay", ps.replay},
              {"bad_signature", ps.bad_signature}, {"commands", nc.commands},
              {"setpoints_accepted", nc.setpoints_accepted}, {"setpoints_rejected", nc.setpoints_rejected},
              {"foreign_refused", links[0]->refused}, {"frames_out", links[0]->sent},
              {"send_errors", links[0]->send_errors}, {"overruns", overruns}});
    return vdt::app::kExitOk;
  });
}
