#pragma once

// The D2P bridge's own view of the twin and the aircraft: plain values, no DDS types, so that the core logic
// is testable with a fake clock and a scripted aircraft. SI units, radians, NED world, FRD body, Hamilton
// quaternions scalar first (body to NED).

#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vdt::d2p {

// Bad configuration or API misuse; the message names the parameter, its value and the reason.
class D2pError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

using SteadyClock = std::chrono::steady_clock;

// Every entry point takes the time as a value, so a test drives the bridge with a fake clock. The wall
// clock (UNIX ns) is needed because twin stamps are wall-clock stamps made by another process.
struct Instant {
  SteadyClock::time_point steady{};
  std::int64_t wall_ns = 0;

  Instant operator+(std::chrono::nanoseconds d) const { return {steady + d, wall_ns + d.count()}; }
};

// The newest twin state, as far as the bridge needs it.
struct TwinSample {
  std::int64_t stamp_ns = 0;  // the twin's wall-clock stamp of the state
  std::uint32_t sequence = 0;
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ned_mps = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
  bool on_ground = false;  // the twin's landed state
};

enum class FlightMode : std::uint8_t { unknown, manual, hold, takeoff, land, ret, position, velocity, mission, offboard };
enum class VtolPhase : std::uint8_t { undefined, multicopter, transition_to_fw, fixed_wing, transition_to_mc };
enum class LandedState : std::uint8_t { undefined, on_ground, in_air, takeoff, landing };

// The aircraft as its telemetry describes it.
struct AircraftState {
  std::int64_t stamp_ns = 0;        // wall clock when the newest telemetry frame was received
  double boot_time_s = 0.0;         // the autopilot's time_boot_ms of the newest timed message
  bool has_position = false;        // LOCAL_POSITION_NED seen
  bool has_attitude = false;
  bool has_heartbeat = false;
  bool has_origin = false;
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ned_mps = Eigen::Vector3d::Zero();
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // body FRD to NED
  Eigen::Vector3d body_rates_radps = Eigen::Vector3d::Zero();
  double airspeed_mps = 0.0;
  double origin_latitude_rad = 0.0;
  double origin_longitude_rad = 0.0;
  double origin_altitude_amsl_m = 0.0;
  std::uint32_t custom_mode = 0;
  std::uint8_t base_mode = 0;
  bool armed = false;
  FlightMode flight_mode = FlightMode::unknown;
  VtolPhase vtol_phase = VtolPhase::undefined;
  LandedState landed_state = LandedState::undefined;
  double battery_voltage_v = 0.0;
  double battery_current_a = 0.0;
  double battery_state_of_charge = 0.0;  // 0..1
  double battery_consumed_ah = 0.0;
};

// In the order PX4 requires; mirrors vdt::msg::EngagementState.
enum class EngagementState : std::uint8_t {
  disengaged,
  streaming,
  switching_offboard,
  arming,
  taking_off,
  engaged,
  holding,
  disengaging
};

std::string to_string(EngagementState s);

// Whether the setpoint stream flows to the aircraft in this state: from the pre-stream PX4 wants before
// Offboard, through arming and takeoff, to engaged. The one definition the bridge and the gateway use.
constexpr bool setpoints_flow(EngagementState s) noexcept {
  return s == EngagementState::streaming || s == EngagementState::switching_offboard ||
         s == EngagementState::arming || s == EngagementState::taking_off || s == EngagementState::engaged;
}

// Heading of a body-to-NED quaternion, radians in (-pi, pi].
double yaw_of(const Eigen::Quaterniond& q);
// An angle wrapped into (-pi, pi].
double wrap_pi(double a);

}  // namespace vdt::d2p
