// Real-time factor of the twin with its autopilot (KP-2 model + FlightController at 250 Hz) beside the model
// alone with the trimmed inputs held, same frames (4 ms, CVODE), same run; the ratio is the figure to read.
// A third case times the autopilot in airplane mode (hold loiter) against its hover cost.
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

// One autopilot update on the simulator's state, its inputs applied; only the update itself is timed.
void autopilot_update(vehicle::Simulator& sim, control::FlightController& fc, double dt, double& fc_seconds) {
  const auto x = sim.state();
  const control::VehicleState s = control::state_from_simulation(
      sim.time(), std::span<const double>(x.data(), static_cast<std::size_t>(x.size())), sim.outputs());
  const auto c0 = Clock::now();
  sim.set_inputs(fc.update(s, dt));
  fc_seconds += std::chrono::duration<double>(Clock::now() - c0).count();
}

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
      autopilot_update(sim, fc, dt, fc_seconds);
      ++updates;
    }
    sim.step(dt);
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  return {seconds / wall, updates ? 1e6 * fc_seconds / static_cast<double>(updates) : 0.0, sim.rhs_evaluations()};
}

// The autopilot's cost in airplane mode: through the front transition (not timed), then `seconds` of the
// fixed-wing hold loiter (L1 circle, TECS, navigator, allocation with the surfaces) timed.
Figures run_fixed_wing(const vehicle::Kp2Model& model, const trim::TrimResult& trim, double seconds,
                       double dt) {
  Eigen::VectorXd x0 = trim.state;
  x0[2] = -60.0;
  vehicle::Simulator sim(model, x0);
  control::FlightController fc(control::ControlGains{}, model.params().propulsion);
  fc.start_airborne();
  auto step = [&](double& fc_seconds) {
    autopilot_update(sim, fc, dt, fc_seconds);
    sim.step(dt);
  };
  double ignored = 0.0;
  for (int k = 0; k < 500; ++k) step(ignored);
  fc.transition_to_fw();
  while (fc.status().vtol_state != control::VtolState::kFixedWing && sim.time() < 40.0) step(ignored);
  if (fc.status().vtol_state != control::VtolState::kFixedWing) return {};
  double fc_seconds = 0.0;
  long updates = 0;
  const double end = sim.time() + seconds;
  const long rhs0 = sim.rhs_evaluations();
  const auto t0 = Clock::now();
  while (sim.time() < end - 1e-9) {
    step(fc_seconds);
    ++updates;
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  return {seconds / wall, 1e6 * fc_seconds / static_cast<double>(updates), sim.rhs_evaluations() - rhs0};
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
  Figures best_model, best_loop, best_fw;
  for (int k = 0; k < 3; ++k) {  // interleaved, best of 3: the machine is shared
    const Figures m = run(model, hover, seconds, dt, false);
    const Figures l = run(model, hover, seconds, dt, true);
    const Figures f = run_fixed_wing(model, hover, seconds, dt);
    if (m.rtf > best_model.rtf) best_model = m;
    if (l.rtf > best_loop.rtf) best_loop = l;
    if (f.rtf > best_fw.rtf) best_fw = f;
  }
  std::printf("KP-2 hover, %.0f s simulated, %.0f ms CVODE frames, best of 3\n", seconds, dt * 1e3);
  std::printf("  model alone, trimmed inputs held : RTF %8.1f  (%ld RHS evaluations)\n", best_model.rtf, best_model.rhs);
  std::printf("  model + FlightController 250 Hz  : RTF %8.1f  (%ld RHS evaluations, %.2f us per "
              "FlightController::update)\n",
              best_loop.rtf, best_loop.rhs, best_loop.controller_us);
  std::printf("  ratio (twin + autopilot / model alone): %.3f\n", best_loop.rtf / best_model.rtf);
  if (best_fw.rtf <= 0.0) {
    std::fprintf(stderr, "the fixed-wing case never reached fixed wing\n");
    return 1;
  }
  std::printf("  model + FlightController, FW loiter: RTF %8.1f  (%ld RHS evaluations, %.2f us per update)\n",
              best_fw.rtf, best_fw.rhs, best_fw.controller_us);
  std::printf("  ratio (FW update / hover update, same run): %.2f\n",
              best_fw.controller_us / best_loop.controller_us);
  return 0;
}
