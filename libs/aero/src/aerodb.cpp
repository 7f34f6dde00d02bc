#include "vdt/aero/aerodb.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "vdt/aero/error.hpp"

namespace vdt::aero {
namespace {

int order(TableId id) noexcept {
  return static_cast<int>(id.coefficient) * kTermCount + static_cast<int>(id.term);
}

void validate_reference(const ReferenceGeometry& ref) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(ref.area_m2)) throw AeroDbError("", "", "reference area must be a positive finite number");
  if (!positive(ref.span_m)) throw AeroDbError("", "", "reference span must be a positive finite number");
  if (!positive(ref.chord_m)) throw AeroDbError("", "", "reference chord must be a positive finite number");
  if (!ref.moment_reference_point_m.allFinite()) {
    throw AeroDbError("", "", "moment reference point must be finite");
  }
}

double query_value(const AeroQuery& q, Variable v) noexcept {
  switch (v) {
    case Variable::kAlpha:
      return q.alpha;
    case Variable::kBeta:
      return q.beta;
    case Variable::kMach:
      return q.mach;
    case Variable::kDeltaE:
      return q.delta_e;
    case Variable::kDeltaA:
      return q.delta_a;
    case Variable::kDeltaR:
      break;
  }
  return q.delta_r;
}

double term_factor(const AeroQuery& q, Term t) noexcept {
  switch (t) {
    case Term::kPitchRate:
      return q.q_hat;
    case Term::kRollRate:
      return q.p_hat;
    case Term::kYawRate:
      return q.r_hat;
    default:
      return 1.0;
  }
}

}  // namespace

AeroDb::AeroDb(DatabaseInfo info, ReferenceGeometry reference, std::vector<Table> tables)
    : info_(std::move(info)), reference_(std::move(reference)), tables_(std::move(tables)) {
  if (info_.id.empty()) throw AeroDbError("", "", "database id must not be empty");
  if (info_.version.empty()) throw AeroDbError("", "", "database version must not be empty");
  validate_reference(reference_);

  std::vector<std::pair<TableId, std::size_t>> ids;
  for (std::size_t i = 0; i < tables_.size(); ++i) {
    const auto id = parse_table_name(tables_[i].name());
    if (!id) {
      throw AeroDbError(
          "", tables_[i].name(),
          "unknown table name (expected <coefficient>_<term>, coefficient one of CL CD Cm CY Cl Cn, "
          "term one of 0 q p r de da dr)");
    }
    if (!term_allowed(*id)) {
      throw AeroDbError("", tables_[i].name(),
                        "term '" + std::string(name(id->term)) + "' is not part of the buildup of " +
                            std::string(name(id->coefficient)));
    }
    bool has_delta = false;
    for (const auto& axis : tables_[i].axes()) {
      if (!axis_allowed(id->term, axis.kind)) {
        throw AeroDbError("", tables_[i].name(),
                          "axis '" + std::string(name(axis.kind)) + "' is not allowed for term '" +
                              std::string(name(id->term)) + "'");
      }
      has_delta = has_delta || axis.kind == AxisKind::kDelta;
    }
    if (is_control(id->term) && !has_delta) {
      throw AeroDbError("", tables_[i].name(), "a control table needs a 'delta' axis");
    }
    ids.emplace_back(*id, i);
  }
  std::sort(ids.begin(), ids.end(),
            [](const auto& a, const auto& b) { return order(a.first) < order(b.first); });
  for (std::size_t k = 1; k < ids.size(); ++k) {
    if (ids[k].first == ids[k - 1].first)
      throw AeroDbError("", table_name(ids[k].first), "table appears twice");
  }
  for (int c = 0; c < kCoefficientCount; ++c) {
    for (int t = 0; t < kTermCount; ++t) {
      const TableId id{static_cast<Coefficient>(c), static_cast<Term>(t)};
      if (!term_required(id)) continue;
      const bool present = std::any_of(ids.begin(), ids.end(), [&](const auto& p) { return p.first == id; });
      if (!present) throw AeroDbError("", table_name(id), "missing required coefficient table");
    }
  }

  std::vector<Table> sorted;
  sorted.reserve(tables_.size());
  for (const auto& [id, i] : ids) sorted.push_back(std::move(tables_[i]));
  tables_ = std::move(sorted);

  entries_.reserve(tables_.size());
  for (std::size_t i = 0; i < tables_.size(); ++i) {
    Entry entry{ids[i].first, {}};
    const auto& axes = tables_[i].axes();
    for (std::size_t d = 0; d < axes.size(); ++d) {
      const Variable variable = bound_variable(entry.id.term, axes[d].kind);
      auto same = [&](const DistinctAxis& a) {
        return a.variable == variable && tables_[a.table].axis(a.axis).breakpoints == axes[d].breakpoints;
      };
      auto found = std::find_if(distinct_axes_.begin(), distinct_axes_.end(), same);
      if (found == distinct_axes_.end()) {
        if (distinct_axes_.size() == kMaxDistinctAxes) {
          throw AeroDbError(
              "", tables_[i].name(),
              "more than " + std::to_string(kMaxDistinctAxes) +
                  " distinct breakpoint sets in one database; share breakpoints between tables");
        }
        distinct_axes_.push_back({variable, static_cast<std::uint16_t>(i), static_cast<std::uint8_t>(d)});
        found = distinct_axes_.end() - 1;
      }
      entry.axis_ids[d] = static_cast<std::uint8_t>(found - distinct_axes_.begin());
    }
    entries_.push_back(entry);
  }
}

const Table* AeroDb::find(TableId id) const noexcept {
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    if (entries_[i].id == id) return &tables_[i];
  }
  return nullptr;
}

Coefficients AeroDb::evaluate(const AeroQuery& query) const noexcept {
  QueryFlags flags;
  std::array<AxisLocation, kMaxDistinctAxes> located;  // only the first distinct_axes_.size() are used
  for (std::size_t a = 0; a < distinct_axes_.size(); ++a) {
    const auto& axis = distinct_axes_[a];
    located[a] = locate(tables_[axis.table].axes()[axis.axis].breakpoints, query_value(query, axis.variable));
    if (located[a].clamped) flags.set_clamped(axis.variable);
    if (located[a].non_finite) flags.set_non_finite();
  }
  if (!std::isfinite(query.p_hat) || !std::isfinite(query.q_hat) || !std::isfinite(query.r_hat)) {
    flags.set_non_finite();
  }
  // Accumulate in registers, not through the result struct.
  std::array<double, kCoefficientCount> sum{};
  std::array<AxisLocation, kMaxTableRank> locations;
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    const Entry& entry = entries_[i];
    const double factor = term_factor(query, entry.id.term);
    // A rate term at zero rate (hover, straight flight) adds exactly zero: the data are finite.
    if (factor == 0.0) continue;
    const Table& table = tables_[i];
    const std::size_t rank = table.rank();
    for (std::size_t d = 0; d < rank; ++d) locations[d] = located[entry.axis_ids[d]];
    const double value = table.evaluate_located(std::span(locations.data(), rank));
    sum[static_cast<std::size_t>(entry.id.coefficient)] += value * factor;
  }
  Coefficients out;
  for (int c = 0; c < kCoefficientCount; ++c)
    out[static_cast<Coefficient>(c)] = sum[static_cast<std::size_t>(c)];
  out.flags = flags;
  return out;
}

}  // namespace vdt::aero
