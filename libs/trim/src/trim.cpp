#include "vdt/trim/trim.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <optional>
#include <sstream>
#include <vector>

#include "ipopt_adapter.hpp"
#include "polish.hpp"
#include "trim_problem.hpp"

namespace vdt::trim {
namespace {

using detail::Decision;
using detail::TrimProblem;
namespace var = detail::var;
namespace con = detail::con;

// Rotor speed and RC voltage balances are scaled to O(1) (docs); 1e-8 of the reference speed is far below
// anything that moves the accelerations.
constexpr double kActuatorTolerance = 1e-8;

// Which bounds the final point sits on: the plain-words part of an infeasibility report.
std::string active_bounds(const Decision& z, const Decision& lo, const Decision& hi) {
  static constexpr std::array<const char*, var::kCount> kNames = {
      "pitch",          "roll",           "throttle FR",    "throttle RL", "throttle FL", "throttle RR",
      "tilt left",      "tilt right",     "elevator",       "aileron",     "rudder",      "rotor speed FR",
      "rotor speed RL", "rotor speed FL", "rotor speed RR", "RC voltage"};
  std::ostringstream s;
  bool any = false;
  for (int i = 0; i < var::kCount; ++i) {
    if (lo[i] == hi[i]) continue;  // fixed by the request
    const double span = hi[i] - lo[i];
    const bool at_lo = z[i] <= lo[i] + 1e-6 * span, at_hi = z[i] >= hi[i] - 1e-6 * span;
    if (!at_lo && !at_hi) continue;
    s << (any ? ", " : "") << kNames[static_cast<std::size_t>(i)]
      << (at_hi ? " at its upper limit" : " at its lower limit");
    any = true;
  }
  return any ? s.str() : "no bound active";
}

void fill(TrimResult& r, const TrimProblem& p, const Decision& z) {
  detail::FullState x;
  p.assemble(z, x, r.inputs);
  r.state = x;
  r.decision = z;
  r.environment = p.environment();
  std::array<double, con::kMaxCount> g{};
  vehicle::Kp2Outputs out;
  p.constraints(z, g.data(), out);
  r.residual = 0.0;
  for (int i = 0; i < 6; ++i) {
    r.accelerations[static_cast<std::size_t>(i)] = g[static_cast<std::size_t>(i)];
    r.residual = std::max(r.residual, std::fabs(g[static_cast<std::size_t>(i)]));
  }
  r.actuator_residual = 0.0;
  for (int i = con::kMotor; i <= con::kRc; ++i) {
    r.actuator_residual = std::max(r.actuator_residual, std::fabs(g[static_cast<std::size_t>(i)]));
  }
  r.airspeed_mps = p.request().airspeed_mps;
  r.pitch_rad = z[var::kPitch];
  r.roll_rad = z[var::kRoll];
  r.alpha_rad = out.alpha_rad;
  r.throttle = r.inputs.throttle;
  r.tilt_rad = r.inputs.tilt_rad;
  r.elevator_rad = z[var::kElevator];
  r.aileron_rad = z[var::kAileron];
  r.rudder_rad = z[var::kRudder];
  for (std::size_t i = 0; i < 4; ++i) r.rotor_thrust_n[i] = out.propulsion.rotors[i].thrust_n;
  r.bus_power_w = out.propulsion.bus_power_w;
}

}  // namespace

std::string_view name(TrimStatus s) noexcept {
  switch (s) {
    case TrimStatus::kConverged:
      return "converged";
    case TrimStatus::kInfeasible:
      return "infeasible";
    case TrimStatus::kNotConverged:
      return "not converged";
    case TrimStatus::kSolverError:
      break;
  }
  return "solver error";
}

namespace {

TrimResult solve_from(const TrimProblem& problem, const Decision& start, const Decision& lo,
                      const Decision& hi) {
  const TrimRequest& request = problem.request();
  // Candidates must hold every constraint (accelerations and actuator balances) with a wide margin.
  const double threshold = std::min(1e-2 * request.residual_tolerance, kActuatorTolerance);
  detail::SolveOutcome outcome = detail::solve_with_ipopt(problem, start, lo, hi, threshold);
  bool fallback = false, polished = false;
  if (!outcome.optimal && !outcome.infeasible && outcome.ran) {
    // Ipopt stalled (typically circling a kink of the piecewise-linear model, where its dual infeasibility
    // cannot vanish). Newton on the constraints alone from the closest point it saw makes that point an
    // exact trim; the least-power of it and the best feasible point evaluated is returned.
    const auto exact = detail::polish_feasibility(problem, outcome.least_violation_point, lo, hi, threshold);
    if (exact &&
        (!outcome.have_feasible || problem.objective(*exact) < problem.objective(outcome.best_feasible))) {
      outcome.best_feasible = *exact;
      outcome.have_feasible = true;
      polished = true;
    }
  }
  if (!outcome.optimal && outcome.have_feasible) {
    outcome.solution = outcome.best_feasible;
    fallback = true;
  }
  TrimResult r;
  r.solver_status = outcome.status_name;
  r.iterations = outcome.iterations;
  if (!outcome.ran) {
    r.status = TrimStatus::kSolverError;
    r.reason = "Ipopt did not run: " + outcome.message;
    return r;
  }
  fill(r, problem, outcome.solution);
  const bool feasible = r.residual <= request.residual_tolerance &&
                        r.actuator_residual <= kActuatorTolerance && std::isfinite(r.residual);
  std::ostringstream why;
  if (feasible) {
    r.status = TrimStatus::kConverged;
    why << "residual " << r.residual << " (max body acceleration)";
    if (fallback) {
      why << "; Ipopt stopped before optimality (" << outcome.status_name << ")"
          << (polished ? ": its closest point, made exact by Newton steps on the constraints, is returned"
                       : ": the least-power feasible point it evaluated is returned")
          << " (a valid trim, not proven least-power)";
    }
  } else if (outcome.infeasible) {
    r.status = TrimStatus::kInfeasible;
    why << "no trim within the bounds: Ipopt converged to a point of local infeasibility (body-acceleration "
        << "residual " << r.residual << ", rotor-speed/battery imbalance " << r.actuator_residual << "; "
        << active_bounds(outcome.solution, lo, hi) << ")";
  } else {
    r.status = TrimStatus::kNotConverged;
    why << "no feasible point found (" << outcome.status_name << "; body-acceleration residual " << r.residual
        << ", rotor-speed/battery imbalance " << r.actuator_residual << "; "
        << active_bounds(outcome.solution, lo, hi) << ")";
  }
  r.reason = why.str();
  return r;
}

}  // namespace

TrimResult trim(const vehicle::Kp2Model& model, const TrimRequest& request) {
  TrimProblem problem(model, request);
  Decision lo, hi;
  problem.bounds(lo, hi);
  std::vector<Decision> starts;
  if (request.initial_guess) {
    if (request.initial_guess->size() != var::kCount) {
      TrimResult r;
      r.status = TrimStatus::kSolverError;
      r.reason = "initial guess has " + std::to_string(request.initial_guess->size()) +
                 " unknowns, expected " + std::to_string(var::kCount);
      return r;
    }
    starts.push_back(request.initial_guess->cwiseMax(lo).cwiseMin(hi));
  }
  // Several cold starts across the tilt range: the problem is non-convex (pitch, tilt and wing lift trade
  // against each other), so a single start can stall in a poor region without proving anything.
  for (double tilt : {1.5707963267948966, 0.7853981633974483, 0.0}) {
    starts.push_back(problem.initial_guess(tilt));
    if (request.tilt_rad) break;
  }
  // A fixed-tilt request has one cold start; pitch 0 there finds the low-alpha branch that a warm start from
  // a slower, high-alpha point can miss (the problem is non-convex).
  std::optional<TrimResult> infeasible, first, best;
  for (const Decision& start : starts) {
    TrimResult r = solve_from(problem, start, lo, hi);
    if (r.status == TrimStatus::kSolverError) return r;
    if (r.ok()) {
      // Every start is tried: each converged one is a trim, and the least-power one is returned.
      if (!best || r.bus_power_w < best->bus_power_w) best = std::move(r);
      continue;
    }
    if (r.status == TrimStatus::kInfeasible && !infeasible)
      infeasible = std::move(r);
    else if (!first)
      first = std::move(r);
  }
  if (best) return std::move(*best);
  // Local infeasibility from some start and no feasible point from any: reported as infeasible.
  return infeasible ? std::move(*infeasible) : std::move(*first);
}

std::vector<TrimResult> trim_sweep(const vehicle::Kp2Model& model, const std::vector<double>& airspeeds_mps,
                                   const TrimRequest& base) {
  std::vector<TrimResult> out;
  out.reserve(airspeeds_mps.size());
  // Kept as a plain vector (not an optional): GCC 12 warns falsely about a moved-from optional Eigen vector.
  Eigen::VectorXd warm = base.initial_guess ? *base.initial_guess : Eigen::VectorXd();
  for (double v : airspeeds_mps) {
    TrimRequest req = base;
    req.airspeed_mps = v;
    if (warm.size() > 0) req.initial_guess = warm;
    TrimResult r = trim(model, req);
    if (r.ok()) warm = r.decision;
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<TrimResult> trim_scheduled_sweep(const vehicle::Kp2Model& model,
                                             const std::vector<double>& airspeeds_mps,
                                             const TiltSchedule& schedule, const TrimRequest& base) {
  std::vector<TrimResult> out;
  out.reserve(airspeeds_mps.size());
  Eigen::VectorXd warm = base.initial_guess ? *base.initial_guess : Eigen::VectorXd();
  for (double v : airspeeds_mps) {
    TrimRequest req = base;
    req.airspeed_mps = v;
    req.tilt_rad = schedule.tilt_at(v);
    // The warm start carries the previous tilt; trim() clips it to this point's fixed tilt.
    if (warm.size() > 0) req.initial_guess = warm;
    TrimResult r = trim(model, req);
    if (r.ok()) warm = r.decision;
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace vdt::trim
