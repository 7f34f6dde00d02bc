#pragma once
// One simulated aircraft without the socket: the physical KP-2 (its own parameter set, wind, actuator delay),
// the PX4 stand-in (commander + libs/control autopilot + MAVLink node) and the telemetry path (sensor noise,
// latency). step() advances one physics frame; frames ready to send come out of take_outgoing().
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
              const control::ControlGains& gains, std::optional<px4sim::SigningOptions> signing);

  // A datagram from the peer, handled at the current simulated time.
  void receive(std::span<const std::uint8_t> datagram);
  // One physics frame (1 / physics_rate_hz) with the autopilot, then the telemetry due.
  void step();
  // Frames whose latency has passed, in order.
  std::vector<mavlink::Frame> take_outgoing();

  [[nodiscard]] double time() const { return time_s_; }
  [[nodiscard]] double dt() const { return dt_; }
  [[nodiscard]] const px4sim::Commander& commander() const { return commander_; }
  [[nodiscard]] const px4sim::Px4Node& node() const { return node_; }
  [[nodiscard]] control::VehicleState truth();

 private:
  VehicleSimConfig config_;
  double dt_;
  double time_s_ = 0.0;
  std::unique_ptr<vehicle::Simulator> sim_;
  px4sim::ControlAutopilot autopilot_;
  px4sim::Commander commander_;
  px4sim::Px4Node node_;
  px4sim::SensorNoise noise_;
  px4sim::DelayLine<vehicle::Kp2Inputs> actuators_;
  px4sim::DelayLine<mavlink::Frame> link_;
  std::vector<mavlink::Frame> pending_;
};

}  // namespace vdt::vehicle_sim
