// libs/aero_fusion on synthetic sources whose truth is known: the spec's errors name file, line and key; the
// probe samples give the derivatives; an EHK-fused base table matches the HF truth inside the domain, keeps the
// base outside, blends in the band, is antisymmetric for the lateral coefficients, and carries its variance
// (small inside the domain, the prior beyond it) through the file; the advice avoids the sampled sites.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

#include "vdt/aero/aerodb_io.hpp"
#include "vdt/aero_data/io.hpp"
#include "vdt/aero_fusion/advice.hpp"
#include "vdt/aero_fusion/assemble.hpp"
#include "vdt/aero_fusion/report.hpp"
#include "vdt/aero_fusion/spec.hpp"
#include "vdt/aero_fusion/trainer.hpp"
#include "vdt/config/config.hpp"

namespace vdt::aero_fusion {
namespace {

namespace fs = std::filesystem;
using aero_data::Column;
constexpr double kDeg = std::numbers::pi / 180.0;

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("aero-fusion-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

const fs::path kBase = fs::path(VDT_BINARY_DIR) / "data" / "kp2_aerodb.json";

// The truths: a low-fidelity trend and a high-fidelity source that is 1.1 times it plus a smooth offset.
double lf_cl(double a, double b) { return 4.5 * a + 0.1 - 0.3 * b * b; }
double hf_cl(double a, double b) { return 1.1 * lf_cl(a, b) + 0.05 * std::sin(3 * a); }
double lf_cy(double a, double b) { return -0.6 * b * (1 + a); }
double hf_cy(double a, double b) { return 1.2 * lf_cy(a, b) + 0.01; }  // the offset: an asymmetric mesh
double lf_cmq(double a) { return -12.0 + 4 * a; }
double hf_cmq(double a) { return 0.9 * lf_cmq(a) - 1.0; }

void write_source(const fs::path& file, const std::string& id, bool high, int n, std::uint64_t seed,
                  const aero::ReferenceGeometry& ref) {
  aero_data::Dataset d;
  d.header.id = id;
  d.header.source = high ? "openfoam" : "vlm";
  d.header.fidelity = high ? aero_data::Fidelity::kHigh : aero_data::Fidelity::kLow;
  d.header.reference = ref;
  d.header.created = "2026-12-21T00:00:00Z";
  d.header.command = "test_fusion";
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ua(-20 * kDeg, 30 * kDeg), ub(0, 20 * kDeg);
  auto add = [&](double a, double b, double q_hat) {
    aero_data::Sample s;
    s.set(Column::kAlpha, a);
    s.set(Column::kBeta, b);
    s.set(Column::kQHat, q_hat);
    s.set(Column::kMach, 0.0735);
    const double cl = high ? hf_cl(a, b) : lf_cl(a, b);
    s.set(Column::kCL, cl);
    s.set(Column::kCD, 0.03 + 0.5 * cl * cl / 20);
    s.set(Column::kCm, -0.8 * a + q_hat * (high ? hf_cmq(a) : lf_cmq(a)));
    s.set(Column::kCY, high ? hf_cy(a, b) : lf_cy(a, b));
    s.set(Column::kCl, 0.0);
    s.set(Column::kCn, 0.0);
    s.quality = aero_data::Quality::kConverged;
    d.samples.push_back(s);
  };
  for (int i = 0; i < n; ++i) add(ua(rng), ub(rng), 0.0);
  // The probes: an alpha sweep at beta 0, each point with and without a pitch rate.
  for (double a = -20; a <= 30; a += high ? 10 : 2.5) {
    add(a * kDeg, 0.0, 0.0);
    add(a * kDeg, 0.0, 0.02);
  }
  d.columns = aero_data::columns_for(d.samples);
  aero_data::write_dataset(file, d);
}

std::string spec_text(const std::string& extra = "") {
  return "training:\n"
         "  database: {id: test-ehk, version: 0.1.0}\n"
         "  base: " + kBase.string() + "\n"
         "  output: out/test-ehk.json\n"
         "  report_dir: out/report\n"
         "  datasets:\n"
         "    - {name: hf, file: hf.csv}\n"
         "    - {name: lf, file: lf.csv}\n"
         "  groups:\n"
         "    - {term: \"0\", coefficients: [CL, CY], high: hf, low: [lf]}\n"
         "    - {term: q, coefficients: [Cm], high: hf, low: [lf]}\n"
         "  domain: {alpha_deg: [-20, 30], beta_max_deg: 20, blend_deg: 5}\n"
         "  kriging: {starts: 3, threads: 2}\n" + extra;
}

void expect_spec_error(const std::string& text, const std::string& key_part, const std::string& reason_part) {
  try {
    (void)parse_spec(text, "specs/spec.yaml");
    FAIL() << "accepted a spec that should fail with '" << reason_part << "'";
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(e.file(), "specs/spec.yaml");
    EXPECT_GT(e.line(), 0) << e.what();
    EXPECT_NE(e.key().find(key_part), std::string::npos) << e.what();
    EXPECT_NE(e.reason().find(reason_part), std::string::npos) << e.what();
  }
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

TEST(TrainingSpec, ReadsAGoodSpecAndNamesFileLineAndKeyOfEveryBadOne) {
  const auto s = parse_spec(spec_text(), "specs/spec.yaml");
  EXPECT_EQ(s.database_id, "test-ehk");
  EXPECT_EQ(s.groups.size(), 2u);
  EXPECT_EQ(s.dataset("lf").file, fs::path("specs/lf.csv"));
  EXPECT_NEAR(s.domain.alpha_max_rad, 30 * kDeg, 1e-12);
  EXPECT_EQ(s.starts, 3);
  EXPECT_EQ(s.sha256.size(), 64u);

  const std::string good = spec_text();
  expect_spec_error(replace(good, "coefficients: [CL, CY]", "coefficients: [CL, CX]"), "coefficients", "unknown coefficient 'CX'");
  expect_spec_error(replace(good, "coefficients: [Cm]", "coefficients: [CY]"), "coefficients", "no table CY_q");
  expect_spec_error(replace(good, "high: hf, low: [lf]}\n    - {term: q", "high: cfd, low: [lf]}\n    - {term: q"), "high",
                    "no dataset named 'cfd'");
  expect_spec_error(replace(good, "low: [lf]}\n    - {term: q", "low: [hf]}\n    - {term: q"), "low",
                    "both the high- and a low-fidelity source");
  expect_spec_error(replace(good, "term: q,", "term: w,"), "term", "unknown term 'w'");
  expect_spec_error(replace(good, "alpha_deg: [-20, 30]", "alpha_deg: [30, -20]"), "alpha_deg", "min < max");
  expect_spec_error(replace(good, "{name: lf, file: lf.csv}", "{name: hf, file: lf.csv}"), "name", "named twice");
  expect_spec_error(replace(good, "{name: lf, file: lf.csv}", "{name: lf, file: lf.csv, exclude: [bogus]}"), "exclude",
                    "unknown quality 'bogus'");
  expect_spec_error(replace(good, "starts: 3", "starts: 0"), "starts", "");
  try {
    (void)parse_spec(good + "  colour: blue\n", "specs/spec.yaml");
    ADD_FAILURE() << "an unknown key was accepted";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("specs/spec.yaml"), std::string::npos) << e.what();
    EXPECT_NE(e.reason().find("training.colour (line 14)"), std::string::npos) << e.what();
  }
  expect_spec_error(replace(good, "  database: {id: test-ehk, version: 0.1.0}\n", ""), "training", "missing required key 'database'");
  expect_spec_error(replace(good, "low: [lf]}\n  domain", "low: []}\n  domain"), "groups", "at least one low-fidelity");
}

class Fusion : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(temp_dir("train"));
    const auto base = aero::read_aerodb(kBase);
    write_source(*dir_ / "hf.csv", "hf", true, 14, 5, base.reference());
    write_source(*dir_ / "lf.csv", "lf", false, 120, 6, base.reference());
    std::ofstream(*dir_ / "spec.yaml") << spec_text("  advice: {count: 3, candidates: 200, seed: 2}\n");
    spec_ = new TrainingSpec(load_spec(*dir_ / "spec.yaml"));
    result_ = new TrainingResult(train(*spec_));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete spec_;
    fs::remove_all(*dir_);
    delete dir_;
  }
  static const aero::Table& table(const aero::AeroDb& db, const std::string& name) {
    return *db.find(*aero::parse_table_name(name));
  }
  static double at(const aero::Table& t, double alpha, double beta, double mach = 0.0735) {
    std::vector<double> c;
    for (const auto& axis : t.axes())
      c.push_back(axis.kind == aero::AxisKind::kAlpha ? alpha : axis.kind == aero::AxisKind::kBeta ? beta : mach);
    return t.evaluate(c).value;
  }
  // The value stored at the grid point nearest (alpha, beta), at the first Mach breakpoint.
  static std::pair<double, double> point(const aero::Table& t, double alpha, double beta) {
    std::vector<std::size_t> idx(t.rank());
    std::size_t flat = 0;
    for (std::size_t d = 0; d < t.rank(); ++d) {
      const auto& bp = t.axis(d).breakpoints;
      const double want = t.axis(d).kind == aero::AxisKind::kAlpha ? alpha : t.axis(d).kind == aero::AxisKind::kBeta ? beta : bp[0];
      std::size_t best = 0;
      for (std::size_t i = 0; i < bp.size(); ++i)
        if (std::abs(bp[i] - want) < std::abs(bp[best] - want)) best = i;
      flat = flat * bp.size() + best;
    }
    return {t.data()[flat], t.has_variance() ? t.variance()[flat] : -1.0};
  }
  static fs::path* dir_;
  static TrainingSpec* spec_;
  static TrainingResult* result_;
};
fs::path* Fusion::dir_ = nullptr;
TrainingSpec* Fusion::spec_ = nullptr;
TrainingResult* Fusion::result_ = nullptr;

TEST_F(Fusion, ProbesGiveTheRateDerivative) {
  LoadedDataset lf = load_dataset(spec_->dataset("lf"), result_->db.reference());
  const auto d = extract(lf, aero::Term::kPitchRate, aero::Coefficient::kCm);
  ASSERT_EQ(d.y.size(), 21);
  for (Eigen::Index i = 0; i < d.y.size(); ++i) EXPECT_NEAR(d.y[i], lf_cmq(d.X(i, 0)), 1e-9);
}

TEST_F(Fusion, FusedBaseTableFollowsTheHighFidelityTruthInsideAndTheBaseOutside) {
  const auto base = aero::read_aerodb(kBase);
  const auto& cl = table(result_->db, "CL_0");
  const auto& cl_base = table(base, "CL_0");
  ASSERT_TRUE(cl.has_variance());
  double worst = 0.0;
  for (double a : {-15.0, -4.0, 3.0, 12.0, 22.0})
    for (double b : {0.0, 6.0, 14.0}) worst = std::max(worst, std::abs(at(cl, a * kDeg, b * kDeg) - hf_cl(a * kDeg, b * kDeg)));
  EXPECT_LT(worst, 0.02) << "EHK from 14 HF samples and the LF trend";
  // Beyond the blend band the base is untouched.
  EXPECT_EQ(at(cl, 60 * kDeg, 4 * kDeg), at(cl_base, 60 * kDeg, 4 * kDeg));
  EXPECT_EQ(at(cl, 10 * kDeg, 40 * kDeg), at(cl_base, 10 * kDeg, 40 * kDeg));
  // In the band, 2 of its 5 degrees out (beta 22 deg, a breakpoint): 60 % fused, 40 % base. At the training
  // data's Mach number the base's Mach increment cancels.
  const double w = fusion_weight(spec_->domain, 10 * kDeg, 22 * kDeg);
  EXPECT_NEAR(w, 0.6, 1e-12);
  const double fused = result_->models[0].predict(Eigen::Vector2d(10 * kDeg, 22 * kDeg)).value;
  EXPECT_NEAR(at(cl, 10 * kDeg, 22 * kDeg), w * fused + (1 - w) * at(cl_base, 10 * kDeg, 22 * kDeg), 1e-9);
}

TEST_F(Fusion, LateralCoefficientsAreAntisymmetricAndZeroAtZeroSideslip) {
  const auto& cy = table(result_->db, "CY_0");
  for (double a : {-10.0, 5.0, 20.0}) {
    EXPECT_NEAR(point(cy, a * kDeg, 0.0).first, 0.0, 1e-12);
    EXPECT_NEAR(point(cy, a * kDeg, 8 * kDeg).first, -point(cy, a * kDeg, -8 * kDeg).first, 1e-12);
    // The HF offset (0.01 at beta 0) is removed, the slope kept.
    EXPECT_NEAR(point(cy, a * kDeg, 8 * kDeg).first, hf_cy(a * kDeg, 8 * kDeg) - hf_cy(a * kDeg, 0.0), 0.01);
  }
}

TEST_F(Fusion, VarianceIsSmallInsideThePriorOutsideAndSurvivesTheFile) {
  const auto& m = result_->models[0];
  const auto& cl = table(result_->db, "CL_0");
  const double prior = m.process_variance();
  ASSERT_GT(prior, 0.0);
  // Inside the domain the LF trend explains the HF data: the MSE is a small part of the prior.
  EXPECT_LT(point(cl, 12 * kDeg, 6 * kDeg).second, 1e-2 * prior);
  // Beyond the band nothing was learned: the prior itself.
  EXPECT_DOUBLE_EQ(point(cl, 60 * kDeg, 6 * kDeg).second, prior);
  EXPECT_DOUBLE_EQ(point(cl, 10 * kDeg, 40 * kDeg).second, prior);
  const fs::path file = *dir_ / "roundtrip.json";
  aero::write_aerodb(result_->db, file);
  const auto back = aero::read_aerodb(file);
  EXPECT_EQ(aero::format_version_of(back), 2);
  EXPECT_EQ(aero::content_checksum(back), aero::content_checksum(result_->db));
  EXPECT_TRUE(table(back, "Cm_q").has_variance());
  EXPECT_FALSE(table(back, "Cn_0").has_variance()) << "a table not fitted is copied from the base as it was";
}

TEST_F(Fusion, ReportsEhkBetterThanEitherSourceAloneOnThisPair) {
  ASSERT_EQ(result_->tables.size(), 3u);
  const auto& cl = result_->tables[0];
  EXPECT_EQ(cl.high_samples, 20) << "14 random sites and the 6 zero-rate sites of the HF sweep";
  ASSERT_EQ(cl.rho.size(), 1u);
  EXPECT_NEAR(cl.rho[0], 1.1, 0.1);
  EXPECT_LT(cl.loo_rmse, cl.high_only_loo_rmse);
  EXPECT_LT(cl.loo_rmse, cl.low_at_high[0].rmse);
  const auto files = write_report(*spec_, *result_, "test");
  EXPECT_TRUE(fs::file_size(files.figure) > 10000);
  EXPECT_NE(summary_table(*result_).find("| CL_0 | hf (20) |"), std::string::npos) << summary_table(*result_);
}

// HF samples at beta 0 only say nothing about an odd coefficient (zero there by symmetry): not fused, the base
// table kept, with the reason in the report.
TEST(FusionRules, AnOddCoefficientWithoutHighFidelitySamplesOffBetaZeroKeepsTheBase) {
  const fs::path dir = temp_dir("odd");
  const auto base = aero::read_aerodb(kBase);
  write_source(dir / "hf.csv", "hf", true, 0, 5, base.reference());  // the beta-0 sweep only
  write_source(dir / "lf.csv", "lf", false, 120, 6, base.reference());
  std::ofstream(dir / "spec.yaml") << spec_text();
  const auto spec = load_spec(dir / "spec.yaml");
  const auto result = train(spec);
  ASSERT_EQ(result.tables.size(), 3u);
  const auto& cy = result.tables[1];
  ASSERT_EQ(aero::table_name(cy.table), "CY_0");
  ASSERT_FALSE(cy.warnings.empty());
  EXPECT_NE(cy.warnings[0].find("0 samples off beta 0"), std::string::npos) << cy.warnings[0];
  const auto& kept = *result.db.find(*aero::parse_table_name("CY_0"));
  const auto& original = *base.find(*aero::parse_table_name("CY_0"));
  EXPECT_FALSE(kept.has_variance());
  EXPECT_TRUE(std::equal(kept.data().begin(), kept.data().end(), original.data().begin()));
  EXPECT_TRUE(result.db.find(*aero::parse_table_name("CL_0"))->has_variance()) << "an even coefficient is still fused";
  fs::remove_all(dir);
}

TEST_F(Fusion, AdviceGoesWhereNoHighFidelitySampleIsAndSpreadsOut) {
  const auto cases = advise(*spec_, *result_);
  ASSERT_EQ(cases.size(), 3u);
  const auto hf = extract(load_dataset(spec_->dataset("hf"), result_->db.reference()), aero::Term::kBase, aero::Coefficient::kCL);
  for (const auto& c : cases) {
    double nearest = 1e9;
    for (Eigen::Index i = 0; i < hf.X.rows(); ++i)
      nearest = std::min(nearest, std::hypot(hf.X(i, 0) - c.alpha_rad, hf.X(i, 1) - c.beta_rad));
    EXPECT_GT(nearest, 2 * kDeg) << c.case_id;
    EXPECT_NE(c.command.find("kp2-cfd case --level medium"), std::string::npos);
  }
  EXPECT_GT(std::hypot(cases[0].alpha_rad - cases[1].alpha_rad, cases[0].beta_rad - cases[1].beta_rad), 2 * kDeg)
      << "the believer update moves the second pick away from the first";
  EXPECT_GE(cases[0].score, cases[1].score);
}


// A held-out HF case is left out of the fit and reported: one sample fewer in training, its site, its value and
// both predictions in the report, and the RMSE the same as the one point's error.
TEST(FusionRules, AHeldOutCaseIsLeftOutOfTrainingAndReportedPointByPoint) {
  const fs::path dir = temp_dir("holdout");
  const auto base = aero::read_aerodb(kBase);
  write_source(dir / "hf.csv", "hf", true, 14, 5, base.reference());
  write_source(dir / "lf.csv", "lf", false, 120, 6, base.reference());
  std::ofstream(dir / "spec.yaml") << spec_text("  holdout: [[10, 0]]\n");
  const auto result = train(load_spec(dir / "spec.yaml"));
  const auto& cl = result.tables[0];
  ASSERT_EQ(aero::table_name(cl.table), "CL_0");
  EXPECT_EQ(cl.high_samples, 19) << "the 20 HF sites of the suite above less the held-out one";
  ASSERT_EQ(cl.holdout_samples, 1);
  ASSERT_EQ(cl.holdout_points.size(), 1u);
  const auto& p = cl.holdout_points[0];
  ASSERT_EQ(p.x.size(), 2u);
  EXPECT_NEAR(p.x[0], 10 * kDeg, 1e-12);
  EXPECT_NEAR(p.x[1], 0.0, 1e-12);
  EXPECT_NEAR(std::abs(p.fused - p.hf), cl.holdout_rmse, 1e-12);
  EXPECT_NEAR(std::abs(p.high_only - p.hf), cl.holdout_high_only_rmse, 1e-12);
  EXPECT_LT(std::abs(p.fused - p.hf), 0.1 * std::abs(p.hf)) << "a point inside the data is predicted, not guessed";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace vdt::aero_fusion
