#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "aero_test_db.hpp"
#include "vdt/aero/aerodb.hpp"
#include "vdt/aero/error.hpp"

namespace vdt::aero {
namespace {

AeroQuery random_query(std::mt19937& rng) {
  auto u = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  AeroQuery q;
  q.alpha = u(-0.5, 0.4);
  q.beta = u(-0.3, 0.3);
  q.mach = u(0.0, 0.2);
  q.p_hat = u(-0.2, 0.2);
  q.q_hat = u(-0.1, 0.1);
  q.r_hat = u(-0.2, 0.2);
  q.delta_e = u(-0.4, 0.4);
  q.delta_a = u(-0.4, 0.4);
  q.delta_r = u(-0.4, 0.4);
  return q;
}

TEST(AeroBuildup, SumsEveryTermWithItsRateFactor) {
  for (const auto interp : {Interpolation::kLinear, Interpolation::kPchip}) {
    const AeroDb db = test::make_test_db(interp);
    std::mt19937 rng(5);
    for (int i = 0; i < 500; ++i) {
      const AeroQuery q = random_query(rng);
      const Coefficients got = db.evaluate(q);
      const Coefficients want = test::expected_buildup(q);
      for (int c = 0; c < kCoefficientCount; ++c) {
        const auto coefficient = static_cast<Coefficient>(c);
        EXPECT_NEAR(got[coefficient], want[coefficient], 1e-12) << name(coefficient);
      }
      EXPECT_TRUE(got.flags.ok()) << got.flags.describe();
    }
  }
}

TEST(AeroBuildup, RateTermsScaleWithTheNonDimensionalRate) {
  const AeroDb db = test::make_test_db();
  AeroQuery q;
  q.alpha = 0.1;
  const double base = db.evaluate(q).Cm;
  q.q_hat = 0.05;
  const double with_q = db.evaluate(q).Cm;
  const auto cmq = db.find({Coefficient::kCm, Term::kPitchRate})->evaluate(std::vector{0.1, 0.0}).value;
  EXPECT_NEAR(with_q - base, cmq * 0.05, 1e-14);
  // q does not enter the lateral coefficients, nor p and r the longitudinal ones.
  q.q_hat = 0.0;
  q.p_hat = 0.3;
  q.r_hat = -0.2;
  EXPECT_DOUBLE_EQ(db.evaluate(q).Cm, base);
}

TEST(AeroBuildup, FlagsNameTheClampedVariable) {
  const AeroDb db = test::make_test_db();
  AeroQuery q;
  EXPECT_TRUE(db.evaluate(q).flags.ok());
  q.delta_e = 0.9;  // beyond the elevator table
  auto flags = db.evaluate(q).flags;
  EXPECT_TRUE(flags.clamped(Variable::kDeltaE));
  EXPECT_FALSE(flags.clamped(Variable::kDeltaA));
  EXPECT_FALSE(flags.clamped(Variable::kAlpha));
  EXPECT_EQ(flags.describe(), "clamped: delta_e");
  // The clamped value is the edge value.
  AeroQuery edge = q;
  edge.delta_e = 0.4;
  EXPECT_DOUBLE_EQ(db.evaluate(q).Cm, db.evaluate(edge).Cm);
  q.alpha = -2.0;
  q.mach = 0.5;
  flags = db.evaluate(q).flags;
  EXPECT_TRUE(flags.clamped(Variable::kAlpha));
  EXPECT_TRUE(flags.clamped(Variable::kMach));
  EXPECT_FALSE(flags.clamped(Variable::kBeta));
  EXPECT_EQ(flags.describe(), "clamped: alpha mach delta_e");
}

TEST(AeroBuildup, NonFiniteInputGivesNaNAndAFlag) {
  const AeroDb db = test::make_test_db();
  AeroQuery q;
  q.beta = std::numeric_limits<double>::quiet_NaN();
  const auto c = db.evaluate(q);
  EXPECT_TRUE(c.flags.non_finite_input());
  EXPECT_TRUE(std::isnan(c.CY));
  AeroQuery r;
  r.r_hat = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(db.evaluate(r).flags.non_finite_input());
}

TEST(AeroBuildup, TablesAreKeptInCanonicalOrder) {
  auto tables = test::all_required_tables();
  std::reverse(tables.begin(), tables.end());
  const AeroDb db({"t", "1", ""}, test::test_reference(), std::move(tables));
  std::vector<std::string> names;
  for (const auto& t : db.tables()) names.push_back(t.name());
  ASSERT_GE(names.size(), 3u);
  EXPECT_EQ(names[0], "CL_0");
  EXPECT_EQ(names[1], "CL_q");
  EXPECT_EQ(names[2], "CL_de");
  EXPECT_EQ(names.back(), "Cn_dr");
  EXPECT_NE(db.find({Coefficient::kCn, Term::kYawRate}), nullptr);
  EXPECT_EQ(db.find({Coefficient::kCL, Term::kAileron}), nullptr);
}

TEST(AeroBuildup, OptionalCrossTermsAreUsed) {
  auto tables = test::all_required_tables();
  // Aileron drag: allowed, not required.
  tables.push_back(Table("CD_da", {{AxisKind::kDelta, {-0.5, 0.5}}}, {0.02, 0.02}));
  const AeroDb db({"t", "1", ""}, test::test_reference(), std::move(tables));
  AeroQuery q;
  EXPECT_NEAR(db.evaluate(q).CD, test::expected_buildup(q).CD + 0.02, 1e-15);
}

void expect_db_error(std::vector<Table> tables, const std::string& table, const std::string& reason) {
  try {
    AeroDb db({"t", "1", ""}, test::test_reference(), std::move(tables));
    FAIL() << "accepted; expected '" << reason << "'";
  } catch (const AeroDbError& e) {
    EXPECT_EQ(e.table(), table) << e.what();
    EXPECT_NE(e.reason().find(reason), std::string::npos) << e.what();
  }
}

TEST(AeroBuildup, ConstructionChecksTheSchema) {
  auto without = [](const std::string& name) {
    auto t = test::all_required_tables();
    std::erase_if(t, [&](const Table& x) { return x.name() == name; });
    return t;
  };
  expect_db_error(without("Cn_da"), "Cn_da", "missing required coefficient table");
  auto dup = test::all_required_tables();
  dup.push_back(dup.front());
  expect_db_error(dup, "CL_0", "appears twice");
  auto extra = test::all_required_tables();
  extra.push_back(Table("CL_p", {{AxisKind::kAlpha, {0.0, 1.0}}}, {0.0, 0.0}));
  expect_db_error(extra, "CL_p", "is not part of the buildup of CL");
  auto rate_beta = without("CY_p");
  rate_beta.push_back(Table("CY_p", {{AxisKind::kBeta, {0.0, 1.0}}}, {0.0, 0.0}));
  expect_db_error(rate_beta, "CY_p", "axis 'beta' is not allowed for term 'p'");
  auto no_delta = without("Cm_de");
  no_delta.push_back(Table("Cm_de", {{AxisKind::kAlpha, {0.0, 1.0}}}, {0.0, 0.0}));
  expect_db_error(no_delta, "Cm_de", "needs a 'delta' axis");
  auto base_delta = without("CL_0");
  base_delta.push_back(Table("CL_0", {{AxisKind::kDelta, {0.0, 1.0}}}, {0.0, 0.0}));
  expect_db_error(base_delta, "CL_0", "axis 'delta' is not allowed for term '0'");
  auto bad_name = test::all_required_tables();
  bad_name.push_back(Table("lift", {{AxisKind::kAlpha, {0.0, 1.0}}}, {0.0, 0.0}));
  expect_db_error(bad_name, "lift", "unknown table name");

  ReferenceGeometry ref = test::test_reference();
  ref.chord_m = 0.0;
  EXPECT_THROW(AeroDb({"t", "1", ""}, ref, test::all_required_tables()), AeroDbError);
  EXPECT_THROW(AeroDb({"", "1", ""}, test::test_reference(), test::all_required_tables()), AeroDbError);
}

}  // namespace
}  // namespace vdt::aero
