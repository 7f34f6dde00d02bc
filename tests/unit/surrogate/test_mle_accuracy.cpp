// Regression guard for the accuracy shortfall against scikit-learn found on Branin 2-D (docs/SURROGATE.md): the
// former default nugget 1e-10 smoothed the interpolant (the MLE itself was fine: at sklearn's optimum our
// likelihood was lower than at ours). These tests keep the default nugget a numerical jitter, the MLE at least as
// good as a reference optimum, and the fit falling back to a larger nugget only when R cannot be factorised.
#include "test_util.hpp"
#include "vdt/surrogate/surrogate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace vdt::surrogate {
namespace {

using test::branin2;
using test::eval;

double grid_nrmse(const Kriging& k) {
  Eigen::MatrixXd G(40 * 40, 2);
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j) G.row(40 * i + j) << i / 39.0, j / 39.0;
  const Eigen::VectorXd truth = eval(G, branin2);
  const Eigen::VectorXd p = k.predict(G, false).value;
  return std::sqrt((p - truth).squaredNorm() / static_cast<double>(truth.size())) /
         (truth.maxCoeff() - truth.minCoeff());
}

TEST(MleAccuracy, BraninReachesReferenceLikelihoodAndBeatsTheOldNugget) {
  const Eigen::MatrixXd X = maximin_lhs(50, Eigen::VectorXd::Zero(2), Eigen::VectorXd::Ones(2), 3);
  const Eigen::VectorXd y = eval(X, branin2);
  KrigingOptions o;
  o.starts = 3;
  o.threads = 2;
  const Kriging k = Kriging::fit(X, y, o);
  EXPECT_LE(k.nugget(), 1e-12);
  // scikit-learn 1.2.1's optimum on these 50 points (anisotropic RBF, 3 restarts, its amplitude at the 1000
  // bound; NRMSE 6.0e-5 on this grid), in log10 theta on the unit box: our MLE must do at least as well under
  // our own likelihood.
  const Eigen::Vector2d sklearn_optimum(0.63920763, -1.3522568);
  const double l_ref = k.log_likelihood_at(sklearn_optimum);
  EXPECT_GE(k.diagnostics().log_likelihood, l_ref - 1e-6 * std::fabs(l_ref));
  // The former default (nugget 1e-10): its optimum is worse under the jitter-nugget likelihood, and its fit less
  // accurate by a wide margin.
  KrigingOptions old = o;
  old.nugget = 1e-10;
  const Kriging k_old = Kriging::fit(X, y, old);
  const Eigen::VectorXd p_old = k_old.theta().array().log10().matrix();
  EXPECT_GE(k.diagnostics().log_likelihood, k.log_likelihood_at(p_old));
  const double e = grid_nrmse(k), e_old = grid_nrmse(k_old);
  EXPECT_LT(e, 0.5 * e_old) << "NRMSE " << e << " against " << e_old << " with nugget 1e-10";
  EXPECT_LT(e, 6.0e-5) << "sklearn reaches 6.0e-5 on this grid";
  // The MLE no longer spends hundreds of evaluations backtracking on rounding noise (it used ~700 for 3 starts).
  EXPECT_LT(k.diagnostics().likelihood_evaluations, 400);
}

TEST(MleAccuracy, NuggetIsRaisedOnlyWhenRCannotBeFactorised) {
  // 25 points in 1-D with theta held at 1e-3 and no nugget: R is singular to machine precision.
  Eigen::MatrixXd X(25, 1);
  for (int i = 0; i < 25; ++i) X(i, 0) = i / 24.0;
  const Eigen::VectorXd y = eval(X, [](const Eigen::VectorXd& x) { return std::sin(3 * x[0]); });
  KrigingOptions o;
  o.nugget = 0.0;
  const Eigen::VectorXd theta = Eigen::VectorXd::Constant(1, 1e-3);
  o.fixed_theta = theta;
  const Kriging k = Kriging::fit(X, y, o);
  EXPECT_GT(k.nugget(), 0.0);
  EXPECT_LE(k.nugget(), o.nugget_retry_max);
  bool warned = false;
  for (const auto& w : k.diagnostics().warnings) warned = warned || w.find("retried with") != std::string::npos;
  EXPECT_TRUE(warned);
  // At a well-conditioned theta the nugget stays as given.
  o.fixed_theta = Eigen::VectorXd::Constant(1, 30.0);
  EXPECT_EQ(Kriging::fit(X, y, o).nugget(), o.nugget);
  // No retry asked for: the singular R is an error.
  o.fixed_theta = Eigen::VectorXd::Constant(1, 1e-3);
  o.nugget_retry_max = 0.0;
  EXPECT_THROW(Kriging::fit(X, y, o), FitError);
}

}  // namespace
}  // namespace vdt::surrogate
