#include "vdt/aero_fusion/assemble.hpp"

#include <algorithm>
#include <cmath>

#include "vdt/aero_fusion/training_data.hpp"

namespace vdt::aero_fusion {
namespace {

using aero::AxisKind;

// Coordinates of every point of a table, row-major (last axis fastest), as the data are stored.
class PointWalk {
 public:
  explicit PointWalk(const aero::Table& t) : table_(t), index_(t.rank(), 0), coords_(t.rank()) { load(); }
  const std::vector<double>& coords() const { return coords_; }
  double coordinate(AxisKind kind, double fallback) const {
    for (std::size_t d = 0; d < table_.rank(); ++d)
      if (table_.axis(d).kind == kind) return coords_[d];
    return fallback;
  }
  std::vector<double> with(AxisKind kind, double value) const {
    std::vector<double> c = coords_;
    for (std::size_t d = 0; d < table_.rank(); ++d)
      if (table_.axis(d).kind == kind) c[d] = value;
    return c;
  }
  void next() {
    for (std::size_t d = table_.rank(); d-- > 0;) {
      if (++index_[d] < table_.axis(d).breakpoints.size()) break;
      index_[d] = 0;
    }
    load();
  }

 private:
  void load() {
    for (std::size_t d = 0; d < table_.rank(); ++d) coords_[d] = table_.axis(d).breakpoints[index_[d]];
  }
  const aero::Table& table_;
  std::vector<std::size_t> index_;
  std::vector<double> coords_;
};

double evaluate(const aero::Table& t, const std::vector<double>& coords) { return t.evaluate(coords).value; }

const FusedModel* model_for(const std::vector<FusedModel>& models, aero::TableId id) {
  for (const auto& m : models)
    if (m.table() == id) return &m;
  return nullptr;
}

aero::Table fuse_table(const aero::Table& base, const FusedModel& model, const AssembleOptions& o) {
  const aero::TableId id = model.table();
  const bool odd = is_odd_in_beta(id.coefficient);
  const double prior = model.process_variance();
  std::vector<double> data(base.data().size()), variance(base.data().size());
  PointWalk walk(base);
  for (std::size_t i = 0; i < data.size(); ++i, walk.next()) {
    const double alpha = walk.coordinate(AxisKind::kAlpha, 0.0);
    const double beta = walk.coordinate(AxisKind::kBeta, 0.0);
    const double base_value = base.data()[i];
    const double w = fusion_weight(o.domain, alpha, id.term == aero::Term::kBase ? std::abs(beta) : 0.0);
    if (w == 0.0) {
      data[i] = base_value;
      variance[i] = prior;
      continue;
    }
    // The base's change with Mach from the training data's Mach number, kept on top of the fused value.
    const double mach_increment = base_value - evaluate(base, walk.with(AxisKind::kMach, o.mach_reference));
    double fused = 0.0, mse = 0.0;
    if (id.term == aero::Term::kBase) {
      const auto p = model.predict(Eigen::Vector2d(alpha, std::abs(beta)));
      if (odd) {
        const double sign = beta > 0.0 ? 1.0 : (beta < 0.0 ? -1.0 : 0.0);
        const auto p0 = model.predict(Eigen::Vector2d(alpha, 0.0));
        fused = sign * (p.value - p0.value) + mach_increment;
        mse = sign == 0.0 ? 0.0 : p.mse;
      } else {
        fused = p.value + mach_increment;
        mse = p.mse;
      }
    } else if (aero::is_control(id.term)) {
      const auto p = model.predict(Eigen::VectorXd::Constant(1, alpha));
      const double delta = walk.coordinate(AxisKind::kDelta, 0.0);
      const auto probe = o.probe_deflection_rad.find(id.term);
      const double dp = probe == o.probe_deflection_rad.end() ? 0.0 : probe->second;
      const double base_slope = dp != 0.0 ? evaluate(base, walk.with(AxisKind::kDelta, dp)) / dp : 0.0;
      if (std::abs(base_slope) > 1e-6) {
        const double shape = base_value / base_slope;  // an effective deflection: delta where the base is linear
        fused = shape * p.value;
        mse = shape * shape * p.mse;
      } else {
        fused = delta * p.value;
        mse = delta * delta * p.mse;
      }
    } else {
      const auto p = model.predict(Eigen::VectorXd::Constant(1, alpha));
      fused = p.value + mach_increment;
      mse = p.mse;
    }
    data[i] = w * fused + (1.0 - w) * base_value;
    variance[i] = std::max(0.0, w * mse + (1.0 - w) * prior);
  }
  std::vector<aero::TableAxis> axes = base.axes();
  return aero::Table(base.name(), std::move(axes), std::move(data), base.interpolation(), std::move(variance));
}

}  // namespace

double fusion_weight(const FusionDomain& d, double alpha, double abs_beta) noexcept {
  const double outside =
      std::max({d.alpha_min_rad - alpha, alpha - d.alpha_max_rad, abs_beta - d.beta_max_rad, 0.0});
  if (outside == 0.0) return 1.0;
  if (d.blend_rad <= 0.0) return 0.0;
  return std::max(0.0, 1.0 - outside / d.blend_rad);
}

aero::AeroDb assemble(const aero::AeroDb& base, const std::vector<FusedModel>& models, aero::DatabaseInfo info,
                      const AssembleOptions& options) {
  std::vector<aero::Table> tables;
  for (const auto& t : base.tables()) {
    const auto id = aero::parse_table_name(t.name());
    const FusedModel* m = id ? model_for(models, *id) : nullptr;
    if (m) {
      tables.push_back(fuse_table(t, *m, options));
    } else {
      tables.emplace_back(t.name(), t.axes(), std::vector<double>(t.data().begin(), t.data().end()), t.interpolation());
    }
  }
  return aero::AeroDb(std::move(info), base.reference(), std::move(tables));
}

}  // namespace vdt::aero_fusion
