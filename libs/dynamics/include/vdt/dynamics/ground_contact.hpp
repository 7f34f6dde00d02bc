#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

namespace vdt::dynamics {

// Landing-gear contact points against a flat ground at z_NED = ground_z_ned.
//
// Normal: per point N = k d + c min(1, d / damping_depth) d_dot for penetration d > 0, never
// pulling (N >= 0). Ramping the damper in over damping_depth removes the c * v impact spike of a
// plain spring-damper while keeping the full (critical) damping at the static deflection.
//
// Tangential: stick-slip with a ground anchor per point. The friction force is a spring-damper
// toward the anchor, -(k_t (p - a) + c_t v), saturated at mu(|v|) N with a Stribeck blend from
// mu_static at rest to mu_kinetic when sliding. While stuck the anchor does not move, so a
// sub-threshold push gives a bounded, critically damped deflection and no creep (a regularised
// Coulomb law would creep at v_eps F / (mu N)). Anchors are discrete states updated by
// update_anchors() between integrator calls: in the air an anchor follows its point; when the
// spring exceeds the friction limit the anchor is dragged to the limit, which keeps the force
// continuous (it was already saturated) so the integrator need not be restarted.
struct GroundContactOptions {
  std::vector<Eigen::Vector3d> points_body;  // FRD, relative to the CG [m]
  double ground_z_ned = 0.0;                 // m
  double stiffness = 0.0;                    // N/m per point
  double damping = 0.0;                      // N s/m per point, full value beyond damping_depth
  double damping_depth = 0.0;                // m, > 0
  double tangential_stiffness = 0.0;         // N/m per point
  double tangential_damping = 0.0;           // N s/m per point
  double mu_static = 0.8;
  double mu_kinetic = 0.6;
  double stribeck_velocity = 0.05;  // m/s
};

// Per-point parameters for a vehicle of `mass` resting evenly on the points with the given static
// deflection: k = m g / (n d_s), c = 2 sqrt(k m / n) (critically damped per point), damper fully in
// at d_s, tangential spring-damper equal to the normal one.
GroundContactOptions uniform_skid_contact(std::vector<Eigen::Vector3d> points_body, double mass,
                                          double static_deflection = 0.02, double mu_static = 0.8,
                                          double mu_kinetic = 0.6);

struct ContactLoads {
  Eigen::Vector3d force_body = Eigen::Vector3d::Zero();   // N, FRD
  Eigen::Vector3d moment_body = Eigen::Vector3d::Zero();  // N m about the CG
  double normal_force = 0.0;                              // sum of N over points [N]
  int points_in_contact = 0;
};

class GroundContact {
 public:
  explicit GroundContact(GroundContactOptions options);

  // Loads for the rigid-body state x (at least 13 values, rb:: layout). No allocation.
  ContactLoads loads(std::span<const double> x) const;
  // The same with R = body_to_ned(q) built by the caller.
  ContactLoads loads(std::span<const double> x, const Eigen::Matrix3d& body_to_ned_matrix) const;
  // Between integrator calls: anchors of airborne points follow them; slipping anchors are dragged
  // to the friction limit. Returns the number of anchors that slipped.
  int update_anchors(std::span<const double> x);
  // Puts every anchor under its point (start of a run, re-positioning the vehicle).
  void reset_anchors(std::span<const double> x);

  const GroundContactOptions& options() const { return options_; }
  const std::vector<Eigen::Vector2d>& anchors() const { return anchors_; }

 private:
  struct PointKinematics {
    Eigen::Vector3d position_ned;
    Eigen::Vector3d velocity_ned;
  };
  PointKinematics point(std::span<const double> x, const Eigen::Matrix3d& r, std::size_t i) const;
  double normal_force(const PointKinematics& k) const;
  double friction_limit(double normal, double sliding_speed) const;

  GroundContactOptions options_;
  std::vector<Eigen::Vector2d> anchors_;
};

}  // namespace vdt::dynamics
