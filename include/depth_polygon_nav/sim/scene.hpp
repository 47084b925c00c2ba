// A simulated indoor scene: solids standing on the floor (z = 0) or hanging above it, each a vertical box or
// cylinder with a surface material, grouped into named objects that may move along waypoints.
//
// Objects hold their parts in their own frame (origin on the floor at the object's reference point, x along
// its yaw); shapesAt(t) places every part in the world frame (REP-103, z up) at time t.
#pragma once

#include <string>
#include <vector>

#include "depth_polygon_nav/common/geometry.hpp"

namespace depth_polygon_nav::sim {

/// How a surface answers the sensors. The Kinect's projected pattern is lost on IR-absorbing (dark) and on
/// saturating (too bright) surfaces, so they give no depth; the laser sees all three.
enum class Material { kNormal, kDark, kBright };

const char* materialName(Material m);

/// One solid: a box (rectangle footprint, turned by yaw) or an upright cylinder, between z_min and z_max.
struct Shape {
  enum class Kind { kBox, kCylinder };
  Kind kind = Kind::kBox;
  Point2 center{0, 0};
  double yaw = 0.0;                   ///< rad, box only
  double half_x = 0.0, half_y = 0.0;  ///< box half sizes along its own x and y
  double radius = 0.0;                ///< cylinder only
  double z_min = 0.0, z_max = 0.0;    ///< m above the floor
  Material material = Material::kNormal;
  int object = -1;  ///< index of the owning object in Scene::objects

  static Shape box(const Point2& center, double size_x, double size_y, double z_min, double z_max, double yaw = 0.0);
  static Shape cylinder(const Point2& center, double radius, double z_min, double z_max);
  /// Throws InputError for non-positive sizes or z_max <= z_min.
  void validate() const;
};
using Shapes = std::vector<Shape>;

/// Movement of an object's reference point along straight legs between waypoints at constant speed.
struct Motion {
  enum class Mode { kOnce, kLoop, kBackAndForth };
  Points2 waypoints;      ///< world x, y; empty = the object stands still
  double speed = 0.0;     ///< m/s along the legs
  double start_time = 0;  ///< s after scene time 0; before it the object waits at waypoints[0]
  Mode mode = Mode::kBackAndForth;

  bool moving() const { return waypoints.size() >= 2 && speed > 0.0; }
  /// Position of the reference point at scene time t (seconds from the start of the run).
  Point2 positionAt(double t) const;
};

struct SceneObject {
  std::string name;
  std::string type;       ///< the scene file's type ("table", "chair", ...), for messages and ground truth
  Point2 position{0, 0};  ///< reference point when not moving
  double yaw = 0.0;
  Shapes parts;  ///< in the object frame; Shape::object is filled in by Scene
  Motion motion;

  /// A still object of one part centred on `position` (part centre (0, 0) in the object frame).
  static SceneObject single(const std::string& name, const Point2& position, const Shape& part);
};

struct Scene {
  std::string name;
  std::vector<SceneObject> objects;
  double floor_height = 0.0;  ///< the floor plane is always present

  /// Every part of every object in the world frame at scene time t (seconds since the run started).
  Shapes shapesAt(double t) const;
  bool hasMovingObjects() const;
  /// Throws InputError naming the object for an invalid part or motion.
  void validate() const;
};

}  // namespace depth_polygon_nav::sim
