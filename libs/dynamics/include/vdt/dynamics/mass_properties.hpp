#pragma once

#include <Eigen/Core>

namespace vdt::dynamics {

// How a product of inertia is quoted. Flight-mechanics texts (Etkin, Stevens & Lewis) and the seed
// paper quote Ixz as the integral of x z dm; the inertia-tensor element is then -Ixz. The seed's
// printed q-dot line only matches Euler's equation under that reading (tests prove this), so the
// KP-2 value Ixz = -0.1564 kg m^2 is the integral and the tensor element is +0.1564 kg m^2.
enum class ProductConvention {
  kIntegral,       // Ixy = ∫xy dm etc.; tensor off-diagonal = -value
  kTensorElement,  // value is the tensor off-diagonal element itself
};

struct InertiaInput {
  double ixx = 0.0;
  double iyy = 0.0;
  double izz = 0.0;
  double ixy = 0.0;
  double ixz = 0.0;
  double iyz = 0.0;
  ProductConvention convention = ProductConvention::kIntegral;
};

// Mass and inertia tensor about the centre of gravity, in FRD body axes.
class MassProperties {
 public:
  // Rejects a non-positive mass, a tensor that is not positive definite or violates the triangle
  // inequalities of the principal moments (throws InvalidParameter).
  MassProperties(double mass, const InertiaInput& inertia);

  double mass() const { return mass_; }
  const Eigen::Matrix3d& inertia() const { return inertia_; }
  const Eigen::Matrix3d& inertia_inverse() const { return inertia_inverse_; }

  // ∫xz dm (the flight-mechanics "Ixz"), whatever convention the input used.
  double ixz_integral() const { return -inertia_(0, 2); }

 private:
  double mass_;
  Eigen::Matrix3d inertia_;
  Eigen::Matrix3d inertia_inverse_;
};

// KP-2 figures from the seed paper's Table (MTOW 11.828 kg, Ixx 0.7816, Iyy 2.073, Izz 1.423,
// Ixz -0.1564 as ∫xz dm, Ixy = Iyz = 0).
MassProperties kp2_mass_properties();

}  // namespace vdt::dynamics
