// Real-time factor of the assembled KP-2 (AeroDB + propulsion + surfaces + gear) with CVODE, beside a
// fixed-step RK4 of the same model measured in the same run; one vehicle in hover and cruise, and 100
// vehicles in lock-step.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "vdt/trim/trim.hpp"
#include "vdt/vehicle/aerodb_location.hpp"
#include "vdt/vehicle/simulator.hpp"

namespace {

using namespace vdt;
using Clock = std::chrono::steady_clock;

constexpr double kSimTime = 60.0;
constexpr double kFrame = 0.02;

struct Run {
  double wall_s = 0.0;
  double rtf = 0.0;  // simulated seconds per wall second, per vehicle
  long rhs = 0;
  long steps = 0;  // CVODE internal steps (first vehicle; 0 for RK4)
  int order = 0;   // CVODE's last method order
  Eigen::Vector3d final_position = Eigen::Vector3d::Zero();
};

vehicle::SimulatorOptions options(vehicle::IntegratorKind kind, double rk4_step) {
  vehicle::SimulatorOptions o;
  o.integrator = kind;
  o.rk4_step_s = rk4_step;
  return o;
}

Run fly(const vehicle::Kp2Model& model, const trim::TrimResult& trim, const vehicle::SimulatorOptions& o,
        int vehicles) {
  std::vector<std::unique_ptr<vehicle::Simulator>> fleet;
  for (int i = 0; i < vehicles; ++i) {
    fleet.push_back(std::make_unique<vehicle::Simulator>(model, trim.state, o));
    fleet.back()->set_inputs(trim.inputs);
  }
  const int frames = static_cast<int>(kSimTime / kFrame + 0.5);
  const auto t0 = Clock::now();
  for (int f = 0; f < frames; ++f) {
    for (auto& sim : fleet) sim->step(kFrame);
  }
  Run r;
  r.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  r.rtf = kSimTime * vehicles / r.wall_s;
  for (auto& sim : fleet) r.rhs += sim->rhs_evaluations();
  r.final_position = fleet.front()->state().head<3>();
  if (const auto st = fleet.front()->cvode_stats()) {
    r.steps = st->steps;
    r.order = st->last_order;
  }
  return r;
}

Run best_of(int n, const vehicle::Kp2Model& model, const trim::TrimResult& trim,
            const vehicle::SimulatorOptions& o, int vehicles) {
  Run best;
  for (int i = 0; i < n; ++i) {
    Run r = fly(model, trim, o, vehicles);
    if (i == 0 || r.wall_s < best.wall_s) best = r;
  }
  return best;
}

double rhs_cost_ns(const vehicle::Kp2Model& model, const trim::TrimResult& trim) {
  Eigen::Matrix<double, vehicle::layout::kSize, 1> x = trim.state, xdot;
  vehicle::Kp2Outputs out;
  const int n = 200000;
  double sink = 0.0;
  const auto t0 = Clock::now();
  for (int i = 0; i < n; ++i) {
    x[3] = trim.state[3] + 1e-9 * (i & 7);  // defeat hoisting
    model.derivative(vehicle::Kp2Model::ConstState(x.data(), vehicle::layout::kSize), trim.inputs,
                     trim.environment, vehicle::Kp2Model::State(xdot.data(), vehicle::layout::kSize), out);
    sink += xdot[3];
  }
  const double ns = std::chrono::duration<double, std::nano>(Clock::now() - t0).count() / n;
  if (sink == 12345.678) std::printf(" ");
  return ns;
}

void scenario(const char* label, const vehicle::Kp2Model& model, const trim::TrimResult& trim) {
  const double rhs_ns = rhs_cost_ns(model, trim);
  const Run cv = best_of(3, model, trim, options(vehicle::IntegratorKind::kCvode, 0.0), 1);
  const Run rk5 = best_of(3, model, trim, options(vehicle::IntegratorKind::kRk4, 0.005), 1);
  const Run rk1 = best_of(1, model, trim, options(vehicle::IntegratorKind::kRk4, 0.001), 1);
  std::printf("\n%s: one derivative (aero + propulsion + surfaces + gear + rigid body) %.0f ns\n", label,
              rhs_ns);
  std::printf("  %-44s %10s %8s %10s %14s\n", "integrator (60 s, 20 ms frames, 1 vehicle)", "RTF x", "vs RK4",
              "RHS evals", "|dpos| vs RK4 1ms");
  auto row = [&](const char* name, const Run& r) {
    std::printf("  %-44s %10.0f %8.2f %10ld %14.2e\n", name, r.rtf, r.rtf / rk5.rtf, r.rhs,
                (r.final_position - rk1.final_position).norm());
  };
  row("CVODE Adams rtol 1e-6, hmax 50 ms (flight)", cv);
  row("RK4 h = 5 ms (baseline)", rk5);
  row("RK4 h = 1 ms (reference)", rk1);
  std::printf("  CVODE vs RK4 5 ms: max position difference after 60 s %.3e m\n",
              (cv.final_position - rk5.final_position).norm());

  const Run cv100 = best_of(1, model, trim, options(vehicle::IntegratorKind::kCvode, 0.0), 100);
  const Run rk100 = best_of(1, model, trim, options(vehicle::IntegratorKind::kRk4, 0.005), 100);
  std::printf(
      "  100 vehicles lock-step, one core: CVODE %.0f x per vehicle (%.1f x real time for the fleet), RK4 5 "
      "ms "
      "%.0f x per vehicle; ratio %.2f\n",
      cv100.rtf, cv100.rtf / 100.0, rk100.rtf, cv100.rtf / rk100.rtf);
}

// `bench_vehicle --single <hover|cruise> <cvode|rk4>` flies one 60 s run and nothing else, for
// `valgrind --tool=callgrind --toggle-collect='vdt::vehicle::Simulator::step*'`: instruction counts are
// repeatable on a shared machine where wall-clock time is not.
int single(const vehicle::Kp2Model& model, const trim::TrimResult& h, const trim::TrimResult& c,
           const std::string& which, const std::string& integrator) {
  if ((which != "hover" && which != "cruise") || (integrator != "cvode" && integrator != "rk4")) {
    std::fprintf(stderr, "bench_vehicle: --single needs <hover|cruise> <cvode|rk4>, got '%s' '%s'\n",
                 which.c_str(), integrator.c_str());
    return 2;
  }
  const bool cvode = integrator == "cvode";
  const Run r =
      fly(model, which == "hover" ? h : c,
          options(cvode ? vehicle::IntegratorKind::kCvode : vehicle::IntegratorKind::kRk4, 0.005), 1);
  std::printf(
      "%s %s: %ld RHS evaluations, %ld steps (last order %d) in %.0f s simulated, RTF %.0f, final position "
      "%.9f %.9f %.9f\n",
      which.c_str(), integrator.c_str(), r.rhs, r.steps, r.order, kSimTime, r.rtf, r.final_position.x(),
      r.final_position.y(), r.final_position.z());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const auto db = vehicle::load_default_kp2_aerodb();
  const vehicle::Kp2Model model(vehicle::Kp2Parameters{}, db);
  trim::TrimRequest hover;
  hover.tilt_rad = std::numbers::pi / 2;
  hover.altitude_m =
      500.0;  // 60 s open loop: the pack drains and the hover sinks slowly, far from the ground
  hover.state_of_charge = 0.4;
  trim::TrimRequest cruise = hover;
  cruise.airspeed_mps = 25.0;
  cruise.tilt_rad = 0.0;
  const trim::TrimResult h = trim::trim(model, hover), c = trim::trim(model, cruise);
  if (!h.ok() || !c.ok()) {
    std::fprintf(stderr, "bench_vehicle: trim failed: %s / %s\n", h.reason.c_str(), c.reason.c_str());
    return 1;
  }
  if (argc == 4 && std::string(argv[1]) == "--single") return single(model, h, c, argv[2], argv[3]);
  if (argc != 1) {
    std::fprintf(stderr, "usage: bench_vehicle [--single <hover|cruise> <cvode|rk4>]\n");
    return 2;
  }
  std::printf(
      "KP-2 full model, open loop from trim, 60 s simulated, best of 3 (wall clock, this machine, now)\n");
  scenario("hover", model, h);
  scenario("cruise 25 m/s", model, c);
  return 0;
}
