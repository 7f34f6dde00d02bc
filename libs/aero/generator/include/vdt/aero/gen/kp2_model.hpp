#pragma once

#include <Eigen/Core>
#include <array>

// A component-buildup aerodynamic model of the KP-2 box-wing eVTOL, from handbook methods (handbook.hpp).
// It is the source of the generated AeroDB; docs/AERODB.md explains each part and lists the assumptions.
namespace vdt::aero::gen {

// Figures marked [kp2.md] come from shared/reference/kp2.md; the others are engineering assumptions
// made here because the reference does not give them (wing positions, fin size, control-surface sizes, ...).
struct Kp2Parameters {
  // Flight condition and mass [kp2.md]; ISA sea level.
  double mass_kg = 11.828;
  double gravity_mps2 = 9.80665;
  double air_density_kgpm3 = 1.225;
  double speed_of_sound_mps = 340.294;
  double kinematic_viscosity_m2ps = 1.4607e-5;
  double cruise_speed_mps = 25.0;

  // Reference geometry [kp2.md]. The area is taken as the total of both wings. The aspect ratio used is
  // b^2/S = 4.68; the printed 7.19 does not follow from b and S and is not used.
  double area_m2 = 0.8544;
  double span_m = 2.0;
  double mac_m = 0.2995;
  // Aerodynamic reference point relative to the CG, body FRD [kp2.md: ~0.05 m ahead of and 0.10 m above the
  // CG].
  Eigen::Vector3d arp_from_cg_m{0.05, 0.0, -0.10};
  double stall_alpha_deg = 10.0;  // angle of maximum lift [kp2.md: stall near alpha = 10 deg]

  // Box wing (assumed). Vertical gap between the wings = height of the tip surfaces.
  double gap_m = 0.30;
  double kappa = 0.95;          // section lift slope / 2 pi, low-Reynolds-number section (Re ~ 3.7e5)
  double static_margin = 0.10;  // neutral point 10 % MAC behind the CG: a typical small-UAV design value
  double x_front_wing_m =
      0.35;  // quarter-chord points relative to the CG; the rotors sit at +0.474 / -0.486 m
  double x_aft_wing_m = -0.55;
  double stall_sharpness_per_rad = 80.0;  // logistic steepness of the attached/flat-plate blend
  // Reverse flow (|alpha| > 90 deg): the sharp trailing edge leads; lift slope reduced, early stall
  // (assumed).
  double reverse_slope_ratio = 0.5;
  double reverse_stall_deg = 6.0;
  double reverse_sharpness_per_rad = 60.0;

  // Parasite drag buildup (Raymer ch. 12 component method).
  double section_cd0 = 0.011;      // low-Re section profile drag, wings and tip surfaces
  double fuselage_length_m = 1.4;  // [kp2.md]
  double fuselage_diameter_m = 0.16;
  double fuselage_wetted_fraction = 0.8;  // wetted area / (pi d l) for a body with faired nose and tail
  double misc_drag_area_m2 = 0.006;       // motors, stopped rear propellers, booms, gear: D/q
  double interference_factor = 1.15;

  // Vertical tip surfaces (assumed): each panel, centroid position relative to the CG.
  double fin_area_m2 = 0.10;
  double fin_height_m = 0.30;
  double fin_x_m = -0.50;
  double fin_z_m = -0.12;
  double fin_stall_deg = 15.0;
  double fin_sharpness_per_rad = 40.0;
  double fin_cd90 = 1.17;  // Hoerner: normal-force coefficient of a low-aspect-ratio plate broadside

  // Fuselage lateral terms: Allen-Perkins crossflow and Munk's destabilising moment.
  double crossflow_cd = 1.2;
  double munk_k2_minus_k1 = 0.9;  // apparent-mass factor for fineness ~9
  double fuselage_volume_factor = 0.6;

  // Control surfaces (assumed). Ruddervators on the aft wing panels, which rise towards the tip surfaces.
  double aft_dihedral_deg = 14.0;
  double ruddervator_chord_ratio = 0.25;
  double ruddervator_span_fraction = 0.5;  // of the aft wing
  double ruddervator_x_m = -0.60;
  double ruddervator_z_m = -0.15;
  double aileron_chord_ratio = 0.25;
  double aileron_inner_y_m = 0.50;  // on the front wing
  double aileron_outer_y_m = 0.95;
  double control_saturation_deg = 25.0;  // effective deflection delta_s tanh(delta/delta_s): large-angle loss
  double post_stall_control_retention = 0.3;  // fraction of control power left in separated flow
  double adverse_yaw_factor = -0.2;           // Cn_da = K CL Cl_da (Roskam, Airplane Flight Dynamics)
};

// Wing-system coefficients at zero sideslip, wind axes (CL, CD) and body axes (CN up, CA aft-positive).
struct WingPolar {
  double cl = 0.0;
  double cd = 0.0;
  double cn = 0.0;
  double ca = 0.0;
  double cm_cg = 0.0;     // pitching moment about the CG
  double attached = 0.0;  // weight of the attached-flow model
  double reverse = 0.0;   // weight of the reverse-flow attached model
};

// Quantities derived once from the parameters; the generator prints them and the docs discuss them.
struct Kp2Derived {
  double aspect_ratio_geometric = 0.0;
  double box_wing_factor = 0.0;
  double aspect_ratio_effective = 0.0;
  double oswald_box = 0.0;  // relative to the geometric aspect ratio
  double induced_drag_factor = 0.0;
  double cd0 = 0.0;
  double cruise_mach = 0.0;
  double cruise_cl = 0.0;
  double alpha_zero_lift_rad = 0.0;
  double cm_ac = 0.0;
  double stall_centre_pos_rad = 0.0;
  double stall_centre_neg_rad = 0.0;
  double cd90 = 0.0;
  double front_wing_share = 0.0;
  double aft_wing_share = 0.0;
  double fin_aspect_ratio_effective = 0.0;
  double flap_drag_factor = 0.0;
};

using Six = std::array<double, 6>;    // CL, CD, Cm, CY, Cl, Cn (wind forces, body moments about the ARP)
using Three = std::array<double, 3>;  // the three coefficients a term contributes to, in that order

class Kp2Model {
 public:
  explicit Kp2Model(const Kp2Parameters& parameters = {});

  const Kp2Parameters& parameters() const noexcept { return p_; }
  const Kp2Derived& derived() const noexcept { return d_; }

  double lift_slope(double mach) const;
  WingPolar wing(double alpha, double mach) const;

  Six base(double alpha, double beta, double mach) const;
  Three pitch_rate(double alpha, double mach) const;  // CL_q, CD_q, Cm_q per unit q_hat = c q / 2V
  Three roll_rate(double alpha, double mach) const;   // CY_p, Cl_p, Cn_p per unit p_hat = b p / 2V
  Three yaw_rate(double alpha, double mach) const;    // CY_r, Cl_r, Cn_r per unit r_hat = b r / 2V
  Three elevator(double alpha, double mach, double delta_e) const;  // dCL, dCD, dCm
  Three aileron(double alpha, double mach, double delta_a) const;   // dCY, dCl, dCn
  Three rudder(double alpha, double mach, double delta_r) const;    // dCY, dCl, dCn

 private:
  WingPolar wing_with(double alpha, double mach, double alpha0, double centre_pos, double centre_neg,
                      double cm_ac) const;
  // Body-axis force coefficients and moment-per-(qbar S) in metres about the CG, to the database's outputs.
  Six to_output(const Eigen::Vector3d& force, const Eigen::Vector3d& moment_cg_m, double alpha,
                double beta) const;
  double control_retention(double alpha, double mach) const;
  double effective_deflection(double delta) const;
  double fin_lift_slope(double mach) const;

  Kp2Parameters p_;
  Kp2Derived d_;
};

}  // namespace vdt::aero::gen
