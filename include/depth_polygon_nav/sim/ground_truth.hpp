// The true obstacles of a scene as the 2D world model should find them: the footprint of every solid that
// reaches into the robot's height band, as polygons (counter-clockwise, world x-y).
#pragma once

#include <string>

#include "depth_polygon_nav/sim/scene.hpp"

namespace depth_polygon_nav::sim {

struct GroundTruthParams {
  double h_min = 0.05;    ///< m; solids entirely at or below are floor clutter (matches DepthProjectionParams)
  double h_max = 1.5;     ///< m; solids entirely at or above pass over the robot
  int circle_sides = 24;  ///< cylinders become circumscribed regular polygons (never smaller than the solid)
};

struct Footprint {
  int object = -1;   ///< index into Scene::objects
  std::string name;  ///< object name
  Polygon polygon;   ///< polygon.id = object
  Material material = Material::kNormal;
};

/// Footprints of all parts of all objects at scene time t that overlap (h_min, h_max).
std::vector<Footprint> groundTruth(const Scene& scene, double t, const GroundTruthParams& params = {});

/// The footprint outline of one shape (CCW); cylinders as `sides`-gons circumscribing the circle.
Points2 footprintOf(const Shape& s, int sides = 24);

/// True when the robot disc (centre, radius) overlaps any footprint.
bool discHitsFootprints(const Point2& centre, double radius, const std::vector<Footprint>& footprints);
/// The first of `footprints` the disc overlaps; nullptr for none.
const Footprint* footprintHit(const Point2& centre, double radius, const std::vector<Footprint>& footprints);

}  // namespace depth_polygon_nav::sim
