#include "depth_polygon_nav/sim/script.hpp"

#include <algorithm>
#include <cmath>

#include "depth_polygon_nav/perception/camera_model.hpp"
#include "depth_polygon_nav/sim/simulator.hpp"

namespace depth_polygon_nav::sim {

void SensorRates::validate() const {
  for (double r : {pose, joint_states, scan, depth})
    if (!(std::isfinite(r) && r >= 0)) throw InputError("sensor rates must be finite and >= 0");
  if (!(pose > 0)) throw InputError("the pose rate must be positive: every sensor needs poses around it");
  if (!(joint_states > 0)) throw InputError("the joint_states rate must be positive: the head tf needs it");
}

double Script::duration() const {
  double d = 0;
  for (const auto& s : segments) d += s.duration;
  return d;
}

size_t Script::segmentAt(double t) const {
  double t0 = 0;
  for (size_t i = 0; i < segments.size(); ++i) {
    t0 += segments[i].duration;
    if (t < t0) return i;
  }
  return segments.empty() ? 0 : segments.size() - 1;
}

double Script::segmentStart(size_t index) const {
  double t0 = 0;
  for (size_t i = 0; i < index && i < segments.size(); ++i) t0 += segments[i].duration;
  return t0;
}

double Script::depthRate(size_t index) const {
  const double r = segments.at(index).depth_rate;
  return r < 0 ? rates.depth : r;
}

void Script::validate() const {
  if (segments.empty()) throw InputError("script '" + name + "' has no segments");
  if (!(std::isfinite(start.x) && std::isfinite(start.y) && std::isfinite(start.yaw)))
    throw InputError("script start pose is not finite");
  if (!(std::isfinite(start_time) && start_time > 0)) throw InputError("script start_time must be positive");
  rates.validate();
  for (size_t i = 0; i < segments.size(); ++i) {
    const auto& s = segments[i];
    const std::string what = "segment " + std::to_string(i);
    if (!(std::isfinite(s.duration) && s.duration > 0)) throw InputError(what + ": duration must be positive");
    if (!(std::isfinite(s.cmd.vx) && std::isfinite(s.cmd.vy) && std::isfinite(s.cmd.wz)))
      throw InputError(what + ": velocity is not finite");
    if (!std::isfinite(s.depth_rate)) throw InputError(what + ": depth_rate is not finite");
    if (drive == DriveMode::kDifferential && s.cmd.vy != 0) throw InputError(what + ": vy needs drive: holonomic");
  }
}

void runScript(const Script& script, Simulator& sim, double t) {
  while (sim.time() < t) {
    const size_t i = script.segmentAt(sim.time());
    const ScriptSegment& seg = script.segments[i];
    sim.robot().setCommand(seg.cmd);
    sim.ptu().setTarget(seg.pan, seg.tilt);
    const double seg_end = script.segmentStart(i) + seg.duration;
    // Past the last segment the robot stops (and the head holds).
    if (i + 1 == script.segments.size() && sim.time() >= seg_end) sim.robot().setCommand(Twist2{});
    sim.advanceTo(sim.time() < seg_end ? std::min(t, seg_end) : t);
  }
}

}  // namespace depth_polygon_nav::sim

namespace depth_polygon_nav::sim {

SensorSchedule scriptSchedule(const Script& script) {
  // Phases keep the streams apart: no sensor stamp equals a pose stamp.
  constexpr double kJointPhase = 0.004, kScanPhase = 0.013, kDepthPhase = 0.021;
  const double end = script.duration();
  // Joint states go on one period past the end so every depth frame has a head reading after it, and
  // poses two periods past the last joint state.
  const double joints_end = end + 1.0 / script.rates.joint_states;
  const double poses_end = joints_end + 2.0 / script.rates.pose;
  SensorSchedule s;
  s.addPeriodic(Stream::kPose, script.rates.pose, 0.0, 0.0, poses_end);
  s.addPeriodic(Stream::kJointStates, script.rates.joint_states, kJointPhase, 0.0, joints_end);
  s.addPeriodic(Stream::kScan, script.rates.scan, kScanPhase, 0.0, end);
  for (size_t i = 0; i < script.segments.size(); ++i) {
    const double t0 = script.segmentStart(i), t1 = t0 + script.segments[i].duration;
    s.addPeriodic(Stream::kDepth, script.depthRate(i), kDepthPhase, t0, t1);
    if (script.segments[i].snapshot) s.addAt(Stream::kDepth, std::max(t0, t1 - kDepthPhase));
  }
  return s;
}

}  // namespace depth_polygon_nav::sim
