#include "aero_test_db.hpp"

namespace vdt::aero::test {
namespace {

double query_for(const AeroQuery& q, Term term, AxisKind kind) {
  switch (bound_variable(term, kind)) {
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

}  // namespace

AffineSpec affine_spec(TableId id) {
  const int n = static_cast<int>(id.coefficient) * kTermCount + static_cast<int>(id.term);
  AffineSpec s;
  s.offset = 0.01 * (n + 1);
  for (int k = 0; k < kAxisKindCount; ++k) s.slope[static_cast<std::size_t>(k)] = 0.1 * (k + 1) + 0.003 * n;
  return s;
}

std::vector<TableAxis> test_axes(Term term) {
  const TableAxis alpha{AxisKind::kAlpha, {-0.5, -0.2, 0.0, 0.1, 0.4}};
  const TableAxis beta{AxisKind::kBeta, {-0.3, 0.0, 0.3}};
  const TableAxis mach{AxisKind::kMach, {0.0, 0.2}};
  const TableAxis delta{AxisKind::kDelta, {-0.4, 0.0, 0.2, 0.4}};
  if (term == Term::kBase) return {alpha, beta, mach};
  if (is_control(term)) return {alpha, mach, delta};
  return {alpha, mach};
}

Table make_affine_table(TableId id, Interpolation interpolation) {
  const auto axes = test_axes(id.term);
  const AffineSpec spec = affine_spec(id);
  std::size_t total = 1;
  for (const auto& a : axes) total *= a.breakpoints.size();
  std::vector<double> data(total);
  for (std::size_t flat = 0; flat < total; ++flat) {
    std::size_t rest = flat;
    double value = spec.offset;
    for (std::size_t d = axes.size(); d-- > 0;) {
      const std::size_t n = axes[d].breakpoints.size();
      value += spec.slope[static_cast<std::size_t>(axes[d].kind)] * axes[d].breakpoints[rest % n];
      rest /= n;
    }
    data[flat] = value;
  }
  return Table(table_name(id), axes, std::move(data), interpolation);
}

std::vector<Table> all_required_tables(Interpolation interpolation) {
  std::vector<Table> tables;
  for (int c = 0; c < kCoefficientCount; ++c) {
    for (int t = 0; t < kTermCount; ++t) {
      const TableId id{static_cast<Coefficient>(c), static_cast<Term>(t)};
      if (term_required(id)) tables.push_back(make_affine_table(id, interpolation));
    }
  }
  return tables;
}

ReferenceGeometry test_reference() {
  ReferenceGeometry ref;
  ref.area_m2 = 0.8544;
  ref.span_m = 2.0;
  ref.chord_m = 0.2995;
  ref.moment_reference_point_m = Eigen::Vector3d(0.05, 0.0, -0.10);
  return ref;
}

AeroDb make_test_db(Interpolation interpolation) {
  return AeroDb({"test", "0.1", "affine tables for unit tests\nsecond line, UTF-8: \xc2\xb0"},
                test_reference(), all_required_tables(interpolation));
}

Coefficients expected_buildup(const AeroQuery& q) {
  Coefficients out;
  for (int c = 0; c < kCoefficientCount; ++c) {
    for (int t = 0; t < kTermCount; ++t) {
      const TableId id{static_cast<Coefficient>(c), static_cast<Term>(t)};
      if (!term_required(id)) continue;
      const AffineSpec spec = affine_spec(id);
      double value = spec.offset;
      for (const auto& axis : test_axes(id.term)) {
        value += spec.slope[static_cast<std::size_t>(axis.kind)] * query_for(q, id.term, axis.kind);
      }
      double factor = 1.0;
      if (id.term == Term::kPitchRate) factor = q.q_hat;
      if (id.term == Term::kRollRate) factor = q.p_hat;
      if (id.term == Term::kYawRate) factor = q.r_hat;
      out[id.coefficient] += value * factor;
    }
  }
  return out;
}

}  // namespace vdt::aero::test
