// vehicle-sim: the aircraft stand-in. It speaks only MAVLink over UDP, on PX4 SITL's offboard/API link
// (server 127.0.0.1:14580, locked onto the first sender) and optionally its ground-station link (18570), so a
// bridge or a ground station that works against it also works against a real PX4. Several aircraft in one
// process as PX4's multi-vehicle SITL runs them (--instances N: port + i, MAV_SYS_ID + i; aircraft_group.hpp). Inside: the KP-2 model with the "real aircraft" parameter set, the libs/control
// autopilot and PX4's commander rules (vdt::px4sim). No DDS (docs/VEHICLE_SIM.md).
#include <chrono>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "sim_config.hpp"
#include "vdt/app/logger.hpp"
#include "vdt/app/program.hpp"
#include "vdt/app/stop_signal.hpp"
#include "vdt/control/gains.hpp"
#include "vdt/mavlink/error.hpp"
#include "vdt/vehicle/aerodb_location.hpp"
#include "vdt/vehicle/load_parameters.hpp"
#include "aircraft_group.hpp"

namespace {

namespace mr = vdt::mavlink_router;
namespace vs = vdt::vehicle_sim;

// The aircraft's key file (vdt::px4sim::SigningKeyStore): mode 600 and 64 hex digits if it exists; a missing
// file is an aircraft not provisioned yet (SETUP_SIGNING on the trusted link writes it).
std::shared_ptr<vdt::px4sim::SigningKeyStore> open_key_store(const std::filesystem::path& file) {
  try {
    return std::make_shared<vdt::px4sim::SigningKeyStore>(file);
  } catch (const vdt::mavlink::MavlinkError& e) {
    throw vdt::config::ConfigError(file.string(), 1, 0, "vehicle_sim.signing.key_file", e.what());
  }
}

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
  std::optional<int> instances;
  std::optional<int> threads;
  cli.add_flag("--check-config", check_config, "validate the configuration and exit");
  cli.add_option("--port", port, "UDP port to listen on (0: any free port, logged in link.open)")
      ->check(CLI::Range(0, 65535));
  cli.add_option("--gcs-port", gcs_port,
                 "enable the ground-station link (PX4 SITL's 18570) on this UDP port (0: any free port)")
      ->check(CLI::Range(0, 65535));
  cli.add_option("--speed", speed, "simulated seconds per wall-clock second (0.1..50)")->check(CLI::Range(0.1, 50.0));
  cli.add_option("--instances", instances,
                 "fly this many aircraft (PX4 multi-vehicle SITL: instance i on port + i, MAV_SYS_ID + i; "
                 "overrides vehicle_sim.instances.count)")
      ->check(CLI::Range(1, 250));
  cli.add_option("--threads", threads,
                 "worker threads stepping the aircraft (default: one per core, at most one per aircraft; a shared "
                 "link keeps every aircraft on one)")
      ->check(CLI::Range(1, 64));
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e) == 0 ? vdt::app::kExitOk : vdt::app::kExitUsage;
  }

  return vdt::app::run_guarded(name, [&]() -> int {
    auto doc = vdt::app::load_config(common);
    vs::FleetConfig fleet = vs::read_fleet_config(doc.root());
    doc.reject_unknown_keys();
    vs::VehicleSimConfig& config = fleet.base;
    const vdt::vehicle::Kp2Parameters params =
        config.vehicle_file ? vdt::vehicle::load_kp2_parameters_file(*config.vehicle_file) : vdt::vehicle::Kp2Parameters{};
    const vdt::control::ControlGains gains =
        config.gains_file ? vdt::control::load_control_gains_file(*config.gains_file) : vdt::control::ControlGains{};
    if (port) config.bind.port = static_cast<std::uint16_t>(*port);
    if (gcs_port) {
      config.gcs_bind = config.gcs_bind.value_or(mr::loopback(18570));
      config.gcs_bind->port = static_cast<std::uint16_t>(*gcs_port);
    }
    if (speed) config.speed = *speed;
    if (instances) fleet.instances.count = *instances;
    try {
      vs::validate_instances(fleet);
    } catch (const std::invalid_argument& e) {
      std::cerr << name << ": --instances " << fleet.instances.count << ": " << e.what() << "\n";
      return vdt::app::kExitUsage;
    }
    // Every aircraft's configuration and key, read before anything opens (a bad key file stops the start).
    std::vector<vs::AircraftSpec> specs;
    for (int i = 0; i < fleet.instances.count; ++i) {
      vs::AircraftSpec spec{i, vs::instance_config(fleet, i), std::nullopt};
      const vs::VehicleSimConfig& c = spec.config;
      if (c.signing_key_file) {
        spec.signing = vdt::px4sim::SigningOptions(std::nullopt, c.signing_required, c.signing_link_id,
                                                   vdt::mavlink::system_unix_us, open_key_store(*c.signing_key_file));
      }
      specs.push_back(std::move(spec));
    }
    if (check_config) {
      std::cout << doc.source() << ": configuration is valid\n";
      return vdt::app::kExitOk;
    }
    vdt::app::Logger log(name, vdt::app::parse_log_level(common.log_level),
                         vdt::app::parse_log_format(common.log_format));

    // Worker threads: the aircraft dealt round-robin, each group on absolute deadlines of its own.
    const int cores = static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
    int workers = threads.value_or(cores);
    workers = std::clamp(workers, 1, static_cast<int>(specs.size()));
    if (fleet.instances.shared_link) workers = 1;  // one socket, one reader
    std::vector<std::vector<vs::AircraftSpec>> dealt(static_cast<std::size_t>(workers));
    for (std::size_t i = 0; i < specs.size(); ++i) dealt[i % dealt.size()].push_back(std::move(specs[i]));
    const auto aerodb = vdt::vehicle::load_default_kp2_aerodb();  // once for every aircraft
    std::vector<std::unique_ptr<vs::AircraftGroup>> groups;
    for (auto& d : dealt)
      groups.push_back(
          std::make_unique<vs::AircraftGroup>(std::move(d), fleet.instances.shared_link, params, gains, aerodb, log));
    log.info("vehicle_sim.ready",
             {{"config", doc.source()}, {"sysid", static_cast<int>(config.px4.sysid)},
              {"instances", fleet.instances.count}, {"threads", workers},
              {"shared_link", fleet.instances.shared_link},
              {"physics_hz", config.physics_rate_hz}, {"speed", config.speed},
              {"signing", !config.signing_key_file ? std::string("off")
                                                   : config.signing_required ? "required" : "optional"},
              {"links", config.gcs_bind ? 2 : 1}, {"version", std::string(vdt::app::version())}});
    log.flush();

    std::vector<std::thread> running;
    for (std::size_t g = 1; g < groups.size(); ++g) running.emplace_back([&, g] { groups[g]->run(stop); });
    groups[0]->run(stop);
    for (auto& t : running) t.join();
    std::uint64_t overruns = 0;
    for (const auto& g : groups) overruns += g->overruns();
    log.info("vehicle_sim.stop", {{"signal", stop.signal_number()}, {"sim_time_s", groups[0]->sim_time()},
                                  {"instances", fleet.instances.count}, {"overruns", overruns}});
    return vdt::app::kExitOk;
  });
}
