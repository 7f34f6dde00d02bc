#pragma once

#include <Eigen/Core>
#include <Eigen/LU>

#include <map>
#include <string>
#include <vector>

#include "vdt/geometry/geometry.hpp"
#include "vdt/viscous_lattice/polars.hpp"
#include "vdt/vlm/lattice.hpp"
#include "vdt/vlm/solver.hpp"

// A nonlinear vortex lattice in the Vortex Step Method form (docs/VISCOUS_LATTICE.md): one horseshoe per spanwise
// strip of the vdt::vlm lattice (chordwise = 1: the same strips and shared junction nodes as the linear lattice,
// bound leg at the quarter chord, evaluation point at three quarters), the circulation of each strip set by its
// section polar cl(alpha_eff, Re) instead of flow tangency. Body FRD, unit airspeed inside; Reynolds numbers use
// the physical airspeed given in the options.
namespace vdt::viscous_lattice {

using vlm::Coefficients6;
using vlm::FlightCondition;

enum class Scheme {
  kPreconditioned,  // gamma += w J_lin^-1 (gamma_new - gamma), J_lin the linear lattice's (2 pi) Jacobian
  kPlain,           // gamma += w (gamma_new - gamma): the VSM / XFLR5 relaxation
};

struct Options {
  vlm::LatticeOptions lattice;  // chordwise is forced to 1
  double airspeed_mps = 25.0;
  double kinematic_viscosity_m2ps = 1.4607e-5;  // ISA sea level
  // Construction throws (naming the surface, section and airfoil) when a strip's Re at the nominal airspeed lies
  // outside its family's range by more than this factor. During a solve a local Re outside the range uses the
  // nearest polar and is counted in Result::re_clamped_strips.
  double re_outside_factor = 1.25;
  Scheme scheme = Scheme::kPreconditioned;
  double relaxation = 0.5;      // w of the first stage (halved when the residual grows, down to min_relaxation)
  double min_relaxation = 0.02;
  int max_iterations = 150;     // first stage
  int newton_iterations = 30;   // damped Newton (finite-difference Jacobian, backtracking) if the first fails
  double tolerance = 1e-5;      // max |gamma_new - gamma| / max(max |gamma|, 1e-3 c_ref)
  // Chattot's spanwise artificial viscosity (docs/VISCOUS_LATTICE.md): a strip past its section stall gets
  // mu_i sum_j (s_ij gamma_j - gamma_i) over the strips it shares a bound-leg node with (s_ij the filament's
  // continuity sign), mu_i = artificial_viscosity * max(0, -dcl/dalpha_i) / (2 pi). Zero in attached flow, so
  // attached solutions are unchanged; 0 switches it off. It damps the spanwise saw-tooth of strips on either side
  // of cl max, at the price of choosing the smooth one of the several post-stall solutions.
  double artificial_viscosity = 0.0;
};

// Glauert's thin-airfoil flap: a hinge at chord fraction x_h (flap chord E = 1 - x_h) shifts the section's
// alpha by tau delta and its quarter-chord moment by dcm_ddelta delta (per rad):
// cos theta_h = 2 E - 1, tau = 1 - (theta_h - sin theta_h) / pi, dcm/ddelta = -sin theta_h (1 - cos theta_h) / 2.
struct FlapEffect {
  double tau = 0.0;
  double dcm_ddelta = 0.0;
};
FlapEffect glauert_flap(double hinge_chord_fraction);

// One strip's converged state (for plots and checks).
struct StripState {
  double alpha_eff_rad = 0.0;  // the polar's alpha, flap shift included
  double reynolds = 0.0;
  double cl = 0.0, cd = 0.0, cm = 0.0;
  double gamma = 0.0;  // per unit airspeed, m
  bool extrapolated = false;  // the polar point is a Viterna-Corrigan one
};

struct Result {
  Coefficients6 c = Coefficients6::Zero();  // AeroDB CL CD Cm CY Cl Cn (vlm::Coef order)
  double CD_induced = 0.0;  // near-field (Kutta-Joukowski) part of CD
  double CD_profile = 0.0;  // the polars' part
  bool converged = false;
  int iterations = 0;       // total, both stages
  int newton_iterations = 0;
  double residual = 0.0;    // final max |gamma_new - gamma| / scale
  std::string scheme;       // "fixed-point", "fixed-point+newton"
  int extrapolated_strips = 0;
  int re_clamped_strips = 0;
  int viscous_strips = 0;   // strips past their section stall, where the artificial viscosity acted
  Eigen::VectorXd gamma;
  std::vector<StripState> strips;
  double CL() const { return c[vlm::kCL]; }
  double CD() const { return c[vlm::kCD]; }
  double Cm() const { return c[vlm::kCm]; }
  double CY() const { return c[vlm::kCY]; }
  double Cl() const { return c[vlm::kCl]; }
  double Cn() const { return c[vlm::kCn]; }
};

class Solver {
 public:
  // Builds the one-horseshoe-per-strip lattice, matches every strip to its airfoil's polar family (section_at's
  // inner-airfoil rule) and checks its Reynolds number at the nominal airspeed. Throws ViscousLatticeError naming
  // the surface, section eta and airfoil when a polar is missing or no polar covers the Re.
  Solver(const std::vector<geometry::LiftingSurface>& surfaces, const geometry::Reference& reference,
         PolarSet polars, Options options = {});
  Solver(const geometry::Geometry& geometry, PolarSet polars, Options options = {});

  // Solves one condition; `initial` (per unit airspeed, one entry per strip) seeds the iteration, otherwise the
  // linear lattice's solution with each strip's zero-lift angle does; a seeded solve that fails is repeated from
  // that linear start (XFLR5's rule). Never throws for non-convergence: look at Result::converged.
  Result solve(const FlightCondition& condition, const Eigen::VectorXd* initial = nullptr) const;

  const vlm::Lattice& lattice() const noexcept { return lattice_; }
  const Options& options() const noexcept { return options_; }
  std::size_t strips() const noexcept { return lattice_.strips.size(); }
  const std::string& strip_airfoil(std::size_t i) const { return strip_[i].airfoil; }

 private:
  struct StripData {
    Eigen::Vector3d control, mid, leg, chord, up_lift, up, span, cm_axis;
    double c = 0.0, width = 0.0, sign = 1.0, nominal_re = 0.0, alpha0 = 0.0;
    std::string airfoil;
    const airfoil::PolarFamily* family = nullptr;
    std::vector<std::pair<int, double>> control_gains;  // (control input index, gain * tau)
    std::vector<double> control_dcm;                    // per input: gain * dcm/ddelta
    std::vector<std::pair<int, double>> neighbours;     // (strip, continuity sign) sharing a bound-leg node
  };
  using State = vlm::FreestreamState;
  State state_of(const FlightCondition& c) const;
  // gamma_new of every strip for the given gamma; fills strip states when `out` is given.
  Eigen::VectorXd update(const State& s, const Eigen::VectorXd& g, std::vector<StripState>* out, int* clamped,
                         int* viscous) const;
  void forces(const State& s, Result& r) const;
  Eigen::VectorXd linear_start(const State& s) const;
  Result run(const State& s, Eigen::VectorXd g) const;

  vlm::Lattice lattice_;
  Options options_;
  PolarSet polars_;
  std::vector<StripData> strip_;
  Eigen::MatrixXd cx_, cy_, cz_;  // induced velocity at the 3/4-chord points per unit circulation
  Eigen::MatrixXd mx_, my_, mz_;  // at the bound-leg midpoints
  Eigen::PartialPivLU<Eigen::MatrixXd> jlin_;
};

}  // namespace vdt::viscous_lattice
