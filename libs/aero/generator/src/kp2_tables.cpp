#include "vdt/aero/gen/kp2_tables.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

namespace vdt::aero::gen {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Positive breakpoints (degrees) given as [from, to, step] runs, mirrored to the negative side, in radians.
std::vector<double> symmetric_axis(std::initializer_list<std::array<int, 3>> runs) {
  std::vector<double> positive;
  for (const auto& [from, to, step] : runs) {
    for (int d = from; d <= to; d += step) {
      if (positive.empty() || d * kDeg > positive.back()) positive.push_back(d * kDeg);
    }
  }
  std::vector<double> axis;
  for (auto it = positive.rbegin(); it != positive.rend(); ++it) {
    if (*it > 0.0) axis.push_back(-*it);
  }
  axis.insert(axis.end(), positive.begin(), positive.end());
  return axis;
}

TableAxis axis(AxisKind kind, const std::vector<double>& breakpoints) {
  return {kind, breakpoints};
}

}  // namespace

Kp2Grid default_kp2_grid() {
  Kp2Grid g;
  // 1 deg through stall, 2 deg around the reverse-flow window at +-180, 10 deg in between.
  g.alpha = symmetric_axis({{0, 30, 1}, {40, 140, 10}, {150, 180, 2}});
  // Beta in 2.5 deg steps would need half degrees; 2 deg to 30 deg covers the fin stall at 15 deg.
  g.beta = symmetric_axis({{0, 30, 2}, {40, 90, 10}});
  g.mach = {0.0, 0.15, 0.3};
  g.delta = symmetric_axis({{0, 30, 5}});
  return g;
}

AeroDb build_kp2_aerodb(const Kp2Model& model, const Kp2Grid& grid, Interpolation interpolation,
                        const std::string& provenance) {
  const auto& p = model.parameters();
  std::vector<Table> tables;
  auto add = [&](Coefficient c, Term t, std::vector<TableAxis> axes, std::vector<double> data) {
    tables.emplace_back(table_name({c, t}), std::move(axes), std::move(data), interpolation);
  };

  // Base tables: evaluate at |beta| and mirror, so the symmetry is exact rather than up to rounding.
  const std::size_t na = grid.alpha.size(), nb = grid.beta.size(), nm = grid.mach.size();
  std::array<std::vector<double>, 6> base;
  for (auto& v : base) v.resize(na * nb * nm);
  for (std::size_t i = 0; i < na; ++i) {
    for (std::size_t j = 0; j < nb; ++j) {
      const double beta = grid.beta[j];
      for (std::size_t k = 0; k < nm; ++k) {
        const Six c = model.base(grid.alpha[i], std::fabs(beta), grid.mach[k]);
        const std::size_t at = (i * nb + j) * nm + k;
        for (std::size_t n = 0; n < 6; ++n) {
          const bool odd = n >= 3;
          base[n][at] = (odd && beta < 0.0) ? -c[n] : c[n];
        }
      }
    }
  }
  const std::array<Coefficient, 6> all = {Coefficient::kCL, Coefficient::kCD, Coefficient::kCm,
                                          Coefficient::kCY, Coefficient::kCl, Coefficient::kCn};
  for (std::size_t n = 0; n < 6; ++n) {
    add(all[n], Term::kBase,
        {axis(AxisKind::kAlpha, grid.alpha), axis(AxisKind::kBeta, grid.beta),
         axis(AxisKind::kMach, grid.mach)},
        std::move(base[n]));
  }

  using RateFn = std::function<Three(double, double)>;
  auto rates = [&](Term term, std::array<Coefficient, 3> outputs, const RateFn& fn) {
    std::array<std::vector<double>, 3> data;
    for (std::size_t i = 0; i < na; ++i) {
      for (std::size_t k = 0; k < nm; ++k) {
        const Three v = fn(grid.alpha[i], grid.mach[k]);
        for (std::size_t n = 0; n < 3; ++n) data[n].push_back(v[n]);
      }
    }
    for (std::size_t n = 0; n < 3; ++n) {
      add(outputs[n], term, {axis(AxisKind::kAlpha, grid.alpha), axis(AxisKind::kMach, grid.mach)},
          std::move(data[n]));
    }
  };
  const std::array<Coefficient, 3> longitudinal = {Coefficient::kCL, Coefficient::kCD, Coefficient::kCm};
  const std::array<Coefficient, 3> lateral = {Coefficient::kCY, Coefficient::kCl, Coefficient::kCn};
  rates(Term::kPitchRate, longitudinal, [&](double a, double m) { return model.pitch_rate(a, m); });
  rates(Term::kRollRate, lateral, [&](double a, double m) { return model.roll_rate(a, m); });
  rates(Term::kYawRate, lateral, [&](double a, double m) { return model.yaw_rate(a, m); });

  using ControlFn = std::function<Three(double, double, double)>;
  auto control = [&](Term term, std::array<Coefficient, 3> outputs, const ControlFn& fn) {
    std::array<std::vector<double>, 3> data;
    for (std::size_t i = 0; i < na; ++i) {
      for (std::size_t k = 0; k < nm; ++k) {
        for (const double delta : grid.delta) {
          const Three v = fn(grid.alpha[i], grid.mach[k], delta);
          for (std::size_t n = 0; n < 3; ++n) data[n].push_back(v[n]);
        }
      }
    }
    for (std::size_t n = 0; n < 3; ++n) {
      add(outputs[n], term,
          {axis(AxisKind::kAlpha, grid.alpha), axis(AxisKind::kMach, grid.mach),
           axis(AxisKind::kDelta, grid.delta)},
          std::move(data[n]));
    }
  };
  control(Term::kElevator, longitudinal,
          [&](double a, double m, double d) { return model.elevator(a, m, d); });
  control(Term::kAileron, lateral, [&](double a, double m, double d) { return model.aileron(a, m, d); });
  control(Term::kRudder, lateral, [&](double a, double m, double d) { return model.rudder(a, m, d); });

  ReferenceGeometry ref;
  ref.area_m2 = p.area_m2;
  ref.span_m = p.span_m;
  ref.chord_m = p.mac_m;
  ref.moment_reference_point_m = p.arp_from_cg_m;
  return AeroDb({"kp2", std::string(kKp2DatabaseVersion), provenance}, ref, std::move(tables));
}

}  // namespace vdt::aero::gen
