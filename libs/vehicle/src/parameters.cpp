#include "vdt/vehicle/parameters.hpp"

#include <cmath>
#include <string>

#include "vdt/vehicle/errors.hpp"

namespace vdt::vehicle {
namespace {

void require_positive(const std::string& name, double v) {
  if (!(std::isfinite(v) && v > 0.0))
    throw VehicleParameterError(name, std::to_string(v), "must be positive and finite");
}

void require_finite(const std::string& name, const Eigen::Vector3d& v) {
  if (!v.allFinite()) {
    throw VehicleParameterError(
        name, "[" + std::to_string(v.x()) + ", " + std::to_string(v.y()) + ", " + std::to_string(v.z()) + "]",
        "must be finite");
  }
}

}  // namespace

void Kp2Parameters::validate() const {
  require_positive("mass_kg", mass_kg);
  require_finite("cg_offset_m", cg_offset_m);
  // A CG outside the airframe is a typo, not a loading case (the fuselage is 1.4 m long).
  if (cg_offset_m.norm() > 0.5) {
    throw VehicleParameterError("cg_offset_m", std::to_string(cg_offset_m.norm()) + " m from the design CG",
                                "must lie within 0.5 m of the design CG");
  }
  require_positive("aero_scale.lift", aero_scale.lift);
  require_positive("aero_scale.drag", aero_scale.drag);
  require_positive("aero_scale.side_force", aero_scale.side_force);
  require_positive("aero_scale.roll", aero_scale.roll);
  require_positive("aero_scale.pitch", aero_scale.pitch);
  require_positive("aero_scale.yaw", aero_scale.yaw);
  if (gear.points_m.size() < 3) {
    throw VehicleParameterError("gear.points_m", std::to_string(gear.points_m.size()) + " points",
                                "at least three contact points are needed to stand");
  }
  for (std::size_t i = 0; i < gear.points_m.size(); ++i) {
    require_finite("gear.points_m[" + std::to_string(i) + "]", gear.points_m[i]);
  }
  require_positive("gear.static_deflection_m", gear.static_deflection_m);
  require_positive("gear.mu_static", gear.mu_static);
  require_positive("gear.mu_kinetic", gear.mu_kinetic);
  if (gear.mu_kinetic > gear.mu_static) {
    throw VehicleParameterError("gear.mu_kinetic", std::to_string(gear.mu_kinetic),
                                "must not exceed gear.mu_static");
  }
  propulsion.validate();
  surfaces.validate();
}

}  // namespace vdt::vehicle
