// Real-time factor of the twin with its autopilot (KP-2 model + FlightController at 250 Hz) beside the model
// alone with the trimmed inputs held, same frames (4 ms, CVODE), same run; the ratio is the figure to read.
#include <chrono>
#include <cstdio>
#include <numbers>

#include "vdt/control/flight_controller.hpp"
#include "vdt/trim/trim.hpp"
#include "vdt/vehicle/aerodb_location.hpp"
#include "vdt/vehicle/simulator.hpp"

namespace {

using namespace vdt;
using Clock = std::chrono::steady_clock;

struct Figures {
  double rtf = 0.0;
  double controller_us = 0.0;  // mean time of one FlightController::update
  long rhs = 0;
};

Figures run(const vehicle::Kp2Model& model, const trim::TrimResult& trim, double seconds, double dt, bool with_fc) {
  vehicle::Simulator sim(model, trim.state);
  sim.set_inputs(trim.inputs);
  control::FlightController fc(control::ControlGains{}, model.params().propulsion);
  fc.start_airborne();
  double fc_seconds = 0.0;
  long updates = 0;
  const auto t0 = Clock::now();
  while (sim.time() < seconds - 1e-9) {
    if (with_fc) {
      const auto x = sim.state();
      const control::VehicleState s = control::state_from_simulation(
          sim.time(), std::span<const double>(x.data(), static_cast<std::size_t>(x.size())), sim.outputs());
      const auto c0 = Clock::now();
      sim.set_inputs(fc.update(s, dt));
      fc_seconds += std::chrono::duration<double>(Clock::now() - c0).count();
      ++updates;
    }
    sim.step(dt);
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  return {seconds / wall, updates ? 1e6 * fc_seconds / static_cast<double>(updates) : 0.0, sim.rhs_evaluations()};
}

}  // namespace

int main() {
  const vehicle::Kp2Model model(vehicle::Kp2Parameters{}, vehicle::load_default_kp2_aerodb());
  trim::TrimRequest req;
  req.tilt_rad = std::numbers::pi / 2;
  req.state_of_charge = 0.8;
  const trim::TrimResult hover = trim::trim(model, req);
  if (!hover.ok()) {
    std::fprintf(stderr, "hover trim failed: %s\n", hover.reason.c_str());
    return 1;
  }
  const double seconds = 60.0, dt = 0.004;
  Figures best_model, best_loop;
  for (int k = 0; k < 3; ++k) {  // interleaved, best of 3: the machine is shared
    const Figures m = run(model, hover, seconds, dt, false);
    const Figures l = run(model, hover, seconds, dt, true);
    if (m.rtf > best_model.rtf) best_model = m;
    if (l.rtf > best_loop.rtf) best_loop = l;
  }
  std::printf("KP-2 hover, %.0f s simulated, %.0f ms CVODE frames, best of 3\n", seconds, dt * 1e3);
  std::printf("  model alone, trimmed inputs held : RTF %8.1f  (%ld RHS evaluations)\n", best_model.rtf, best_model.rhs);
  std::printf("  model + FlightController 250 Hz  : RTF %8.1f  (%ld RHS evaluations, %.2f us per "
              "FlightController::update)\n",
              best_loop.rtf, best_loop.rhs, best_loop.controller_us);
  std::printf("  ratio (twin + autopilot / model alone): %.3f\n", best_loop.rtf / best_model.rtf);
  return 0;
}
