#include "polish.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <array>
#include <cmath>

namespace vdt::trim::detail {
namespace {

// Largest violation of the active constraints at z; g receives them.
double violation(const TrimProblem& p, const Decision& z, Eigen::VectorXd& g) {
  std::array<double, con::kMaxCount> all{};
  vehicle::Kp2Outputs out;
  p.constraints(z, all.data(), out);
  double worst = 0.0;
  for (int j = 0; j < p.constraint_count(); ++j) {
    g[j] = all[static_cast<std::size_t>(p.active_constraint(j))];
    worst = std::isfinite(g[j]) ? std::max(worst, std::fabs(g[j])) : INFINITY;
  }
  return worst;
}

}  // namespace

std::optional<Decision> polish_feasibility(const TrimProblem& problem, const Decision& start,
                                           const Decision& lo, const Decision& hi, double threshold) {
  constexpr int kMaxIterations = 30;
  const int m = problem.constraint_count();
  std::array<int, var::kCount> free{};
  int n = 0;
  for (int i = 0; i < var::kCount; ++i) {
    if (lo[i] < hi[i]) free[static_cast<std::size_t>(n++)] = i;
  }
  Decision z = start.cwiseMax(lo).cwiseMin(hi);
  Eigen::VectorXd g(m), gp(m), gm(m), trial_g(m);
  double worst = violation(problem, z, g);
  Eigen::MatrixXd jac(m, n);
  for (int it = 0; it < kMaxIterations && std::isfinite(worst); ++it) {
    if (worst <= threshold) return z;
    for (int k = 0; k < n; ++k) {
      const int i = free[static_cast<std::size_t>(k)];
      const double h = 1e-7 * (1.0 + std::fabs(z[i]));
      Decision a = z, b = z;
      a[i] = std::min(z[i] + h, hi[i]);
      b[i] = std::max(z[i] - h, lo[i]);
      violation(problem, a, gp);
      violation(problem, b, gm);
      jac.col(k) = (gp - gm) / (a[i] - b[i]);
    }
    const Eigen::VectorXd step = jac.completeOrthogonalDecomposition().solve(g);  // minimum-norm
    double lambda = 1.0;
    bool improved = false;
    for (int backtrack = 0; backtrack < 12; ++backtrack, lambda *= 0.5) {
      Decision trial = z;
      for (int k = 0; k < n; ++k) {
        const int i = free[static_cast<std::size_t>(k)];
        trial[i] = std::clamp(z[i] - lambda * step[k], lo[i], hi[i]);
      }
      const double w = violation(problem, trial, trial_g);
      if (w < worst) {
        z = trial;
        g = trial_g;
        worst = w;
        improved = true;
        break;
      }
    }
    if (!improved) break;
  }
  if (worst <= threshold) return z;
  return std::nullopt;
}

}  // namespace vdt::trim::detail
