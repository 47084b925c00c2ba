// A scripted run: where the robot starts, how it drives and where the pan/tilt head looks, segment by
// segment, and which sensor streams are sampled at which rates. dpn simulate turns one into a rosbag.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "depth_polygon_nav/sim/robot_model.hpp"

namespace depth_polygon_nav::sim {

class Simulator;

struct ScriptSegment {
  double duration = 0.0;  ///< s, > 0
  Twist2 cmd;             ///< held for the whole segment
  /// Reported head targets (rad, tilt positive = down); NaN keeps the previous target.
  double pan = std::numeric_limits<double>::quiet_NaN();
  double tilt = std::numeric_limits<double>::quiet_NaN();
  double depth_rate = -1.0;  ///< Hz during this segment; < 0 = the script's default, 0 = no depth
  bool snapshot = false;     ///< one depth frame just before the segment ends (the head has settled)
};

struct SensorRates {
  double pose = 20.0;          ///< Hz, world -> base_footprint on /tf
  double joint_states = 30.0;  ///< Hz, /joint_states
  double scan = 10.0;          ///< Hz, /scan
  double depth = 0.0;          ///< Hz, depth + camera_info, unless a segment says otherwise
  void validate() const;
};

struct Script {
  std::string name;
  Pose2 start;
  DriveMode drive = DriveMode::kDifferential;
  double start_pan = 0.0;    ///< rad, reported
  double start_tilt = 0.0;   ///< rad, reported
  double start_time = 10.0;  ///< s, ROS time stamp of the run's beginning (bags cannot start at 0)
  SensorRates rates;
  std::vector<ScriptSegment> segments;

  double duration() const;
  /// Index of the segment running at run time t (the last one after the end).
  size_t segmentAt(double t) const;
  double segmentStart(size_t index) const;
  double depthRate(size_t index) const;
  void validate() const;  ///< throws InputError naming the segment
};

/// Advances the simulator to run time t, applying each segment's command and head targets on the way.
void runScript(const Script& script, Simulator& sim, double t);

}  // namespace depth_polygon_nav::sim

#include "depth_polygon_nav/sim/sensor_schedule.hpp"

namespace depth_polygon_nav::sim {
/// Every message time of a scripted run: joint states from 0 until one period past the end, poses until two
/// periods past the last joint state (so every sensor stamp has a pose on both sides), scans over the run, depth frames
/// per segment and snapshots.
SensorSchedule scriptSchedule(const Script& script);
}  // namespace depth_polygon_nav::sim
