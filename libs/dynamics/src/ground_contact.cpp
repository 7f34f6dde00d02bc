#include "vdt/dynamics/ground_contact.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "vdt/dynamics/errors.hpp"
#include "vdt/dynamics/quaternion.hpp"
#include "vdt/dynamics/rigid_body.hpp"

namespace vdt::dynamics {
namespace {

void require_state(std::size_t n) {
  require(n >= static_cast<std::size_t>(rb::kSize), "GroundContact", "state size", static_cast<double>(n),
          "state arrays need at least 13 elements");
}

}  // namespace

GroundContactOptions uniform_skid_contact(std::vector<Eigen::Vector3d> points_body, double mass,
                                          double static_deflection, double mu_static, double mu_kinetic) {
  require(!points_body.empty(), "uniform_skid_contact", "number of points", 0.0, "need at least one point");
  require(std::isfinite(mass) && mass > 0.0, "uniform_skid_contact", "mass [kg]", mass,
          "must be finite and > 0");
  require(std::isfinite(static_deflection) && static_deflection > 0.0, "uniform_skid_contact",
          "static_deflection [m]", static_deflection, "must be finite and > 0");
  const double n = static_cast<double>(points_body.size());
  GroundContactOptions o;
  o.points_body = std::move(points_body);
  o.stiffness = mass * kStandardGravity / (n * static_deflection);
  o.damping = 2.0 * std::sqrt(o.stiffness * mass / n);
  o.damping_depth = static_deflection;
  o.tangential_stiffness = o.stiffness;
  o.tangential_damping = o.damping;
  o.mu_static = mu_static;
  o.mu_kinetic = mu_kinetic;
  return o;
}

GroundContact::GroundContact(GroundContactOptions options) : options_(std::move(options)) {
  constexpr const char* kWhere = "GroundContact";
  const auto& o = options_;
  require(!o.points_body.empty(), kWhere, "number of points", 0.0, "need at least one contact point");
  for (std::size_t i = 0; i < o.points_body.size(); ++i)
    require(o.points_body[i].allFinite(), kWhere, ("points_body[" + std::to_string(i) + "] norm [m]").c_str(),
            o.points_body[i].norm(), "must be finite");
  require(std::isfinite(o.ground_z_ned), kWhere, "ground_z_ned [m]", o.ground_z_ned, "must be finite");
  require(std::isfinite(o.stiffness) && o.stiffness > 0.0, kWhere, "stiffness [N/m]", o.stiffness,
          "must be > 0");
  require(std::isfinite(o.damping) && o.damping >= 0.0, kWhere, "damping [N s/m]", o.damping, "must be >= 0");
  require(std::isfinite(o.damping_depth) && o.damping_depth > 0.0, kWhere, "damping_depth [m]",
          o.damping_depth, "must be > 0");
  require(std::isfinite(o.tangential_stiffness) && o.tangential_stiffness > 0.0, kWhere,
          "tangential_stiffness [N/m]", o.tangential_stiffness, "must be > 0");
  require(std::isfinite(o.tangential_damping) && o.tangential_damping >= 0.0, kWhere,
          "tangential_damping [N s/m]", o.tangential_damping, "must be >= 0");
  require(std::isfinite(o.mu_kinetic) && o.mu_kinetic >= 0.0, kWhere, "mu_kinetic", o.mu_kinetic,
          "must be >= 0");
  require(std::isfinite(o.mu_static) && o.mu_static >= o.mu_kinetic, kWhere, "mu_static", o.mu_static,
          "must be >= mu_kinetic");
  require(std::isfinite(o.stribeck_velocity) && o.stribeck_velocity > 0.0, kWhere, "stribeck_velocity [m/s]",
          o.stribeck_velocity, "must be > 0");
  anchors_.assign(o.points_body.size(), Eigen::Vector2d::Zero());
}

GroundContact::PointKinematics GroundContact::point(std::span<const double> x, const Eigen::Matrix3d& r,
                                                    std::size_t i) const {
  const Eigen::Map<const Eigen::Vector3d> pos(&x[rb::kPosition]);
  const Eigen::Map<const Eigen::Vector3d> vel(&x[rb::kVelocity]);
  const Eigen::Map<const Eigen::Vector3d> rate(&x[rb::kRate]);
  const Eigen::Vector3d& arm = options_.points_body[i];
  return {pos + r * arm, r * (vel + rate.cross(arm))};
}

double GroundContact::normal_force(const PointKinematics& k) const {
  const double depth = k.position_ned.z() - options_.ground_z_ned;
  if (depth <= 0.0) return 0.0;
  const double damper = options_.damping * std::min(1.0, depth / options_.damping_depth);
  return std::max(0.0, options_.stiffness * depth + damper * k.velocity_ned.z());
}

double GroundContact::friction_limit(double normal, double sliding_speed) const {
  const double s = sliding_speed / options_.stribeck_velocity;
  const double mu = options_.mu_kinetic + (options_.mu_static - options_.mu_kinetic) * std::exp(-s * s);
  return mu * normal;
}

ContactLoads GroundContact::loads(std::span<const double> x) const {
  require_state(x.size());
  return loads(x, body_to_ned(&x[rb::kQuaternion]));
}

ContactLoads GroundContact::loads(std::span<const double> x, const Eigen::Matrix3d& r) const {
  require_state(x.size());
  ContactLoads out;
  for (std::size_t i = 0; i < options_.points_body.size(); ++i) {
    const PointKinematics k = point(x, r, i);
    const double normal = normal_force(k);
    if (normal <= 0.0) continue;
    const Eigen::Vector2d v_t = k.velocity_ned.head<2>();
    Eigen::Vector2d f_t = -(options_.tangential_stiffness * (k.position_ned.head<2>() - anchors_[i]) +
                            options_.tangential_damping * v_t);
    const double limit = friction_limit(normal, v_t.norm());
    const double magnitude = f_t.norm();
    if (magnitude > limit) f_t *= limit / magnitude;
    const Eigen::Vector3d f_body = r.transpose() * Eigen::Vector3d(f_t.x(), f_t.y(), -normal);
    out.force_body += f_body;
    out.moment_body += options_.points_body[i].cross(f_body);
    out.normal_force += normal;
    ++out.points_in_contact;
  }
  return out;
}

int GroundContact::update_anchors(std::span<const double> x) {
  require_state(x.size());
  const Eigen::Matrix3d r = body_to_ned(&x[rb::kQuaternion]);
  int slipped = 0;
  for (std::size_t i = 0; i < options_.points_body.size(); ++i) {
    const PointKinematics k = point(x, r, i);
    const Eigen::Vector2d p = k.position_ned.head<2>();
    const double normal = normal_force(k);
    if (normal <= 0.0) {
      anchors_[i] = p;
      continue;
    }
    const Eigen::Vector2d stretch = p - anchors_[i];
    const double limit = friction_limit(normal, k.velocity_ned.head<2>().norm());
    const double spring = options_.tangential_stiffness * stretch.norm();
    if (spring > limit) {
      anchors_[i] = p - stretch * (limit / spring);
      ++slipped;
    }
  }
  return slipped;
}

void GroundContact::reset_anchors(std::span<const double> x) {
  require_state(x.size());
  const Eigen::Matrix3d r = body_to_ned(&x[rb::kQuaternion]);
  for (std::size_t i = 0; i < options_.points_body.size(); ++i)
    anchors_[i] = point(x, r, i).position_ned.head<2>();
}

}  // namespace vdt::dynamics
