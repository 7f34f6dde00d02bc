// What one frame shows, without DDS: the twin and the aircraft as the renderer last heard them, the link, their
// trails and the route being flown. The service fills it from the bus; tests and benchmarks fill it by hand.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <deque>
#include <numbers>
#include <string>
#include <vector>

namespace vdt::render {

struct VehicleSnapshot {
  bool valid = false;
  std::int64_t stamp_ns = 0;  // the state's source stamp (UNIX epoch ns)
  std::uint32_t sequence = 0;
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ned_mps = Eigen::Vector3d::Zero();
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // body FRD to NED
  double front_tilt_rad = std::numbers::pi / 2.0;                 // pi/2 rotors up, 0 forward
  std::array<double, 4> rotor_throttle{};                         // geometry's rotor order
  double airspeed_mps = 0.0;
  std::string flight_mode = "UNKNOWN";
  std::string vtol_phase = "UNDEFINED";
  bool armed = false;
  double battery_soc = 0.0;
  double battery_voltage_v = 0.0;
};

struct LinkSnapshot {
  bool valid = false;
  bool link_up = false;
  std::string engagement = "DISENGAGED";
  double round_trip_time_s = 0.0;
  double loss_ratio = 0.0;
  double setpoint_rate_hz = 0.0;
  double sync_position_error_m = 0.0;
};

// A polyline of where a vehicle has been: a point every `spacing_m`, at most `max_points`.
class Trail {
 public:
  explicit Trail(double spacing_m = 0.5, std::size_t max_points = 600) : spacing_m_(spacing_m), max_(max_points) {}
  void add(const Eigen::Vector3d& p);
  void clear() { points_.clear(); }
  const std::deque<Eigen::Vector3d>& points() const { return points_; }

 private:
  double spacing_m_;
  std::size_t max_;
  std::deque<Eigen::Vector3d> points_;
};

struct SceneState {
  VehicleSnapshot twin;
  VehicleSnapshot physical;
  LinkSnapshot link;
  Trail twin_trail;
  Trail physical_trail;
  std::vector<Eigen::Vector3d> route_ned_m;  // the square or waypoints being flown
  double twin_age_s = 1e9;                   // since the newest twin state arrived
  double physical_age_s = 1e9;
  double stale_after_s = 0.5;
  std::array<double, 4> rotor_phase_rad{};   // blade angles, advanced by the renderer from the throttles
  bool twin_stale() const { return !twin.valid || twin_age_s > stale_after_s; }
  bool physical_stale() const { return !physical.valid || physical_age_s > stale_after_s; }
};

// Heading (rad, 0 north, positive clockwise from above), pitch and roll of a body-to-NED attitude.
struct EulerAngles {
  double roll = 0.0, pitch = 0.0, yaw = 0.0;
};
EulerAngles euler_of(const Eigen::Quaterniond& body_to_ned);

}  // namespace vdt::render
