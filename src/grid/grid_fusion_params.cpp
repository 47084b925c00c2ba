#include <algorithm>
#include <cmath>
#include <string>

#include "depth_polygon_nav/grid/grid_fusion.hpp"

namespace depth_polygon_nav {

GridWindow GridFusionParams::window() const {
  GridWindow w;
  w.resolution = resolution;
  w.width = static_cast<int>(std::lround(size_x / resolution));
  w.height = static_cast<int>(std::lround(size_y / resolution));
  return w;
}

void GridFusionParams::validate() const {
  if (!(resolution > 0.0) || !std::isfinite(resolution))
    throw ParameterError("resolution must be positive, got " + std::to_string(resolution));
  if (!(size_x >= resolution) || !std::isfinite(size_x))
    throw ParameterError("size_x must be finite and at least one cell, got " + std::to_string(size_x));
  if (!(size_y >= resolution) || !std::isfinite(size_y))
    throw ParameterError("size_y must be finite and at least one cell, got " + std::to_string(size_y));
  if (size_x / resolution * size_y / resolution > 1e8)
    throw ParameterError("size_x, size_y, resolution: grid of more than 1e8 cells");
  if (!(recentre_distance >= 0.0) || 2 * recentre_distance > std::min(size_x, size_y))
    throw ParameterError("recentre_distance must be in [0, half the window size], got " +
                         std::to_string(recentre_distance));
  if (!(laser_max_range >= 0.0) || !std::isfinite(laser_max_range))
    throw ParameterError("laser_max_range must be >= 0 (0: the scan's range_max), got " +
                         std::to_string(laser_max_range));
  // The sensor models name their fields; the prefix makes that the parameter's name ("laser/p_hit").
  for (const auto& [model, prefix] : {std::pair{&kinect, "kinect/"}, {&laser, "laser/"}}) {
    try {
      model->validate();
    } catch (const InputError& e) {
      throw ParameterError(prefix + std::string(e.what()));
    }
  }
}

namespace {
LogOddsParams logOddsFrom(const ParameterSource& source, const std::string& prefix) {
  LogOddsParams p;
  p.p_hit = source.get(prefix + "p_hit", p.p_hit);
  p.p_miss = source.get(prefix + "p_miss", p.p_miss);
  p.p_min = source.get(prefix + "p_min", p.p_min);
  p.p_max = source.get(prefix + "p_max", p.p_max);
  p.p_occupied = source.get(prefix + "p_occupied", p.p_occupied);
  p.p_free = source.get(prefix + "p_free", p.p_free);
  return p;
}
}  // namespace

GridFusionParams GridFusionParams::from(const ParameterSource& source) {
  GridFusionParams p;
  p.size_x = source.get("size_x", p.size_x);
  p.size_y = source.get("size_y", p.size_y);
  p.resolution = source.get("resolution", p.resolution);
  p.recentre_distance = source.get("recentre_distance", p.recentre_distance);
  p.laser_max_range = source.get("laser_max_range", p.laser_max_range);
  p.unknown_is_obstacle = source.get("unknown_is_obstacle", p.unknown_is_obstacle);
  p.kinect = logOddsFrom(source, "kinect/");
  p.laser = logOddsFrom(source, "laser/");
  p.validate();
  return p;
}

VirtualScanParams VirtualScanParams::from(const ParameterSource& source) {
  VirtualScanParams p;
  p.angle_min = source.get("virtual_scan/angle_min", kUnset);
  p.angle_max = source.get("virtual_scan/angle_max", kUnset);
  p.angle_increment = source.get("virtual_scan/angle_increment", kUnset);
  p.range_min = source.get("virtual_scan/range_min", kUnset);
  p.range_max = source.get("virtual_scan/range_max", kUnset);
  p.validate();
  return p;
}

void VirtualScanParams::validate() const {
  // NaN is "unset"; anything else must be a usable number. Consistency with the laser's own values is
  // checked per scan (geometryFor), as those are only known then.
  for (const auto& [value, name] : {std::pair{angle_min, "virtual_scan/angle_min"},
                                    {angle_max, "virtual_scan/angle_max"},
                                    {angle_increment, "virtual_scan/angle_increment"},
                                    {range_min, "virtual_scan/range_min"},
                                    {range_max, "virtual_scan/range_max"}}) {
    if (std::isinf(value)) throw ParameterError(std::string(name) + " must be finite or unset");
  }
  if (!std::isnan(angle_increment) && !(angle_increment > 0.0))
    throw ParameterError("virtual_scan/angle_increment must be > 0, got " + std::to_string(angle_increment));
  if (!std::isnan(range_min) && !(range_min >= 0.0))
    throw ParameterError("virtual_scan/range_min must be >= 0, got " + std::to_string(range_min));
  if (!std::isnan(range_max) && !(range_max > 0.0))
    throw ParameterError("virtual_scan/range_max must be > 0, got " + std::to_string(range_max));
  if (!std::isnan(range_min) && !std::isnan(range_max) && !(range_min < range_max))
    throw ParameterError("virtual_scan/range_min must be below virtual_scan/range_max");
  if (!std::isnan(angle_min) && !std::isnan(angle_max) && !(angle_min <= angle_max))
    throw ParameterError("virtual_scan/angle_max must not be below virtual_scan/angle_min");
}

PlanarScan VirtualScanParams::geometryFor(const PlanarScan& laser) const {
  auto pick = [](double mine, double theirs) { return std::isnan(mine) ? theirs : mine; };
  PlanarScan g;
  g.angle_min = pick(angle_min, laser.angle_min);
  g.angle_increment = pick(angle_increment, laser.angle_increment);
  g.range_min = pick(range_min, laser.range_min);
  g.range_max = pick(range_max, laser.range_max);
  // The laser's last beam when its angle_max is wanted; LaserScan's angle_max is that beam's angle.
  const double laser_max = laser.ranges.empty() ? laser.angle_min : laser.angle(laser.ranges.size() - 1);
  const double last = pick(angle_max, laser_max);
  g.validate();
  const double beams = std::floor((last - g.angle_min) / g.angle_increment + 1e-6) + 1.0;
  if (!(beams >= 1.0) || beams > 1e5)
    throw InputError("virtual scan: angle_min " + std::to_string(g.angle_min) + " to angle_max " +
                     std::to_string(last) + " by " + std::to_string(g.angle_increment) + " gives no beams");
  g.ranges.assign(static_cast<size_t>(beams), std::numeric_limits<float>::infinity());
  return g;
}

}  // namespace depth_polygon_nav
