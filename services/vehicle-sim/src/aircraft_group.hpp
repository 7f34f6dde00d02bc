#pragma once
// Some of vehicle-sim's aircraft with their UDP links, stepped together on one thread against absolute
// deadlines (1 / physics_rate_hz of simulated time each). Each aircraft has its own links (PX4 multi-vehicle
// SITL: a port per instance), or every aircraft of the group shares one offboard link (and one GCS link) and
// each answers only what is addressed to its own system id. Groups share nothing: vehicle-sim runs one per
// worker thread.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sim_config.hpp"
#include "vdt/app/logger.hpp"
#include "vdt/app/stop_signal.hpp"
#include "vdt/mavlink_router/udp_link.hpp"
#include "vehicle_loop.hpp"

namespace vdt::vehicle_sim {

struct AircraftSpec {
  int instance = 0;
  VehicleSimConfig config;
  std::optional<px4sim::SigningOptions> signing;
};

class AircraftGroup {
 public:
  // Opens every socket (a port taken is a std::system_error / SocketError here, before any thread starts) and
  // logs link.open for each.
  AircraftGroup(std::vector<AircraftSpec> specs, bool shared_link, const vehicle::Kp2Parameters& params,
                const control::ControlGains& gains, std::shared_ptr<const aero::AeroDb> aerodb,
                const app::Logger& log);
  AircraftGroup(const AircraftGroup&) = delete;
  AircraftGroup& operator=(const AircraftGroup&) = delete;

  // The physics loop until `stop` (call from one thread); then logs vehicle_sim.link per link and aircraft.
  void run(const app::StopSignal& stop);

  [[nodiscard]] std::size_t size() const { return aircraft_.size(); }
  [[nodiscard]] std::uint64_t overruns() const { return overruns_; }
  [[nodiscard]] double sim_time() const;

 private:
  struct Aircraft {
    AircraftSpec spec;
    std::unique_ptr<VehicleLoop> loop;
    std::vector<std::size_t> socket_of_link;  // the loop's link index -> index in sockets_
    px4sim::NavState last_mode{};
    bool last_armed = false;
  };
  void receive_all();
  void send_all();
  void log_modes();
  void log_counters() const;

  const app::Logger& log_;
  double physics_rate_hz_;
  double speed_;
  std::vector<std::unique_ptr<mavlink_router::UdpLink>> sockets_;  // server links, PX4's UDP link
  std::vector<Aircraft> aircraft_;
  // For each socket, who hears its datagrams: (aircraft, that aircraft's link index).
  std::vector<std::vector<std::pair<std::size_t, std::size_t>>> listeners_;
  std::uint64_t overruns_ = 0;
};

}  // namespace vdt::vehicle_sim
