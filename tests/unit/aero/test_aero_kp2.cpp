// The generated KP-2 AeroDB (built by kp2-aerodb-gen at build time) against the figures of
// shared/reference/kp2.md. Those figures come partly from a JSBSim-format model of unverified provenance, so
// the tolerances are those of handbook methods, stated at each check.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

#include "vdt/aero/aerodb_io.hpp"
#include "vdt/aero/error.hpp"
#include "vdt/aero/gen/kp2_model.hpp"

namespace vdt::aero {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// kp2.md: mass, reference area, cruise speed; ISA sea level.
constexpr double kMass = 11.828, kArea = 0.8544, kSpan = 2.0, kChord = 0.2995, kCruise = 25.0;
constexpr double kRho = 1.225, kG = 9.80665, kSoundSpeed = 340.294;
constexpr double kCruiseMach = kCruise / kSoundSpeed;

const AeroDb& kp2() {
  static const AeroDb db = read_aerodb(VDT_KP2_AERODB);
  return db;
}

Coefficients at(double alpha, double beta = 0.0, double mach = kCruiseMach) {
  AeroQuery q;
  q.alpha = alpha;
  q.beta = beta;
  q.mach = mach;
  return kp2().evaluate(q);
}

double table(Coefficient c, Term t, std::vector<double> x) {
  return kp2().find({c, t})->evaluate(x).value;
}

TEST(AeroKp2, LoadsWithTheKp2ReferenceGeometry) {
  const AeroDb& db = kp2();
  EXPECT_EQ(db.info().id, "kp2");
  EXPECT_DOUBLE_EQ(db.reference().area_m2, kArea);
  EXPECT_DOUBLE_EQ(db.reference().span_m, kSpan);
  EXPECT_DOUBLE_EQ(db.reference().chord_m, kChord);
  EXPECT_NE(db.info().provenance.find("kp2-aerodb-gen"), std::string::npos);
}

TEST(AeroKp2, LiftSlopeAndZeroAlphaLiftMatchTheReference) {
  const double slope = (at(1.0 * kDeg).CL - at(-1.0 * kDeg).CL) / (2.0 * kDeg);
  // kp2.md: about 4.4 /rad. Helmbold/DATCOM lift slopes are good to roughly 5-10 % for straight wings; the
  // box-wing effective aspect ratio adds uncertainty, so +-10 %.
  EXPECT_NEAR(slope, 4.4, 0.44);
  // kp2.md: CL(alpha = 0) about 0.36. +-0.02 (5 %) is the scatter between 0.36 and the 0.355 cruise
  // requirement.
  EXPECT_NEAR(at(0.0).CL, 0.36, 0.02);
}

TEST(AeroKp2, LevelCruiseAt25MetresPerSecondTrimsNearZeroAlpha) {
  const double cl_required = kMass * kG / (0.5 * kRho * kCruise * kCruise * kArea);
  EXPECT_NEAR(cl_required, 0.355, 0.001);  // the kp2.md statement itself
  double lo = -10.0 * kDeg, hi = 8.0 * kDeg;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (at(mid).CL < cl_required ? lo : hi) = mid;
  }
  // "near alpha = 0": within one degree.
  EXPECT_NEAR(0.5 * (lo + hi), 0.0, 1.0 * kDeg);
}

TEST(AeroKp2, StallsNearTenDegreesAndKeepsAFlatPlateAfter) {
  double best = -1.0, best_alpha = 0.0;
  for (double a = 0.0; a <= 30.0 * kDeg; a += 0.1 * kDeg) {
    const double cl = at(a).CL;
    if (cl > best) best = cl, best_alpha = a;
  }
  // kp2.md: stall near 10 deg. The table has 1 deg spacing there, so +-1 deg.
  EXPECT_NEAR(best_alpha, 10.0 * kDeg, 1.0 * kDeg);
  EXPECT_GT(best, 0.9);
  EXPECT_LT(best, 1.5);
  // Separated flow: lift falls clearly below the peak, drag rises towards the broadside-plate value at 90
  // deg.
  EXPECT_LT(at(16.0 * kDeg).CL, 0.7 * best);
  EXPECT_NEAR(at(90.0 * kDeg).CL, 0.0, 0.05);
  EXPECT_GT(at(90.0 * kDeg).CD, 1.0);
  EXPECT_LT(at(90.0 * kDeg).CD, 2.0);
  // Reverse flow is a flow, not a clamp: small drag when flying backwards.
  EXPECT_LT(at(180.0 * kDeg).CD, 0.1);
}

TEST(AeroKp2, DragPolarIsPlausible) {
  double best_ld = 0.0;
  for (double a = -4.0 * kDeg; a <= 9.0 * kDeg; a += 0.25 * kDeg)
    best_ld = std::max(best_ld, at(a).CL / at(a).CD);
  // Small electric UAVs with fuselage, booms and stopped rotors: L/D between 8 and 18.
  EXPECT_GT(best_ld, 8.0);
  EXPECT_LT(best_ld, 18.0);
  // The polar's minimum is near zero lift and positive.
  double cd_min = 1.0;
  for (double a = -10.0 * kDeg; a <= 10.0 * kDeg; a += 0.25 * kDeg) cd_min = std::min(cd_min, at(a).CD);
  EXPECT_GT(cd_min, 0.015);
  EXPECT_LT(cd_min, 0.05);
}

TEST(AeroKp2, StaticStabilityHasTheRightSigns) {
  // Pitch (about the CG: the database is about the ARP, which only shifts Cm by the lift and drag moments).
  const double cm_alpha = (at(2.0 * kDeg).Cm - at(-2.0 * kDeg).Cm) / (4.0 * kDeg);
  EXPECT_LT(cm_alpha, 0.0);
  // Sideslip: side force opposes it, the nose turns into the wind, the windward wing rises.
  const double b = 4.0 * kDeg;
  EXPECT_LT(at(0.0, b).CY, 0.0);
  EXPECT_GT(at(0.0, b).Cn, 0.0);
  EXPECT_LT(at(0.0, b).Cl, 0.0);
}

TEST(AeroKp2, DampingDerivativesAgreeWithTheReference) {
  const std::vector<double> x{0.0, kCruiseMach};
  // kp2.md (per rad, c/2V or b/2V). Pitch damping of a tandem wing is set by the lever arms squared; the arms
  // are assumptions (+-12 %), so +-25 %.
  EXPECT_NEAR(table(Coefficient::kCm, Term::kPitchRate, x), -19.56, 0.25 * 19.56);
  // Roll damping, elliptic lifting line with the antisymmetric lift slope: +-25 %.
  EXPECT_NEAR(table(Coefficient::kCl, Term::kRollRate, x), -0.48, 0.25 * 0.48);
  // Fin-driven derivatives depend on the assumed tip-surface size and position: within a factor of two.
  auto within_factor_two = [](double value, double reference) {
    EXPECT_GT(value / reference, 0.5) << value << " vs " << reference;
    EXPECT_LT(value / reference, 2.0) << value << " vs " << reference;
  };
  within_factor_two(table(Coefficient::kCY, Term::kYawRate, x), 0.32);
  within_factor_two(table(Coefficient::kCn, Term::kYawRate, x), -0.14);
  within_factor_two(table(Coefficient::kCl, Term::kYawRate, x), 0.18);
  // The reference values 0.014 and -0.016 are small; their sign hinges on the fin height, so only the
  // magnitude.
  EXPECT_LT(std::fabs(table(Coefficient::kCY, Term::kRollRate, x)), 0.1);
  EXPECT_LT(std::fabs(table(Coefficient::kCn, Term::kRollRate, x)), 0.1);
  // kp2.md gives CZq = -8.99, i.e. CL_q ~ +9: that is a tail ~0.9 m behind the CG. For a box wing with the CG
  // between the wings, quasi-steady theory gives CL_q = 2 CL_alpha * static margin (here ~0.9), so only the
  // sign is compared and the difference is documented in docs/AERODB.md.
  const double clq = table(Coefficient::kCL, Term::kPitchRate, x);
  EXPECT_GT(clq, 0.0);
  EXPECT_LT(clq, 8.99 / 2.0);
}

TEST(AeroKp2, ControlsFollowTheSignConventionsAndSaturate) {
  auto ctl = [](Coefficient c, Term t, double delta) { return table(c, t, {0.0, kCruiseMach, delta}); };
  const double d = 10.0 * kDeg;
  EXPECT_GT(ctl(Coefficient::kCL, Term::kElevator, d), 0.0);  // trailing edge down: more lift
  EXPECT_LT(ctl(Coefficient::kCm, Term::kElevator, d), 0.0);  // ... and nose down
  EXPECT_GT(ctl(Coefficient::kCD, Term::kElevator, d), 0.0);
  EXPECT_LT(ctl(Coefficient::kCl, Term::kAileron, d), 0.0);  // right TE down: left wing down
  EXPECT_GT(ctl(Coefficient::kCn, Term::kAileron, d), 0.0);  // adverse yaw
  EXPECT_GT(ctl(Coefficient::kCY, Term::kRudder, d), 0.0);   // TE left: side force right
  EXPECT_LT(ctl(Coefficient::kCn, Term::kRudder, d), 0.0);   // ... nose left
  EXPECT_DOUBLE_EQ(ctl(Coefficient::kCm, Term::kElevator, 0.0), 0.0);
  // Non-linear in the deflection: 30 deg buys less than three times 10 deg.
  const double small = ctl(Coefficient::kCm, Term::kElevator, d);
  const double large = ctl(Coefficient::kCm, Term::kElevator, 3.0 * d);
  EXPECT_LT(std::fabs(large), 3.0 * std::fabs(small) * 0.95);
  EXPECT_GT(std::fabs(large), std::fabs(small));
  // The elevator can trim the aircraft over the attached-flow range (power of the order of Cm_alpha * 10
  // deg).
  EXPECT_GT(std::fabs(ctl(Coefficient::kCm, Term::kElevator, 20.0 * kDeg)), 0.2);
}

TEST(AeroKp2, CoversTheWholeSphereWithoutClamping) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> alpha(-std::numbers::pi, std::numbers::pi);
  std::uniform_real_distribution<double> beta(-std::numbers::pi / 2, std::numbers::pi / 2);
  for (int i = 0; i < 2000; ++i) {
    const auto c = at(alpha(rng), beta(rng));
    EXPECT_TRUE(c.flags.ok()) << c.flags.describe();
    EXPECT_GE(c.CD, 0.0);
  }
  AeroQuery fast;
  fast.mach = 0.5;
  EXPECT_TRUE(kp2().evaluate(fast).flags.clamped(Variable::kMach));
}

// Continuity of the tables across the stall blend and the reverse-flow blend. Between two adjacent alpha
// nodes the coefficient may change by at most L * d_alpha. L bounds the steepest legitimate slope: the
// logistic blend's peak slope is (sharpness / 4) * |attached - flat plate| = 20 /rad * 1.2 plus the lift
// slope, so 30 /rad; a jump of the model (a wrong branch, a missing weight) would exceed it at 1 deg spacing.
TEST(AeroKp2, TablesHaveNoJumpsAcrossStallAndReverseFlow) {
  const Table& cl0 = *kp2().find({Coefficient::kCL, Term::kBase});
  const auto& alpha = cl0.axis(0).breakpoints;
  for (const Coefficient c : {Coefficient::kCL, Coefficient::kCD, Coefficient::kCm, Coefficient::kCY,
                              Coefficient::kCl, Coefficient::kCn}) {
    const Table& t = *kp2().find({c, Term::kBase});
    for (double beta : {0.0, 6.0 * kDeg, 20.0 * kDeg, 60.0 * kDeg}) {
      for (std::size_t i = 0; i + 1 < alpha.size(); ++i) {
        const double a = t.evaluate(std::vector{alpha[i], beta, kCruiseMach}).value;
        const double b = t.evaluate(std::vector{alpha[i + 1], beta, kCruiseMach}).value;
        EXPECT_LE(std::fabs(b - a), 30.0 * (alpha[i + 1] - alpha[i]))
            << name(c) << " between " << alpha[i] / kDeg << " and " << alpha[i + 1] / kDeg << " deg, beta "
            << beta / kDeg;
      }
      // The circle closes: -180 deg and +180 deg are the same flow.
      EXPECT_NEAR(t.evaluate(std::vector{alpha.front(), beta, kCruiseMach}).value,
                  t.evaluate(std::vector{alpha.back(), beta, kCruiseMach}).value, 1e-12)
          << name(c);
    }
  }
}

// The same check on the generator's model at 0.002 deg resolution, where the bound per step is 1e-3: this is
// what proves the blend itself is continuous, not only its samples.
TEST(AeroKp2, ModelIsContinuousAcrossTheBlendsAtFineResolution) {
  const gen::Kp2Model model;
  const double h = 0.002 * kDeg;
  for (double beta : {0.0, 14.0 * kDeg, 16.0 * kDeg}) {
    gen::Six previous = model.base(-std::numbers::pi, beta, kCruiseMach);
    double worst = 0.0;
    for (double a = -std::numbers::pi + h; a <= std::numbers::pi; a += h) {
      const gen::Six now = model.base(a, beta, kCruiseMach);
      for (std::size_t n = 0; n < 6; ++n) worst = std::max(worst, std::fabs(now[n] - previous[n]));
      previous = now;
    }
    EXPECT_LT(worst, 30.0 * h) << "beta " << beta / kDeg;
  }
}

TEST(AeroKp2, LateralCoefficientsAreOddAndLongitudinalEvenInBeta) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> alpha(-std::numbers::pi, std::numbers::pi);
  std::uniform_real_distribution<double> beta(0.0, std::numbers::pi / 2);
  std::uniform_real_distribution<double> mach(0.0, 0.3);
  for (int i = 0; i < 1000; ++i) {
    const double a = alpha(rng), b = beta(rng), m = mach(rng);
    const Coefficients plus = at(a, b, m), minus = at(a, -b, m);
    EXPECT_NEAR(plus.CY, -minus.CY, 1e-12);
    EXPECT_NEAR(plus.Cl, -minus.Cl, 1e-12);
    EXPECT_NEAR(plus.Cn, -minus.Cn, 1e-12);
    EXPECT_NEAR(plus.CL, minus.CL, 1e-12);
    EXPECT_NEAR(plus.CD, minus.CD, 1e-12);
    EXPECT_NEAR(plus.Cm, minus.Cm, 1e-12);
    const Coefficients zero = at(a, 0.0, m);
    EXPECT_EQ(zero.CY, 0.0);
    EXPECT_EQ(zero.Cl, 0.0);
    EXPECT_EQ(zero.Cn, 0.0);
  }
}

TEST(AeroKp2, ChecksumDetectsAOneDigitChangeInTheGeneratedFile) {
  std::ifstream in(VDT_KP2_AERODB);
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  EXPECT_NO_THROW((void)parse_aerodb(text, "kp2 copy"));
  // A digit in the middle of the file, inside some data array.
  const auto digit = text.find_first_of("123456789", text.size() / 2);
  text[digit] = text[digit] == '9' ? '8' : static_cast<char>(text[digit] + 1);
  try {
    (void)parse_aerodb(text, "kp2 edited");
    FAIL() << "one-digit change accepted";
  } catch (const AeroDbError& e) {
    EXPECT_NE(e.reason().find("checksum mismatch"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vdt::aero
