#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "vdt/aero/aerodb.hpp"
#include "vdt/aero/gen/kp2_model.hpp"
#include "vdt/aero/table.hpp"

namespace vdt::aero::gen {

// Version of the generated data: bump it whenever the model, its parameters or the grid change.
inline constexpr std::string_view kKp2DatabaseVersion = "1.0.0";

// Breakpoints in radians (Mach dimensionless). Angles are built on whole degrees and mirrored, so the grids
// are exactly symmetric about zero: the generator relies on that to make CY, Cl, Cn exactly odd in beta.
struct Kp2Grid {
  std::vector<double> alpha;  // full circle: hover, transition and backward flight all have large angles
  std::vector<double> beta;   // [-90, 90] deg, the whole range of asin(v/V)
  std::vector<double> mach;
  std::vector<double> delta;  // same for the three control terms
};

Kp2Grid default_kp2_grid();

// Tabulates the model on the grid. Base tables: (alpha, beta, mach); rate tables: (alpha, mach);
// control tables: (alpha, mach, delta).
AeroDb build_kp2_aerodb(const Kp2Model& model, const Kp2Grid& grid, Interpolation interpolation,
                        const std::string& provenance);

}  // namespace vdt::aero::gen
