#include "depth_polygon_nav/world/world_model.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <numeric>

#include "depth_polygon_nav/common/cell_key.hpp"

namespace depth_polygon_nav {

WorldUpdateMode worldUpdateModeFromString(const std::string& s) {
  std::string u(s);
  std::transform(u.begin(), u.end(), u.begin(), [](unsigned char c) { return std::toupper(c); });
  if (u == "AWR") return WorldUpdateMode::kAWR;
  if (u == "FRA") return WorldUpdateMode::kFRA;
  throw ParameterError("mode: '" + s + "' is neither AWR nor FRA");
}

const char* toString(WorldUpdateMode mode) { return mode == WorldUpdateMode::kAWR ? "AWR" : "FRA"; }

void WorldModelParams::validate() const {
  if (!std::isfinite(resolution) || resolution < 0.0)
    throw ParameterError("resolution: must be >= 0 m (0 disables dedup), got " + std::to_string(resolution));
  if (!(window_radius >= 0.0))  // +inf is allowed and means the same as 0
    throw ParameterError("window_radius: must be >= 0 m (0 disables the window), got " + std::to_string(window_radius));
  if (max_points == 0 || max_points > std::numeric_limits<uint32_t>::max())
    throw ParameterError("max_points: must be in [1, 2^32), got " + std::to_string(max_points));
  if (!std::isfinite(decay_time) || decay_time < 0.0)
    throw ParameterError("decay_time: must be >= 0 s, got " + std::to_string(decay_time));
}

void checkFootprint(const ViewFootprint& f) {
  const size_t n = f.bearings.size();
  if (f.near.size() != n || f.far.size() != n)
    throw InputError("view footprint: bearings, near and far differ in length (" + std::to_string(n) + ", " +
                     std::to_string(f.near.size()) + ", " + std::to_string(f.far.size()) + ")");
  if (!isFinite(f.apex) || !std::isfinite(f.centre_bearing))
    throw InputError("view footprint: apex or centre_bearing is not finite");
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(f.bearings[i]) || !std::isfinite(f.near[i]) || !std::isfinite(f.far[i]))
      throw InputError("view footprint: bearing, near or far " + std::to_string(i) + " is not finite");
    if (i > 0 && !(f.bearings[i] > f.bearings[i - 1]))
      throw InputError("view footprint: bearings do not increase at index " + std::to_string(i));
  }
}

ViewFootprint laserFreeSpace(const Point2& origin, double yaw, double angle_min, double angle_increment,
                             const std::vector<float>& ranges, double range_min, double range_max, double margin) {
  if (!(std::abs(angle_increment) > 0.0) || !std::isfinite(angle_increment) || !std::isfinite(angle_min))
    throw InputError("laser scan: angle_increment must be finite and non-zero");
  if (!isFinite(origin) || !std::isfinite(yaw)) throw InputError("laser scan: the laser pose is not finite");
  ViewFootprint f;
  f.apex = origin;
  f.centre_bearing = yaw;
  const size_t n = ranges.size();
  f.bearings.resize(n);
  f.near.resize(n);
  f.far.resize(n);
  const double near = std::max(0.0, std::isfinite(range_min) ? range_min : 0.0);
  for (size_t k = 0; k < n; ++k) {
    // Bearings must increase: a scan turning clockwise is read backwards.
    const size_t i = angle_increment > 0.0 ? k : n - 1 - k;
    f.bearings[k] = angle_min + angle_increment * static_cast<double>(i);
    const double r = ranges[i];
    double free_to = 0.0;  // nothing seen
    if (std::isinf(r) && r > 0.0) {
      free_to = range_max;  // no echo: free as far as the laser reaches
    } else if (std::isfinite(r) && r >= range_min) {
      free_to = r > range_max ? range_max : r - margin;
    }
    f.near[k] = near;
    f.far[k] = std::isfinite(free_to) ? std::max(0.0, free_to) : 0.0;
  }
  return f;
}

ViewFootprint laserFreeSpace(const PlanarScan& scan, const ScanPose& pose, double margin) {
  const double sign = pose.upside_down ? -1.0 : 1.0;
  return laserFreeSpace(pose.origin, pose.yaw, sign * scan.angle_min, sign * scan.angle_increment, scan.ranges,
                        scan.range_min, scan.range_max, margin);
}

WorldModelParams WorldModelParams::from(const ParameterSource& source) {
  WorldModelParams p;
  p.mode = worldUpdateModeFromString(source.get("mode", toString(p.mode)));
  p.resolution = source.get("resolution", p.resolution);
  p.window_radius = source.get("window_radius", p.window_radius);
  const int max_points = source.get("max_points", static_cast<int>(p.max_points));
  if (max_points <= 0) throw ParameterError("max_points: must be positive, got " + std::to_string(max_points));
  p.max_points = static_cast<size_t>(max_points);
  p.decay_time = source.get("decay_time", p.decay_time);
  p.validate();
  return p;
}

namespace {

constexpr double kPi = 3.14159265358979323846;

/// A cheap, conservative test in front of ViewFootprint::contains(): the annulus between the smallest near
/// and largest far range, and (when the view spans less than a half-turn) the wedge between the outer
/// bearings. Everything contains() accepts passes; most stored points of a sweep fail in a few flops.
class FootprintBound {
 public:
  explicit FootprintBound(const ViewFootprint& f) : apex_(f.apex) {
    if (f.empty() || f.near.size() != f.bearings.size() || f.far.size() != f.bearings.size()) return;
    double r_min = std::numeric_limits<double>::infinity(), r_max = 0.0, max_step = 0.0;
    for (size_t i = 0; i < f.bearings.size(); ++i) {
      r_min = std::min(r_min, f.near[i]);
      r_max = std::max(r_max, f.far[i]);
      if (i > 0) max_step = std::max(max_step, f.bearings[i] - f.bearings[i - 1]);
    }
    if (!(r_max > 0.0)) return;
    // A chord between two samples comes nearer to the apex than either end, by at most cos(step / 2).
    r_min = std::max(0.0, r_min * std::cos(std::min(max_step, kPi) / 2.0)) - kSlack;
    r_max += kSlack;
    r_min2_ = r_min > 0.0 ? r_min * r_min : 0.0;
    r_max2_ = r_max * r_max;
    const double lo = f.centre_bearing + f.bearings.front(), hi = f.centre_bearing + f.bearings.back();
    wedge_ = hi - lo < kPi - 1e-6;
    if (wedge_) {
      lo_ = Point2(std::cos(lo - kAngleSlack), std::sin(lo - kAngleSlack));
      hi_ = Point2(std::cos(hi + kAngleSlack), std::sin(hi + kAngleSlack));
    }
    usable_ = true;
  }

  bool mayContain(const Point2& p) const {
    if (!usable_) return false;
    const Point2 v = p - apex_;
    const double d2 = v.squaredNorm();
    if (d2 > r_max2_ || d2 < r_min2_) return false;
    if (!wedge_) return true;
    return lo_.x() * v.y() - lo_.y() * v.x() >= 0.0 && v.x() * hi_.y() - v.y() * hi_.x() >= 0.0;
  }

 private:
  static constexpr double kSlack = 1e-6;       // m
  static constexpr double kAngleSlack = 1e-6;  // rad
  Point2 apex_;
  bool usable_ = false, wedge_ = false;
  double r_min2_ = 0.0, r_max2_ = 0.0;
  Point2 lo_{1, 0}, hi_{1, 0};
};

}  // namespace

WorldModel::WorldModel(const WorldModelParams& params) : params_(params) { params_.validate(); }

WorldModel::CellKey WorldModel::cellOf(const Point2& p) const {
  // Every stored point is finite and has a cell: one beyond the key's range (10,000 km at 1 cm) shares the
  // outermost cell of its row or column.
  constexpr double kLimit = kMaxCellIndex - 1.0;
  const auto index = [&](double v) { return std::clamp(std::floor(v / params_.resolution), -kLimit, kLimit); };
  return packCell(index(p.x()), index(p.y())).value_or(0);
}

bool WorldModel::insert(const Point2& p, double time, LastCell& last) {
  if (dedup()) {
    const CellKey key = cellOf(p);
    // Neighbouring pixels of a depth row mostly fall into one cell: skip the hash lookup for them.
    if (last.valid && last.key == key) return false;
    last = {key, true};
    const auto [it, inserted] = cells_.try_emplace(key, static_cast<uint32_t>(points_.size()));
    if (!inserted) {
      confirmed_[it->second] = std::max(confirmed_[it->second], time);  // seen again: confirmed
      return false;
    }
    keys_.push_back(key);
  }
  points_.push_back(p);
  confirmed_.push_back(time);
  return true;
}

void WorldModel::removeAt(size_t i) {
  const size_t last = points_.size() - 1;
  if (dedup()) {
    cells_.erase(keys_[i]);
    if (i != last) {
      keys_[i] = keys_[last];
      cells_[keys_[i]] = static_cast<uint32_t>(i);
    }
    keys_.pop_back();
  }
  if (i != last) {
    points_[i] = points_[last];
    confirmed_[i] = confirmed_[last];
  }
  points_.pop_back();
  confirmed_.pop_back();
}

size_t WorldModel::removeInside(const ViewFootprint& area, double older_than) {
  const FootprintBound bound(area);
  size_t removed = 0;
  for (size_t i = points_.size(); i-- > 0;) {  // descending: see enforceCapacity()
    if (confirmed_[i] < older_than && bound.mayContain(points_[i]) && area.contains(points_[i])) {
      removeAt(i);
      ++removed;
    }
  }
  return removed;
}

size_t WorldModel::forget(const ViewFootprint& free_space, double time) {
  const size_t removed = removeInside(free_space, time - params_.decay_time);
  if (removed > 0) ++revision_;
  last_time_ = std::max(last_time_, time);
  return removed;
}

size_t WorldModel::enforceCapacity(const Point2& robot_xy) {
  if (points_.size() <= params_.max_points) return 0;
  std::vector<double> d2(points_.size());
  for (size_t i = 0; i < points_.size(); ++i) d2[i] = (points_[i] - robot_xy).squaredNorm();
  std::vector<uint32_t> order(points_.size());
  std::iota(order.begin(), order.end(), 0u);
  std::nth_element(order.begin(), order.begin() + static_cast<long>(params_.max_points), order.end(),
                   [&](uint32_t a, uint32_t b) { return d2[a] < d2[b]; });
  std::vector<char> drop(points_.size(), 0);
  for (size_t k = params_.max_points; k < order.size(); ++k) drop[order[k]] = 1;
  // Descending, so the element removeAt() moves into slot i has already been visited (and kept).
  const size_t before = points_.size();
  for (size_t i = points_.size(); i-- > 0;)
    if (drop[i]) removeAt(i);
  return before - points_.size();
}

WorldUpdateStats WorldModel::update(const Points2& points, const ViewFootprint& footprint, const Point2& robot_xy,
                                    double time) {
  WorldUpdateStats s;
  s.input = points.size();
  const bool window = params_.window_radius > 0.0 && std::isfinite(params_.window_radius) && isFinite(robot_xy);
  const double r2 = params_.window_radius * params_.window_radius;
  const bool fra = params_.mode == WorldUpdateMode::kFRA;
  // Without decay, what is in view goes before the frame adds its points (a moved point takes its new place);
  // with decay the frame first confirms what it sees again, and only the unconfirmed old points go.
  const bool forget_first = fra && params_.decay_time <= 0.0;
  const FootprintBound bound(footprint);
  if (isFinite(robot_xy)) last_robot_ = robot_xy;
  last_time_ = std::max(last_time_, time);

  for (size_t i = points_.size(); i-- > 0;) {  // descending: see enforceCapacity()
    const Point2& p = points_[i];
    if (window && (p - robot_xy).squaredNorm() > r2) {
      removeAt(i);
      ++s.removed_outside_window;
    } else if (forget_first && bound.mayContain(p) && footprint.contains(p)) {
      removeAt(i);
      ++s.removed_in_view;
    }
  }

  LastCell last;
  for (const Point2& p : points) {
    if (!isFinite(p)) {
      ++s.invalid;
    } else if (window && (p - robot_xy).squaredNorm() > r2) {
      ++s.outside_window;
    } else if (insert(p, time, last)) {
      ++s.added;
    } else {
      ++s.deduplicated;
    }
  }
  if (fra && !forget_first) s.removed_in_view = removeInside(footprint, time - params_.decay_time);
  s.removed_over_capacity = enforceCapacity(robot_xy);
  s.total = points_.size();
  if (s.added + s.removed_in_view + s.removed_outside_window + s.removed_over_capacity > 0) ++revision_;
  return s;
}

size_t WorldModel::replace(const Points2& points) {
  WorldModel fresh(params_);
  LastCell last;
  for (const Point2& p : points)
    if (isFinite(p)) fresh.insert(p, last_time_, last);
  fresh.enforceCapacity(last_robot_);
  // Only non-throwing moves from here on.
  points_.swap(fresh.points_);
  confirmed_.swap(fresh.confirmed_);
  keys_.swap(fresh.keys_);
  cells_.swap(fresh.cells_);
  ++revision_;
  return points_.size();
}

void WorldModel::setParams(const WorldModelParams& params) {
  params.validate();
  if (params.resolution != params_.resolution) {
    WorldModel rebinned(params);
    LastCell last;
    for (size_t i = 0; i < points_.size(); ++i) rebinned.insert(points_[i], confirmed_[i], last);
    points_.swap(rebinned.points_);
    confirmed_.swap(rebinned.confirmed_);
    keys_.swap(rebinned.keys_);
    cells_.swap(rebinned.cells_);
    ++revision_;
  }
  params_ = params;
}

void WorldModel::clear() {
  points_.clear();
  confirmed_.clear();
  keys_.clear();
  cells_.clear();
  ++revision_;
}

}  // namespace depth_polygon_nav
