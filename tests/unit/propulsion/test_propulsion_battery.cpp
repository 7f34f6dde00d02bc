#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "rk4.hpp"
#include "vdt/propulsion/propulsion_system.hpp"

namespace vdt::propulsion {
namespace {

TEST(PropulsionBattery, PackFiguresFromCellFigures) {
  const Battery b{BatteryParams{}};
  EXPECT_NEAR(b.fullVoltage(), 16.8, 1e-12);
  EXPECT_NEAR(b.cutoffVoltage(), 13.2, 1e-12);
  EXPECT_NEAR(b.capacityAh(), 32.0, 1e-12);
  EXPECT_NEAR(b.seriesResistance(), 4 * 0.003 / 2, 1e-15);
  double previous = 0.0;
  for (double soc = 0.0; soc <= 1.0; soc += 0.01) {
    const double v = b.openCircuitVoltage(soc);
    EXPECT_GT(v, previous) << soc;
    previous = v;
  }
  // 14.8 V nominal (3.7 V per cell) lies inside the table's range.
  EXPECT_LT(b.openCircuitVoltage(0.0), 14.8);
  EXPECT_GT(b.openCircuitVoltage(0.5), 14.8);
}

TEST(PropulsionBattery, VoltageSagsUnderLoad) {
  const Battery b{BatteryParams{}};
  const std::array<double, 2> x{0.8, 0.0};
  const BatteryOutput idle = b.output(x, 0.0);
  EXPECT_EQ(idle.current_a, 0.0);
  EXPECT_NEAR(idle.terminal_v, idle.open_circuit_v, 1e-12);
  double previous_v = idle.terminal_v;
  for (double p : {500.0, 1000.0, 2500.0, 5000.0}) {
    const BatteryOutput o = b.output(x, p);
    EXPECT_LT(o.terminal_v, previous_v) << p;
    EXPECT_NEAR(o.terminal_v, o.open_circuit_v - o.current_a * b.seriesResistance(), 1e-9) << p;
    EXPECT_NEAR(o.terminal_v * o.current_a, p, 1e-9) << p;
    previous_v = o.terminal_v;
  }
  // Beyond the maximum-power point the circuit delivers E^2/(4 R0) and flags it.
  const double e = b.openCircuitVoltage(0.8);
  const BatteryOutput over = b.output(x, 1.5 * e * e / (4.0 * b.seriesResistance()));
  EXPECT_TRUE(over.power_limited);
  EXPECT_NEAR(over.terminal_v, 0.5 * e, 1e-12);
}

TEST(PropulsionBattery, RcBranchAddsSlowSag) {
  const Battery b{BatteryParams{}};
  std::array<double, 2> x{0.9, 0.0};
  const double current = 150.0;
  const double tau = b.params().rc_time_constant_s;
  const double dt = 0.01;
  for (int k = 0; k < static_cast<int>(tau / dt); ++k) {
    test::rk4Step(x, dt, [&](const std::array<double, 2>& s, std::array<double, 2>& d) {
      b.derivatives(s, current, d);
    });
  }
  EXPECT_NEAR(x[Battery::kRcVoltage] / (current * b.rcResistance()), 1.0 - std::exp(-1.0), 1e-6);
}

TEST(PropulsionBattery, StateOfChargeFollowsIntegratedCurrent) {
  const Battery b{BatteryParams{}};
  std::array<double, 2> x{1.0, 0.0};
  const double power = 2200.0;
  const double dt = 0.5;
  double charge_as = 0.0;  // trapezoidal integral of the current actually drawn
  double current_before = b.output(x, power).current_a;
  double previous_current = current_before;
  for (int k = 0; k < 1200; ++k) {  // 10 minutes
    test::rk4Step(x, dt, [&](const std::array<double, 2>& s, std::array<double, 2>& d) {
      b.derivatives(s, b.output(s, power).current_a, d);
    });
    const double current = b.output(x, power).current_a;
    charge_as += 0.5 * dt * (previous_current + current);
    previous_current = current;
  }
  EXPECT_NEAR((1.0 - x[Battery::kSoc]) * b.capacityAh() * 3600.0 / charge_as, 1.0, 1e-4);
  // Constant power from a falling voltage: the current must have risen.
  EXPECT_GT(previous_current, current_before);
}

TEST(PropulsionBattery, ThrustIsLimitedAtLowVoltage) {
  const PropulsionSystem sys;
  PropulsionInputs in;
  in.throttle = {1.0, 1.0, 1.0, 1.0};
  const auto settle = [&](double soc) {
    auto x = sys.initialState(soc, std::numbers::pi / 2);
    PropulsionOutputs out;
    for (int k = 0; k < 5000; ++k) {
      test::rk4Step(x, 1e-4, [&](const auto& s, auto& d) { sys.derivatives(s, in, d, out); });
    }
    std::array<double, PropulsionSystem::kStates> xdot{};
    sys.derivatives(x, in, xdot, out);
    return out;
  };
  const PropulsionOutputs full = settle(1.0);
  const PropulsionOutputs low = settle(0.08);
  EXPECT_LT(low.battery.terminal_v, full.battery.terminal_v - 1.0);
  const double ref_v = sys.params().motor.reference_voltage_v;
  for (const PropulsionOutputs* o : {&full, &low}) {
    const double k = o->battery.terminal_v / ref_v;
    // Static: thrust = T0 (V / V_ref)^2 at full throttle, within the 0.1 % lag residue.
    EXPECT_NEAR(o->rotors[0].thrust_n / (67.3 * k * k), 1.0, 2e-3);
  }
  EXPECT_LT(low.rotors[0].thrust_n, 0.85 * full.rotors[0].thrust_n);
  // Even at full charge the sag under four full-throttle motors keeps thrust below the table's
  // 67.3 N, which was measured at the reference voltage.
  EXPECT_LT(full.rotors[0].thrust_n, 67.3);
}

}  // namespace
}  // namespace vdt::propulsion
