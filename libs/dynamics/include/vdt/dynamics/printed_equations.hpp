#pragma once

#include <Eigen/Core>

namespace vdt::dynamics::printed {

// The seed paper's equation eq_VDT_Vehicle_Dynamics_Final_Model, transcribed term by term as
// printed, errors included. It exists only so tests and docs/DYNAMICS.md can show where it departs
// from Euler's equation; the simulator uses RigidBody::derivative.
//
// ixz is the paper's Ixz (the integral ∫xz dm, -0.1564 for the KP-2). Force is the body force
// without gravity, moment is (L, M, N) about the CG, phi/theta are roll/pitch [rad].
struct Inputs {
  double mass = 0.0;
  double g = 0.0;
  double ixx = 0.0, iyy = 0.0, izz = 0.0, ixz = 0.0;
  Eigen::Vector3d velocity_body = Eigen::Vector3d::Zero();  // u, v, w
  Eigen::Vector3d rate_body = Eigen::Vector3d::Zero();      // p, q, r
  double phi = 0.0, theta = 0.0;
  Eigen::Vector3d force_body = Eigen::Vector3d::Zero();   // Fx, Fy, Fz
  Eigen::Vector3d moment_body = Eigen::Vector3d::Zero();  // L, M, N
};

struct Rates {
  Eigen::Vector3d velocity_dot;  // u_dot, v_dot, w_dot
  Eigen::Vector3d rate_dot;      // p_dot, q_dot, r_dot
};

Rates seed_equations(const Inputs& in);

}  // namespace vdt::dynamics::printed
