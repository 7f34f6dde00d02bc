#pragma once

#include <array>
#include <vector>

#include "vdt/aero/aerodb.hpp"
#include "vdt/aero/schema.hpp"
#include "vdt/aero/table.hpp"

// A small complete database whose every table is an affine function of its axes, so multilinear and PCHIP
// interpolation reproduce it exactly and the buildup can be checked against a direct evaluation.
namespace vdt::aero::test {

struct AffineSpec {
  double offset = 0.0;
  std::array<double, kAxisKindCount> slope{};  // per axis kind
};

AffineSpec affine_spec(TableId id);
std::vector<TableAxis> test_axes(Term term);
Table make_affine_table(TableId id, Interpolation interpolation = Interpolation::kLinear);
std::vector<Table> all_required_tables(Interpolation interpolation = Interpolation::kLinear);
ReferenceGeometry test_reference();
AeroDb make_test_db(Interpolation interpolation = Interpolation::kLinear);

// The buildup evaluated directly from the affine specs (no tables), for queries inside the breakpoints.
Coefficients expected_buildup(const AeroQuery& q);

}  // namespace vdt::aero::test
