#pragma once

#include <string>

#include "trim_problem.hpp"

namespace vdt::trim::detail {

struct SolveOutcome {
  bool ran = false;         // Ipopt started (options valid, no exception)
  bool optimal = false;     // Solve_Succeeded or Solved_To_Acceptable_Level
  bool infeasible = false;  // Infeasible_Problem_Detected
  int iterations = 0;
  std::string status_name;
  std::string message;
  Decision solution = Decision::Zero();
  // The lowest-objective point evaluated during the run whose constraints all held to `feasibility_threshold`
  // (the model is only piecewise smooth, so Ipopt can stall near a kink after passing feasible points).
  bool have_feasible = false;
  Decision best_feasible = Decision::Zero();
  // The point with the smallest largest-constraint violation evaluated during the run (a start for
  // polish_feasibility() when Ipopt stalls at a kink before reaching the threshold).
  double least_violation = 0.0;
  Decision least_violation_point = Decision::Zero();
};

// Runs Ipopt on the trim problem: dense central-difference constraint Jacobian, limited-memory Hessian.
SolveOutcome solve_with_ipopt(const TrimProblem& problem, const Decision& start, const Decision& lower,
                              const Decision& upper, double feasibility_threshold);

}  // namespace vdt::trim::detail
