#pragma once
// Small geometric helpers shared by the controller stages (PX4 ControlMath equivalents).
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vdt::control {

// v0 + s v1 with the largest s in [0, 1] such that the norm stays <= max; if v0 alone exceeds max, v0
// scaled to max. Gives the position correction priority over the feed-forward.
Eigen::Vector2d constrain_xy(const Eigen::Vector2d& v0, const Eigen::Vector2d& v1, double max);

// Rotates the unit vector body_z toward reference so that the angle between them is at most tilt_max.
Eigen::Vector3d limit_tilt(const Eigen::Vector3d& body_z, const Eigen::Vector3d& reference, double tilt_max);

// Attitude whose body z axis is body_z (unit, NED) and whose heading is yaw.
Eigen::Quaterniond bodyz_to_attitude(const Eigen::Vector3d& body_z, double yaw);

double wrap_pi(double angle);

// First-order low-pass for a derivative term (bilinear-free: alpha = dt / (dt + 1 / (2 pi fc))).
double lowpass_alpha(double dt, double cutoff_hz);

}  // namespace vdt::control
