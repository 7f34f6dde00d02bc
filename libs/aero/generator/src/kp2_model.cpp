#include "vdt/aero/gen/kp2_model.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "vdt/aero/gen/handbook.hpp"

namespace vdt::aero::gen {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Eigen::Matrix3d wind_to_body(double alpha, double beta) {
  const double ca = std::cos(alpha), sa = std::sin(alpha), cb = std::cos(beta), sb = std::sin(beta);
  Eigen::Matrix3d r;
  r << ca * cb, -ca * sb, -sa, sb, cb, 0.0, sa * cb, -sa * sb, ca;
  return r;
}

}  // namespace

Kp2Model::Kp2Model(const Kp2Parameters& parameters) : p_(parameters) {
  const double s = p_.area_m2, b = p_.span_m;
  d_.aspect_ratio_geometric = b * b / s;
  d_.box_wing_factor = prandtl_box_wing_factor(p_.gap_m / b);
  d_.aspect_ratio_effective = d_.aspect_ratio_geometric / d_.box_wing_factor;
  // The box wing has the induced drag of a monoplane of the same span divided by Prandtl's factor.
  d_.oswald_box = raymer_oswald_straight_wing(d_.aspect_ratio_geometric) / d_.box_wing_factor;
  d_.induced_drag_factor = 1.0 / (std::numbers::pi * d_.aspect_ratio_geometric * d_.oswald_box);

  const double re_per_m = p_.cruise_speed_mps / p_.kinematic_viscosity_m2ps;
  const double fuselage_wet =
      p_.fuselage_wetted_fraction * std::numbers::pi * p_.fuselage_diameter_m * p_.fuselage_length_m;
  const double fuselage = turbulent_skin_friction(re_per_m * p_.fuselage_length_m) *
                          fuselage_form_factor(p_.fuselage_length_m / p_.fuselage_diameter_m) * fuselage_wet /
                          s;
  const double wings = p_.section_cd0;  // the reference area is the wing planform
  const double fins = p_.section_cd0 * 2.0 * p_.fin_area_m2 / s;
  d_.cd0 = p_.interference_factor * (wings + fins + fuselage) + p_.misc_drag_area_m2 / s;

  d_.cruise_mach = p_.cruise_speed_mps / p_.speed_of_sound_mps;
  d_.cruise_cl = p_.mass_kg * p_.gravity_mps2 /
                 (0.5 * p_.air_density_kgpm3 * p_.cruise_speed_mps * p_.cruise_speed_mps * s);
  d_.cd90 = viterna_cd_max(d_.aspect_ratio_geometric);

  // Per-wing share of the lift slope, from the neutral point the static margin puts behind the CG.
  const double x_np = -p_.static_margin * p_.mac_m;
  d_.front_wing_share = (x_np - p_.x_aft_wing_m) / (p_.x_front_wing_m - p_.x_aft_wing_m);
  d_.aft_wing_share = 1.0 - d_.front_wing_share;
  // Each tip surface is end-plated by both wings, which doubles its effective aspect ratio (DATCOM 5.3).
  d_.fin_aspect_ratio_effective = 2.0 * p_.fin_height_m * p_.fin_height_m / p_.fin_area_m2;
  // Profile-drag increment K (Sf/S) sin^2(delta), matched at 30 deg to Raymer's plain-flap formula
  // dCD = 0.0144 (cf/c) (Sf/S) (delta_deg - 10) and smooth through zero deflection.
  d_.flap_drag_factor = 0.0144 * p_.ruddervator_chord_ratio * 20.0 / std::pow(std::sin(30.0 * kDeg), 2);

  // Design intent [kp2.md]: cruise trim near alpha = 0. The zero-lift angle is what makes CL(0) the cruise
  // CL, the stall-window centre is what puts the lift maximum at the stated stall angle, and Cm_ac is what
  // trims the aircraft there with zero elevator. They depend on each other, so iterate to a fixed point.
  const double stall = p_.stall_alpha_deg * kDeg;
  const double a_cruise = lift_slope(d_.cruise_mach);
  double alpha0 = -d_.cruise_cl / a_cruise;
  double centre = stall;
  for (int outer = 0; outer < 8; ++outer) {
    auto argmax = [&](double c) {
      double best_alpha = 0.0, best = -1e9;
      for (double alpha = 0.0; alpha <= 30.0 * kDeg; alpha += 0.005 * kDeg) {
        const double cl = wing_with(alpha, d_.cruise_mach, alpha0, c, 2.0 * alpha0 - c, 0.0).cl;
        if (cl > best) best = cl, best_alpha = alpha;
      }
      return best_alpha;
    };
    double lo = stall, hi = stall + 10.0 * kDeg;
    for (int i = 0; i < 40; ++i) {
      const double mid = 0.5 * (lo + hi);
      (argmax(mid) < stall ? lo : hi) = mid;
    }
    centre = 0.5 * (lo + hi);
    const double weight = wing_with(0.0, d_.cruise_mach, alpha0, centre, 2.0 * alpha0 - centre, 0.0).attached;
    alpha0 = -d_.cruise_cl / (a_cruise * weight);
  }
  d_.alpha_zero_lift_rad = alpha0;
  d_.stall_centre_pos_rad = centre;
  // Negative stall mirrors positive stall about the zero-lift angle.
  d_.stall_centre_neg_rad = 2.0 * alpha0 - centre;
  const WingPolar at_zero = wing_with(0.0, d_.cruise_mach, alpha0, centre, d_.stall_centre_neg_rad, 0.0);
  // Cm_cg(0) = attached * Cm_ac - CN * lever / c = 0.
  d_.cm_ac = -at_zero.cm_cg / at_zero.attached;
}

double Kp2Model::lift_slope(double mach) const {
  return helmbold_lift_slope(d_.aspect_ratio_effective, p_.kappa, mach);
}

double Kp2Model::fin_lift_slope(double mach) const {
  return helmbold_lift_slope(d_.fin_aspect_ratio_effective, p_.kappa, mach);
}

WingPolar Kp2Model::wing(double alpha, double mach) const {
  return wing_with(alpha, mach, d_.alpha_zero_lift_rad, d_.stall_centre_pos_rad, d_.stall_centre_neg_rad,
                   d_.cm_ac);
}

WingPolar Kp2Model::wing_with(double alpha, double mach, double alpha0, double centre_pos, double centre_neg,
                              double cm_ac) const {
  const double a = lift_slope(mach);
  const double k = d_.induced_drag_factor;
  const double cd0 = d_.cd0;
  const double sa = std::sin(alpha), ca = std::cos(alpha);

  const double w_att = attached_weight(alpha, centre_neg, centre_pos, p_.stall_sharpness_per_rad);
  const double alpha_rev = wrap_pi(alpha - std::numbers::pi);
  const double rs = p_.reverse_stall_deg * kDeg;
  const double w_rev = attached_weight(alpha_rev, -rs, rs, p_.reverse_sharpness_per_rad);
  const double w_plate = std::max(0.0, 1.0 - w_att - w_rev);

  const double cl_att = a * (alpha - alpha0);
  const double cd_att = cd0 + k * cl_att * cl_att;
  // In reverse flow the lift direction (perpendicular to the velocity) is flipped with respect to the body,
  // so a positive alpha_rev gives positive CL; camber effects are neglected there.
  const double cl_rev = p_.reverse_slope_ratio * a * alpha_rev;
  const double cd_rev = cd0 + k * cl_rev * cl_rev;
  // Flat plate (Hoerner): normal force CD90 sin(alpha), axial friction CD0 cos(alpha).
  const double cl_plate = d_.cd90 * sa * ca;
  const double cd_plate = d_.cd90 * sa * sa + cd0 * ca * ca;

  WingPolar out;
  out.attached = w_att;
  out.reverse = w_rev;
  out.cl = w_att * cl_att + w_rev * cl_rev + w_plate * cl_plate;
  out.cd = w_att * cd_att + w_rev * cd_rev + w_plate * cd_plate;
  out.cn = out.cl * ca + out.cd * sa;
  out.ca = out.cd * ca - out.cl * sa;
  // Where the normal force acts, aft of the CG: the neutral point in attached flow; the planform centroid
  // (quarter chord further aft) for the flat plate; three-quarter chord (half a chord aft) in reverse flow.
  const double chord = p_.area_m2 / (2.0 * p_.span_m);
  const double lever_att = p_.static_margin * p_.mac_m;
  const double lever =
      w_att * lever_att + w_rev * (lever_att + 0.5 * chord) + w_plate * (lever_att + 0.25 * chord);
  out.cm_cg = w_att * cm_ac - out.cn * lever / p_.mac_m;
  return out;
}

Six Kp2Model::to_output(const Eigen::Vector3d& force, const Eigen::Vector3d& moment_cg, double alpha,
                        double beta) const {
  // M_arp = M_cg + (r_cg - r_arp) x F
  const Eigen::Vector3d moment = moment_cg + (-p_.arp_from_cg_m).cross(force);
  const Eigen::Vector3d wind = wind_to_body(alpha, beta).transpose() * force;
  return {
      -wind.z(), -wind.x(), moment.y() / p_.mac_m, wind.y(), moment.x() / p_.span_m, moment.z() / p_.span_m};
}

Six Kp2Model::base(double alpha, double beta, double mach) const {
  const WingPolar w = wing(alpha, mach);
  const double sb = std::sin(beta), cb = std::cos(beta);
  const double s = p_.area_m2;
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();

  // Wing system: crossflow principle, only the velocity component in the symmetry plane loads it.
  const double in_plane = cb * cb;
  force += in_plane * Eigen::Vector3d(-w.ca, 0.0, -w.cn);
  moment.y() += in_plane * w.cm_cg * p_.mac_m;
  // Dihedral effect of the rising aft wing panels (strip theory, uniform chord): Cl_beta = -a share Gamma
  // / 4.
  const double gamma = p_.aft_dihedral_deg * kDeg;
  moment.x() += -lift_slope(mach) * d_.aft_wing_share * gamma / 4.0 * w.attached * sb * cb * p_.span_m;

  // Tip surfaces: attached lift on the chordwise flow, blended into broadside plate drag past the fin stall.
  const double fin_ratio = 2.0 * p_.fin_area_m2 / s;
  const double w_fin =
      attached_weight(beta, -p_.fin_stall_deg * kDeg, p_.fin_stall_deg * kDeg, p_.fin_sharpness_per_rad);
  const double cy_fin = w_fin * (-fin_lift_slope(mach) * fin_ratio * sb * cb * std::fabs(std::cos(alpha))) +
                        (1.0 - w_fin) * (-p_.fin_cd90 * fin_ratio * sb * std::fabs(sb));
  force.y() += cy_fin;
  moment.x() += -p_.fin_z_m * cy_fin;
  moment.z() += p_.fin_x_m * cy_fin;

  // Fuselage: crossflow side force at its centroid (taken at the CG) and Munk's moment, N = -(k2-k1) q Vol
  // sin 2b.
  const double side_area = p_.fuselage_length_m * p_.fuselage_diameter_m;
  force.y() += -p_.crossflow_cd * side_area / s * sb * std::fabs(sb);
  const double volume = p_.fuselage_volume_factor * std::numbers::pi / 4.0 * p_.fuselage_diameter_m *
                        p_.fuselage_diameter_m * p_.fuselage_length_m;
  moment.z() += -p_.munk_k2_minus_k1 * volume / s * std::sin(2.0 * beta);

  return to_output(force, moment, alpha, beta);
}

// Quasi-steady rate terms. A rotation changes the local velocity of each lifting element; with the element's
// normal and axial force C(alpha) (u^2 + w^2) / V^2, a perturbation dw or du of the local velocity gives
//   dC/d(dw/V) = C'(alpha) cos(alpha) + 2 C sin(alpha),   dC/d(du/V) = -C'(alpha) sin(alpha) + 2 C
//   cos(alpha),
// which holds in attached flow (C' = lift slope) and for the flat plate in hover alike.
Three Kp2Model::pitch_rate(double alpha, double mach) const {
  const double h = 1e-6;
  const WingPolar w = wing(alpha, mach);
  const WingPolar wp = wing(alpha + h, mach), wm = wing(alpha - h, mach);
  const double cn1 = (wp.cn - wm.cn) / (2 * h), ca1 = (wp.ca - wm.ca) / (2 * h);
  const double sa = std::sin(alpha), ca = std::cos(alpha);
  const double dn = cn1 * ca + 2.0 * w.cn * sa;
  const double da = ca1 * ca + 2.0 * w.ca * sa;
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  const std::array<std::pair<double, double>, 2> wings = {std::pair{p_.x_front_wing_m, d_.front_wing_share},
                                                          std::pair{p_.x_aft_wing_m, d_.aft_wing_share}};
  for (const auto& [x, share] : wings) {
    // Pitch rate q changes the local w by -q x, i.e. dw/V = -(2 x / c) q_hat.
    const double dw = -2.0 * x / p_.mac_m;
    const Eigen::Vector3d f(-share * da * dw, 0.0, -share * dn * dw);
    force += f;
    moment.y() += -x * f.z();
  }
  const Six out = to_output(force, moment, alpha, 0.0);
  return {out[0], out[1], out[2]};
}

Three Kp2Model::roll_rate(double alpha, double mach) const {
  const double h = 1e-6;
  const WingPolar w = wing(alpha, mach);
  const WingPolar wp = wing(alpha + h, mach), wm = wing(alpha - h, mach);
  const double cn1 = (wp.cn - wm.cn) / (2 * h), ca1 = (wp.ca - wm.ca) / (2 * h);
  const double sa = std::sin(alpha), ca = std::cos(alpha);
  // Antisymmetric loading has more downwash per unit incidence: lifting-line slope ratio for the circulatory
  // part.
  const double anti =
      helmbold_antisymmetric_lift_slope(d_.aspect_ratio_effective, p_.kappa, mach) / lift_slope(mach);
  const double dn = anti * cn1 * ca + 2.0 * w.cn * sa;
  const double da = ca1 * ca + 2.0 * w.ca * sa;
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  // Wing strips see dw/V = (2y/b) p_hat; integrated over an elliptic load distribution, the factor is 1/8.
  moment.x() += -dn / 8.0 * p_.span_m;
  moment.z() += da / 8.0 * p_.span_m;
  // Tip surfaces above the CG see dv = -p z.
  const double fin_slope = -fin_lift_slope(mach) * 2.0 * p_.fin_area_m2 / p_.area_m2 * std::fabs(ca);
  const double cy = fin_slope * (-2.0 * p_.fin_z_m / p_.span_m);
  force.y() += cy;
  moment.x() += -p_.fin_z_m * cy;
  moment.z() += p_.fin_x_m * cy;
  const Six out = to_output(force, moment, alpha, 0.0);
  return {out[3], out[4], out[5]};
}

Three Kp2Model::yaw_rate(double alpha, double mach) const {
  const double h = 1e-6;
  const WingPolar w = wing(alpha, mach);
  const WingPolar wp = wing(alpha + h, mach), wm = wing(alpha - h, mach);
  const double cn1 = (wp.cn - wm.cn) / (2 * h), ca1 = (wp.ca - wm.ca) / (2 * h);
  const double sa = std::sin(alpha), ca = std::cos(alpha);
  const double en = -cn1 * sa + 2.0 * w.cn * ca;
  const double ea = -ca1 * sa + 2.0 * w.ca * ca;
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  // Wing strips see du/V = -(2y/b) r_hat: the advancing (left) wing gains normal and axial force.
  moment.x() += en / 8.0 * p_.span_m;
  moment.z() += -ea / 8.0 * p_.span_m;
  // Tip surfaces behind the CG see dv = r x.
  const double fin_slope = -fin_lift_slope(mach) * 2.0 * p_.fin_area_m2 / p_.area_m2 * std::fabs(ca);
  const double cy = fin_slope * (2.0 * p_.fin_x_m / p_.span_m);
  force.y() += cy;
  moment.x() += -p_.fin_z_m * cy;
  moment.z() += p_.fin_x_m * cy;
  const Six out = to_output(force, moment, alpha, 0.0);
  return {out[3], out[4], out[5]};
}

double Kp2Model::control_retention(double alpha, double mach) const {
  const double attached = wing(alpha, mach).attached;
  const double ca = std::cos(alpha);
  return attached + (1.0 - attached) * p_.post_stall_control_retention * ca * ca;
}

double Kp2Model::effective_deflection(double delta) const {
  const double ds = p_.control_saturation_deg * kDeg;
  return ds * std::tanh(delta / ds);
}

// Positive delta_e: both ruddervators trailing edge down -> more lift on the aft wing, nose-down moment.
Three Kp2Model::elevator(double alpha, double mach, double delta) const {
  const double share = p_.ruddervator_span_fraction * 0.5;  // flapped area / S (aft wing is half of S)
  const double tau = flap_effectiveness(p_.ruddervator_chord_ratio);
  const double gamma = p_.aft_dihedral_deg * kDeg;
  const double dcl = lift_slope(mach) * tau * share * std::cos(gamma) * effective_deflection(delta) *
                     control_retention(alpha, mach);
  const WingPolar w = wing(alpha, mach);
  const double sd = std::sin(delta);
  const double dcd =
      2.0 * d_.induced_drag_factor * w.cl * dcl * w.attached + d_.flap_drag_factor * share * sd * sd;
  const Eigen::Vector3d force = wind_to_body(alpha, 0.0) * Eigen::Vector3d(-dcd, 0.0, -dcl);
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  moment.y() = p_.ruddervator_z_m * force.x() - p_.ruddervator_x_m * force.z();
  const Six out = to_output(force, moment, alpha, 0.0);
  return {out[0], out[1], out[2]};
}

// Positive delta_a = (right TE down - left TE down) / 2 -> right wing lifts -> negative (left-wing-down)
// roll.
Three Kp2Model::aileron(double alpha, double mach, double delta) const {
  const double tau = flap_effectiveness(p_.aileron_chord_ratio);
  const double y1 = p_.aileron_inner_y_m, y2 = p_.aileron_outer_y_m, b = p_.span_m;
  // Strip theory on the front wing (chord S / 2b): Cl_da = -a_anti tau (y2^2 - y1^2) / (2 b^2).
  const double a_anti = helmbold_antisymmetric_lift_slope(d_.aspect_ratio_effective, p_.kappa, mach);
  const double dcl_roll = -a_anti * tau * (y2 * y2 - y1 * y1) / (2.0 * b * b) * effective_deflection(delta) *
                          control_retention(alpha, mach);
  const double dcn = p_.adverse_yaw_factor * wing(alpha, mach).cl * dcl_roll;
  // A pure couple: no force, so the moment is the same about any point.
  return {0.0, dcl_roll, dcn};
}

// Positive delta_r: ruddervators deflected so that their trailing edges move left -> side force to the right
// (+CY) acting behind the CG -> nose-left (negative) yawing moment.
Three Kp2Model::rudder(double alpha, double mach, double delta) const {
  const double share = p_.ruddervator_span_fraction * 0.5;
  const double tau = flap_effectiveness(p_.ruddervator_chord_ratio);
  const double gamma = p_.aft_dihedral_deg * kDeg;
  const double dcy = lift_slope(mach) * tau * share * std::sin(gamma) * effective_deflection(delta) *
                     control_retention(alpha, mach);
  const Eigen::Vector3d force(0.0, dcy, 0.0);
  const Eigen::Vector3d moment(-p_.ruddervator_z_m * dcy, 0.0, p_.ruddervator_x_m * dcy);
  const Six out = to_output(force, moment, alpha, 0.0);
  return {out[3], out[4], out[5]};
}

}  // namespace vdt::aero::gen
