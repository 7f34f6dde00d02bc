// One vehicle's digital twin: the KP-2 model (libs/vehicle) flown by its own autopilot (libs/control), fed with
// checked operator commands, and read out as a VehicleState sample.
#pragma once

#include <Eigen/Core>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "vdt/control/flight_controller.hpp"
#include "vdt/msg/reflect.hpp"
#include "vdt/propulsion/control_surfaces.hpp"
#include "vdt/vehicle/simulator.hpp"

namespace vdt::twin {

struct TwinConfig {
  std::string id;
  Eigen::Vector3d start_ned = Eigen::Vector3d::Zero();  // on the ground at this point
  double yaw_rad = 0.0;
  double latitude_rad = 0.0, longitude_rad = 0.0, altitude_amsl_m = 0.0;
  vehicle::Kp2Parameters parameters{};
};

class Twin {
 public:
  Twin(const TwinConfig& config, std::shared_ptr<const aero::AeroDb> aerodb, const control::ControlGains& gains,
       std::string aerodb_version);

  // Applies a checked command; the autopilot's reason when it refuses (e.g. a transition while landed).
  std::optional<std::string> apply(const msg::OperatorCommand& c);
  // Moves the twin onto the aircraft's actual state (position, velocity, attitude, rates), keeping its own
  // actuator and battery states, and holds there.
  void reanchor(const msg::VehicleState& aircraft);
  void step(double dt);
  // Flies on another database from the next step on. On the ground the resting state is solved again with
  // the new model (position and heading kept); in flight the integrator restarts from the current state, as
  // the right-hand side changed. The caller decides whether an in-flight swap is allowed.
  void swap_aerodb(std::shared_ptr<const aero::AeroDb> aerodb, std::string aerodb_version);
  bool on_ground() const { return fc_.landed() && !fc_.armed(); }
  const std::string& aerodb_version() const { return aerodb_version_; }
  void fill(msg::VehicleState& out, int64_t stamp_ns, uint32_t sequence);
  const std::string& id() const { return config_.id; }
  const control::ControllerStatus& autopilot() const { return fc_.status(); }
  // Telemetry of the model at the current state (aerodynamic and propulsive loads, air data).
  const vehicle::Kp2Outputs& outputs() { return sim_.outputs(); }

 private:
  control::VehicleState estimate();

  TwinConfig config_;
  std::string aerodb_version_;
  vehicle::Simulator sim_;
  control::FlightController fc_;
  propulsion::ControlSurfaceSystem surfaces_;  // its mixer turns elevator/rudder into the two ruddervators
  Eigen::Vector3d last_velocity_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration_ = Eigen::Vector3d::Zero();
};

}  // namespace vdt::twin
