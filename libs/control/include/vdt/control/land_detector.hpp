#pragma once
// Multicopter land detector (PX4 MulticopterLandDetector, reduced): ground contact when the vehicle is trying
// to descend but does not move and the thrust is low; landed when that has lasted; airborne again once it
// climbs away.
#include "vdt/control/param_table_fwd.hpp"

namespace vdt::control {

struct LandDetectorParams {
  double vertical_speed_max_mps = 0.25;   // LNDMC_Z_VEL_MAX
  double horizontal_speed_max_mps = 0.5;  // LNDMC_XY_VEL_MAX
  double thrust_fraction = 0.75;          // of the hover thrust: below it the weight is on the gear
  double ground_contact_time_s = 0.3;
  double landed_time_s = 1.0;             // after ground contact
  double takeoff_height_m = 0.3;          // above the touchdown point: airborne
  static const ParamSet<LandDetectorParams>& table();  // keys, units, bounds (param_table.hpp)
  void validate() const;
};

class LandDetector {
 public:
  explicit LandDetector(const LandDetectorParams& p);
  // descending_demand: the setpoint asks to go down; collective_fraction: collective / hover thrust;
  // height_up: up positive (−z).
  void update(double time_s, double vertical_speed, double horizontal_speed, double collective_fraction,
              bool descending_demand, double height_up);
  void set_landed(double height_up);
  bool landed() const { return landed_; }
  bool ground_contact() const { return contact_; }
  const LandDetectorParams& params() const { return p_; }

 private:
  LandDetectorParams p_;
  bool landed_ = true;
  bool contact_ = false;
  double candidate_since_ = -1.0;
  double contact_since_ = -1.0;
  double touchdown_height_ = 0.0;
};

}  // namespace vdt::control
