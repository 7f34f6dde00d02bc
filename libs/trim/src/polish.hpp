#pragma once

#include <optional>

#include "trim_problem.hpp"

namespace vdt::trim::detail {

// Gauss-Newton on the active constraints alone (no objective): minimum-norm steps z -= J^+ g over the free
// unknowns, clipped to the bounds, with backtracking on the largest violation. Ipopt cannot satisfy its
// optimality conditions when the least-power point sits on a kink of the model (the linear AeroDB tables
// put one at every alpha breakpoint, and the transition optimum rides the lift maximum at 10 deg), but the
// constraints themselves are smooth enough near such a point for Newton to reach 1e-12. Returns the point
// once its largest violation is <= `threshold`, else nothing.
std::optional<Decision> polish_feasibility(const TrimProblem& problem, const Decision& start,
                                           const Decision& lower, const Decision& upper, double threshold);

}  // namespace vdt::trim::detail
