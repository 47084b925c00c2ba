#include "depth_polygon_nav/avoidance/path_follower.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "depth_polygon_nav/common/errors.hpp"
#include "depth_polygon_nav/polygon/polygon_ops.hpp"

namespace depth_polygon_nav {

namespace {

void requirePositive(double v, const char* name) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw ParameterError(std::string("path follower: ") + name + " must be a positive number, got " +
                         std::to_string(v));
}

double wrapPi(double a) { return std::atan2(std::sin(a), std::cos(a)); }

double clampAbs(double v, double limit) { return std::clamp(v, -limit, limit); }

}  // namespace

FollowerParams FollowerParams::from(const ParameterSource& source) {
  FollowerParams f;
  for (auto [field, name] : {std::pair{&f.lookahead, "lookahead"},
                             {&f.corner_cut, "corner_cut"},
                             {&f.max_linear, "max_linear"},
                             {&f.max_angular, "max_angular"},
                             {&f.max_linear_accel, "max_linear_accel"},
                             {&f.max_angular_accel, "max_angular_accel"},
                             {&f.goal_tolerance, "goal_tolerance"},
                             {&f.rotate_in_place_angle, "rotate_in_place_angle"},
                             {&f.sample_spacing, "sample_spacing"},
                             {&f.search_window, "search_window"}})
    *field = source.get(name, *field);
  f.goal_tolerance = source.get("xy_goal_tolerance", f.goal_tolerance);
  f.validate();
  return f;
}

void FollowerParams::validate() const {
  requirePositive(lookahead, "lookahead");
  requirePositive(corner_cut, "corner_cut");
  requirePositive(max_linear, "max_linear");
  requirePositive(max_angular, "max_angular");
  requirePositive(max_linear_accel, "max_linear_accel");
  requirePositive(max_angular_accel, "max_angular_accel");
  requirePositive(goal_tolerance, "xy_goal_tolerance");
  requirePositive(rotate_in_place_angle, "rotate_in_place_angle");
  requirePositive(sample_spacing, "sample_spacing");
  requirePositive(search_window, "search_window");
}

// ---------------------------------------------------------------------------------------------------------
SampledPath::SampledPath(const Path& path, double spacing) : points_(path.sample(spacing)) {
  s_.reserve(points_.size());
  double s = 0.0;
  for (size_t i = 0; i < points_.size(); ++i) {
    if (i > 0) s += (points_[i] - points_[i - 1]).norm();
    s_.push_back(s);
  }
}

size_t SampledPath::indexAt(double s) const {
  const auto it = std::upper_bound(s_.begin(), s_.end(), s);
  return it == s_.begin() ? 0 : static_cast<size_t>(it - s_.begin()) - 1;
}

Point2 SampledPath::at(double s) const {
  if (points_.empty()) return Point2(std::nan(""), std::nan(""));
  s = std::clamp(s, 0.0, length());
  const size_t i = indexAt(s);
  if (i + 1 >= points_.size()) return points_.back();
  const double span = s_[i + 1] - s_[i];
  const double f = span > 0.0 ? (s - s_[i]) / span : 0.0;
  return points_[i] + f * (points_[i + 1] - points_[i]);
}

double SampledPath::nearest(const Point2& p, double from, double to) const {
  if (points_.size() < 2) return 0.0;
  from = std::clamp(from, 0.0, length());
  to = std::clamp(to, from, length());
  double best_s = from, best_d = INFINITY;
  for (size_t i = indexAt(from); i + 1 < points_.size() && s_[i] <= to; ++i) {
    // Nearest point of the chord i, i+1 (projection clamped to it).
    const Point2 d = points_[i + 1] - points_[i];
    const double len2 = d.squaredNorm();
    const double f = len2 > 0.0 ? std::clamp((p - points_[i]).dot(d) / len2, 0.0, 1.0) : 0.0;
    const double dist = (points_[i] + f * d - p).norm();
    const double s = std::clamp(s_[i] + f * (s_[i + 1] - s_[i]), from, to);
    if (dist < best_d) {
      best_d = dist;
      best_s = s;
    }
  }
  return best_s;
}

Points2 SampledPath::slice(double from, double to) const {
  Points2 out;
  if (points_.empty()) return out;
  from = std::clamp(from, 0.0, length());
  to = std::clamp(to, from, length());
  out.push_back(at(from));
  for (size_t i = indexAt(from) + 1; i < points_.size() && s_[i] < to; ++i) out.push_back(points_[i]);
  out.push_back(at(to));
  return out;
}

// ---------------------------------------------------------------------------------------------------------
PathFollower::PathFollower(const FollowerParams& params) : params_(params) { params_.validate(); }

void PathFollower::setPath(const Path& path) {
  path_ = path;
  track_ = SampledPath(path, params_.sample_spacing);
  progress_ = 0.0;
  located_ = false;
  goal_reached_ = false;
}

void PathFollower::clearPath() { setPath(Path{}); }

void PathFollower::setParams(const FollowerParams& params) {
  params.validate();
  const bool resample = params.sample_spacing != params_.sample_spacing;
  params_ = params;
  // Progress is an arc length, so it stays valid on the path sampled anew.
  if (resample && hasPath()) track_ = SampledPath(path_, params_.sample_spacing);
}

VelocityCommand PathFollower::limited(const VelocityCommand& wanted, double dt) {
  dt = std::max(0.0, dt);
  VelocityCommand out;
  out.linear = std::clamp(clampAbs(wanted.linear, params_.max_linear), last_.linear - params_.max_linear_accel * dt,
                          last_.linear + params_.max_linear_accel * dt);
  out.angular =
      std::clamp(clampAbs(wanted.angular, params_.max_angular), last_.angular - params_.max_angular_accel * dt,
                 last_.angular + params_.max_angular_accel * dt);
  last_ = out;
  return out;
}

VelocityCommand PathFollower::brake(double dt) { return limited(VelocityCommand{}, dt); }

bool PathFollower::locate(const PlanarPose& pose) {
  if (track_.empty() || !isFinite(pose.position) || !std::isfinite(pose.yaw)) return false;
  // The first fix on a path searches all of it; later ones only a window ahead, so progress never jumps back.
  progress_ = located_ ? track_.nearest(pose.position, progress_, progress_ + params_.search_window)
                       : track_.nearest(pose.position, 0.0, track_.length());
  located_ = true;
  const double to_end = (track_.at(track_.length()) - pose.position).norm();
  const double remaining = track_.length() - progress_;
  // The approach profile of update() brakes for a point half the tolerance before the end, so braking from
  // here within the acceleration limit stops the robot inside the tolerance.
  if (to_end < params_.goal_tolerance && remaining < params_.lookahead) goal_reached_ = true;
  return true;
}

VelocityCommand PathFollower::update(const PlanarPose& pose, double dt) {
  if (!locate(pose) || goal_reached_) return brake(dt);
  const double to_end = (track_.at(track_.length()) - pose.position).norm();

  const Point2 target = track_.at(progress_ + steeringDistance());
  const Point2 d = target - pose.position;
  const double distance = d.norm();
  const double alpha = wrapPi(std::atan2(d.y(), d.x()) - pose.yaw);

  VelocityCommand wanted;
  if (std::abs(alpha) > params_.rotate_in_place_angle) {
    // The target is far off to the side or behind: turn on the spot before driving.
    wanted.angular = std::copysign(params_.max_angular, alpha);
  } else {
    // Pure pursuit: the circle through the robot, tangent to its heading, through the target.
    const double curvature = distance > 1e-9 ? 2.0 * std::sin(alpha) / distance : 0.0;
    // Brake so the robot could stop half the tolerance before the end (v^2 = 2 a d), creeping on until arrived.
    const double creep = 0.05;  // m/s
    const double stop_distance = std::max(0.0, to_end - 0.5 * params_.goal_tolerance);
    double v = std::min(params_.max_linear, std::max(creep, std::sqrt(2.0 * params_.max_linear_accel * stop_distance)));
    v = std::min(v, std::max(0.0, std::cos(alpha)) * params_.max_linear + 0.05);
    if (std::abs(curvature) * v > params_.max_angular) v = params_.max_angular / std::abs(curvature);
    // The acceleration limit applies to v; the turn rate follows the limited v to stay on the circle.
    v = std::clamp(v, last_.linear - params_.max_linear_accel * std::max(0.0, dt),
                   last_.linear + params_.max_linear_accel * std::max(0.0, dt));
    wanted.linear = v;
    wanted.angular = curvature * v;
  }
  return limited(wanted, dt);
}

double PathFollower::steeringDistance() const {
  // Pure pursuit drives roughly the chord to its target; round an obstacle's corner on an arc of robot_radius
  // a 0.4 m chord passes 10 cm inside the arc.
  const double step = params_.sample_spacing;
  for (double l = params_.lookahead; l > step; l -= step)
    if (followsChord(progress_, l)) return l;
  return std::min(step, params_.lookahead);
}

bool PathFollower::followsChord(double s, double l) const {
  const Points2 stretch = track_.slice(s, s + l);
  for (const Point2& p : stretch)
    if (pointSegmentDistance(p, stretch.front(), stretch.back()) > params_.corner_cut) return false;
  return true;
}

VelocityCommand PathFollower::turnBy(double yaw_error, double dt) {
  // The speed from which the turn can still stop on the heading (w^2 = 2 a phi), with a floor so it ends.
  const double w =
      std::min(params_.max_angular, std::max(0.1, std::sqrt(2.0 * params_.max_angular_accel * std::abs(yaw_error))));
  VelocityCommand wanted;
  wanted.angular = std::copysign(w, yaw_error);
  return limited(wanted, dt);
}

}  // namespace depth_polygon_nav
