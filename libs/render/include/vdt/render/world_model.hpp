// The 3D map around the local origin: terrain (a height field, flat near the pad), a ground grid, the vertiport
// and buildings. Coordinates are NED metres; the data (buildings, terrain size) come from the renderer config.
#pragma once

#include <vector>

#include "vdt/render/mesh.hpp"

namespace vdt::render {

struct Building {
  Eigen::Vector2d center_ne_m = Eigen::Vector2d::Zero();  // north, east
  Eigen::Vector2d size_m = Eigen::Vector2d(10.0, 10.0);   // along north, along east
  double height_m = 10.0;
};

struct WorldSpec {
  double terrain_half_size_m = 300.0;
  int terrain_cells = 48;              // per side
  double hill_height_m = 12.0;         // amplitude of the rolling terrain outside the flat zone
  double flat_radius_m = 60.0;         // flat around the origin (the vertiport and the flying field)
  double grid_spacing_m = 10.0;
  double vertiport_size_m = 12.0;
  std::vector<Building> buildings;
};

// The default map: a handful of buildings around the field, none on the flying square.
WorldSpec default_world();

struct WorldModel {
  Mesh solid;      // terrain, pad, buildings
  LineMesh lines;  // ground grid
};

// Terrain height above the origin's ground (positive up, metres) at a north/east point.
double terrain_height_m(const WorldSpec& spec, double north_m, double east_m);
WorldModel build_world_model(const WorldSpec& spec);

}  // namespace vdt::render
