#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

// A transition schedule as a flight controller flies it: front-rotor tilt fixed per airspeed.
namespace vdt::trim {

// Bad schedule text or file: what() names the source, the entry (line or item number) and the reason.
class TiltScheduleError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Tilt (delta_t, radians: pi/2 thrust up .. 0 thrust forward) against airspeed, linear between the points and
// held beyond the first and last. Airspeeds strictly increasing and >= 0; tilts within [0, pi/2].
class TiltSchedule {
 public:
  TiltSchedule(std::vector<double> airspeeds_mps, std::vector<double> tilts_rad);

  double tilt_at(double airspeed_mps) const;
  const std::vector<double>& airspeeds_mps() const { return airspeeds_; }
  const std::vector<double>& tilts_rad() const { return tilts_; }

 private:
  std::vector<double> airspeeds_;
  std::vector<double> tilts_;
};

// The edge format, degrees: "V:tilt_deg" items separated by commas or whitespace, e.g. "0:90, 10:65, 25:0";
// in a file also one item per line, '#' starts a comment. `source` names the text in errors.
TiltSchedule parse_tilt_schedule(std::string_view text, std::string_view source = "tilt schedule");
TiltSchedule load_tilt_schedule_file(const std::string& path);

// A schedule that follows the free-tilt least-power trims of the default KP-2 through transition (smoothed,
// monotone) and ends in airplane mode at 25 m/s; used by kp2-trim when none is given.
TiltSchedule default_kp2_tilt_schedule();

}  // namespace vdt::trim
