// Kinematics of the simulated robot (a Pioneer P3-DX base, optionally holonomic as the thesis's planner
// assumes) and of its pan/tilt head. Both integrate commanded velocities/targets over time steps.
#pragma once

#include <string>

#include "depth_polygon_nav/common/geometry.hpp"

namespace depth_polygon_nav::sim {

struct Pose2 {
  double x = 0, y = 0, yaw = 0;
};

/// Body-frame velocity command: vx forward, vy left (holonomic only), wz counter-clockwise.
struct Twist2 {
  double vx = 0, vy = 0, wz = 0;
};

enum class DriveMode { kDifferential, kHolonomic };
/// "differential" or "holonomic"; throws InputError otherwise.
DriveMode driveModeFromString(const std::string& s);

struct RobotParams {
  DriveMode drive = DriveMode::kDifferential;
  double radius = 0.25;       ///< m, the P3-DX footprint as a disc
  double max_linear = 0.75;   ///< m/s (P3-DX top speed is about 1.2 m/s; indoor limit)
  double max_angular = 1.75;  ///< rad/s
  void validate() const;
};

class RobotModel {
 public:
  explicit RobotModel(const RobotParams& params = {}, const Pose2& start = {});
  /// Clamps the command to the limits (vy = 0 for differential drive) and keeps it until changed.
  void setCommand(const Twist2& cmd);
  /// Integrates the current command exactly (arcs for constant vx, wz) over dt seconds.
  void step(double dt);
  const Pose2& pose() const { return pose_; }
  void setPose(const Pose2& p) { pose_ = p; }
  const Twist2& command() const { return cmd_; }
  const RobotParams& params() const { return params_; }

 private:
  RobotParams params_;
  Pose2 pose_;
  Twist2 cmd_;
};

struct PanTiltParams {
  double max_speed = 1.0;                    ///< rad/s per joint (a PTU-D46 turns at about 60 deg/s)
  double pan_min = -2.775, pan_max = 2.775;  ///< rad
  double tilt_min = -0.5, tilt_max = 0.8;    ///< rad, reported tilt (positive = looking down)
  void validate() const;
};

/// Reported joint angles (what the unit says, without RobotGeometry::tilt_offset) moving towards targets.
class PanTiltModel {
 public:
  explicit PanTiltModel(const PanTiltParams& params = {}, double pan = 0, double tilt = 0);
  void setTarget(double pan, double tilt);  ///< clamped to the limits
  void step(double dt);
  double pan() const { return pan_; }
  double tilt() const { return tilt_; }
  double panVelocity() const { return pan_vel_; }
  double tiltVelocity() const { return tilt_vel_; }
  bool settled() const { return pan_ == target_pan_ && tilt_ == target_tilt_; }

 private:
  PanTiltParams params_;
  double pan_, tilt_, target_pan_, target_tilt_;
  double pan_vel_ = 0, tilt_vel_ = 0;
};

}  // namespace depth_polygon_nav::sim
