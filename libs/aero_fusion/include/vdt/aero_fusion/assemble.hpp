// Writes fused models into the tables of a base AeroDB. Inside the fusion domain a table point takes the fused
// value; over the blend band outside it the value moves linearly to the base's; beyond, the base's stays.
//   base term:    C(alpha, beta, M) = f(alpha, |beta|) (even in beta) or sign(beta) (f(alpha, |beta|) - f(alpha, 0))
//                 (odd: antisymmetric and continuous at beta = 0), plus the base's Mach increment from M_ref;
//   rate term:    C_x(alpha, M) = f(alpha) plus the base's Mach increment;
//   control term: dC(delta, alpha, ...) = base(delta, alpha, ...) f(alpha) / s_base(alpha, ...), the base's
//                 shape in the deflection scaled to the fused slope (s_base: the base's secant slope at the
//                 probes' deflection); linear in delta where the base has no slope.
// The variance beside each point is the kriging MSE inside the domain (scaled like the value), the model's
// prior variance beyond the band, and their blend in it.
#pragma once

#include <map>
#include <vector>

#include "vdt/aero/aerodb.hpp"
#include "vdt/aero_fusion/fused_model.hpp"
#include "vdt/aero_fusion/spec.hpp"

namespace vdt::aero_fusion {

struct AssembleOptions {
  FusionDomain domain;
  double mach_reference = 0.0;                      // Mach number of the training data
  std::map<aero::Term, double> probe_deflection_rad;  // per control term: the deflection of its probes
};

// Weight of the fused value at (alpha, |beta|): 1 inside the domain, 0 beyond the blend band.
double fusion_weight(const FusionDomain& domain, double alpha, double abs_beta) noexcept;

aero::AeroDb assemble(const aero::AeroDb& base, const std::vector<FusedModel>& models, aero::DatabaseInfo info,
                      const AssembleOptions& options);

}  // namespace vdt::aero_fusion
