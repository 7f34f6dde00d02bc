#include "vdt/render/mesh.hpp"

#include <Eigen/Geometry>

#include <limits>

namespace vdt::render {
namespace {

Vertex vertex(const Eigen::Vector3d& p, const Eigen::Vector3d& n, const Eigen::Vector4f& c) {
  Vertex v{};
  for (int i = 0; i < 3; ++i) {
    v.position[i] = static_cast<float>(p[i]);
    v.normal[i] = static_cast<float>(n[i]);
  }
  for (int i = 0; i < 4; ++i) v.color[i] = c[i];
  return v;
}

}  // namespace

void Mesh::add_triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                        const Eigen::Vector4f& color) {
  Eigen::Vector3d n = (b - a).cross(c - a);
  if (n.norm() > 0) n.normalize();
  const auto base = static_cast<std::uint32_t>(vertices.size());
  vertices.push_back(vertex(a, n, color));
  vertices.push_back(vertex(b, n, color));
  vertices.push_back(vertex(c, n, color));
  indices.insert(indices.end(), {base, base + 1, base + 2});
}

void Mesh::add_quad(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                    const Eigen::Vector3d& d, const Eigen::Vector4f& color) {
  add_triangle(a, b, c, color);
  add_triangle(a, c, d, color);
}

void Mesh::add_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const Eigen::Vector4f& color) {
  const auto p = [&](int x, int y, int z) {
    return Eigen::Vector3d(x ? hi.x() : lo.x(), y ? hi.y() : lo.y(), z ? hi.z() : lo.z());
  };
  add_quad(p(0, 0, 0), p(1, 0, 0), p(1, 1, 0), p(0, 1, 0), color);
  add_quad(p(0, 0, 1), p(0, 1, 1), p(1, 1, 1), p(1, 0, 1), color);
  add_quad(p(0, 0, 0), p(0, 0, 1), p(1, 0, 1), p(1, 0, 0), color);
  add_quad(p(0, 1, 0), p(1, 1, 0), p(1, 1, 1), p(0, 1, 1), color);
  add_quad(p(0, 0, 0), p(0, 1, 0), p(0, 1, 1), p(0, 0, 1), color);
  add_quad(p(1, 0, 0), p(1, 0, 1), p(1, 1, 1), p(1, 1, 0), color);
}

void Mesh::append(const Mesh& other) {
  const auto base = static_cast<std::uint32_t>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  for (auto i : other.indices) indices.push_back(base + i);
}

Eigen::Vector3d Mesh::min_corner() const {
  Eigen::Vector3d m = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  for (const auto& v : vertices)
    for (int i = 0; i < 3; ++i) m[i] = std::min(m[i], static_cast<double>(v.position[i]));
  return m;
}

Eigen::Vector3d Mesh::max_corner() const {
  Eigen::Vector3d m = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());
  for (const auto& v : vertices)
    for (int i = 0; i < 3; ++i) m[i] = std::max(m[i], static_cast<double>(v.position[i]));
  return m;
}

void LineMesh::add_segment(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector4f& color) {
  vertices.push_back(vertex(a, Eigen::Vector3d::UnitZ() * -1.0, color));
  vertices.push_back(vertex(b, Eigen::Vector3d::UnitZ() * -1.0, color));
}

}  // namespace vdt::render
