#include "depth_polygon_nav/tracking/obstacle_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>

#include "depth_polygon_nav/clustering/connected_components.hpp"
#include "depth_polygon_nav/common/cell_key.hpp"
#include "depth_polygon_nav/common/errors.hpp"

namespace depth_polygon_nav {

namespace {
constexpr size_t kMaxCoasting = 32;         // tracks coasting at once
constexpr double kSettleAfterMoving = 4.0;  // histories an object that moved must stand still to be settled

// The cells a frame's points occupy, numbered in the order of their first point.
struct OccupiedCells {
  std::unordered_map<uint64_t, uint32_t> cell_of;  // cell key -> cell
  std::vector<std::pair<double, double>> index;    // cell -> its indices (whole numbers)
  std::vector<size_t> first_point;                 // cell -> its first point: an outline has one point per cell
  std::vector<uint32_t> of_point;                  // point -> its cell; kNoRank: not finite or beyond the keys

  OccupiedCells(const Points2& points, double cell_size) : of_point(points.size(), kNoRank) {
    for (size_t k = 0; k < points.size(); ++k) {
      const double i = std::floor(points[k].x() / cell_size), j = std::floor(points[k].y() / cell_size);
      const std::optional<uint64_t> key = packCell(i, j);
      if (!key) continue;
      const auto [it, added] = cell_of.try_emplace(*key, static_cast<uint32_t>(index.size()));
      if (added) {
        index.emplace_back(i, j);
        first_point.push_back(k);
      }
      of_point[k] = it->second;
    }
  }

  /// Cells that touch (the 8 around each) are one component; numbered in the order of their first point.
  std::vector<int> components() const {
    // Half of the 8 neighbours: the other half finds this cell among theirs.
    constexpr int kHalf[4][2] = {{1, -1}, {1, 0}, {1, 1}, {0, 1}};
    DisjointSets sets(index.size());
    for (uint32_t c = 0; c < index.size(); ++c)
      for (const auto& [di, dj] : kHalf) {
        const std::optional<uint64_t> key = packCell(index[c].first + di, index[c].second + dj);
        const auto it = key ? cell_of.find(*key) : cell_of.end();
        if (it != cell_of.end()) sets.unite(it->second, c);
      }
    std::vector<uint32_t> rank(index.size());  // cells are numbered by their first point already
    std::iota(rank.begin(), rank.end(), 0u);
    return componentLabels(sets, rank);
  }
};
}  // namespace

struct ObstacleTracker::Object {
  Point2 sum = Point2::Zero();
  Point2 lo = Point2::Constant(std::numeric_limits<double>::infinity());
  Point2 hi = -Point2::Constant(std::numeric_limits<double>::infinity());
  size_t count = 0;
  Point2 centroid() const { return sum / static_cast<double>(count); }
  double size() const { return (hi - lo).norm(); }
};

struct ObstacleTracker::Frame {
  std::vector<Object> objects;
  std::vector<int> object_of_point;   ///< -1: a point in no cell
  std::vector<size_t> cell_point;     ///< the first point of each occupied cell
  std::vector<long> track_of_object;  ///< the old track an object continues; -1: none
  std::vector<bool> track_taken;      ///< per old track: continued by an object of this frame
  /// Per object that continues no track: the last time a walker it is a piece of moved (-inf: none).
  std::vector<double> inherited_moved;
  Points2 object_velocity;
  std::vector<bool> object_settled;
  std::vector<size_t> object_track;  ///< an object's place in the next tracks
};

namespace {
// Each field's parameter name: one prefix for the tracker's settings in every nodelet that tracks.
constexpr std::pair<double TrackerParams::*, const char*> kTrackerFields[] = {
    {&TrackerParams::cell_size, "tracker_cell_size"}, {&TrackerParams::max_object_size, "tracker_max_object_size"},
    {&TrackerParams::max_speed, "tracker_max_speed"}, {&TrackerParams::min_speed, "tracker_min_speed"},
    {&TrackerParams::history, "tracker_history"},     {&TrackerParams::coast_time, "tracker_coast_time"}};
}  // namespace

void TrackerParams::validate() const {
  for (const auto& [field, name] : kTrackerFields)
    if (!(this->*field > 0.0) || !std::isfinite(this->*field))
      throw ParameterError(std::string(name) + " must be > 0 and finite, got " + std::to_string(this->*field));
  if (!(min_speed < max_speed))
    throw ParameterError("tracker_min_speed must be below tracker_max_speed (" + std::to_string(max_speed) +
                         " m/s), got " + std::to_string(min_speed));
}

TrackerParams TrackerParams::from(const ParameterSource& source) {
  TrackerParams p;
  for (const auto& [field, name] : kTrackerFields) p.*field = source.get(name, p.*field);
  p.validate();
  return p;
}

ObstacleTracker::ObstacleTracker(const TrackerParams& params) : params_(params) { params_.validate(); }

void ObstacleTracker::setParams(const TrackerParams& params) {
  params.validate();
  params_ = params;
}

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

  Frame frame = groupIntoObjects(points);
  matchTracks(frame, time);
  findPiecesOfWalkers(frame, time);
  std::vector<Track> next = updateTracks(frame, time);
  addOutlines(frame, points, next);
  coastUnseen(frame, time, next);
  tracks_ = std::move(next);
  for (size_t k = 0; k < points.size(); ++k) {
    const int o = frame.object_of_point[k];
    if (o < 0) continue;
    velocity[k] = frame.object_velocity[static_cast<size_t>(o)];
    settled_[k] = frame.object_settled[static_cast<size_t>(o)];
  }
  return velocity;
}

bool ObstacleTracker::personSized(const Object& o) const { return o.size() <= params_.max_object_size; }

Point2 ObstacleTracker::predicted(const Track& t, double time) {
  const auto& last = t.centroids.back();
  return last.second + t.velocity * (time - last.first);
}

// Objects: connected components of the occupied cells.
ObstacleTracker::Frame ObstacleTracker::groupIntoObjects(const Points2& points) const {
  const OccupiedCells cells(points, params_.cell_size);
  const std::vector<int> object_of_cell = cells.components();
  Frame f;
  f.cell_point = cells.first_point;
  for (const int o : object_of_cell) f.objects.resize(std::max(f.objects.size(), static_cast<size_t>(o) + 1));
  f.object_of_point.assign(points.size(), -1);
  for (size_t k = 0; k < points.size(); ++k) {
    if (cells.of_point[k] == kNoRank) continue;
    const int o = object_of_cell[cells.of_point[k]];
    Object& object = f.objects[static_cast<size_t>(o)];
    object.sum += points[k];
    object.lo = object.lo.cwiseMin(points[k]);
    object.hi = object.hi.cwiseMax(points[k]);
    ++object.count;
    f.object_of_point[k] = o;
  }
  return f;
}

// Person-sized objects continue the nearest track that could have moved there, nearest pairs first.
void ObstacleTracker::matchTracks(Frame& f, double time) const {
  struct Pair {
    double distance;
    size_t object, track;
  };
  std::vector<Pair> pairs;
  for (size_t o = 0; o < f.objects.size(); ++o) {
    if (!personSized(f.objects[o])) continue;
    for (size_t t = 0; t < tracks_.size(); ++t) {
      const double d = (f.objects[o].centroid() - predicted(tracks_[t], time)).norm();
      // How far it may have gone since it was last seen: one frame, or longer for a track that coasted.
      const double unseen = time - tracks_[t].centroids.back().first;
      if (d <= params_.max_speed * unseen + params_.cell_size * 2.0) pairs.push_back({d, o, t});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.distance < b.distance; });
  f.track_of_object.assign(f.objects.size(), -1);
  f.track_taken.assign(tracks_.size(), false);
  for (const Pair& p : pairs) {
    if (f.track_of_object[p.object] >= 0 || f.track_taken[p.track]) continue;
    f.track_of_object[p.object] = static_cast<long>(p.track);
    f.track_taken[p.track] = true;
  }
}

// A new object next to someone who walks is a piece of them (the sliver of a walker leaving the sensor's view
// stands still at its edge, an arm split off): it is as unsettled as they are, not new and still.
void ObstacleTracker::findPiecesOfWalkers(Frame& f, double time) const {
  f.inherited_moved.assign(f.objects.size(), -std::numeric_limits<double>::infinity());
  for (size_t o = 0; o < f.objects.size(); ++o) {
    if (f.track_of_object[o] >= 0 || !personSized(f.objects[o])) continue;
    for (const Track& t : tracks_) {
      if (!(t.last_moved > -std::numeric_limits<double>::infinity())) continue;
      if ((f.objects[o].centroid() - predicted(t, time)).norm() <= params_.max_object_size)
        f.inherited_moved[o] = std::max(f.inherited_moved[o], t.last_moved);
    }
  }
}

// Every person-sized object becomes a track of the next frame: the one it continues, or a new one.
std::vector<ObstacleTracker::Track> ObstacleTracker::updateTracks(Frame& f, double time) {
  std::vector<Track> next;
  f.object_velocity.assign(f.objects.size(), Point2::Zero());
  f.object_settled.assign(f.objects.size(), true);
  f.object_track.assign(f.objects.size(), 0);
  for (size_t o = 0; o < f.objects.size(); ++o) {
    if (!personSized(f.objects[o])) continue;
    Track t;
    if (f.track_of_object[o] >= 0) {
      t = std::move(tracks_[static_cast<size_t>(f.track_of_object[o])]);
    } else {
      t.first_seen = time;
      t.last_moved = f.inherited_moved[o];
    }
    advance(t, f.objects[o].centroid(), time);
    f.object_velocity[o] = t.velocity;
    // Standing still for `history` since it was first seen, and for kSettleAfterMoving since it last moved: a
    // walker turning around is slow for a moment, and the sliver of one who walks out of the sensor's view
    // stands still at its edge; neither is settled for it.
    f.object_settled[o] = t.velocity.isZero() && time - t.first_seen >= params_.history &&
                          time - t.last_moved >= kSettleAfterMoving * params_.history;
    f.object_track[o] = next.size();
    next.push_back(std::move(t));
  }
  return next;
}

void ObstacleTracker::advance(Track& t, const Point2& centroid, double time) const {
  t.centroids.emplace_back(time, centroid);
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
}

void ObstacleTracker::addOutlines(const Frame& f, const Points2& points, std::vector<Track>& next) const {
  for (const size_t k : f.cell_point) {
    const auto o = static_cast<size_t>(f.object_of_point[k]);  // a cell's first point is in an object
    if (personSized(f.objects[o])) next[f.object_track[o]].outline.push_back(points[k]);
  }
}

// Someone walking who is not seen in this frame (gone round the robot's side, out of the sensor's view, or
// hidden for a moment) coasts on at their velocity for coast_time; bounded, so noise cannot pile them up.
void ObstacleTracker::coastUnseen(const Frame& f, double time, std::vector<Track>& next) {
  size_t coasting = 0;
  for (size_t t = 0; t < tracks_.size(); ++t) {
    Track& old_track = tracks_[t];
    if (f.track_taken[t] || old_track.velocity.isZero() || coasting >= kMaxCoasting) continue;
    const double unseen = time - old_track.centroids.back().first;
    if (unseen > params_.coast_time) continue;
    for (const Point2& p : old_track.outline)
      coasting_.push_back({p + unseen * old_track.velocity, old_track.velocity});
    next.push_back(std::move(old_track));
    ++coasting;
  }
}

}  // namespace depth_polygon_nav
