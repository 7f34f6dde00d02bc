#pragma once
// One simulated aircraft without the sockets: the physical KP-2 (its own parameter set, wind, actuator delay),
// the PX4 stand-in (commander + libs/control autopilot) and one MAVLink node per link (offboard link, and the
// ground-station link when configured), each with its telemetry path (latency). step() advances one physics
// frame; frames ready to send on a link come out of take_outgoing(link).
#include <memory>
#include <span>
#include <vector>

#include "sim_config.hpp"
#include "vdt/mavlink/frame.hpp"
#include "vdt/px4sim/commander.hpp"
#include "vdt/px4sim/control_autopilot.hpp"
#include "vdt/px4sim/delay_line.hpp"
#include "vdt/px4sim/px4_node.hpp"
#include "vdt/px4sim/sensor_noise.hpp"
#include "vdt/vehicle/simulator.hpp"

namespace vdt::vehicle_sim {

class VehicleLoop {
 public:
  VehicleLoop(const VehicleSimConfig& config, const vehicle::Kp2Parameters& params,
              const control::ControlGains& gains, const std::optional<px4sim::SigningOptions>& signing,
              std::size_t links = 1, std::shared_ptr<const aero::AeroDb> aerodb = nullptr);  // none: the KP-2's

  // A datagram from a link's peer, handled at the current simulated time.
  void receive(std::size_t link, std::span<const std::uint8_t> datagram);
  // One physics frame (1 / physics_rate_hz) with the autopilot, then the telemetry due on every link.
  void step();
  // Frames of a link whose latency has passed, in order.
  std::vector<mavlink::Frame> take_outgoing(std::size_t link);

  [[nodiscard]] double time() const { return time_s_; }
  [[nodiscard]] double dt() const { return dt_; }
  [[nodiscard]] const px4sim::Commander& commander() const { return commander_; }
  [[nodiscard]] std::size_t links() const { return links_.size(); }
  [[nodiscard]] const px4sim::Px4Node& node(std::size_t link = 0) const { return links_.at(link)->node; }
  [[nodiscard]] control::VehicleState truth();

 private:
  struct Link {
    Link(px4sim::Commander& c, const std::optional<px4sim::SigningOptions>& signing, double latency_s)
        : node(c, signing), delay(latency_s) {}
    px4sim::Px4Node node;
    px4sim::DelayLine<mavlink::Frame> delay;
    std::vector<mavlink::Frame> pending;
  };

  VehicleSimConfig config_;
  double dt_;
  double time_s_ = 0.0;
  std::unique_ptr<vehicle::Simulator> sim_;
  px4sim::ControlAutopilot autopilot_;
  px4sim::Commander commander_;
  std::vector<std::unique_ptr<Link>> links_;  // Px4Node refers to the commander: never moved
  px4sim::SensorNoise noise_;
  px4sim::DelayLine<vehicle::Kp2Inputs> actuators_;
};

}  // namespace vdt::vehicle_sim
