#include "ipopt_adapter.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>

// Ipopt's headers are not clean under the project's warning flags; they are third-party code.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wold-style-cast"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wnon-virtual-dtor"
#pragma GCC diagnostic ignored "-Woverloaded-virtual"
#pragma GCC diagnostic ignored "-Wpedantic"
#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#pragma GCC diagnostic pop

namespace vdt::trim::detail {
namespace {

using Ipopt::Index;
using Ipopt::Number;

constexpr int kMaxConstraints = con::kMaxCount;

const char* status_name(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option:
      return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception:
      return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown:
      return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory:
      return "Insufficient_Memory";
    case Ipopt::Internal_Error:
      return "Internal_Error";
  }
  return "unknown Ipopt status";
}

class TrimNlp final : public Ipopt::TNLP {
 public:
  TrimNlp(const TrimProblem& problem, const Decision& start, const Decision& lower, const Decision& upper,
          double feasibility_threshold)
      : problem_(problem),
        start_(start),
        lower_(lower),
        upper_(upper),
        m_(problem.constraint_count()),
        threshold_(feasibility_threshold) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& style) override {
    n = var::kCount;
    m = m_;
    nnz_jac_g = n * m;  // dense: 16 x 12 is small and the model couples nearly everything
    nnz_h_lag = 0;      // limited-memory Hessian
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l, Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = lower_[i];
      x_u[i] = upper_[i];
    }
    for (Index j = 0; j < m; ++j) g_l[j] = g_u[j] = 0.0;
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    if (init_x) {
      for (Index i = 0; i < n; ++i) x[i] = start_[i];
    }
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& f) override {
    f = problem_.objective(Decision(Eigen::Map<const Decision>(x)));
    return std::isfinite(f);
  }

  bool eval_grad_f(Index, const Number* x, bool, Number* grad) override {
    problem_.objective_gradient(Decision(Eigen::Map<const Decision>(x)), grad);
    return true;
  }

  bool eval_g(Index, const Number* x, bool, Index m, Number* g) override {
    return evaluate(Decision(Eigen::Map<const Decision>(x)), g, m);
  }

  bool eval_jac_g(Index n, const Number* x, bool, Index m, Index, Index* rows, Index* cols,
                  Number* values) override {
    if (values == nullptr) {
      Index k = 0;
      for (Index j = 0; j < m; ++j) {
        for (Index i = 0; i < n; ++i, ++k) {
          rows[k] = j;
          cols[k] = i;
        }
      }
      return true;
    }
    // Central differences; the step is clipped to the bounds so the model never sees an out-of-range unknown.
    const Decision z = Eigen::Map<const Decision>(x);
    std::array<double, kMaxConstraints> gp{}, gm{};
    for (Index i = 0; i < n; ++i) {
      const double h = 1e-6 * (1.0 + std::fabs(z[i]));
      const double zp = std::min(z[i] + h, upper_[i] + 1e-8), zm = std::max(z[i] - h, lower_[i] - 1e-8);
      Decision a = z, b = z;
      a[i] = zp;
      b[i] = zm;
      if (!evaluate(a, gp.data(), m) || !evaluate(b, gm.data(), m)) return false;
      const double d = zp - zm;
      for (Index j = 0; j < m; ++j)
        values[j * n + i] =
            d > 0.0 ? (gp[static_cast<std::size_t>(j)] - gm[static_cast<std::size_t>(j)]) / d : 0.0;
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*, const Number*, Index,
                         const Number*, const Number*, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    for (Index i = 0; i < n; ++i) solution_[i] = x[i];
  }

  const Decision& solution() const { return solution_; }
  bool have_feasible() const { return have_feasible_; }
  const Decision& best_feasible() const { return best_; }
  double least_violation() const { return least_violation_; }
  const Decision& least_violation_point() const { return least_point_; }

 private:
  bool evaluate(const Decision& z, Number* g, Index m) {
    std::array<double, kMaxConstraints> all{};
    problem_.constraints(z, all.data(), scratch_);
    double worst = 0.0;
    for (Index j = 0; j < m; ++j) {
      g[j] = all[static_cast<std::size_t>(problem_.active_constraint(j))];
      if (!std::isfinite(g[j])) return false;
      worst = std::max(worst, std::fabs(g[j]));
    }
    if (!have_any_ || worst < least_violation_) {
      have_any_ = true;
      least_violation_ = worst;
      least_point_ = z;
    }
    if (worst <= threshold_) {
      const double f = problem_.objective(z, scratch_);
      if (!have_feasible_ || f < best_objective_) {
        have_feasible_ = true;
        best_objective_ = f;
        best_ = z;
      }
    }
    return true;
  }

  const TrimProblem& problem_;
  Decision start_, lower_, upper_;
  Index m_;
  double threshold_;
  Decision solution_ = Decision::Zero();
  bool have_feasible_ = false;
  double best_objective_ = 0.0;
  Decision best_ = Decision::Zero();
  bool have_any_ = false;
  double least_violation_ = 0.0;
  Decision least_point_ = Decision::Zero();
  vehicle::Kp2Outputs scratch_;
};

}  // namespace

SolveOutcome solve_with_ipopt(const TrimProblem& problem, const Decision& start, const Decision& lower,
                              const Decision& upper, double feasibility_threshold) {
  SolveOutcome out;
  out.solution = start;
  try {
    Ipopt::SmartPtr<TrimNlp> nlp = new TrimNlp(problem, start, lower, upper, feasibility_threshold);
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
    auto& o = *app->Options();
    o.SetStringValue("sb", "yes");
    o.SetIntegerValue("print_level", problem.request().print_level);
    o.SetStringValue("hessian_approximation", "limited-memory");
    o.SetIntegerValue("max_iter", problem.request().max_iterations);
    o.SetNumericValue("tol", 1e-10);
    o.SetNumericValue("constr_viol_tol", 1e-10);
    o.SetNumericValue("acceptable_tol", 1e-7);
    o.SetNumericValue("acceptable_constr_viol_tol", 1e-9);
    o.SetStringValue("mu_strategy", "adaptive");
    o.SetNumericValue("bound_relax_factor", 0.0);  // never evaluate the model outside the bounds
    if (app->Initialize() != Ipopt::Solve_Succeeded) {
      out.message = "Ipopt initialisation failed";
      return out;
    }
    const Ipopt::ApplicationReturnStatus s = app->OptimizeTNLP(nlp);
    out.status_name = status_name(s);
    out.ran = s != Ipopt::Invalid_Option && s != Ipopt::Invalid_Problem_Definition &&
              s != Ipopt::Unrecoverable_Exception && s != Ipopt::NonIpopt_Exception_Thrown &&
              s != Ipopt::Insufficient_Memory && s != Ipopt::Internal_Error;
    out.optimal = s == Ipopt::Solve_Succeeded || s == Ipopt::Solved_To_Acceptable_Level;
    out.infeasible = s == Ipopt::Infeasible_Problem_Detected;
    if (Ipopt::IsValid(app->Statistics())) out.iterations = app->Statistics()->IterationCount();
    out.solution = nlp->solution();
    out.have_feasible = nlp->have_feasible();
    out.best_feasible = nlp->best_feasible();
    out.least_violation = nlp->least_violation();
    out.least_violation_point = nlp->least_violation_point();
    if (!out.ran) out.message = out.status_name;
  } catch (const std::exception& e) {
    out.ran = false;
    out.message = e.what();
  }
  return out;
}

}  // namespace vdt::trim::detail
