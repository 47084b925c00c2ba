// Synthetic 2D obstacle points for tests, benchmarks and offline checks: the outlines of a furnished room
// (walls with a door gap, an L-shaped desk, a desk, two chairs, a bookcase, a round bin) sampled uniformly
// along their length with Gaussian noise, as the world model holds them after a sweep. Rooms can be tiled
// to grow the world at constant point density.
#pragma once

#include <cstdint>

#include "depth_polygon_nav/common/geometry.hpp"

namespace depth_polygon_nav {

struct SyntheticScene {
  Points2 points;      ///< sampled outline points [m]
  Polygons furniture;  ///< true footprints of the furniture (counter-clockwise); walls are not included
};

struct SyntheticSceneParams {
  size_t points_per_room = 24000;
  double noise_sigma = 0.01;  ///< [m] standard deviation of the Gaussian noise added to each point
  int rooms_x = 1;            ///< rooms are 6 m x 5 m, tiled with a 0.5 m gap
  int rooms_y = 1;
  bool walls = true;  ///< sample the walls too (false: furniture outlines only)
  uint32_t seed = 1;
};

SyntheticScene makeSyntheticScene(const SyntheticSceneParams& params);

}  // namespace depth_polygon_nav
