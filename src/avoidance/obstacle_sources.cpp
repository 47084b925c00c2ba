#include "depth_polygon_nav/avoidance/obstacle_sources.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "depth_polygon_nav/common/errors.hpp"

namespace depth_polygon_nav {

namespace {
constexpr double kDefaultTimeout = 1.0;  // s

double positiveSeconds(const ParameterSource& source, const std::string& key, double fallback) {
  const double v = source.get(key, fallback);
  if (!(v > 0.0) || !std::isfinite(v)) throw ParameterError(key + " must be > 0 s, got " + std::to_string(v));
  return v;
}
}  // namespace

ObstacleSources::ObstacleSources(std::vector<std::string> names, const TrackerParams& tracker)
    : max_object_size_(tracker.max_object_size) {
  sources_.reserve(names.size());
  for (std::string& n : names) sources_.push_back(Source{std::move(n), ObstacleTracker(tracker), {}, {}});
}

std::vector<double> ObstacleSources::timeoutsFrom(const ParameterSource& source) const {
  const double all = positiveSeconds(source, "obstacle_timeout", kDefaultTimeout);
  std::vector<double> out;
  for (const Source& s : sources_)
    out.push_back(s.memory ? std::numeric_limits<double>::infinity()
                           : positiveSeconds(source, s.name + "_timeout", all));
  return out;
}

void ObstacleSources::setTimeouts(const std::vector<double>& timeouts) {
  if (timeouts.size() != sources_.size())
    throw std::invalid_argument(std::to_string(timeouts.size()) + " timeouts for " + std::to_string(sources_.size()) +
                                " obstacle sources");
  for (size_t i = 0; i < sources_.size(); ++i) sources_[i].timeout = timeouts[i];
}

void ObstacleSources::setTrackerParams(const TrackerParams& tracker) {
  max_object_size_ = tracker.max_object_size;
  for (Source& s : sources_) s.tracker.setParams(tracker);
}

bool ObstacleSources::store(size_t source, Points2 points, double stamp, double steady) {
  Source& s = sources_.at(source);
  if (!inOrder(source, stamp)) return false;
  s.newest = stamp;
  Points2 velocities;
  if (s.memory) {
    velocities.assign(points.size(), Point2::Zero());
  } else {
    velocities = s.tracker.update(points, steady);
    for (const MovingPoint& m : s.tracker.coasting()) {  // walkers this sensor has just lost sight of
      points.push_back(m.position);
      velocities.push_back(m.velocity);
    }
  }
  s.points = std::move(points);
  s.velocities = std::move(velocities);
  s.stamp = stamp;
  s.stored = true;
  return true;
}

ObstacleSources::Merged ObstacleSources::merge(double now) const {
  Merged out;
  Points2 movers;  // where the live sources see someone walk
  for (const Source& s : sources_) {
    if (!s.stored || s.memory || now - s.stamp > s.timeout) continue;
    out.points.insert(out.points.end(), s.points.begin(), s.points.end());
    out.velocities.insert(out.velocities.end(), s.velocities.begin(), s.velocities.end());
    for (size_t i = 0; i < s.points.size(); ++i)
      if (!s.velocities[i].isZero()) movers.push_back(s.points[i]);
  }
  // A stored point within a person's size of someone walking is of them (the map took a moment of theirs for
  // standing still): a wall there would turn them in the prediction, a blocker would stop the robot for them.
  const double reach = 0.5 * max_object_size_;
  for (const Source& s : sources_) {
    if (!s.stored || !s.memory) continue;
    for (const Point2& p : s.points) {
      const bool of_walker = std::any_of(movers.begin(), movers.end(),
                                         [&](const Point2& m) { return (m - p).squaredNorm() <= reach * reach; });
      if (of_walker) continue;
      out.points.push_back(p);
      out.velocities.push_back(Point2::Zero());
    }
  }
  return out;
}

void ObstacleSources::resetTime(double now) {
  for (Source& s : sources_) {
    if (s.stored) s.stamp = now;
    s.newest = -1e300;
    s.tracker.reset();
  }
}

}  // namespace depth_polygon_nav
