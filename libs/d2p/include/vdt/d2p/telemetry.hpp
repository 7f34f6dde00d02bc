#pragma once

// Aircraft telemetry frames -> AircraftState: LOCAL_POSITION_NED, ATTITUDE_QUATERNION (with body rates),
// HEARTBEAT (mode, armed), EXTENDED_SYS_STATE (VTOL phase, landed state), BATTERY_STATUS / SYS_STATUS,
// VFR_HUD (airspeed), HOME_POSITION / GLOBAL_POSITION_INT for the geodetic origin of the local frame.

#include <cstdint>

#include "vdt/d2p/types.hpp"
#include "vdt/mavlink/frame.hpp"

namespace vdt::d2p {

// PX4 custom_mode -> the flight mode names the bus uses.
FlightMode flight_mode_of(std::uint32_t custom_mode);

class TelemetryDecoder {
 public:
  TelemetryDecoder(std::uint8_t aircraft_system, std::uint8_t aircraft_component);

  // Folds one frame into the state; true when it came from the aircraft and changed the state.
  bool apply(const mavlink::Frame& frame, std::int64_t wall_ns);
  [[nodiscard]] const AircraftState& state() const noexcept { return state_; }
  [[nodiscard]] bool from_aircraft(const mavlink::Frame& frame) const noexcept {
    return frame.sysid() == system_ && frame.compid() == component_;
  }

 private:
  void origin_from(double lat_rad, double lon_rad, double alt_m, const Eigen::Vector3d& local_ned);

  std::uint8_t system_;
  std::uint8_t component_;
  bool origin_from_home_ = false;  // HOME_POSITION is preferred to GLOBAL_POSITION_INT
  AircraftState state_;
};

}  // namespace vdt::d2p
