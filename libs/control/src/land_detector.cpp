#include "vdt/control/land_detector.hpp"

#include <cmath>

#include "vdt/control/errors.hpp"

namespace vdt::control {

void LandDetectorParams::validate() const {
  require_in("modes.land_detector.vertical_speed_max_mps", vertical_speed_max_mps, 0.01, 5.0);
  require_in("modes.land_detector.horizontal_speed_max_mps", horizontal_speed_max_mps, 0.01, 5.0);
  require_in("modes.land_detector.thrust_fraction", thrust_fraction, 0.05, 1.0);
  require_in("modes.land_detector.ground_contact_time_s", ground_contact_time_s, 0.0, 10.0);
  require_in("modes.land_detector.landed_time_s", landed_time_s, 0.0, 10.0);
  require_in("modes.land_detector.takeoff_height_m", takeoff_height_m, 0.01, 10.0);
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
