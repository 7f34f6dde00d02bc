#pragma once
// Shared set-up of the fixed-wing closed-loop tests: a KP-2 hovering at a height, taken through the front
// transition into airplane mode.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "closed_loop.hpp"

namespace vdt::control::loop {

// Airborne in hover at `height_m` (heading north) and the front transition requested.
inline void start_transition(ClosedLoop& cl) {
  cl.fc.start_airborne();
  cl.run(2.0);
  ASSERT_TRUE(cl.fc.transition_to_fw());
}

// Runs until fixed wing (the transition takes ~11 s; 30 s is a failure).
inline void wait_fixed_wing(ClosedLoop& cl) {
  for (double waited = 0.0; cl.fc.status().vtol_state != VtolState::kFixedWing && waited < 30.0;
       waited += 0.1) {
    cl.run(0.1);
  }
  ASSERT_EQ(cl.fc.status().vtol_state, VtolState::kFixedWing) << "no fixed wing after 30 s of transition";
}

inline double course_of(const VehicleState& s) {
  return std::atan2(s.velocity_ned.y(), s.velocity_ned.x());
}

inline double wrap(double a) {
  return std::remainder(a, 2.0 * std::numbers::pi);
}

}  // namespace vdt::control::loop
