#include "vdt/px4sim/control_autopilot.hpp"

namespace vdt::px4sim {

control::ControlGains gains_with_limits(control::ControlGains g, const Px4Params& p) {
  g.mc.position.xy_vel_max = p.xy_vel_max_mps;
  g.mc.position.z_vel_max_up = p.z_vel_max_up_mps;
  g.mc.position.z_vel_max_down = p.z_vel_max_down_mps;
  g.modes.default_speed_mps = std::min(g.modes.default_speed_mps, p.xy_vel_max_mps);
  g.modes.land_speed_mps = p.land_speed_mps;
  g.validate();
  return g;
}

ControlAutopilot::ControlAutopilot(const control::ControlGains& gains, const propulsion::PropulsionParams& propulsion)
    : fc_(gains, propulsion), land_speed_mps_(gains.modes.land_speed_mps) {}

void ControlAutopilot::land() {
  // PX4 Land descends at MPC_LAND_SPEED and leaves the disarm to the commander (COM_DISARM_LAND); the
  // controller's own land mode disarms at touchdown, so the descent is flown as a velocity command.
  control::VelocityCommand c;
  c.velocity_ned = Eigen::Vector3d(0.0, 0.0, land_speed_mps_);
  c.yaw_rate_rad_s = 0.0;
  fc_.set_velocity(c);
}

void ControlAutopilot::go_to(const Eigen::Vector3d& position_ned) {
  control::PositionCommand c;
  c.position_ned = position_ned;
  fc_.go_to(c);
}

mavlink::MavVtolState ControlAutopilot::vtol_state() const {
  return static_cast<mavlink::MavVtolState>(control::mavlink_vtol_state(fc_.status().vtol_state));
}

control::OffboardSetpoint ControlAutopilot::target() const {
  control::OffboardSetpoint s;
  s.position_ned = fc_.status().position_sp;
  s.velocity_ned = fc_.status().velocity_sp;
  return s;
}

}  // namespace vdt::px4sim
