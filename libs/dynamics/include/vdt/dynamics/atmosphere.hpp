#pragma once

namespace vdt::dynamics {

// ISA constants from shared/reference/kp2.md.
struct IsaConstants {
  static constexpr double kT0 = 288.15;      // K
  static constexpr double kP0 = 101325.0;    // Pa
  static constexpr double kRho0 = 1.225;     // kg/m^3 (p0 / (R T0) = 1.22500)
  static constexpr double kLapse = -0.0065;  // K/m, 0 to 11 km
  static constexpr double kG0 = 9.80665;     // m/s^2
  static constexpr double kGamma = 1.4;
  static constexpr double kR = 287.05;               // J/(kg K)
  static constexpr double kEarthRadius = 6356766.0;  // m, for geometric -> geopotential altitude
};

struct AtmosphereState {
  double temperature = 0.0;     // K
  double pressure = 0.0;        // Pa
  double density = 0.0;         // kg/m^3
  double speed_of_sound = 0.0;  // m/s
};

struct AtmosphereOptions {
  double origin_altitude = 0.0;     // geometric altitude MSL [m] of the NED origin
  double temperature_offset = 0.0;  // ISA + dT [K]; pressure keeps the standard profile
};

// International Standard Atmosphere (equal to the US Standard Atmosphere 1976 below 32 km):
// troposphere to 11 km, isothermal tropopause 11-20 km, +1 K/km to 32 km. Layers are defined in
// geopotential altitude; inputs are geometric and are converted.
class Atmosphere {
 public:
  static constexpr double kMinAltitude = -5000.0;  // m
  static constexpr double kMaxAltitude = 32000.0;  // m

  explicit Atmosphere(AtmosphereOptions options = {});

  // Geometric altitude MSL [m]; outside [kMinAltitude, kMaxAltitude] throws InvalidParameter.
  AtmosphereState at_altitude(double altitude_msl) const;
  // altitude = origin_altitude - z_ned.
  AtmosphereState at_ned_z(double z_ned) const { return at_altitude(options_.origin_altitude - z_ned); }

  const AtmosphereOptions& options() const { return options_; }

 private:
  AtmosphereOptions options_;
};

}  // namespace vdt::dynamics
