#include "depth_polygon_nav/avoidance/motion_prediction.hpp"

#include <algorithm>
#include <cmath>

#include "depth_polygon_nav/polygon/polygon_ops.hpp"  // pointSegmentDistance

namespace depth_polygon_nav {

namespace {
constexpr double kTimeStep = 0.05;  // s between the predicted positions compared
// Someone walking changes speed and heading: the predicted position is trusted less the further ahead it lies.
constexpr double kGrowth = 0.1;  // m of extra clearance per second ahead
// People turn around at about arm's length from a wall: their centre ~0.5 m from it, so the side of them that
// is seen (facing the robot, ~0.2 m behind their centre) ~0.75 m; what lies beside their line within their
// shoulder width stops them too. Turning early is the cautious guess: they are predicted back sooner.
constexpr double kTurnBefore = 0.75;  // m between the point seen of them and the obstacle when they turn
constexpr double kShoulder = 0.3;     // m either side of their line
// m ahead of the point seen: static points this close are the person's own outline (parts the tracker has
// not joined to them yet) as often as a wall they are about to turn at; they are not taken for a wall.
constexpr double kOwnOutline = 0.3;
constexpr double kWalkingSpeed = 1.0;  // m/s a person's line of walking is taken at, at least
}  // namespace

Point2 predictedPosition(const MovingPoint& m, double t) {
  const double speed = m.velocity.norm();
  const double walked = speed * t;
  if (!(walked > m.turn_after)) return m.position + t * m.velocity;
  return m.position + (2.0 * m.turn_after - walked) / speed * m.velocity;
}

double turnDistance(const Point2& position, const Point2& velocity, const Points2& obstacles, double reach) {
  const double speed = velocity.norm();
  if (!(speed > 0.0)) return std::numeric_limits<double>::infinity();
  const Point2 u = velocity / speed;
  double nearest = std::numeric_limits<double>::infinity();
  for (const Point2& q : obstacles) {
    const Point2 d = q - position;
    const double ahead = d.dot(u);
    if (ahead <= kOwnOutline || ahead >= nearest || ahead > reach) continue;
    if (std::abs(u.x() * d.y() - u.y() * d.x()) < kShoulder) nearest = ahead;
  }
  return std::max(0.0, nearest - kTurnBefore);
}

PlanOutcome predictPlan(const SampledPath& track, double s0, double v0, double drive_time, const FollowerParams& limits,
                        const MovingPoints& moving, double clearance, double stand_time, const Points2& walked) {
  PlanOutcome out;
  if ((moving.empty() && walked.empty()) || track.empty() || !(stand_time > 0.0)) return out;
  const double a = limits.max_linear_accel;
  double s = s0, v = std::max(0.0, v0);
  // Driving, braking (at most max_linear / a), then standing: the steps of the whole plan, bounded.
  const double stop_time = a > 0.0 ? limits.max_linear / a : 0.0;
  const int steps = static_cast<int>(std::ceil((std::min(drive_time, 1e3) + stop_time + stand_time) / kTimeStep));
  double stopped_at = v > 0.0 || drive_time > 0.0 ? -1.0 : 0.0;
  auto note = [&out](double slack, double t) {
    out.slack = std::min(out.slack, slack);
    if (slack < 0.0 && out.conflict == kNoConflict) out.conflict = t;
  };
  for (int k = 0; k <= steps; ++k) {
    const double t = k * kTimeStep;
    const Point2 robot = track.at(s);
    const double reach = clearance + kGrowth * std::min(t, stand_time);
    for (const MovingPoint& m : moving) note((predictedPosition(m, t) - robot).norm() - reach, t);
    if (stopped_at >= 0.0 && t - stopped_at >= stand_time) break;
    if (stopped_at >= 0.0 && t - stopped_at < 0.5 * kTimeStep) {
      // Where the robot comes to stand: not in anyone's way, whichever way along it they walk on or back (a
      // velocity measured while they turn is slow: their line is taken at walking speed), nor where someone
      // crossing walked lately (they walk back the same way).
      const double lane_reach = clearance + kGrowth * stand_time;
      for (const MovingPoint& m : moving) {
        const double speed = m.velocity.norm();
        if (!(speed > 0.0)) continue;
        const Point2 p = predictedPosition(m, t), w = m.velocity * (std::max(speed, kWalkingSpeed) / speed * stand_time);
        note(pointSegmentDistance(robot, p - w, p + w) - lane_reach, t);
      }
      for (const Point2& q : walked) note((q - robot).norm() - lane_reach, t);
    }
    // The speed over the next step: on towards max_linear while driving, down to zero after.
    const double v_next =
        t < drive_time ? std::min(limits.max_linear, v + a * kTimeStep) : std::max(0.0, v - a * kTimeStep);
    const double s_next = std::min(track.length(), s + 0.5 * (v + v_next) * kTimeStep);
    if (stopped_at < 0.0 && (s_next == s || (v_next == 0.0 && t >= drive_time))) stopped_at = t + kTimeStep;
    s = s_next;
    v = v_next;
  }
  return out;
}

}  // namespace depth_polygon_nav
