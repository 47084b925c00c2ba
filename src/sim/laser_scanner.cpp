#include "depth_polygon_nav/sim/laser_scanner.hpp"

#include <cmath>
#include <limits>

#include "depth_polygon_nav/perception/camera_model.hpp"

namespace depth_polygon_nav::sim {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

void LaserParams::validate() const {
  if (!(angle_increment > 0 && angle_max > angle_min))
    throw InputError("laser angles need angle_max > angle_min and a positive increment");
  if (!(range_min >= 0 && range_max > range_min))
    throw InputError("laser range must satisfy 0 <= range_min < range_max");
  if (!(range_sigma >= 0)) throw InputError("laser range_sigma must be >= 0");
}

int LaserParams::beams() const {
  return static_cast<int>(std::floor((angle_max - angle_min) / angle_increment + 1e-9)) + 1;
}

double rayToFootprint(const Shape& s, const Point2& o, const Point2& dir) {
  const Point2 rel = o - s.center;
  if (s.kind == Shape::Kind::kCylinder) {
    const double b = rel.dot(dir), c = rel.squaredNorm() - s.radius * s.radius;
    const double disc = b * b - c;
    if (disc < 0) return kInf;
    const double t = -b - std::sqrt(disc);
    return t > 0 ? t : kInf;
  }
  const double cy = std::cos(s.yaw), sy = std::sin(s.yaw);
  const double lo[2] = {cy * rel.x() + sy * rel.y(), -sy * rel.x() + cy * rel.y()};
  const double ld[2] = {cy * dir.x() + sy * dir.y(), -sy * dir.x() + cy * dir.y()};
  const double half[2] = {s.half_x, s.half_y};
  double t_near = 0.0, t_far = kInf;
  for (int i = 0; i < 2; ++i) {
    if (std::abs(ld[i]) < 1e-12) {
      if (std::abs(lo[i]) > half[i]) return kInf;
      continue;
    }
    double t0 = (-half[i] - lo[i]) / ld[i], t1 = (half[i] - lo[i]) / ld[i];
    if (t0 > t1) std::swap(t0, t1);
    t_near = std::max(t_near, t0);
    t_far = std::min(t_far, t1);
    if (t_near > t_far) return kInf;
  }
  return t_near > 0 ? t_near : kInf;
}

LaserScanner::LaserScanner(const LaserParams& params) : params_(params) { params_.validate(); }

std::vector<float> LaserScanner::scan(const Shapes& shapes, const Point2& origin, double yaw, double z,
                                      std::mt19937* rng) const {
  Shapes cut;  // only solids crossing the scan plane
  for (const auto& s : shapes)
    if (s.z_min <= z && z <= s.z_max) cut.push_back(s);
  const int n = params_.beams();
  std::vector<float> ranges(static_cast<size_t>(n), std::numeric_limits<float>::infinity());
  std::normal_distribution<double> noise(0.0, params_.range_sigma);
  for (int i = 0; i < n; ++i) {
    const double a = yaw + params_.angle_min + i * params_.angle_increment;
    const Point2 dir(std::cos(a), std::sin(a));
    double best = kInf;
    for (const auto& s : cut) best = std::min(best, rayToFootprint(s, origin, dir));
    if (rng && params_.range_sigma > 0 && std::isfinite(best)) best += noise(*rng);
    if (best > params_.range_max) continue;
    if (best < params_.range_min) {  // too close to measure (REP-117: -inf)
      ranges[static_cast<size_t>(i)] = -std::numeric_limits<float>::infinity();
      continue;
    }
    ranges[static_cast<size_t>(i)] = static_cast<float>(best);
  }
  return ranges;
}

}  // namespace depth_polygon_nav::sim
