#pragma once
// Lock-step closed loop of the KP-2 model (CVODE frames) and the FlightController for the tests.
#include <Eigen/Core>
#include <functional>
#include <memory>
#include <numbers>

#include "vdt/control/flight_controller.hpp"
#include "vdt/trim/trim.hpp"
#include "vdt/vehicle/aerodb_location.hpp"
#include "vdt/vehicle/simulator.hpp"

namespace vdt::control::loop {

inline const std::shared_ptr<const aero::AeroDb>& aerodb() {
  static const auto db = vehicle::load_default_kp2_aerodb();
  return db;
}

inline vehicle::Kp2Model kp2_model() { return vehicle::Kp2Model(vehicle::Kp2Parameters{}, aerodb()); }

// The hover trim at SOC 0.8 moved to the given NED height: a vehicle already flying.
inline Eigen::VectorXd hover_state(double z_ned) {
  static const Eigen::VectorXd trimmed = [] {
    trim::TrimRequest r;
    r.tilt_rad = std::numbers::pi / 2;
    r.state_of_charge = 0.8;
    return trim::trim(kp2_model(), r).state;
  }();
  Eigen::VectorXd x = trimmed;
  x[0] = 0.0;
  x[1] = 0.0;
  x[2] = z_ned;
  return x;
}

struct ClosedLoop {
  explicit ClosedLoop(const Eigen::VectorXd& x0, vehicle::SimulatorOptions options = {},
                      const ControlGains& gains = ControlGains{})
      : sim(kp2_model(), x0, options), fc(gains, sim.model().params().propulsion) {}

  VehicleState state() { return state_from_simulation(sim.time(), std::span<const double>(sim.state().data(), static_cast<std::size_t>(sim.state().size())), sim.outputs()); }

  // Runs `seconds` at the control period dt; `each` sees the state after every frame.
  void run(double seconds, const std::function<void(const VehicleState&)>& each = {}) {
    const double end = sim.time() + seconds - 1e-9;
    while (sim.time() < end) {
      const VehicleState s = state();
      sim.set_inputs(fc.update(s, dt));
      sim.step(dt);
      if (each) each(state());
    }
  }

  vehicle::Simulator sim;
  FlightController fc;
  double dt = 0.004;  // 250 Hz
};

}  // namespace vdt::control::loop
