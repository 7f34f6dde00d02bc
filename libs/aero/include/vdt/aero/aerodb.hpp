#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "vdt/aero/schema.hpp"
#include "vdt/aero/table.hpp"

namespace vdt::aero {

// Reference geometry that makes the coefficients dimensional. The moment reference point is given in body FRD
// axes relative to the vehicle body origin (for the KP-2: the design centre of gravity).
struct ReferenceGeometry {
  double area_m2 = 0.0;
  double span_m = 0.0;
  double chord_m = 0.0;
  Eigen::Vector3d moment_reference_point_m = Eigen::Vector3d::Zero();
};

struct DatabaseInfo {
  std::string id;          // e.g. "kp2"
  std::string version;     // version of the data, independent of the file-format version
  std::string provenance;  // how the data were made, free text
};

// An immutable, validated aerodynamic database and its coefficient buildup (docs/AERODB.md):
//   C_i = C_i0(alpha, beta, M) + C_iq(alpha, M) q_hat + sum_s dC_is(alpha, M, delta_s)        i = L, D, m
//   C_i = C_i0(alpha, beta, M) + C_ip(alpha, M) p_hat + C_ir(alpha, M) r_hat + sum_s dC_is(...) i = Y, l, n
// Lookups never allocate: each distinct (variable, breakpoints) axis is located once per query and shared.
class AeroDb {
 public:
  // The limit on distinct axes keeps the per-query scratch on the stack; real databases use a handful.
  static constexpr std::size_t kMaxDistinctAxes = 32;

  // Checks the schema (known names, no duplicates, every required table, allowed axes) and the geometry;
  // throws AeroDbError naming the table and the defect.
  AeroDb(DatabaseInfo info, ReferenceGeometry reference, std::vector<Table> tables);

  const DatabaseInfo& info() const noexcept { return info_; }
  const ReferenceGeometry& reference() const noexcept { return reference_; }
  // In canonical order: by coefficient (CL, CD, Cm, CY, Cl, Cn), then by term (0, q, p, r, de, da, dr).
  std::span<const Table> tables() const noexcept { return tables_; }
  const Table* find(TableId id) const noexcept;

  Coefficients evaluate(const AeroQuery& query) const noexcept;

 private:
  struct DistinctAxis {
    Variable variable;
    std::uint16_t table;  // a table holding these breakpoints (for their storage)
    std::uint8_t axis;
  };
  struct Entry {
    TableId id;
    std::array<std::uint8_t, kMaxTableRank> axis_ids{};  // indices into distinct_axes_
  };

  DatabaseInfo info_;
  ReferenceGeometry reference_;
  std::vector<Table> tables_;
  std::vector<Entry> entries_;
  std::vector<DistinctAxis> distinct_axes_;
};

}  // namespace vdt::aero
