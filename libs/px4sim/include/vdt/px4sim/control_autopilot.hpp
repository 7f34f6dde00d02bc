#pragma once
// The libs/control FlightController behind the Autopilot interface, with the firmware speed limits of the
// Px4Params written into its position-loop gains (so position setpoints obey them too).
#include "vdt/control/flight_controller.hpp"
#include "vdt/px4sim/autopilot.hpp"
#include "vdt/px4sim/params.hpp"

namespace vdt::px4sim {

// The gains with MPC_XY_VEL_MAX / MPC_Z_VEL_MAX_* / MPC_LAND_SPEED taken from the PX4 parameters.
control::ControlGains gains_with_limits(control::ControlGains gains, const Px4Params& p);

class ControlAutopilot final : public Autopilot {
 public:
  ControlAutopilot(const control::ControlGains& gains, const propulsion::PropulsionParams& propulsion);

  bool arm() override { return fc_.arm(); }
  void disarm() override { fc_.disarm(); }
  [[nodiscard]] bool armed() const override { return fc_.armed(); }
  [[nodiscard]] bool landed() const override { return fc_.landed(); }
  void hold() override { fc_.hold(); }
  void takeoff(double altitude_m) override { fc_.takeoff(altitude_m); }
  void land() override;
  void set_land_speed(double mps) override { land_speed_mps_ = mps; }
  void go_to(const Eigen::Vector3d& position_ned) override;
  void set_offboard(const control::OffboardSetpoint& s) override { fc_.set_offboard(s); }
  bool transition_to_fw() override { return fc_.transition_to_fw(); }
  void transition_to_mc() override { fc_.transition_to_mc(); }
  [[nodiscard]] mavlink::MavVtolState vtol_state() const override;
  vehicle::Kp2Inputs update(const control::VehicleState& s, double dt) override { return fc_.update(s, dt); }
  [[nodiscard]] control::OffboardSetpoint target() const override;
  [[nodiscard]] double collective() const override { return fc_.status().collective; }

  const control::FlightController& controller() const { return fc_; }

 private:
  control::FlightController fc_;
  double land_speed_mps_;
};

}  // namespace vdt::px4sim
