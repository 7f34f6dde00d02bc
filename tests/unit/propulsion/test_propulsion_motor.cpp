#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "rk4.hpp"
#include "vdt/propulsion/propulsion_system.hpp"

namespace vdt::propulsion {
namespace {

TEST(PropulsionMotor, FirstOrderStepResponse) {
  const Propeller prop{PropellerParams{}};
  const MotorParams p;
  const Motor motor(p, prop.referenceOmega());
  const double command = motor.speedCommand(0.7, 15.5);
  std::array<double, 1> w{0.0};
  const double dt = 1e-5;
  double t = 0.0;
  for (double check : {1.0, 2.0, 3.0}) {
    while (t < check * p.time_constant_s - 1e-12) {
      test::rk4Step(w, dt, [&](const std::array<double, 1>& s, std::array<double, 1>& d) {
        d[0] = motor.speedDerivative(s[0], command);
      });
      t += dt;
    }
    EXPECT_NEAR(w[0] / command, 1.0 - std::exp(-check), 1e-6) << check;
  }
}

TEST(PropulsionMotor, SpeedCommandScalesWithThrottleAndVoltage) {
  const Propeller prop{PropellerParams{}};
  const MotorParams p;
  const Motor motor(p, prop.referenceOmega());
  // Full throttle at the reference voltage reaches the table's reference speed.
  EXPECT_NEAR(motor.speedCommand(1.0, p.reference_voltage_v), prop.referenceOmega(), 1e-9);
  EXPECT_NEAR(motor.speedCommand(0.5, 14.0) / motor.speedCommand(1.0, 14.0), 0.5, 1e-12);
  EXPECT_NEAR(motor.speedCommand(1.0, 12.0) / motor.speedCommand(1.0, 16.0), 0.75, 1e-12);
  EXPECT_EQ(motor.speedCommand(-0.2, 16.0), 0.0);
  EXPECT_EQ(motor.speedCommand(1.4, 16.0), motor.speedCommand(1.0, 16.0));
  // Effective constant, in rpm/V, for the report: 10,600 rpm / 16.8 V.
  EXPECT_NEAR(motor.speedConstant() * 60.0 / (2.0 * std::numbers::pi), 10600.0 / 16.8, 1e-9);
}

TEST(PropulsionMotor, ElectricalPowerCoversShaftPowerPlusLosses) {
  const Propeller prop{PropellerParams{}};
  const MotorParams p;
  const Motor motor(p, prop.referenceOmega());
  const double omega = 730.0;
  const double q = 0.62;
  const MotorElectrical e = motor.electrical(omega, q);
  EXPECT_NEAR(e.motor_current_a, q / motor.torqueConstant() + p.no_load_current_a, 1e-12);
  const double copper = e.motor_current_a * e.motor_current_a * p.winding_resistance_ohm;
  const double iron = p.no_load_current_a * omega * motor.torqueConstant();
  EXPECT_NEAR(e.input_power_w * p.esc_efficiency, q * omega + copper + iron, 1e-9);
  const double efficiency = q * omega / e.input_power_w;
  EXPECT_GT(efficiency, 0.7);
  EXPECT_LT(efficiency, 0.95);
}

TEST(PropulsionMotor, SystemThrottleStepSettlesToCommandedSpeed) {
  const PropulsionSystem sys;
  auto x = sys.initialState(1.0, std::numbers::pi / 2);
  PropulsionInputs in;
  in.throttle = {0.6, 0.6, 0.6, 0.6};
  std::array<double, PropulsionSystem::kStates> xdot{};
  PropulsionOutputs out;
  const double dt = 1e-4;
  for (int k = 0; k < 5000; ++k) {  // 0.5 s = 10 tau
    test::rk4Step(x, dt, [&](const auto& s, auto& d) { sys.derivatives(s, in, d, out); });
  }
  sys.derivatives(x, in, xdot, out);
  for (int i = 0; i < 4; ++i) {
    const auto k = static_cast<std::size_t>(i);
    EXPECT_NEAR(out.rotors[k].omega_rad_s / out.rotors[k].omega_command_rad_s, 1.0, 1e-3) << i;
    EXPECT_NEAR(out.rotors[k].omega_command_rad_s, 0.6 * sys.motor().speedConstant() * out.battery.terminal_v,
                1e-9);
  }
}

}  // namespace
}  // namespace vdt::propulsion
