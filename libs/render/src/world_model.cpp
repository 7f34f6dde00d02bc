#include "vdt/render/world_model.hpp"

#include <cmath>
#include <numbers>

namespace vdt::render {

WorldSpec default_world() {
  WorldSpec w;
  // A small town east of the field and a hangar row north: none stands on the flying square (+-30 m).
  w.buildings = {{{-20.0, 60.0}, {14.0, 10.0}, 18.0}, {{10.0, 75.0}, {12.0, 12.0}, 30.0},
                 {{40.0, 65.0}, {10.0, 16.0}, 12.0}, {{80.0, -10.0}, {20.0, 40.0}, 9.0},
                 {{-70.0, -50.0}, {16.0, 16.0}, 24.0}, {{-40.0, 110.0}, {20.0, 14.0}, 45.0}};
  return w;
}

double terrain_height_m(const WorldSpec& spec, double north_m, double east_m) {
  const double r = std::hypot(north_m, east_m);
  if (r <= spec.flat_radius_m) return 0.0;
  // Rolling hills rising smoothly from the flat zone's edge over 60 m.
  const double blend = std::min(1.0, (r - spec.flat_radius_m) / 60.0);
  const double h = 0.5 * (1.0 + std::sin(north_m / 37.0) * std::cos(east_m / 53.0)) +
                   0.25 * std::sin((north_m + east_m) / 23.0);
  return spec.hill_height_m * blend * blend * h;
}

WorldModel build_world_model(const WorldSpec& spec) {
  WorldModel w;
  const int n = spec.terrain_cells;
  const double half = spec.terrain_half_size_m;
  const double cell = 2.0 * half / n;
  const auto at = [&](int i, int j) {
    const double north = -half + i * cell, east = -half + j * cell;
    return Eigen::Vector3d(north, east, -terrain_height_m(spec, north, east));
  };
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double h = -at(i, j).z() / std::max(1.0, spec.hill_height_m);
      const Eigen::Vector4f c(0.33F + 0.10F * static_cast<float>(h), 0.50F + 0.12F * static_cast<float>(h),
                              0.30F, 1.0F);
      w.solid.add_quad(at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i + 1, j), c);
    }
  }
  // The grid over the flat field, a few centimetres above the ground so that it does not flicker.
  const Eigen::Vector4f grid(0.85F, 0.90F, 0.85F, 0.6F);
  const double g = spec.grid_spacing_m;
  const int lines = static_cast<int>(std::floor(spec.flat_radius_m / g));
  for (int k = -lines; k <= lines; ++k) {
    w.lines.add_segment({k * g, -lines * g, -0.03}, {k * g, lines * g, -0.03}, grid);
    w.lines.add_segment({-lines * g, k * g, -0.03}, {lines * g, k * g, -0.03}, grid);
  }
  // Vertiport: a dark pad, a white edge and an H.
  const double s = spec.vertiport_size_m / 2.0;
  const Eigen::Vector4f pad(0.18F, 0.19F, 0.21F, 1.0F), white(0.95F, 0.95F, 0.95F, 1.0F);
  w.solid.add_box({-s, -s, -0.08}, {s, s, 0.0}, pad);
  const double e = 0.3;
  w.solid.add_box({-s, -s, -0.10}, {s, -s + e, -0.08}, white);
  w.solid.add_box({-s, s - e, -0.10}, {s, s, -0.08}, white);
  w.solid.add_box({-s, -s, -0.10}, {-s + e, s, -0.08}, white);
  w.solid.add_box({s - e, -s, -0.10}, {s, s, -0.08}, white);
  const double hh = s * 0.5, hw = s * 0.35, bar = 0.5;
  w.solid.add_box({-hh, -hw - bar / 2, -0.11}, {hh, -hw + bar / 2, -0.08}, white);
  w.solid.add_box({-hh, hw - bar / 2, -0.11}, {hh, hw + bar / 2, -0.08}, white);
  w.solid.add_box({-bar / 2, -hw, -0.11}, {bar / 2, hw, -0.08}, white);
  for (const auto& b : spec.buildings) {
    const double ground = terrain_height_m(spec, b.center_ne_m.x(), b.center_ne_m.y());
    const Eigen::Vector3d lo(b.center_ne_m.x() - b.size_m.x() / 2, b.center_ne_m.y() - b.size_m.y() / 2,
                             -(ground + b.height_m));
    const Eigen::Vector3d hi(b.center_ne_m.x() + b.size_m.x() / 2, b.center_ne_m.y() + b.size_m.y() / 2, -ground + 1.0);
    w.solid.add_box(lo, hi, Eigen::Vector4f(0.62F, 0.60F, 0.58F, 1.0F));
  }
  return w;
}

}  // namespace vdt::render
