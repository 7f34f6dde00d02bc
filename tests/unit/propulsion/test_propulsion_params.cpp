#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "vdt/propulsion/control_surfaces.hpp"
#include "vdt/propulsion/edge_units.hpp"
#include "vdt/propulsion/errors.hpp"
#include "vdt/propulsion/propulsion_system.hpp"

namespace vdt::propulsion {
namespace {

// Builds the system from defaults modified by `edit` and expects a ParameterError naming `name`.
void expectRejected(const std::function<void(PropulsionParams&)>& edit, const std::string& name,
                    double value) {
  PropulsionParams p;
  edit(p);
  try {
    const PropulsionSystem sys(p);
    ADD_FAILURE() << "accepted " << name;
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.parameter(), name);
    EXPECT_EQ(e.value(), value) << name;
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
  }
}

TEST(PropulsionParams, DefaultsAreValid) {
  EXPECT_NO_THROW(PropulsionParams{}.validate());
  EXPECT_NO_THROW(PropulsionSystem{});
  EXPECT_NO_THROW(ControlSurfaceSystem{});
}

TEST(PropulsionParams, RejectsNegativeTimeConstants) {
  expectRejected([](PropulsionParams& p) { p.motor.time_constant_s = -0.05; }, "motor.time_constant_s",
                 -0.05);
  expectRejected([](PropulsionParams& p) { p.tilt_actuators[1].time_constant_s = -1.0; },
                 "tilt_actuators[1].time_constant_s", -1.0);
  expectRejected([](PropulsionParams& p) { p.battery.rc_time_constant_s = 0.0; },
                 "battery.rc_time_constant_s", 0.0);
}

TEST(PropulsionParams, RejectsNonMonotonicTables) {
  expectRejected([](PropulsionParams& p) { p.propeller.thrust_table.max_thrust_n[3] = 61.0; },
                 "thrust_table.max_thrust_n[3]", 61.0);
  expectRejected([](PropulsionParams& p) { p.propeller.thrust_table.inflow_mps[2] = 4.0; },
                 "thrust_table.inflow_mps[2]", 4.0);
  expectRejected([](PropulsionParams& p) { p.propeller.thrust_table.inflow_mps[0] = 1.0; },
                 "thrust_table.inflow_mps[0]", 1.0);
  expectRejected([](PropulsionParams& p) { p.battery.ocv_cell_v[7] = 3.70; }, "battery.ocv_cell_v[7]", 3.70);
  expectRejected([](PropulsionParams& p) { p.battery.ocv_soc[4] = 0.1; }, "battery.ocv_soc[4]", 0.1);
}

TEST(PropulsionParams, RejectsUnphysicalValues) {
  expectRejected([](PropulsionParams& p) { p.propeller.diameter_m = -0.381; }, "propeller.diameter_m",
                 -0.381);
  // Zero thrust before the last measured point contradicts the table.
  expectRejected([](PropulsionParams& p) { p.propeller.zero_thrust_advance_ratio = 0.25; },
                 "propeller.zero_thrust_advance_ratio", 0.25);
  expectRejected([](PropulsionParams& p) { p.motor.esc_efficiency = 1.2; }, "motor.esc_efficiency", 1.2);
  expectRejected([](PropulsionParams& p) { p.battery.cells_in_series = 0; }, "battery.cells_in_series", 0.0);
  expectRejected([](PropulsionParams& p) { p.battery.cutoff_cell_v = 2.5; }, "battery.cutoff_cell_v", 2.5);
  expectRejected([](PropulsionParams& p) { p.tilt_actuators[0].max_position_rad = -0.1; },
                 "tilt_actuators[0].max_position_rad", -0.1);
  expectRejected([](PropulsionParams& p) { p.rotors[2].tilt_actuator = 2; }, "rotors[2].tilt_actuator", 2.0);
  expectRejected(
      [](PropulsionParams& p) {
        p.rotors[1].axis_vtol = {0.0, 0.0, -2.0};
      },
      "rotors[1].axis_vtol.norm", 2.0);
  expectRejected([](PropulsionParams& p) { p.auxiliary_power_w = -5.0; }, "auxiliary_power_w", -5.0);
}

TEST(PropulsionParams, RejectsNonFinitePwm) {
  EXPECT_THROW(throttleFromPwm(std::nan("")), InputError);
}

}  // namespace
}  // namespace vdt::propulsion
