#include "vdt/viscous_lattice/solver.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "vdt/aero/body_loads.hpp"
#include "vdt/viscous_lattice/errors.hpp"
#include "vdt/vlm/errors.hpp"
#include "vdt/vlm/biot_savart.hpp"

namespace vdt::viscous_lattice {
namespace {

constexpr double kPi = std::numbers::pi;
const Eigen::Vector3d kDownstream(-1.0, 0.0, 0.0);  // the vdt::vlm wake: along -x (body), to infinity

// The linear lattice's kernel; a point on a filament gives zero here (the strips' own control points never lie on
// one: the lattice checks that when it is built).
Eigen::Vector3d horseshoe(const Eigen::Vector3d& p, const vlm::Element& e, double rc) {
  bool on_bound = false;
  bool on_leg = false;
  return vlm::detail::horseshoe(p, e.a, e.b, kDownstream, rc, on_bound, on_leg);
}

Eigen::Vector3d mirror(const Eigen::Vector3d& v) { return {v.x(), -v.y(), v.z()}; }

double wrap_pi(double a) {
  while (a > kPi) a -= 2.0 * kPi;
  while (a < -kPi) a += 2.0 * kPi;
  return a;
}

std::string strip_name(const vlm::Lattice& lat, const vlm::Strip& s) {
  std::ostringstream m;
  m << "surface '" << lat.surface_names[static_cast<std::size_t>(s.surface)] << "'" << (s.side < 0 ? " (left)" : "")
    << ", strip at eta " << s.eta;
  return m.str();
}

vlm::LatticeOptions one_chordwise(vlm::LatticeOptions o) {
  o.chordwise = 1;
  return o;
}

}  // namespace

FlapEffect glauert_flap(double hinge_chord_fraction) {
  const double e = 1.0 - hinge_chord_fraction;
  const double th = std::acos(std::clamp(2.0 * e - 1.0, -1.0, 1.0));
  return {1.0 - (th - std::sin(th)) / kPi, -0.5 * std::sin(th) * (1.0 - std::cos(th))};
}

Solver::Solver(const geometry::Geometry& geometry, PolarSet polars, Options options)
    : Solver(geometry.surfaces(), geometry.reference(), std::move(polars), std::move(options)) {}

Solver::Solver(const std::vector<geometry::LiftingSurface>& surfaces, const geometry::Reference& reference,
               PolarSet polars, Options options)
    : options_(std::move(options)), polars_(std::move(polars)) {
  if (!(options_.airspeed_mps > 0.0)) throw ViscousLatticeError("airspeed_mps must be positive");
  if (!(options_.kinematic_viscosity_m2ps > 0.0)) throw ViscousLatticeError("kinematic_viscosity_m2ps must be positive");
  if (!(options_.relaxation > 0.0 && options_.relaxation <= 1.0))
    throw ViscousLatticeError("relaxation must be in (0, 1]");
  if (!(options_.re_outside_factor >= 1.0)) throw ViscousLatticeError("re_outside_factor must be >= 1");
  if (!(options_.tolerance > 0.0)) throw ViscousLatticeError("tolerance must be positive");
  // The camber lines only tilt the linear lattice's normals; here camber enters through the polars, so flat
  // placeholder airfoils are enough to build the same lattice.
  std::map<std::string, geometry::Airfoil> flat;
  for (const auto& s : surfaces)
    for (const auto& sec : s.sections) flat.emplace(sec.airfoil, geometry::Airfoil::naca4("naca0012"));
  lattice_ = vlm::build_lattice(surfaces, flat, reference, one_chordwise(options_.lattice));
  options_.lattice.chordwise = 1;

  const std::size_t n = lattice_.strips.size();
  strip_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const vlm::Strip& st = lattice_.strips[i];
    const vlm::Element& e = lattice_.elements[static_cast<std::size_t>(st.first_element)];
    const geometry::LiftingSurface& surf = surfaces[static_cast<std::size_t>(st.surface)];
    StripData& d = strip_[i];
    d.control = e.control;
    d.mid = 0.5 * (e.a + e.b);
    d.leg = e.b - e.a;
    d.span = d.leg.normalized();
    d.c = st.chord_m;
    d.width = d.leg.norm();
    // Chord direction from the lattice itself (the junction blending of the tip plates included): the 3/4-chord
    // point lies half a chord behind the bound leg's midpoint.
    Eigen::Vector3d chord = d.control - d.mid;
    chord -= chord.dot(d.span) * d.span;
    d.chord = chord.normalized();
    d.up_lift = d.chord.cross(d.span).normalized();  // where positive circulation lifts
    const geometry::SectionFrame f = surf.frame_at(st.eta);
    const Eigen::Vector3d up_geom = st.side > 0 ? f.up : mirror(f.up);
    d.sign = up_geom.dot(d.up_lift) >= 0.0 ? 1.0 : -1.0;
    d.up = d.sign * d.up_lift;
    d.cm_axis = d.up.cross(d.chord);  // a positive section cm turns the leading edge towards `up`
    d.airfoil = surf.section_at(st.eta).airfoil;
    auto it = polars_.families.find(d.airfoil);
    if (it == polars_.families.end()) {
      std::string have;
      for (const auto& [k, fam] : polars_.families) have += (have.empty() ? "" : ", ") + k;
      throw ViscousLatticeError(strip_name(lattice_, st) + ": no polar for its section's airfoil '" + d.airfoil +
                                "' (polars given for: " + (have.empty() ? "none" : have) + ")");
    }
    d.family = &it->second;
    d.nominal_re = options_.airspeed_mps * d.c / options_.kinematic_viscosity_m2ps;
    const double f_out = options_.re_outside_factor;
    if (d.nominal_re < d.family->re_min() / f_out || d.nominal_re > d.family->re_max() * f_out) {
      std::ostringstream m;
      m << strip_name(lattice_, st) << ", airfoil '" << d.airfoil << "': Re " << d.nominal_re << " (chord " << d.c
        << " m at " << options_.airspeed_mps << " m/s) is outside every polar (Re " << d.family->re_min() << " .. "
        << d.family->re_max() << ", tolerance factor " << f_out << ")";
      throw ViscousLatticeError(m.str());
    }
    // Zero-lift angle of the nearest polar, for the linear starting solution.
    const airfoil::Polar* near = &d.family->polars().front();
    for (const auto& p : d.family->polars())
      if (std::abs(std::log(p.reynolds() / d.nominal_re)) < std::abs(std::log(near->reynolds() / d.nominal_re)))
        near = &p;
    const auto fit = near->lift_fit(-4.0 * kPi / 180.0, 6.0 * kPi / 180.0);
    d.alpha0 = fit.points >= 2 ? fit.alpha_zero_lift : 0.0;
    // Controls: the whole strip's polar is shifted by tau delta (Glauert), its cm by dcm/ddelta delta.
    d.control_dcm.assign(lattice_.controls.size(), 0.0);
    for (const auto& cs : surf.controls) {
      if (!(st.eta > cs.eta_from && st.eta < cs.eta_to)) continue;
      const FlapEffect fe = glauert_flap(cs.hinge_chord_fraction);
      for (const auto& [input, gains] : cs.mix) {
        const int k = lattice_.control_index(input);
        const double gain = st.side > 0 ? gains[0] : gains[1];
        d.control_gains.emplace_back(k, gain * fe.tau);
        d.control_dcm[static_cast<std::size_t>(k)] += gain * fe.dcm_ddelta;
      }
    }
  }

  // Spanwise neighbours for the artificial viscosity: strips whose bound legs share a node. The lattice's legs
  // run inboard to outboard on both sides, so two legs that start (or end) at the same node carry the same
  // filament with opposite signs.
  if (options_.artificial_viscosity < 0.0) throw ViscousLatticeError("artificial_viscosity must be >= 0");
  const double node_tol = 1e-9 * std::max(1.0, reference.span_m);
  auto same = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& q) { return (p - q).norm() < node_tol; };
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const StripData& a = strip_[i];
      const StripData& b = strip_[j];
      const Eigen::Vector3d a0 = a.mid - 0.5 * a.leg, a1 = a.mid + 0.5 * a.leg;
      const Eigen::Vector3d b0 = b.mid - 0.5 * b.leg, b1 = b.mid + 0.5 * b.leg;
      double sign = 0.0;
      if (same(a1, b0) || same(a0, b1)) sign = 1.0;
      if (same(a0, b0) || same(a1, b1)) sign = -1.0;
      if (sign == 0.0) continue;
      strip_[i].neighbours.emplace_back(static_cast<int>(j), sign);
      strip_[j].neighbours.emplace_back(static_cast<int>(i), sign);
    }

  const double core = lattice_.options.vortex_core_fraction;
  cx_.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  cy_ = cz_ = mx_ = my_ = mz_ = cx_;
  for (std::size_t j = 0; j < n; ++j) {
    const vlm::Element& ej = lattice_.elements[static_cast<std::size_t>(lattice_.strips[j].first_element)];
    for (std::size_t i = 0; i < n; ++i) {
      const vlm::Element& ei = lattice_.elements[static_cast<std::size_t>(lattice_.strips[i].first_element)];
      const double rc = ei.component == ej.component ? 0.0 : core * ej.width_m;
      const Eigen::Vector3d vc = horseshoe(strip_[i].control, ej, rc);
      const Eigen::Vector3d vm = horseshoe(strip_[i].mid, ej, rc);
      const auto ii = static_cast<Eigen::Index>(i), jj = static_cast<Eigen::Index>(j);
      cx_(ii, jj) = vc.x(), cy_(ii, jj) = vc.y(), cz_(ii, jj) = vc.z();
      mx_(ii, jj) = vm.x(), my_(ii, jj) = vm.y(), mz_(ii, jj) = vm.z();
    }
  }
  // The linear (cl = 2 pi alpha, unit airspeed) Jacobian of gamma - gamma_new: -pi c_i (w_ij . up_lift_i), the
  // 3/4-chord tangency matrix of the one-panel lattice (the own 2-D bound-vortex term cancels the identity).
  Eigen::MatrixXd j(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    const Eigen::Vector3d& u = strip_[i].up_lift;
    j.row(ii) = -kPi * strip_[i].c * (u.x() * cx_.row(ii) + u.y() * cy_.row(ii) + u.z() * cz_.row(ii));
  }
  jlin_.compute(j);
  if (!(jlin_.rcond() > 1e-13)) throw ViscousLatticeError("the linear lattice matrix is singular");
}

Solver::State Solver::state_of(const FlightCondition& c) const {
  try {
    return vlm::freestream_state(lattice_, c);
  } catch (const vlm::VlmError& e) {
    throw ViscousLatticeError(e.what());
  }
}

Eigen::VectorXd Solver::update(const State& s, const Eigen::VectorXd& g, std::vector<StripState>* out,
                               int* clamped, int* viscous) const {
  const Eigen::Index n = g.size();
  const Eigen::VectorXd wx = cx_ * g, wy = cy_ * g, wz = cz_ * g;
  const Eigen::Vector3d ref = lattice_.reference.moment_reference_point_m;
  Eigen::VectorXd gn(n);
  if (out) out->assign(static_cast<std::size_t>(n), StripState{});
  for (Eigen::Index i = 0; i < n; ++i) {
    const StripData& d = strip_[static_cast<std::size_t>(i)];
    const Eigen::Vector3d vair = -(s.velocity + s.rates.cross(d.control - ref));
    // VSM: the velocity at 3/4 chord from every horseshoe, minus the own bound vortex's 2-D downwash there
    // (gamma / (pi c)), which the section polar already contains.
    const Eigen::Vector3d v = vair + Eigen::Vector3d(wx[i], wy[i], wz[i]) + g[i] / (kPi * d.c) * d.up_lift;
    const Eigen::Vector3d v2 = v - v.dot(d.span) * d.span;
    const double speed = v2.norm();
    double alpha = std::atan2(v.dot(d.up), v.dot(d.chord));
    for (const auto& [k, gt] : d.control_gains) alpha += gt * s.deltas[static_cast<std::size_t>(k)];
    alpha = wrap_pi(alpha);
    double re = speed * d.nominal_re;
    const double lo = d.family->re_min(), hi = d.family->re_max();
    // The nominal Re was checked at construction; the local one (induced and rotational speed, a plate's
    // in-plane speed at incidence) may leave the family's range: the nearest polar is used and counted.
    if ((re < lo || re > hi) && clamped) ++*clamped;
    const airfoil::Coefficients k = d.family->at(alpha, re, airfoil::PolarFamily::OutsideRe::kClamp);
    gn[i] = d.sign * 0.5 * speed * d.c * k.cl;
    if (options_.artificial_viscosity > 0.0) {
      // The slope over +-1 deg: the polars are piecewise linear between XFOIL's points, a narrower difference
      // would switch on and off at every kink.
      constexpr double h = kPi / 180.0;
      const double slope = (d.family->at(wrap_pi(alpha + h), re, airfoil::PolarFamily::OutsideRe::kClamp).cl -
                            d.family->at(wrap_pi(alpha - h), re, airfoil::PolarFamily::OutsideRe::kClamp).cl) / (2.0 * h);
      if (slope < 0.0) {
        const double mu = options_.artificial_viscosity * -slope / (2.0 * kPi);
        double laplacian = 0.0;
        for (const auto& [j, sj] : d.neighbours) laplacian += sj * g[j] - g[i];
        gn[i] += mu * laplacian;
        if (viscous) ++*viscous;
      }
    }
    if (out) {
      StripState& o = (*out)[static_cast<std::size_t>(i)];
      o.alpha_eff_rad = alpha;
      o.reynolds = re;
      o.cl = k.cl;
      o.cd = k.cd;
      o.cm = k.cm;
      for (std::size_t c = 0; c < s.deltas.size(); ++c) o.cm += d.control_dcm[c] * s.deltas[c];
      o.gamma = g[i];
      o.extrapolated = k.extrapolated;
    }
  }
  return gn;
}

void Solver::forces(const State& s, Result& r) const {
  const Eigen::VectorXd& g = r.gamma;
  const Eigen::Index n = g.size();
  const Eigen::VectorXd wx = mx_ * g, wy = my_ * g, wz = mz_ * g;
  const Eigen::VectorXd ux = cx_ * g, uy = cy_ * g, uz = cz_ * g;
  const Eigen::Vector3d ref = lattice_.reference.moment_reference_point_m;
  Eigen::Vector3d f_inv = Eigen::Vector3d::Zero(), f_vis = Eigen::Vector3d::Zero(), m = Eigen::Vector3d::Zero();
  for (Eigen::Index i = 0; i < n; ++i) {
    const StripData& d = strip_[static_cast<std::size_t>(i)];
    const StripState& st = r.strips[static_cast<std::size_t>(i)];
    const Eigen::Vector3d arm = d.mid - ref;
    // Kutta-Joukowski on the bound leg with the local velocity at its midpoint (as vdt::vlm; rho = 1).
    const Eigen::Vector3d vm = -(s.velocity + s.rates.cross(arm)) + Eigen::Vector3d(wx[i], wy[i], wz[i]);
    const Eigen::Vector3d fk = g[i] * vm.cross(d.leg);
    // Profile drag along the section-plane velocity the polar saw, section moment about the span axis.
    const Eigen::Vector3d vc = -(s.velocity + s.rates.cross(d.control - ref)) + Eigen::Vector3d(ux[i], uy[i], uz[i]) +
                               g[i] / (kPi * d.c) * d.up_lift;
    const Eigen::Vector3d v2 = vc - vc.dot(d.span) * d.span;
    const double q = 0.5 * v2.squaredNorm();
    const Eigen::Vector3d fd = q * d.c * d.width * st.cd * v2.normalized();
    const Eigen::Vector3d ms = q * d.c * d.c * d.width * st.cm * d.cm_axis;
    f_inv += fk;
    f_vis += fd;
    m += arm.cross(fk + fd) + ms;
  }
  const auto& rf = lattice_.reference;
  const double qs = 0.5 * rf.area_m2;
  const double alpha = std::atan2(s.velocity.z(), s.velocity.x());
  const double beta = std::asin(std::clamp(s.velocity.y() / s.velocity.norm(), -1.0, 1.0));
  const Eigen::Matrix3d wb = aero::wind_to_body(alpha, beta);
  const Eigen::Vector3d fw_inv = wb.transpose() * f_inv / qs, fw_vis = wb.transpose() * f_vis / qs;
  const Eigen::Vector3d fw = fw_inv + fw_vis;
  r.c[vlm::kCL] = -fw.z();
  r.c[vlm::kCD] = -fw.x();
  r.c[vlm::kCY] = fw.y();
  r.CD_induced = -fw_inv.x();
  r.CD_profile = -fw_vis.x();
  r.c[vlm::kCl] = m.x() / qs / rf.span_m;
  r.c[vlm::kCm] = m.y() / qs / rf.chord_m;
  r.c[vlm::kCn] = m.z() / qs / rf.span_m;
}

Eigen::VectorXd Solver::linear_start(const State& s) const {
  // The linear lattice with each strip's zero-lift angle: gamma = J_lin^-1 gamma_lin(0).
  const Eigen::Index n = static_cast<Eigen::Index>(strip_.size());
  Eigen::VectorXd rhs(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const StripData& d = strip_[static_cast<std::size_t>(i)];
    const Eigen::Vector3d v = -(s.velocity + s.rates.cross(d.control - lattice_.reference.moment_reference_point_m));
    double alpha = std::atan2(v.dot(d.up), v.dot(d.chord)) - d.alpha0;
    for (const auto& [k, gt] : d.control_gains) alpha += gt * s.deltas[static_cast<std::size_t>(k)];
    const Eigen::Vector3d v2 = v - v.dot(d.span) * d.span;
    rhs[i] = d.sign * kPi * d.c * v2.norm() * std::sin(alpha);
  }
  return jlin_.solve(rhs);
}

Result Solver::solve(const FlightCondition& condition, const Eigen::VectorXd* initial) const {
  const State s = state_of(condition);
  const Eigen::Index n = static_cast<Eigen::Index>(strip_.size());
  if (initial && initial->size() != n)
    throw ViscousLatticeError("initial circulation has " + std::to_string(initial->size()) + " entries, the "
                              "lattice " + std::to_string(n) + " strips");
  Result r = run(s, initial ? *initial : linear_start(s));
  if (!r.converged && initial) {
    // XFLR5's rule: after a failure from the previous point, start again from the linear solution.
    Result again = run(s, linear_start(s));
    again.iterations += r.iterations;
    again.newton_iterations += r.newton_iterations;
    again.scheme = "seeded, then linear start: " + again.scheme;
    if (again.converged || again.residual < r.residual) r = std::move(again);
  }
  return r;
}

Result Solver::run(const State& s, Eigen::VectorXd g) const {
  const Eigen::Index n = g.size();
  Result r;
  r.scheme = options_.scheme == Scheme::kPreconditioned ? "fixed-point(preconditioned)" : "fixed-point(plain)";
  const double scale_floor = 1e-3 * lattice_.reference.chord_m;
  auto residual_of = [&](const Eigen::VectorXd& gg, const Eigen::VectorXd& gn) {
    return (gn - gg).cwiseAbs().maxCoeff() / std::max(gg.cwiseAbs().maxCoeff(), scale_floor);
  };
  int clamped = 0;
  double w = options_.relaxation;
  Eigen::VectorXd gn = update(s, g, nullptr, nullptr, nullptr);
  double res = residual_of(g, gn), prev = res;
  int it = 0;
  for (; it < options_.max_iterations && !(res < options_.tolerance); ++it) {
    const Eigen::VectorXd step =
        options_.scheme == Scheme::kPreconditioned ? Eigen::VectorXd(jlin_.solve(gn - g)) : Eigen::VectorXd(gn - g);
    // jlin_ is the Jacobian of gamma - gamma_new, so its inverse applied to (gamma_new - gamma) is the step.
    g += w * step;
    gn = update(s, g, nullptr, nullptr, nullptr);
    res = residual_of(g, gn);
    if (res > prev) w = std::max(options_.min_relaxation, 0.5 * w);
    prev = res;
  }
  r.iterations = it;
  if (!(res < options_.tolerance) && options_.newton_iterations > 0) {
    // Damped Newton on R(gamma) = gamma - gamma_new(gamma), forward-difference Jacobian, backtracking.
    r.scheme += "+newton";
    Eigen::VectorXd best = g;
    double best_res = res;
    for (int k = 0; k < options_.newton_iterations && !(res < options_.tolerance); ++k) {
      const Eigen::VectorXd rv = g - gn;
      Eigen::MatrixXd jac(n, n);
      const double h = 1e-6 * std::max(g.cwiseAbs().maxCoeff(), scale_floor);
      for (Eigen::Index j = 0; j < n; ++j) {
        Eigen::VectorXd gp = g;
        gp[j] += h;
        jac.col(j) = ((gp - update(s, gp, nullptr, nullptr, nullptr)) - rv) / h;
      }
      const Eigen::VectorXd dx = -jac.partialPivLu().solve(rv);
      const double r0 = rv.norm();
      double lambda = 1.0;
      bool moved = false;
      for (int ls = 0; ls < 12; ++ls, lambda *= 0.5) {
        const Eigen::VectorXd gt = g + lambda * dx;
        const Eigen::VectorXd gnt = update(s, gt, nullptr, nullptr, nullptr);
        if ((gt - gnt).norm() < (1.0 - 1e-4 * lambda) * r0 && gt.allFinite()) {
          g = gt;
          gn = gnt;
          moved = true;
          break;
        }
      }
      ++r.newton_iterations;
      ++r.iterations;
      res = residual_of(g, gn);
      if (res < best_res) best = g, best_res = res;
      if (!moved) {
        // At a kink of the piecewise-linear polars Newton's direction can fail the line search: take a small
        // preconditioned fixed-point step instead and go on.
        g += 0.1 * Eigen::VectorXd(jlin_.solve(gn - g));
        gn = update(s, g, nullptr, nullptr, nullptr);
        res = residual_of(g, gn);
        if (res < best_res) best = g, best_res = res;
      }
    }
    if (best_res < res) {
      g = best;
      gn = update(s, g, nullptr, nullptr, nullptr);
      res = best_res;
    }
  }
  r.residual = res;
  r.converged = res < options_.tolerance && g.allFinite();
  r.gamma = g;
  int viscous = 0;
  update(s, g, &r.strips, &clamped, &viscous);
  r.re_clamped_strips = clamped;
  r.viscous_strips = viscous;
  for (const auto& st : r.strips) r.extrapolated_strips += st.extrapolated ? 1 : 0;
  forces(s, r);
  return r;
}

}  // namespace vdt::viscous_lattice
