// Triangle and line meshes in the world's render frame, built on the CPU once and uploaded to GL.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace vdt::render {

struct Vertex {
  float position[3];
  float normal[3];
  float color[4];
};

struct Mesh {
  std::vector<Vertex> vertices;
  std::vector<std::uint32_t> indices;

  void add_triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                    const Eigen::Vector4f& color);
  void add_quad(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                const Eigen::Vector3d& d, const Eigen::Vector4f& color);
  // An axis-aligned box between two corners.
  void add_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const Eigen::Vector4f& color);
  void append(const Mesh& other);
  std::size_t triangle_count() const { return indices.size() / 3; }
  Eigen::Vector3d min_corner() const;
  Eigen::Vector3d max_corner() const;
};

// Line segments (pairs of vertices): grids, trails, routes.
struct LineMesh {
  std::vector<Vertex> vertices;
  void add_segment(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector4f& color);
};

}  // namespace vdt::render
