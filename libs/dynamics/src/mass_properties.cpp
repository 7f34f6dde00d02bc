#include "vdt/dynamics/mass_properties.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "vdt/dynamics/errors.hpp"

namespace vdt::dynamics {

MassProperties::MassProperties(double mass, const InertiaInput& in) : mass_(mass) {
  constexpr const char* kWhere = "MassProperties";
  require(std::isfinite(mass) && mass > 0.0, kWhere, "mass [kg]", mass, "must be finite and > 0");
  require(std::isfinite(in.ixx) && in.ixx > 0.0, kWhere, "Ixx [kg m^2]", in.ixx, "must be finite and > 0");
  require(std::isfinite(in.iyy) && in.iyy > 0.0, kWhere, "Iyy [kg m^2]", in.iyy, "must be finite and > 0");
  require(std::isfinite(in.izz) && in.izz > 0.0, kWhere, "Izz [kg m^2]", in.izz, "must be finite and > 0");
  require(std::isfinite(in.ixy), kWhere, "Ixy [kg m^2]", in.ixy, "must be finite");
  require(std::isfinite(in.ixz), kWhere, "Ixz [kg m^2]", in.ixz, "must be finite");
  require(std::isfinite(in.iyz), kWhere, "Iyz [kg m^2]", in.iyz, "must be finite");

  const double sign = in.convention == ProductConvention::kIntegral ? -1.0 : 1.0;
  inertia_ << in.ixx, sign * in.ixy, sign * in.ixz,  //
      sign * in.ixy, in.iyy, sign * in.iyz,          //
      sign * in.ixz, sign * in.iyz, in.izz;

  // A physical body has principal moments obeying I1 + I2 >= I3; a small slack absorbs rounding in
  // quoted figures.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(inertia_);
  const Eigen::Vector3d principal = eig.eigenvalues();
  require(principal.minCoeff() > 0.0, kWhere, "smallest principal moment [kg m^2]", principal.minCoeff(),
          "inertia tensor must be positive definite");
  const double slack = 1e-9 * principal.sum();
  require(principal(0) + principal(1) + slack >= principal(2), kWhere, "largest principal moment [kg m^2]",
          principal(2), "violates the triangle inequality I1 + I2 >= I3");
  inertia_inverse_ = inertia_.inverse();
}

MassProperties kp2_mass_properties() {
  InertiaInput in;
  in.ixx = 0.7816;
  in.iyy = 2.073;
  in.izz = 1.423;
  in.ixz = -0.1564;
  in.convention = ProductConvention::kIntegral;
  return MassProperties(11.828, in);
}

}  // namespace vdt::dynamics
