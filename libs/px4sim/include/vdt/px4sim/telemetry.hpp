#pragma once
// What the vehicle reports and how often. VehicleSnapshot is the measured state (truth plus sensor noise);
// TelemetryRates holds one interval per streamed message, PX4 SITL's defaults, settable by
// SET_MESSAGE_INTERVAL.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "vdt/control/vehicle_state.hpp"
#include "vdt/vehicle/kp2_model.hpp"

namespace vdt::px4sim {

struct VehicleSnapshot {
  double time_s = 0.0;
  Eigen::Vector3d position_ned = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ned = Eigen::Vector3d::Zero();
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // body-to-NED
  Eigen::Vector3d body_rate = Eigen::Vector3d::Zero();
  double airspeed_mps = 0.0;
  double battery_voltage_v = 16.8;
  double battery_current_a = 0.0;
  double state_of_charge = 1.0;  // 0..1
};

// The truth of a simulated KP-2 as a snapshot.
VehicleSnapshot snapshot_from_state(const control::VehicleState& s, double state_of_charge,
                                    double battery_current_a);

class TelemetryRates {
 public:
  // PX4 SITL's onboard/API link defaults (mavlink "onboard" mode, rounded): heartbeat 1 Hz, attitude and
  // positions 50/30 Hz, status messages a few Hz.
  TelemetryRates();

  // SET_MESSAGE_INTERVAL semantics: interval_us -1 stops the stream, 0 restores the default, > 0 sets it.
  // False for a message the vehicle does not stream.
  bool set_interval(std::uint32_t msgid, double interval_us);
  [[nodiscard]] bool streams(std::uint32_t msgid) const { return streams_.count(msgid) != 0; }
  // Interval in seconds, 0 when stopped; nullopt for a message that is not streamed.
  [[nodiscard]] std::optional<double> interval_s(std::uint32_t msgid) const;
  // The messages due at now_s (each advanced to its next due time).
  std::vector<std::uint32_t> due(double now_s);

 private:
  struct Stream {
    double default_s = 0.0;
    double interval_s = 0.0;
    double next_s = 0.0;
  };
  std::map<std::uint32_t, Stream> streams_;
};

}  // namespace vdt::px4sim
