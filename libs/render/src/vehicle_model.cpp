#include "vdt/render/vehicle_model.hpp"

#include <cmath>
#include <numbers>

namespace vdt::render {
namespace {

// Lofts one copy (right, or mirrored to the left) of a lifting surface: rings of airfoil contour points at
// spanwise stations, joined by quads, with the end sections closed.
void loft_surface(const geometry::LiftingSurface& s, const geometry::Geometry& g, bool left, int points_per_side,
                  int steps, const Eigen::Vector4f& color, Mesh& mesh) {
  const auto etas = s.section_etas();
  std::vector<double> stations;
  for (std::size_t i = 0; i + 1 < etas.size(); ++i)
    for (int k = 0; k < steps; ++k) stations.push_back(etas[i] + (etas[i + 1] - etas[i]) * k / steps);
  stations.push_back(1.0);
  std::vector<std::vector<Eigen::Vector3d>> rings;
  for (double eta : stations) {
    const auto section = s.section_at(eta);
    const auto contour = g.airfoil(section.airfoil).contour(points_per_side);
    std::vector<Eigen::Vector3d> ring;
    for (const auto& c : contour) {
      Eigen::Vector3d p = s.point(eta, c.x(), c.y());
      if (left) p.y() = -p.y();
      ring.push_back(p);
    }
    rings.push_back(std::move(ring));
  }
  for (std::size_t r = 0; r + 1 < rings.size(); ++r) {
    const auto& a = rings[r];
    const auto& b = rings[r + 1];
    for (std::size_t i = 0; i + 1 < a.size(); ++i) {
      if (left)
        mesh.add_quad(a[i], a[i + 1], b[i + 1], b[i], color);
      else
        mesh.add_quad(a[i], b[i], b[i + 1], a[i + 1], color);
    }
  }
  for (const auto* ring : {&rings.front(), &rings.back()}) {  // end caps as a fan
    for (std::size_t i = 1; i + 1 < ring->size(); ++i) mesh.add_triangle((*ring)[0], (*ring)[i], (*ring)[i + 1], color);
  }
}

void body_of_revolution(const geometry::Body& b, int around, const Eigen::Vector4f& color, Mesh& mesh) {
  const Eigen::Vector3d axis = b.axis.normalized();
  Eigen::Vector3d u = axis.unitOrthogonal();
  const Eigen::Vector3d v = axis.cross(u);
  std::vector<std::vector<Eigen::Vector3d>> rings;
  for (const auto& st : b.stations_m) {
    std::vector<Eigen::Vector3d> ring;
    for (int k = 0; k <= around; ++k) {
      const double t = 2.0 * std::numbers::pi * k / around;
      ring.push_back(b.nose_m + axis * st[0] + st[1] * (std::cos(t) * u + std::sin(t) * v));
    }
    rings.push_back(std::move(ring));
  }
  for (std::size_t r = 0; r + 1 < rings.size(); ++r)
    for (int k = 0; k < around; ++k)
      mesh.add_quad(rings[r][k], rings[r + 1][k], rings[r + 1][k + 1], rings[r][k + 1], color);
}

// Unit-radius rotor, thrust along -z: a thin translucent disc and two opaque blades along x.
Mesh unit_rotor(const Eigen::Vector4f& color) {
  Mesh m;
  const int n = 24;
  Eigen::Vector4f disc = color;
  disc[3] = 0.35F;
  for (int k = 0; k < n; ++k) {
    const double a0 = 2.0 * std::numbers::pi * k / n, a1 = 2.0 * std::numbers::pi * (k + 1) / n;
    m.add_triangle(Eigen::Vector3d::Zero(), Eigen::Vector3d(std::cos(a1), std::sin(a1), 0),
                   Eigen::Vector3d(std::cos(a0), std::sin(a0), 0), disc);
  }
  Eigen::Vector4f blade = color;
  blade[3] = 1.0F;
  const double w = 0.08;
  m.add_box(Eigen::Vector3d(-1.0, -w, -0.02), Eigen::Vector3d(1.0, w, 0.0), blade);
  m.add_box(Eigen::Vector3d(-0.08, -0.08, -0.12), Eigen::Vector3d(0.08, 0.08, 0.05), blade);  // hub
  return m;
}

}  // namespace

VehicleModel build_vehicle_model(const geometry::Geometry& g, const VehicleStyle& style, int points_per_side,
                                 int spanwise_steps) {
  VehicleModel model;
  for (const auto& s : g.surfaces()) {
    const auto& color = s.role == geometry::SurfaceRole::kWing ? style.wing : style.body;
    loft_surface(s, g, false, points_per_side, spanwise_steps, color, model.airframe);
    if (s.mirrored) loft_surface(s, g, true, points_per_side, spanwise_steps, color, model.airframe);
  }
  for (const auto& b : g.bodies()) body_of_revolution(b, 16, style.body, model.airframe);
  model.rotor = unit_rotor(style.rotor);
  for (const auto& r : g.rotors()) model.rotors.push_back({r.hub_m, r.diameter_m / 2.0, r.tilting, r.spin});
  model.span_m = g.reference().span_m;
  return model;
}

Eigen::Matrix3d rotor_orientation(const RotorPart& rotor, double front_tilt_rad, double blade_phase_rad) {
  const Eigen::Matrix3d spin(Eigen::AngleAxisd(blade_phase_rad, Eigen::Vector3d::UnitZ()));
  if (!rotor.tilting) return spin;
  // The disc's thrust axis -z turns towards +x (forward) as the tilt goes from pi/2 to 0.
  const Eigen::Matrix3d tilt(Eigen::AngleAxisd(-(std::numbers::pi / 2.0 - front_tilt_rad), Eigen::Vector3d::UnitY()));
  return tilt * spin;
}

}  // namespace vdt::render
