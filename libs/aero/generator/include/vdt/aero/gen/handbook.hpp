#pragma once

// Classical handbook estimates used by the KP-2 AeroDB generator. Each function cites its source; all angles
// in radians. These are textbook-grade (roughly 10-20 % for lift slope, 20-50 % for damping derivatives).
namespace vdt::aero::gen {

// Helmbold / DATCOM (Polhamus form, unswept): CL_alpha = 2 pi A / (2 + sqrt(A^2 beta^2 / kappa^2 + 4)),
// beta = sqrt(1 - M^2) (Prandtl-Glauert), kappa = section lift slope / (2 pi). Per radian.
double helmbold_lift_slope(double aspect_ratio, double kappa, double mach);

// Lift slope for an antisymmetric (rolling) load: lifting-line theory gives 2 pi A / (A + 4) for the elliptic
// wing against 2 pi A / (A + 2) for the symmetric load; written in the same Helmbold form with 4 in place
// of 2.
double helmbold_antisymmetric_lift_slope(double aspect_ratio, double kappa, double mach);

// Prandtl (1924) box-wing induced-drag factor: induced drag of a box wing of gap h relative to a monoplane of
// the same span and lift, k = (1 + 0.45 h/b) / (1.04 + 2.81 h/b). The effective aspect ratio is A / k.
double prandtl_box_wing_factor(double gap_over_span);

// Raymer, Aircraft Design (eq. 12.48): Oswald factor of a straight wing, e = 1.78 (1 - 0.045 A^0.68) - 0.64.
double raymer_oswald_straight_wing(double aspect_ratio);

// Thin-airfoil (Glauert) plain-flap effectiveness tau = d(alpha_0)/d(delta) for flap-chord ratio cf/c:
// tau = 1 - (theta_f - sin theta_f) / pi, cos theta_f = 2 cf/c - 1.
double flap_effectiveness(double flap_chord_ratio);

// Viterna & Corrigan (1982): drag coefficient of a stalled finite wing at 90 deg, CD_max = 1.11 + 0.018 A.
double viterna_cd_max(double aspect_ratio);

// Schlichting fully turbulent flat-plate skin friction, Cf = 0.455 / (log10 Re)^2.58 (as in Raymer
// eq. 12.27).
double turbulent_skin_friction(double reynolds);

// Raymer eq. 12.31: fuselage form factor for fineness ratio f = l/d, FF = 1 + 60/f^3 + f/400.
double fuselage_form_factor(double fineness);

double logistic(double x);

// Weight of the attached-flow model: ~1 between `lower` and `upper`, ~0 outside, with logistic edges of
// steepness `sharpness` (per radian). Generalises the sigmoid blend of Beard & McLain, Small Unmanned
// Aircraft (2012), eq. 4.10, to an asymmetric stall window.
double attached_weight(double angle, double lower, double upper, double sharpness);

// Wraps an angle to [-pi, pi).
double wrap_pi(double angle);

}  // namespace vdt::aero::gen
