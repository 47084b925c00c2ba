#include "depth_polygon_nav/sim/scene.hpp"

#include <cmath>

#include "depth_polygon_nav/perception/camera_model.hpp"

namespace depth_polygon_nav::sim {

const char* materialName(Material m) {
  switch (m) {
    case Material::kDark:
      return "dark";
    case Material::kBright:
      return "bright";
    default:
      return "normal";
  }
}

Shape Shape::box(const Point2& center, double size_x, double size_y, double z_min, double z_max, double yaw) {
  Shape s;
  s.kind = Kind::kBox;
  s.center = center;
  s.half_x = size_x / 2;
  s.half_y = size_y / 2;
  s.z_min = z_min;
  s.z_max = z_max;
  s.yaw = yaw;
  return s;
}

Shape Shape::cylinder(const Point2& center, double radius, double z_min, double z_max) {
  Shape s;
  s.kind = Kind::kCylinder;
  s.center = center;
  s.radius = radius;
  s.z_min = z_min;
  s.z_max = z_max;
  return s;
}

void Shape::validate() const {
  bool finite = isFinite(center) && std::isfinite(yaw) && std::isfinite(z_min) && std::isfinite(z_max);
  if (!finite) throw InputError("shape has a non-finite value");
  if (!(z_max > z_min))
    throw InputError("shape top " + std::to_string(z_max) + " is not above its bottom " + std::to_string(z_min));
  if (kind == Kind::kBox && !(half_x > 0 && half_y > 0)) throw InputError("box size is not positive");
  if (kind == Kind::kCylinder && !(radius > 0)) throw InputError("cylinder radius is not positive");
}

SceneObject SceneObject::single(const std::string& name, const Point2& position, const Shape& part) {
  SceneObject o;
  o.name = name;
  o.type = part.kind == Shape::Kind::kBox ? "box" : "cylinder";
  o.position = position;
  o.parts = {part};
  return o;
}

Point2 Motion::positionAt(double t) const {
  if (waypoints.empty()) return Point2(0, 0);
  if (!moving() || t <= start_time) return waypoints.front();
  // Legs walked in order; a loop adds the closing leg, back-and-forth walks the polyline and then back.
  std::vector<Point2> path(waypoints.begin(), waypoints.end());
  if (mode == Mode::kLoop) path.push_back(waypoints.front());
  if (mode == Mode::kBackAndForth)
    for (size_t i = waypoints.size() - 1; i-- > 0;) path.push_back(waypoints[i]);
  double total = 0.0;
  for (size_t i = 1; i < path.size(); ++i) total += (path[i] - path[i - 1]).norm();
  if (total <= 0.0) return waypoints.front();
  double s = speed * (t - start_time);
  if (mode == Mode::kOnce) {
    if (s >= total) return path.back();
  } else {
    s = std::fmod(s, total);
  }
  for (size_t i = 1; i < path.size(); ++i) {
    double leg = (path[i] - path[i - 1]).norm();
    if (s <= leg && leg > 0) return path[i - 1] + (path[i] - path[i - 1]) * (s / leg);
    s -= leg;
  }
  return path.back();
}

Shapes Scene::shapesAt(double t) const {
  Shapes out;
  for (size_t i = 0; i < objects.size(); ++i) {
    const SceneObject& o = objects[i];
    const Point2 origin = o.motion.moving() ? o.motion.positionAt(t) : o.position;
    const double c = std::cos(o.yaw), s = std::sin(o.yaw);
    for (Shape part : o.parts) {
      part.center =
          origin + Point2(c * part.center.x() - s * part.center.y(), s * part.center.x() + c * part.center.y());
      part.yaw += o.yaw;
      part.z_min += floor_height;
      part.z_max += floor_height;
      part.object = static_cast<int>(i);
      out.push_back(part);
    }
  }
  return out;
}

bool Scene::hasMovingObjects() const {
  for (const auto& o : objects)
    if (o.motion.moving()) return true;
  return false;
}

void Scene::validate() const {
  if (!std::isfinite(floor_height)) throw InputError("scene floor height is not finite");
  for (const auto& o : objects) {
    const std::string what = "object '" + o.name + "' (" + o.type + ")";
    if (o.parts.empty()) throw InputError(what + " has no parts");
    if (!isFinite(o.position) || !std::isfinite(o.yaw)) throw InputError(what + ": pose is not finite");
    for (const auto& p : o.parts) {
      try {
        p.validate();
      } catch (const InputError& e) {
        throw InputError(what + ": " + e.what());
      }
    }
    if (!o.motion.waypoints.empty()) {
      if (!(std::isfinite(o.motion.speed) && o.motion.speed >= 0))
        throw InputError(what + ": motion speed must be >= 0");
      for (const auto& w : o.motion.waypoints)
        if (!isFinite(w)) throw InputError(what + ": a waypoint is not finite");
    }
  }
}

}  // namespace depth_polygon_nav::sim
