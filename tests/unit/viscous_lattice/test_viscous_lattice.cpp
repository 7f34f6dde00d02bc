// Viscous lattice (docs/VISCOUS_LATTICE.md): linear limit equals the linear lattice, stall, profile drag,
// symmetry, KP-2 convergence, input errors.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "vdt/geometry/geometry.hpp"
#include "vdt/viscous_lattice/errors.hpp"
#include "vdt/viscous_lattice/solver.hpp"
#include "vdt/vlm/solver.hpp"

namespace {

using namespace vdt;
using viscous_lattice::Solver;
constexpr double kDeg = std::numbers::pi / 180.0;

// A synthetic polar family: cl = 2 pi sin(alpha) (thin airfoil, exact equivalence with tangency), optionally
// with a smooth stall at alpha_stall,
// constant cd. Two Re so that the family brackets every strip.
airfoil::PolarFamily synthetic(double alpha_stall_deg, double cd, bool stall) {
  std::vector<airfoil::Polar> ps;
  for (double re : {1e4, 1e8}) {
    std::vector<airfoil::PolarPoint> pts;
    for (int k = -720; k <= 720; ++k) {
      const double a = k * 0.25 * kDeg;
      double cl = 2.0 * std::numbers::pi * std::sin(a);
      // Smooth stall: cl = 2 pi sin(a) / (1 + (a/a_s)^6)^(1/3), peak 0.794 x 2 pi sin(a_s) at a_s, then falling.
      if (stall) cl /= std::cbrt(1.0 + std::pow(a / (alpha_stall_deg * kDeg), 6));
      pts.push_back({a, cl, cd, 0.0, airfoil::PointOrigin::kXfoil});
    }
    ps.emplace_back(re, 0.0, pts);
  }
  return airfoil::PolarFamily(ps);
}

viscous_lattice::PolarSet synthetic_set(double stall_deg, double cd, bool stall) {
  viscous_lattice::PolarSet set;
  set.add("flat", synthetic(stall_deg, cd, stall));
  return set;
}

geometry::LiftingSurface wing(const std::string& name, double span, double root, double tip, double sweep_rad,
                              double z = 0.0, double x = 0.0) {
  geometry::LiftingSurface s;
  s.name = name;
  geometry::Section a, b;
  a.leading_edge_m = {x, 0.0, z};
  a.chord_m = root;
  a.airfoil = "flat";
  b.leading_edge_m = {x - 0.5 * span * std::tan(sweep_rad), 0.5 * span, z};
  b.chord_m = tip;
  b.airfoil = "flat";
  s.sections = {a, b};
  return s;
}

std::vector<geometry::LiftingSurface> box(double span, double chord, double gap) {
  auto lo = wing("lower", span, chord, chord, 0.0, 0.5 * gap);
  auto up = wing("upper", span, chord, chord, 0.0, -0.5 * gap, -0.6);
  geometry::LiftingSurface plate;
  plate.name = "plate";
  plate.role = geometry::SurfaceRole::kFin;
  plate.joins = {"lower", "upper"};
  geometry::Section b, t;
  b.leading_edge_m = {0.0, 0.5 * span, 0.5 * gap};
  b.chord_m = chord;
  b.airfoil = "flat";
  t = b;
  t.leading_edge_m = {-0.6, 0.5 * span, -0.5 * gap};
  plate.sections = {b, t};
  return {lo, up, plate};
}

geometry::Reference ref(double s, double b, double c) {
  geometry::Reference r;
  r.area_m2 = s;
  r.span_m = b;
  r.chord_m = c;
  return r;
}

std::map<std::string, geometry::Airfoil> flat() {
  std::map<std::string, geometry::Airfoil> m;
  m.emplace("flat", geometry::Airfoil::naca4("naca0012"));
  return m;
}

viscous_lattice::Options opts(int span) {
  viscous_lattice::Options o;
  o.lattice.spanwise = span;
  o.lattice.spanwise_by_surface.clear();
  o.airspeed_mps = 25.0;
  return o;
}

std::filesystem::path kp2_geometry() { return std::filesystem::path(VDT_SOURCE_DIR) / "config/vehicles/kp2-geometry.yaml"; }
std::filesystem::path kp2_polars() { return std::filesystem::path(VDT_SOURCE_DIR) / "data/aero/polars"; }

// 1. Linear limit: 2 pi sin(alpha) polar, no stall, no drag -> the one-chordwise-panel linear lattice exactly
// (the same horseshoes, tangency at 3/4 chord); and within 3 % of the 8-chordwise-panel lattice.
TEST(ViscousLattice, LinearPolarEqualsLinearLatticeOnSweptWingAndBoxWing) {
  for (int shape = 0; shape < 2; ++shape) {
    std::vector<geometry::LiftingSurface> surfs;
    geometry::Reference r;
    if (shape == 0) {
      surfs = {wing("w", 2.0, 0.4, 0.2, 20.0 * kDeg)};
      r = ref(0.6, 2.0, 0.3);
    } else {
      surfs = box(2.0, 0.25, 0.3);
      surfs[2].name = "plate";
      r = ref(1.0, 2.0, 0.25);
    }
    auto o = opts(16);
    if (shape == 1) o.lattice.spanwise_by_surface["plate"] = 6;
    const Solver nl(surfs, r, synthetic_set(0, 0.0, false), o);
    vlm::LatticeOptions l1 = o.lattice;
    l1.chordwise = 1;
    const vlm::Solver lin1(vlm::build_lattice(surfs, flat(), r, l1));
    vlm::LatticeOptions l8 = o.lattice;
    l8.chordwise = 8;
    const vlm::Solver lin8(vlm::build_lattice(surfs, flat(), r, l8));
    for (double a : {-6.0, 2.0, 8.0}) {
      vlm::FlightCondition fc;
      fc.alpha_rad = a * kDeg;
      fc.beta_rad = 3.0 * kDeg;
      const auto res = nl.solve(fc);
      ASSERT_TRUE(res.converged) << "shape " << shape << " alpha " << a;
      const auto l = lin1.solve(fc);
      EXPECT_NEAR(res.CL(), l.CL(), 2e-4 * std::abs(l.CL())) << "shape " << shape << " alpha " << a;
      EXPECT_NEAR(res.Cm(), l.Cm(), 2e-4 * std::abs(l.CL()) + 1e-6);
      EXPECT_NEAR(res.CY(), l.CY(), 2e-4 * std::abs(l.CL()) + 1e-6);
      EXPECT_NEAR(res.CD(), l.CD_nearfield, 1e-3 * std::abs(l.CD_nearfield) + 1e-6);
      EXPECT_NEAR(res.CL(), lin8.solve(fc).CL(), 0.03 * std::abs(l.CL()));
      EXPECT_LE(res.iterations, 20);  // linear-Jacobian preconditioner, w 0.5: geometric, about 0.5 per step
    }
  }
}

// 2. A stalling polar: CL(alpha) has an interior maximum and falls after it.
TEST(ViscousLattice, StallingPolarGivesCLmaxAndDrop) {
  const Solver nl({wing("w", 2.0, 0.3, 0.3, 0.0)}, ref(0.6, 2.0, 0.3), synthetic_set(12.0, 0.0, true), opts(16));
  // An XFLR5-like sequence: each point seeded from the previous converged one. Up to 22 deg (10 deg past the
  // section stall) every point must converge; deeper post-stall points may fail, and must then say so.
  double best = -1.0, best_a = 0.0, cl_last = 0.0;
  Eigen::VectorXd prev;
  int unconverged = 0;
  for (double a = 0.0; a <= 30.0; a += 1.0) {
    vlm::FlightCondition fc;
    fc.alpha_rad = a * kDeg;
    const auto r = nl.solve(fc, prev.size() ? &prev : nullptr);
    if (a <= 22.0) {
      EXPECT_TRUE(r.converged) << "alpha " << a << " residual " << r.residual;
    }
    if (!r.converged) {
      ++unconverged;
      EXPECT_GE(r.residual, nl.options().tolerance);
      continue;
    }
    prev = r.gamma;
    if (r.CL() > best) best = r.CL(), best_a = a;
    cl_last = r.CL();
  }
  EXPECT_LE(unconverged, 6);  // of the 8 points beyond 22 deg (measured: 5 with the default options)
  EXPECT_GT(best_a, 10.0);
  EXPECT_LT(best_a, 26.0);
  EXPECT_LT(cl_last, 0.9 * best);
  // Linear-ish below the stall: CL(4 deg) / CL(2 deg) = 2 within 2 %.
  vlm::FlightCondition a2, a4;
  a2.alpha_rad = 2 * kDeg;
  a4.alpha_rad = 4 * kDeg;
  EXPECT_NEAR(nl.solve(a4).CL() / nl.solve(a2).CL(), 2.0, 0.04);
}

// 2b. Chattot's artificial viscosity acts only on strips past their section stall: attached solutions are the
// same with and without it, and in deep stall it reports where it acted and smooths the circulation.
TEST(ViscousLattice, ArtificialViscosityActsOnlyPastStall) {
  auto with_mu = [](double mu) {
    auto o = opts(16);
    o.artificial_viscosity = mu;
    return Solver({wing("w", 2.0, 0.3, 0.3, 0.0)}, ref(0.6, 2.0, 0.3), synthetic_set(12.0, 0.0, true), o);
  };
  const Solver plain = with_mu(0.0), viscous = with_mu(1.0);
  vlm::FlightCondition attached;
  attached.alpha_rad = 4 * kDeg;
  const auto a0 = plain.solve(attached), a1 = viscous.solve(attached);
  ASSERT_TRUE(a0.converged && a1.converged);
  EXPECT_EQ(a1.viscous_strips, 0);
  EXPECT_NEAR(a1.CL(), a0.CL(), 1e-12);
  vlm::FlightCondition stalled;
  stalled.alpha_rad = 18 * kDeg;
  const auto s1 = viscous.solve(stalled);
  EXPECT_GT(s1.viscous_strips, 0);
  EXPECT_EQ(plain.solve(stalled).viscous_strips, 0);
  auto bad = opts(16);
  bad.artificial_viscosity = -1.0;
  EXPECT_THROW(Solver({wing("w", 2.0, 0.3, 0.3, 0.0)}, ref(0.6, 2.0, 0.3), synthetic_set(12.0, 0.0, true), bad),
               viscous_lattice::ViscousLatticeError);
}

// 3. Profile drag adds to the induced drag: CD = CD_induced + CD_profile, the profile part ~ cd S_wet/S, and
// CD rises by it.
TEST(ViscousLattice, ProfileDragAddsToInducedDrag) {
  const auto surfs = std::vector<geometry::LiftingSurface>{wing("w", 2.0, 0.3, 0.3, 0.0)};
  const Solver inviscid(surfs, ref(0.6, 2.0, 0.3), synthetic_set(0, 0.0, false), opts(16));
  const Solver viscous(surfs, ref(0.6, 2.0, 0.3), synthetic_set(0, 0.012, false), opts(16));
  vlm::FlightCondition fc;
  fc.alpha_rad = 5.0 * kDeg;
  const auto a = inviscid.solve(fc), b = viscous.solve(fc);
  EXPECT_NEAR(a.CD_profile, 0.0, 1e-12);
  EXPECT_GT(a.CD_induced, 0.0);
  EXPECT_NEAR(b.CD(), b.CD_induced + b.CD_profile, 1e-12);
  EXPECT_NEAR(b.CD_profile, 0.012, 0.012 * 0.03);  // slightly above: local speed > 1 nowhere much
  EXPECT_NEAR(b.CD_induced, a.CD_induced, 0.02 * a.CD_induced);
  EXPECT_NEAR(b.CD() - a.CD(), 0.012, 0.001);
}

// 4. KP-2 with its XFOIL polars: symmetry at beta 0, convergence at a few angles, sensible CL.
class Kp2 : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    geom_ = new geometry::Geometry(geometry::Geometry::load_file(kp2_geometry()));
    viscous_lattice::Options o;
    o.lattice.spanwise = 16;
    o.lattice.spanwise_by_surface["tip_plate"] = 6;
    solver_ = new Solver(*geom_, viscous_lattice::load_polar_directory(kp2_polars()), o);
  }
  static void TearDownTestSuite() {
    delete solver_;
    delete geom_;
  }
  static geometry::Geometry* geom_;
  static Solver* solver_;
};
geometry::Geometry* Kp2::geom_ = nullptr;
Solver* Kp2::solver_ = nullptr;

TEST_F(Kp2, SymmetricAtBetaZero) {
  for (double a : {0.0, 8.0, 18.0}) {
    vlm::FlightCondition fc;
    fc.alpha_rad = a * kDeg;
    const auto r = solver_->solve(fc);
    EXPECT_NEAR(r.CY(), 0.0, 1e-9) << a;
    EXPECT_NEAR(r.Cl(), 0.0, 1e-9) << a;
    EXPECT_NEAR(r.Cn(), 0.0, 1e-9) << a;
    // odd in beta
    fc.beta_rad = 6.0 * kDeg;
    const auto p = solver_->solve(fc);
    fc.beta_rad = -6.0 * kDeg;
    const auto m = solver_->solve(fc);
    EXPECT_NEAR(p.CY(), -m.CY(), 1e-7);
    EXPECT_NEAR(p.Cl(), -m.Cl(), 1e-7);
    EXPECT_NEAR(p.CL(), m.CL(), 1e-7);
  }
}

TEST_F(Kp2, ConvergesAtSeveralAnglesWithStallAndDrag) {
  double cl_prev = -10.0;
  for (double a : {-8.0, -2.0, 0.0, 4.0, 8.0, 12.0}) {
    vlm::FlightCondition fc;
    fc.alpha_rad = a * kDeg;
    const auto r = solver_->solve(fc);
    EXPECT_TRUE(r.converged) << "alpha " << a << " residual " << r.residual << " it " << r.iterations;
    EXPECT_LT(r.residual, solver_->options().tolerance);
    EXPECT_GT(r.CL(), cl_prev) << a;  // attached: monotone
    cl_prev = r.CL();
    EXPECT_GT(r.CD_profile, 0.005) << a;
    EXPECT_GT(r.CD(), r.CD_profile) << a;
  }
  // Plain VSM relaxation converges too (slowly) and to the same answer.
  viscous_lattice::Options o = solver_->options();
  o.scheme = viscous_lattice::Scheme::kPlain;
  o.relaxation = 0.03;
  o.max_iterations = 4000;
  o.newton_iterations = 0;
  o.tolerance = 1e-6;
  o.lattice.spanwise_by_surface["tip_plate"] = 6;
  const Solver plain(*geom_, viscous_lattice::load_polar_directory(kp2_polars()), o);
  vlm::FlightCondition fc;
  fc.alpha_rad = 4.0 * kDeg;
  const auto a = plain.solve(fc), b = solver_->solve(fc);
  EXPECT_TRUE(a.converged) << a.residual << " after " << a.iterations;
  EXPECT_NEAR(a.CL(), b.CL(), 1e-4);
}

TEST_F(Kp2, ElevatorShiftsPolarWithGlauertEffectiveness) {
  const auto fe = viscous_lattice::glauert_flap(0.75);
  EXPECT_NEAR(fe.tau, 0.609, 0.001);
  EXPECT_NEAR(fe.dcm_ddelta, -0.6495, 0.001);
  vlm::FlightCondition fc;
  fc.alpha_rad = 2.0 * kDeg;
  const auto base = solver_->solve(fc);
  fc.deltas_rad["delta_e"] = 5.0 * kDeg;
  const auto de = solver_->solve(fc);
  EXPECT_GT(de.CL(), base.CL());
  EXPECT_LT(de.Cm(), base.Cm());  // rear surface lift: nose down
  fc.deltas_rad = {{"delta_x", 0.1}};
  EXPECT_THROW(solver_->solve(fc), viscous_lattice::ViscousLatticeError);
}

// 5. Bad input: missing polar, Re outside every polar.
TEST(ViscousLattice, MissingPolarNamesSectionAndAirfoil) {
  const auto geom = geometry::Geometry::load_file(kp2_geometry());
  auto set = viscous_lattice::load_polar_directory(kp2_polars());
  set.families.erase("naca2412");
  try {
    Solver s(geom, set);
    FAIL() << "no error";
  } catch (const viscous_lattice::ViscousLatticeError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("rear_wing"), std::string::npos) << m;
    EXPECT_NE(m.find("naca2412"), std::string::npos) << m;
    EXPECT_NE(m.find("eta"), std::string::npos) << m;
  }
}

TEST(ViscousLattice, ReynoldsOutsideEveryPolarNamesSectionAndAirfoil) {
  viscous_lattice::PolarSet set;
  std::vector<airfoil::Polar> ps;
  for (double re : {5e6, 1e7}) ps.emplace_back(re, 0.0, std::vector<airfoil::PolarPoint>{{-0.5, -3, 0.01, 0}, {0.5, 3, 0.01, 0}});
  set.add("flat", airfoil::PolarFamily(ps));
  try {
    Solver s({wing("lonely", 2.0, 0.3, 0.3, 0.0)}, ref(0.6, 2.0, 0.3), set, opts(8));
    FAIL() << "no error";
  } catch (const viscous_lattice::ViscousLatticeError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("lonely"), std::string::npos) << m;
    EXPECT_NE(m.find("'flat'"), std::string::npos) << m;
    EXPECT_NE(m.find("outside every polar"), std::string::npos) << m;
  }
}

}  // namespace
