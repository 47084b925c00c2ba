#include "depth_polygon_nav/avoidance/motion_prediction.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "depth_polygon_nav/avoidance/stopwatch.hpp"
#include "depth_polygon_nav/common/errors.hpp"
#include "depth_polygon_nav/polygon/polygon_ops.hpp"  // pointSegmentDistance

namespace depth_polygon_nav {

namespace {
// Numerics, not settings: s between the predicted positions compared (someone walking and the robot close in by
// less than 10 cm from one to the next, well inside the clearance kept), and the longest drive a plan is stepped
// through (a huge drive_time would otherwise take as many steps).
constexpr double kTimeStep = 0.05;
constexpr double kMaxDriveTime = 1e3;

/// Takes `slack` at time `t` into the plan's outcome: the least slack, and the first time it is negative.
void note(PlanOutcome& out, double slack, double t) {
  out.slack = std::min(out.slack, slack);
  if (slack < 0.0 && out.conflict == kNoConflict) out.conflict = t;
}

/// Where the robot comes to stand at `robot` (at time `t`): not in anyone's way, whichever way along it they walk
/// on or back (their line taken at walking_speed at least), nor where someone crossing walked lately (they walk
/// back the same way).
void noteStandingPlace(PlanOutcome& out, const Point2& robot, double t, const MovingPoints& moving,
                       const Points2& walked, double lane_reach, double stand_time,
                       const PredictionParams& prediction) {
  for (const MovingPoint& m : moving) {
    const double speed = m.velocity.norm();
    if (!(speed > 0.0)) continue;
    const Point2 p = predictedPosition(m, t);
    const Point2 w = m.velocity * (std::max(speed, prediction.walking_speed) / speed * stand_time);
    note(out, pointSegmentDistance(robot, p - w, p + w) - lane_reach, t);
  }
  for (const Point2& q : walked) note(out, (q - robot).norm() - lane_reach, t);
}
}  // namespace

void PredictionParams::validate() const {
  for (const auto& [value, name] : {std::pair{clearance_growth, "clearance_growth"},
                                    {wall_turn_distance, "wall_turn_distance"},
                                    {walker_half_width, "walker_half_width"},
                                    {walker_outline, "walker_outline"},
                                    {walking_speed, "walking_speed"}}) {
    if (!(value >= 0.0) || !std::isfinite(value))
      throw ParameterError(std::string("motion prediction: ") + name + " must be >= 0, got " + std::to_string(value));
  }
}

PredictionParams PredictionParams::from(const ParameterSource& source) {
  PredictionParams p;
  for (auto [field, name] : {std::pair{&p.clearance_growth, "clearance_growth"},
                             {&p.wall_turn_distance, "wall_turn_distance"},
                             {&p.walker_half_width, "walker_half_width"},
                             {&p.walker_outline, "walker_outline"},
                             {&p.walking_speed, "walking_speed"}})
    *field = source.get(name, *field);
  p.validate();
  return p;
}

Point2 predictedPosition(const MovingPoint& m, double t) {
  const double speed = m.velocity.norm();
  const double walked = speed * t;
  if (!(walked > m.turn_after)) return m.position + t * m.velocity;
  return m.position + (2.0 * m.turn_after - walked) / speed * m.velocity;
}

double turnDistance(const Point2& position, const Point2& velocity, const Points2& obstacles, double reach,
                    const PredictionParams& prediction) {
  const double speed = velocity.norm();
  if (!(speed > 0.0)) return std::numeric_limits<double>::infinity();
  const Point2 u = velocity / speed;
  double nearest = std::numeric_limits<double>::infinity();
  for (const Point2& q : obstacles) {
    const Point2 d = q - position;
    const double ahead = d.dot(u);
    if (ahead <= prediction.walker_outline || ahead >= nearest || ahead > reach) continue;
    if (std::abs(u.x() * d.y() - u.y() * d.x()) < prediction.walker_half_width) nearest = ahead;
  }
  return std::max(0.0, nearest - prediction.wall_turn_distance);
}

PlanOutcome predictPlan(const SampledPath& track, double s0, double v0, double drive_time, const FollowerParams& limits,
                        const MovingPoints& moving, double clearance, double stand_time, const Points2& walked,
                        const PredictionParams& prediction) {
  PlanOutcome out;
  if ((moving.empty() && walked.empty()) || track.empty() || !(stand_time > 0.0)) return out;
  const double a = limits.max_linear_accel;
  double s = s0, v = std::max(0.0, v0);
  // Driving, braking (at most max_linear / a), then standing: the steps of the whole plan, bounded.
  const double stop_time = a > 0.0 ? limits.max_linear / a : 0.0;
  const int steps =
      static_cast<int>(std::ceil((std::min(drive_time, kMaxDriveTime) + stop_time + stand_time) / kTimeStep));
  Stopwatch standing;  // since the robot stands
  if (!(v > 0.0 || drive_time > 0.0)) standing.start(0.0);
  const double lane_reach = clearance + prediction.clearance_growth * stand_time;
  for (int k = 0; k <= steps; ++k) {
    const double t = k * kTimeStep;
    const Point2 robot = track.at(s);
    const double reach = clearance + prediction.clearance_growth * std::min(t, stand_time);
    for (const MovingPoint& m : moving) note(out, (predictedPosition(m, t) - robot).norm() - reach, t);
    if (standing.ranFor(stand_time, t)) break;
    if (standing.running() && *standing.elapsed(t) < 0.5 * kTimeStep)
      noteStandingPlace(out, robot, t, moving, walked, lane_reach, stand_time, prediction);
    // The speed over the next step: on towards max_linear while driving, down to zero after.
    const double v_next =
        t < drive_time ? std::min(limits.max_linear, v + a * kTimeStep) : std::max(0.0, v - a * kTimeStep);
    const double s_next = std::min(track.length(), s + 0.5 * (v + v_next) * kTimeStep);
    if (!standing.running() && (s_next == s || (v_next == 0.0 && t >= drive_time))) standing.start(t + kTimeStep);
    s = s_next;
    v = v_next;
  }
  return out;
}

}  // namespace depth_polygon_nav
