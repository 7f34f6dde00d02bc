// Real-time factor of the KP-2 rigid body under CVODE (Adams, fixed-point) against the RK4 baseline
// at a fixed 1 ms step, both measured in this run, with the difference of their trajectories.
//
// The forcing is a light-weight stand-in for aerodynamics (linear lift slope, quadratic drag, rate
// damping from kp2.md, smooth elevator/aileron sweeps) so the trajectory is a realistic manoeuvre,
// not a free tumble; the real aero and propulsion models come from libs/aero and libs/propulsion.
// The inputs are smooth in t on purpose: a step input would measure how each method straddles the
// step, not its accuracy.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "vdt/dynamics/cvode_integrator.hpp"
#include "vdt/dynamics/quaternion.hpp"
#include "vdt/dynamics/rigid_body.hpp"
#include "vdt/dynamics/rk4_integrator.hpp"

namespace {

using namespace vdt::dynamics;

constexpr double kSimSeconds = 60.0;
constexpr double kRho = 1.225, kS = 0.8544, kB = 2.0, kC = 0.2995;

struct Surrogate {
  RigidBody body{kp2_mass_properties()};

  void operator()(double t, ConstStateView x, StateView xdot) const {
    const Eigen::Vector3d v = x.segment<3>(rb::kVelocity);
    const Eigen::Vector3d w = x.segment<3>(rb::kRate);
    const double speed = std::max(v.norm(), 1.0);
    const double alpha = std::atan2(v.z(), v.x());
    const double beta = std::asin(std::clamp(v.y() / speed, -1.0, 1.0));
    const double qbar_s = 0.5 * kRho * speed * speed * kS;
    const double cl = 0.36 + 4.4 * alpha;
    const double cd = 0.03 + 0.05 * cl * cl;
    const double lift = qbar_s * cl, drag = qbar_s * cd;
    const double thrust = 0.5 * kRho * 25.0 * 25.0 * kS * 0.0365;  // trim drag at 25 m/s
    const double doublet = std::sin(0.7 * t) + 0.5 * std::sin(1.9 * t);
    const Eigen::Vector3d force(thrust - drag * std::cos(alpha) + lift * std::sin(alpha),
                                qbar_s * (-0.5 * beta + 0.32 * kB * w.z() / (2 * speed)),
                                -lift * std::cos(alpha) - drag * std::sin(alpha));
    const double cl_roll =
        -0.1 * beta - 0.48 * kB * w.x() / (2 * speed) + 0.18 * kB * w.z() / (2 * speed) + 0.002 * doublet;
    const double cm = -1.0 * alpha - 19.56 * kC * w.y() / (2 * speed) + 0.003 * doublet;
    const double cn = 0.1 * beta - 0.14 * kB * w.z() / (2 * speed);
    const Eigen::Vector3d moment(qbar_s * kB * cl_roll, qbar_s * kC * cm, qbar_s * kB * cn);
    body.derivative({x.data(), rb::kSize}, force, moment, {xdot.data(), rb::kSize});
  }
};

Eigen::VectorXd cruise_start() {
  RigidBodyState s;
  s.position_ned = {0.0, 0.0, -100.0};
  s.velocity_body = {25.0, 0.0, 0.0};
  Eigen::VectorXd x(rb::kSize);
  s.pack({x.data(), rb::kSize});
  return x;
}

struct Run {
  std::string name;
  double wall_seconds = 0.0;
  long rhs = 0;
  std::vector<Eigen::VectorXd> samples;  // state every 100 ms
};

// Advances in frames of `frame` seconds (the co-simulation rate), keeping the best of `repeats`.
Run measure(const std::string& name, const std::function<std::unique_ptr<Integrator>()>& make, double frame,
            int repeats) {
  Run best;
  best.name = name;
  best.wall_seconds = 1e300;
  const int frames = static_cast<int>(std::lround(kSimSeconds / frame));
  const int sample_every = std::max(1, static_cast<int>(std::lround(0.1 / frame)));
  for (int r = 0; r < repeats; ++r) {
    std::unique_ptr<Integrator> integ = make();
    std::vector<Eigen::VectorXd> samples;
    samples.reserve(static_cast<std::size_t>(frames / sample_every + 1));
    const auto start = std::chrono::steady_clock::now();
    for (int i = 1; i <= frames; ++i) {
      integ->advance_to(i * frame);
      if (i % sample_every == 0) samples.emplace_back(integ->state());
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (wall < best.wall_seconds) {
      best.wall_seconds = wall;
      best.rhs = integ->rhs_evaluations();
      best.samples = std::move(samples);
    }
  }
  return best;
}

struct Difference {
  double position = 0.0;  // m
  double attitude = 0.0;  // rad
};

Difference max_difference(const Run& a, const Run& b) {
  Difference d;
  const std::size_t n = std::min(a.samples.size(), b.samples.size());
  for (std::size_t i = 0; i < n; ++i) {
    d.position = std::max(d.position, (a.samples[i].segment<3>(0) - b.samples[i].segment<3>(0)).norm());
    const Eigen::Quaterniond qa = quaternion_from_array(a.samples[i].data() + rb::kQuaternion).normalized();
    const Eigen::Quaterniond qb = quaternion_from_array(b.samples[i].data() + rb::kQuaternion).normalized();
    d.attitude = std::max(d.attitude, qa.angularDistance(qb));
  }
  return d;
}

}  // namespace

int main() {
  const Surrogate model;
  const Derivative f = [&model](double t, ConstStateView x, StateView xdot) { model(t, x, xdot); };
  const Eigen::VectorXd x0 = cruise_start();

  // Reference: RK4 at 0.05 ms (its error is ~(1/20)^4 of the 1 ms run's).
  const Run reference = measure(
      "reference RK4 0.05 ms", [&] { return std::make_unique<Rk4Integrator>(f, 0.0, x0, 0.00005); }, 0.1, 1);

  auto cvode = [&](double rtol, double atol, double max_step, bool stop_at_target) {
    return [&f, &x0, rtol, atol, max_step, stop_at_target] {
      CvodeOptions o;
      o.relative_tolerance = rtol;
      o.absolute_tolerance = atol;
      o.max_step = max_step;
      o.stop_at_target = stop_at_target;
      return std::unique_ptr<Integrator>(std::make_unique<CvodeIntegrator>(f, 0.0, x0, o));
    };
  };
  std::vector<Run> runs;
  runs.push_back(measure(
      "RK4 h=1 ms, 1 ms frames (baseline)",
      [&] { return std::make_unique<Rk4Integrator>(f, 0.0, x0, 0.001); }, 0.001, 5));
  runs.push_back(measure("CVODE 1e-6 hmax 10ms, 1 ms frames, stop", cvode(1e-6, 1e-8, 0.01, true), 0.001, 5));
  runs.push_back(
      measure("CVODE 1e-6 hmax 10ms, 1 ms frames, interp", cvode(1e-6, 1e-8, 0.01, false), 0.001, 5));
  runs.push_back(measure("CVODE 1e-6 hmax 10ms, 10 ms frames, stop", cvode(1e-6, 1e-8, 0.01, true), 0.01, 5));
  runs.push_back(
      measure("CVODE 1e-8 hmax 10ms, 10 ms frames, stop", cvode(1e-8, 1e-10, 0.01, true), 0.01, 5));
  runs.push_back(measure("CVODE 1e-6 hmax 50ms, 20 ms frames, stop", cvode(1e-6, 1e-8, 0.05, true), 0.02, 5));

  std::printf("KP-2 rigid body, %.0f s simulated, surrogate aero forcing; best of 5 runs\n", kSimSeconds);
  std::printf("%-44s %12s %10s %12s %14s %14s %14s\n", "integrator", "real-time x", "vs RK4", "rhs evals",
              "dpos vs RK4 m", "dpos vs ref m", "datt vs ref rad");
  const double baseline_rtf = kSimSeconds / runs.front().wall_seconds;
  for (const Run& r : runs) {
    const double rtf = kSimSeconds / r.wall_seconds;
    const Difference to_rk4 = max_difference(r, runs.front());
    const Difference to_ref = max_difference(r, reference);
    std::printf("%-44s %12.0f %10.2f %12ld %14.3e %14.3e %14.3e\n", r.name.c_str(), rtf, rtf / baseline_rtf,
                r.rhs, to_rk4.position, to_ref.position, to_ref.attitude);
  }
  const Eigen::VectorXd& last = reference.samples.back();
  std::printf("reference end state: position NED (%.1f, %.1f, %.1f) m, speed %.2f m/s\n", last(0), last(1),
              last(2), last.segment<3>(rb::kVelocity).norm());
  return 0;
}
