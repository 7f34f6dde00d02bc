#pragma once
// What the commander asks of the flight controller underneath it. The real one (ControlAutopilot) runs the
// libs/control cascade; unit tests put a scripted one here to test PX4's rules without any dynamics.
#include <Eigen/Core>

#include "vdt/control/setpoint.hpp"
#include "vdt/control/vehicle_state.hpp"
#include "vdt/mavlink/enums.hpp"
#include "vdt/vehicle/kp2_model.hpp"

namespace vdt::px4sim {

class Autopilot {
 public:
  virtual ~Autopilot() = default;

  virtual bool arm() = 0;  // false when it refuses (e.g. not on the ground)
  virtual void disarm() = 0;
  [[nodiscard]] virtual bool armed() const = 0;
  [[nodiscard]] virtual bool landed() const = 0;

  virtual void hold() = 0;                                  // hold the position of the next update
  virtual void takeoff(double altitude_m) = 0;              // climb to altitude above the arming point
  virtual void land() = 0;                                  // descend; stays armed on touchdown
  virtual void set_land_speed(double /*mps*/) {}            // MPC_LAND_SPEED changed (PARAM_SET)
  virtual void go_to(const Eigen::Vector3d& position_ned) = 0;
  virtual void set_offboard(const control::OffboardSetpoint& s) = 0;  // holds at least one of pos/vel/acc
  virtual bool transition_to_fw() = 0;                      // false when not possible now
  virtual void transition_to_mc() = 0;
  [[nodiscard]] virtual mavlink::MavVtolState vtol_state() const = 0;

  virtual vehicle::Kp2Inputs update(const control::VehicleState& s, double dt) = 0;

  // What it is steering to (POSITION_TARGET_LOCAL_NED outside Offboard); NaN where unused.
  [[nodiscard]] virtual control::OffboardSetpoint target() const = 0;
  [[nodiscard]] virtual double collective() const = 0;  // 0..1, VFR_HUD throttle
};

}  // namespace vdt::px4sim
