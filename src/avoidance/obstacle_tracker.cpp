#include "depth_polygon_nav/avoidance/obstacle_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <unordered_map>

#include "depth_polygon_nav/common/errors.hpp"

namespace depth_polygon_nav {

namespace {
// Cells beyond this many from the origin do not fit the packed key; such points are left static.
constexpr int64_t kMaxCell = 1 << 30;
constexpr size_t kMaxCoasting = 32;  // tracks coasting at once
constexpr double kSettleAfterMoving = 4.0;  // histories an object that moved must stand still to be settled

int64_t key(int64_t i, int64_t j) { return (i + kMaxCell) << 32 | (j + kMaxCell); }

struct Object {
  Point2 sum = Point2::Zero();
  Point2 lo = Point2::Constant(std::numeric_limits<double>::infinity());
  Point2 hi = -Point2::Constant(std::numeric_limits<double>::infinity());
  size_t count = 0;
  Point2 centroid() const { return sum / static_cast<double>(count); }
  double size() const { return (hi - lo).norm(); }
};

size_t findRoot(std::vector<size_t>& parent, size_t i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}
}  // namespace

void TrackerParams::validate() const {
  for (const auto& [value, name] : {std::pair{cell_size, "cell_size"},
                                    {max_object_size, "max_object_size"},
                                    {max_speed, "max_speed"},
                                    {min_speed, "min_speed"},
                                    {history, "history"},
                                    {coast_time, "coast_time"}})
    if (!(value > 0.0) || !std::isfinite(value))
      throw ParameterError(std::string("obstacle tracker: ") + name + " must be > 0, got " + std::to_string(value));
}

ObstacleTracker::ObstacleTracker(const TrackerParams& params) : params_(params) { params_.validate(); }

Point2 ObstacleTracker::fitVelocity(const Track& t) const {
  const auto& c = t.centroids;
  if (c.size() < 3 || c.back().first - c.front().first < 0.5 * params_.history) return Point2::Zero();
  double mt = 0.0;
  Point2 mp = Point2::Zero();
  for (const auto& [time, p] : c) {
    mt += time;
    mp += p;
  }
  mt /= static_cast<double>(c.size());
  mp /= static_cast<double>(c.size());
  double stt = 0.0;
  Point2 stp = Point2::Zero();
  for (const auto& [time, p] : c) {
    stt += (time - mt) * (time - mt);
    stp += (time - mt) * (p - mp);
  }
  const Point2 v = stp / stt;
  return v.norm() >= params_.min_speed ? v : Point2::Zero();
}

Points2 ObstacleTracker::update(const Points2& points, double time) {
  Points2 velocity(points.size(), Point2::Zero());
  settled_.assign(points.size(), false);
  coasting_.clear();
  if (!std::isfinite(time)) return velocity;
  if (time < last_time_) tracks_.clear();
  last_time_ = time;

  // Objects: connected components of the occupied cells.
  std::unordered_map<int64_t, size_t> cell_of;  // cell key -> cell index
  std::vector<size_t> point_cell(points.size(), std::numeric_limits<size_t>::max());
  std::vector<std::pair<int64_t, int64_t>> cells;
  std::vector<size_t> cell_point;  // the first point of each cell: an object's outline, one point per cell
  for (size_t k = 0; k < points.size(); ++k) {
    const Point2& p = points[k];
    if (!isFinite(p)) continue;
    const double ci = std::floor(p.x() / params_.cell_size), cj = std::floor(p.y() / params_.cell_size);
    if (std::abs(ci) >= kMaxCell || std::abs(cj) >= kMaxCell) continue;
    const auto [it, added] = cell_of.try_emplace(key(static_cast<int64_t>(ci), static_cast<int64_t>(cj)), cells.size());
    if (added) {
      cells.emplace_back(static_cast<int64_t>(ci), static_cast<int64_t>(cj));
      cell_point.push_back(k);
    }
    point_cell[k] = it->second;
  }
  std::vector<size_t> parent(cells.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (size_t c = 0; c < cells.size(); ++c)
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj) {
        const auto it = cell_of.find(key(cells[c].first + di, cells[c].second + dj));
        if (it != cell_of.end()) parent[findRoot(parent, it->second)] = findRoot(parent, c);
      }
  std::unordered_map<size_t, size_t> object_of_root;
  std::vector<Object> objects;
  std::vector<size_t> point_object(points.size(), std::numeric_limits<size_t>::max());
  for (size_t k = 0; k < points.size(); ++k) {
    if (point_cell[k] == std::numeric_limits<size_t>::max()) continue;
    const auto [it, added] = object_of_root.try_emplace(findRoot(parent, point_cell[k]), objects.size());
    if (added) objects.emplace_back();
    Object& o = objects[it->second];
    o.sum += points[k];
    o.lo = o.lo.cwiseMin(points[k]);
    o.hi = o.hi.cwiseMax(points[k]);
    ++o.count;
    point_object[k] = it->second;
  }

  // Person-sized objects continue the nearest track that could have moved there, nearest pairs first.
  struct Pair {
    double distance;
    size_t object, track;
  };
  std::vector<Pair> pairs;
  for (size_t o = 0; o < objects.size(); ++o) {
    if (objects[o].size() > params_.max_object_size) continue;
    for (size_t t = 0; t < tracks_.size(); ++t) {
      const auto& last = tracks_[t].centroids.back();
      const Point2 predicted = last.second + tracks_[t].velocity * (time - last.first);
      const double d = (objects[o].centroid() - predicted).norm();
      // How far it may have gone since it was last seen: one frame, or longer for a track that coasted.
      if (d <= params_.max_speed * (time - last.first) + params_.cell_size * 2.0) pairs.push_back({d, o, t});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.distance < b.distance; });
  std::vector<long> track_of_object(objects.size(), -1);
  std::vector<bool> track_taken(tracks_.size(), false);
  for (const Pair& p : pairs) {
    if (track_of_object[p.object] >= 0 || track_taken[p.track]) continue;
    track_of_object[p.object] = static_cast<long>(p.track);
    track_taken[p.track] = true;
  }
  // A new object next to someone who walks is a piece of them (the sliver of a walker leaving the sensor's view
  // stands still at its edge, an arm split off): it is as unsettled as they are, not new and still.
  std::vector<double> inherited_moved(objects.size(), -std::numeric_limits<double>::infinity());
  for (size_t o = 0; o < objects.size(); ++o) {
    if (track_of_object[o] >= 0 || objects[o].size() > params_.max_object_size) continue;
    for (const Track& t : tracks_) {
      if (!(t.last_moved > -std::numeric_limits<double>::infinity())) continue;
      const auto& last = t.centroids.back();
      const Point2 predicted = last.second + t.velocity * (time - last.first);
      if ((objects[o].centroid() - predicted).norm() <= params_.max_object_size)
        inherited_moved[o] = std::max(inherited_moved[o], t.last_moved);
    }
  }
  std::vector<Track> next;
  Points2 object_velocity(objects.size(), Point2::Zero());
  std::vector<bool> object_settled(objects.size(), true);
  std::vector<size_t> object_track(objects.size(), 0);  // its place in `next`
  for (size_t o = 0; o < objects.size(); ++o) {
    if (objects[o].size() > params_.max_object_size) continue;
    Track t;
    if (track_of_object[o] >= 0)
      t = std::move(tracks_[static_cast<size_t>(track_of_object[o])]);
    else {
      t.first_seen = time;
      t.last_moved = inherited_moved[o];
    }
    t.centroids.emplace_back(time, objects[o].centroid());
    t.outline.clear();
    while (t.centroids.size() > 1 && time - t.centroids.front().first > params_.history) t.centroids.pop_front();
    const Point2 fitted = fitVelocity(t);
    if (!fitted.isZero()) {
      t.velocity = fitted;
      t.last_moved = time;
    } else if (time - t.last_moved > params_.history) {
      t.velocity = Point2::Zero();
    }
    // Slow for less than `history` after moving (turning around, stopping): the last velocity is kept, so
    // someone turning at a wall is still predicted (back from the wall) and does not vanish for a moment.
    object_velocity[o] = t.velocity;
    // Standing still for `history` since it was first seen, and for kSettleAfterMoving since it last moved: a
    // walker turning around is slow for a moment, and the sliver of one who walks out of the sensor's view
    // stands still at its edge; neither is settled for it.
    object_settled[o] = t.velocity.isZero() && time - t.first_seen >= params_.history &&
                        time - t.last_moved >= kSettleAfterMoving * params_.history;
    object_track[o] = next.size();
    next.push_back(std::move(t));
  }
  for (size_t c = 0; c < cells.size(); ++c) {
    const size_t o = point_object[cell_point[c]];
    if (o < objects.size() && objects[o].size() <= params_.max_object_size)
      next[object_track[o]].outline.push_back(points[cell_point[c]]);
  }
  // Someone walking who is not seen in this frame (gone round the robot's side, out of the sensor's view, or
  // hidden for a moment) coasts on at their velocity for coast_time; bounded, so noise cannot pile them up.
  size_t coasting = 0;
  for (size_t t = 0; t < tracks_.size(); ++t) {
    Track& old_track = tracks_[t];
    if (track_taken[t] || old_track.velocity.isZero() || coasting >= kMaxCoasting) continue;
    const double unseen = time - old_track.centroids.back().first;
    if (unseen > params_.coast_time) continue;
    for (const Point2& p : old_track.outline) coasting_.push_back({p + unseen * old_track.velocity, old_track.velocity});
    next.push_back(std::move(old_track));
    ++coasting;
  }
  tracks_ = std::move(next);
  for (size_t k = 0; k < points.size(); ++k)
    if (point_object[k] != std::numeric_limits<size_t>::max()) {
      velocity[k] = object_velocity[point_object[k]];
      settled_[k] = object_settled[point_object[k]];
    }
  return velocity;
}

}  // namespace depth_polygon_nav
