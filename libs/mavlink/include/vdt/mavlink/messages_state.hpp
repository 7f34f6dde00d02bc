#pragma once

// Vehicle state telemetry. Fields in XML declaration order; wire order is derived (definition.hpp).

#include <array>
#include <cstdint>
#include <string_view>
#include <tuple>

#include "vdt/mavlink/definition.hpp"
#include "vdt/mavlink/enums.hpp"

namespace vdt::mavlink {

struct Attitude {
  static constexpr std::uint32_t kId = 30;
  static constexpr std::string_view kName = "ATTITUDE";
  std::uint32_t time_boot_ms = 0;
  float roll = 0, pitch = 0, yaw = 0;                 // rad
  float rollspeed = 0, pitchspeed = 0, yawspeed = 0;  // rad/s

  static constexpr auto fields() {
    return std::tuple{field("time_boot_ms", &Attitude::time_boot_ms),
                      field("roll", &Attitude::roll),
                      field("pitch", &Attitude::pitch),
                      field("yaw", &Attitude::yaw),
                      field("rollspeed", &Attitude::rollspeed),
                      field("pitchspeed", &Attitude::pitchspeed),
                      field("yawspeed", &Attitude::yawspeed)};
  }
  bool operator==(const Attitude&) const = default;
};

struct AttitudeQuaternion {
  static constexpr std::uint32_t kId = 31;
  static constexpr std::string_view kName = "ATTITUDE_QUATERNION";
  std::uint32_t time_boot_ms = 0;
  float q1 = 1, q2 = 0, q3 = 0, q4 = 0;  // w, x, y, z; body FRD to NED
  float rollspeed = 0, pitchspeed = 0, yawspeed = 0;
  std::array<float, 4> repr_offset_q{};

  static constexpr auto fields() {
    return std::tuple{field("time_boot_ms", &AttitudeQuaternion::time_boot_ms),
                      field("q1", &AttitudeQuaternion::q1),
                      field("q2", &AttitudeQuaternion::q2),
                      field("q3", &AttitudeQuaternion::q3),
                      field("q4", &AttitudeQuaternion::q4),
                      field("rollspeed", &AttitudeQuaternion::rollspeed),
                      field("pitchspeed", &AttitudeQuaternion::pitchspeed),
                      field("yawspeed", &AttitudeQuaternion::yawspeed),
                      extension_field("repr_offset_q", &AttitudeQuaternion::repr_offset_q)};
  }
  bool operator==(const AttitudeQuaternion&) const = default;
};

struct LocalPositionNed {
  static constexpr std::uint32_t kId = 32;
  static constexpr std::string_view kName = "LOCAL_POSITION_NED";
  std::uint32_t time_boot_ms = 0;
  float x = 0, y = 0, z = 0;     // m
  float vx = 0, vy = 0, vz = 0;  // m/s

  static constexpr auto fields() {
    return std::tuple{field("time_boot_ms", &LocalPositionNed::time_boot_ms),
                      field("x", &LocalPositionNed::x),
                      field("y", &LocalPositionNed::y),
                      field("z", &LocalPositionNed::z),
                      field("vx", &LocalPositionNed::vx),
                      field("vy", &LocalPositionNed::vy),
                      field("vz", &LocalPositionNed::vz)};
  }
  bool operator==(const LocalPositionNed&) const = default;
};

struct GlobalPositionInt {
  static constexpr std::uint32_t kId = 33;
  static constexpr std::string_view kName = "GLOBAL_POSITION_INT";
  std::uint32_t time_boot_ms = 0;
  std::int32_t lat = 0;                 // degE7
  std::int32_t lon = 0;                 // degE7
  std::int32_t alt = 0;                 // mm MSL
  std::int32_t relative_alt = 0;        // mm above home
  std::int16_t vx = 0, vy = 0, vz = 0;  // cm/s NED
  std::uint16_t hdg = 65535;            // cdeg, 65535 unknown

  static constexpr auto fields() {
    return std::tuple{field("time_boot_ms", &GlobalPositionInt::time_boot_ms),
                      field("lat", &GlobalPositionInt::lat),
                      field("lon", &GlobalPositionInt::lon),
                      field("alt", &GlobalPositionInt::alt),
                      field("relative_alt", &GlobalPositionInt::relative_alt),
                      field("vx", &GlobalPositionInt::vx),
                      field("vy", &GlobalPositionInt::vy),
                      field("vz", &GlobalPositionInt::vz),
                      field("hdg", &GlobalPositionInt::hdg)};
  }
  bool operator==(const GlobalPositionInt&) const = default;
};

struct VfrHud {
  static constexpr std::uint32_t kId = 74;
  static constexpr std::string_view kName = "VFR_HUD";
  float airspeed = 0;          // m/s
  float groundspeed = 0;       // m/s
  std::int16_t heading = 0;    // deg (a wire edge: degrees by definition)
  std::uint16_t throttle = 0;  // %
  float alt = 0;               // m MSL
  float climb = 0;             // m/s

  static constexpr auto fields() {
    return std::tuple{field("airspeed", &VfrHud::airspeed), field("groundspeed", &VfrHud::groundspeed),
                      field("heading", &VfrHud::heading),   field("throttle", &VfrHud::throttle),
                      field("alt", &VfrHud::alt),           field("climb", &VfrHud::climb)};
  }
  bool operator==(const VfrHud&) const = default;
};

struct HighresImu {
  static constexpr std::uint32_t kId = 105;
  static constexpr std::string_view kName = "HIGHRES_IMU";
  std::uint64_t time_usec = 0;
  float xacc = 0, yacc = 0, zacc = 0;     // m/s^2
  float xgyro = 0, ygyro = 0, zgyro = 0;  // rad/s
  float xmag = 0, ymag = 0, zmag = 0;     // gauss
  float abs_pressure = 0;                 // hPa
  float diff_pressure = 0;                // hPa
  float pressure_alt = 0;
  float temperature = 0;  // degC
  std::uint16_t fields_updated = 0;
  std::uint8_t id = 0;

  static constexpr auto fields() {
    return std::tuple{field("time_usec", &HighresImu::time_usec),
                      field("xacc", &HighresImu::xacc),
                      field("yacc", &HighresImu::yacc),
                      field("zacc", &HighresImu::zacc),
                      field("xgyro", &HighresImu::xgyro),
                      field("ygyro", &HighresImu::ygyro),
                      field("zgyro", &HighresImu::zgyro),
                      field("xmag", &HighresImu::xmag),
                      field("ymag", &HighresImu::ymag),
                      field("zmag", &HighresImu::zmag),
                      field("abs_pressure", &HighresImu::abs_pressure),
                      field("diff_pressure", &HighresImu::diff_pressure),
                      field("pressure_alt", &HighresImu::pressure_alt),
                      field("temperature", &HighresImu::temperature),
                      field("fields_updated", &HighresImu::fields_updated),
                      extension_field("id", &HighresImu::id)};
  }
  bool operator==(const HighresImu&) const = default;
};

struct Odometry {
  static constexpr std::uint32_t kId = 331;
  static constexpr std::string_view kName = "ODOMETRY";
  std::uint64_t time_usec = 0;
  MavFrame frame_id = MavFrame::local_ned;
  MavFrame child_frame_id = MavFrame::body_frd;
  float x = 0, y = 0, z = 0;
  std::array<float, 4> q{1.0F, 0.0F, 0.0F, 0.0F};
  float vx = 0, vy = 0, vz = 0;
  float rollspeed = 0, pitchspeed = 0, yawspeed = 0;
  std::array<float, 21> pose_covariance{};  // upper triangle, row-major; NaN in [0] = unknown
  std::array<float, 21> velocity_covariance{};
  std::uint8_t reset_counter = 0;
  std::uint8_t estimator_type = 0;
  std::int8_t quality = 0;  // %, -1 failed, 0 unknown

  static constexpr auto fields() {
    return std::tuple{field("time_usec", &Odometry::time_usec),
                      field("frame_id", &Odometry::frame_id),
                      field("child_frame_id", &Odometry::child_frame_id),
                      field("x", &Odometry::x),
                      field("y", &Odometry::y),
                      field("z", &Odometry::z),
                      field("q", &Odometry::q),
                      field("vx", &Odometry::vx),
                      field("vy", &Odometry::vy),
                      field("vz", &Odometry::vz),
                      field("rollspeed", &Odometry::rollspeed),
                      field("pitchspeed", &Odometry::pitchspeed),
                      field("yawspeed", &Odometry::yawspeed),
                      field("pose_covariance", &Odometry::pose_covariance),
                      field("velocity_covariance", &Odometry::velocity_covariance),
                      extension_field("reset_counter", &Odometry::reset_counter),
                      extension_field("estimator_type", &Odometry::estimator_type),
                      extension_field("quality", &Odometry::quality)};
  }
  bool operator==(const Odometry&) const = default;
};

}  // namespace vdt::mavlink
