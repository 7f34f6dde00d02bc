// Hover operating point of the KP-2 defaults: rpm against kp2.md's static figure, current, power
// and endurance to the 13.2 V cutoff. The figures are printed for the design report; the checks
// bound them by independent physics (momentum theory, pack capacity).

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>

#include "rk4.hpp"
#include "vdt/propulsion/propulsion_system.hpp"

namespace vdt::propulsion {
namespace {

using State = std::array<double, PropulsionSystem::kStates>;
constexpr double kHoverThrust = 29.0;  // per rotor, kp2.md (11.828 kg * g / 4)

struct Hover {
  double omega = 0.0;
  double throttle = 0.0;
  PropulsionOutputs out{};
};

// Rotor speed that gives the hover thrust with zero inflow, found by bisection on the model itself.
double hoverOmega(const PropulsionSystem& sys) {
  double lo = 0.0, hi = 2.0 * sys.propeller().referenceOmega();
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (sys.propeller().loads(mid, 0.0, 1.225).thrust_n < kHoverThrust ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

Hover hoverAt(const PropulsionSystem& sys, State x, double omega) {
  for (int i = 0; i < 4; ++i) x[static_cast<std::size_t>(PropulsionSystem::omegaIndex(i))] = omega;
  PropulsionInputs in;
  in.tilt_command_rad = {std::numbers::pi / 2, std::numbers::pi / 2};
  State xdot{};
  Hover h;
  h.omega = omega;
  sys.derivatives(x, in, xdot, h.out);
  h.throttle = omega / (sys.motor().speedConstant() * h.out.battery.terminal_v);
  return h;
}

TEST(PropulsionHover, RpmCurrentAndPowerAreSane) {
  const PropulsionSystem sys;
  const double omega = hoverOmega(sys);
  const Hover h = hoverAt(sys, sys.initialState(1.0, std::numbers::pi / 2), omega);
  const double rpm = omega * 60.0 / (2.0 * std::numbers::pi);
  const auto& r = h.out.rotors[0];
  const double shaft = r.torque_nm * omega;
  const double area = std::numbers::pi * std::pow(sys.params().propeller.diameter_m / 2, 2);
  const double ideal = std::pow(kHoverThrust, 1.5) / std::sqrt(2.0 * 1.225 * area);
  const double induced_velocity = std::sqrt(kHoverThrust / (2.0 * 1.225 * area));
  std::cout << "[hover, full pack] rpm " << rpm << ", throttle " << h.throttle << " (PWM "
            << 1000 + 1000 * h.throttle << " us), shaft power/rotor " << shaft << " W, figure of merit "
            << ideal / shaft << ", motor current " << r.motor_current_a << " A, bus " << h.out.bus_power_w
            << " W, battery " << h.out.battery.current_a << " A at " << h.out.battery.terminal_v
            << " V, induced velocity " << induced_velocity << " m/s\n";
  // Thrust ~ rpm^2 from kp2.md's 67.3 N ~ 10,600 rpm.
  EXPECT_NEAR(rpm, 10600.0 * std::sqrt(kHoverThrust / 67.3), 1.0);
  EXPECT_GT(ideal / shaft, 0.5);  // figure of merit of a good small rotor: 0.5..0.8
  EXPECT_LT(ideal / shaft, 0.8);
  EXPECT_GT(h.out.battery.current_a, 100.0);
  EXPECT_LT(h.out.battery.current_a, 200.0);
  EXPECT_LT(r.motor_current_a, sys.params().motor.peak_current_a);
  EXPECT_GT(h.throttle, 0.5);
  EXPECT_LT(h.throttle, 0.85);
}

TEST(PropulsionHover, EnduranceToCutoffIsSane) {
  const PropulsionSystem sys;
  const double omega = hoverOmega(sys);
  State x = sys.initialState(1.0, std::numbers::pi / 2);
  for (int i = 0; i < 4; ++i) x[static_cast<std::size_t>(PropulsionSystem::omegaIndex(i))] = omega;
  const double dt = 1.0;
  double t = 0.0;
  Hover h = hoverAt(sys, x, omega);
  const double soc0 = x[PropulsionSystem::kSoc];
  // Hold the hover speed (a perfect speed loop); integrate the battery until cutoff or until the
  // throttle needed to hold hover exceeds 100 %.
  while (!h.out.battery.below_cutoff && h.throttle <= 1.0 && t < 3600.0) {
    test::rk4Step(x, dt, [&](const State& s, State& d) {
      const Hover hs = hoverAt(sys, s, omega);
      PropulsionInputs in;
      in.throttle.fill(hs.throttle);
      in.tilt_command_rad = {std::numbers::pi / 2, std::numbers::pi / 2};
      PropulsionOutputs o;
      sys.derivatives(s, in, d, o);
      for (int i = 0; i < 4; ++i) d[static_cast<std::size_t>(PropulsionSystem::omegaIndex(i))] = 0.0;
    });
    t += dt;
    h = hoverAt(sys, x, omega);
  }
  const double used_ah = (soc0 - x[PropulsionSystem::kSoc]) * sys.battery().capacityAh();
  std::cout << "[hover endurance] " << t / 60.0 << " min, ended by "
            << (h.out.battery.below_cutoff ? "13.2 V cutoff" : "throttle saturation") << " at SOC "
            << x[PropulsionSystem::kSoc] << ", " << used_ah << " Ah used, final throttle " << h.throttle
            << ", terminal " << h.out.battery.terminal_v << " V\n";
  // Upper bound: the whole 32 Ah at the initial (lowest) current.
  const double initial_current =
      hoverAt(sys, sys.initialState(1.0, std::numbers::pi / 2), omega).out.battery.current_a;
  EXPECT_LT(t, 32.0 * 3600.0 / initial_current);
  EXPECT_GT(t / 60.0, 8.0);
  EXPECT_LT(t / 60.0, 16.0);
  EXPECT_GT(used_ah, 0.8 * 32.0);  // the cutoff sits near the knee: most of the charge is usable
}

}  // namespace
}  // namespace vdt::propulsion
