#include "vdt/control/land_detector.hpp"

#include <cmath>

#include "vdt/control/param_table.hpp"

namespace vdt::control {

const ParamSet<LandDetectorParams>& LandDetectorParams::table() {
  using P = LandDetectorParams;
  using units::si;
  static const ParamSet<P> set{
      "modes.land_detector",
      "Land detector: ground contact when trying to descend without moving at low thrust; landed once that "
      "lasts.",
      {
          {"vertical_speed_max_mps", &P::vertical_speed_max_mps, si("m/s"), 0.01, 5.0, "LNDMC_Z_VEL_MAX"},
          {"horizontal_speed_max_mps", &P::horizontal_speed_max_mps, si("m/s"), 0.01, 5.0,
           "LNDMC_XY_VEL_MAX"},
          {"thrust_fraction", &P::thrust_fraction, si("-"), 0.05, 1.0,
           "of the hover thrust: below it the weight is on the gear"},
          {"ground_contact_time_s", &P::ground_contact_time_s, si("s"), 0.0, 10.0,
           "ground contact after this long"},
          {"landed_time_s", &P::landed_time_s, si("s"), 0.0, 10.0, "landed this long after ground contact"},
          {"takeoff_height_m", &P::takeoff_height_m, si("m"), 0.01, 10.0,
           "above the touchdown point: airborne again"},
      }};
  return set;
}

void LandDetectorParams::validate() const {
  check_params(table(), *this, std::string(table().path));
}

LandDetector::LandDetector(const LandDetectorParams& p) : p_(p) { p_.validate(); }

void LandDetector::set_landed(double height_up) {
  landed_ = true;
  contact_ = true;
  touchdown_height_ = height_up;
}

void LandDetector::update(double t, double vz, double vxy, double collective_fraction, bool descending_demand,
                          double height_up) {
  if (landed_) {
    if (height_up - touchdown_height_ > p_.takeoff_height_m) {
      landed_ = false;
      contact_ = false;
      candidate_since_ = contact_since_ = -1.0;
    }
    return;
  }
  const bool candidate = descending_demand && std::fabs(vz) < p_.vertical_speed_max_mps &&
                         vxy < p_.horizontal_speed_max_mps && collective_fraction < p_.thrust_fraction;
  if (!candidate) {
    candidate_since_ = contact_since_ = -1.0;
    contact_ = false;
    return;
  }
  if (candidate_since_ < 0.0) candidate_since_ = t;
  if (!contact_ && t - candidate_since_ >= p_.ground_contact_time_s) {
    contact_ = true;
    contact_since_ = t;
  }
  if (contact_ && t - contact_since_ >= p_.landed_time_s) {
    landed_ = true;
    touchdown_height_ = height_up;
  }
}

}  // namespace vdt::control
