// The simulated robot in its scene: a P3-DX base, a planar laser and a Kinect on a pan/tilt unit (the head
// chain of RobotGeometry). Time advances explicitly; each sensor draws its noise from its own seeded
// generator, so the same calls in the same order give the same data.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <random>
#include <vector>

#include "depth_polygon_nav/perception/camera_model.hpp"
#include "depth_polygon_nav/perception/robot_geometry.hpp"
#include "depth_polygon_nav/sim/depth_renderer.hpp"
#include "depth_polygon_nav/sim/ground_truth.hpp"
#include "depth_polygon_nav/sim/kinect_error_model.hpp"
#include "depth_polygon_nav/sim/laser_scanner.hpp"
#include "depth_polygon_nav/sim/robot_model.hpp"
#include "depth_polygon_nav/sim/scene.hpp"

namespace depth_polygon_nav::sim {

/// How the wheel odometry of the simulated base errs (REP-105: odom drifts, map -> odom corrects it). Per
/// metre driven the odometry reports (1 + scale_error) metres and turns yaw_drift rad more than the robot
/// did. Both 0: odom and map coincide.
struct OdometryDrift {
  double scale_error = 0.0;
  double yaw_drift = 0.0;  ///< rad per metre driven
  void validate() const;
};

struct SimulatorConfig {
  CameraModel camera = CameraModel::kinect();
  RobotGeometry geometry;
  KinectErrorParams kinect;
  LaserParams laser;
  /// base_link -> laser translation; z = 0.06 puts the scan plane 0.3 m above the floor.
  Eigen::Vector3d laser_offset{0.12, 0.0, 0.06};
  /// IR projector to IR camera distance (m) along optical +x; 0 = no structured-light shadows.
  double projector_baseline = 0.075;
  RobotParams robot;
  PanTiltParams ptu;
  OdometryDrift odometry;
  uint64_t seed = 1;
  double max_step = 0.01;  ///< s, longest integration step
  /// A step that would move the robot into an obstacle is undone and the robot stops (a bumper), instead
  /// of driving through it. inCollision() stays true only if it started inside.
  bool stop_at_obstacles = false;
  void validate() const;
};

class Simulator {
 public:
  Simulator(Scene scene, const SimulatorConfig& config, const Pose2& start = {}, double pan = 0, double tilt = 0);

  double time() const { return time_; }  ///< s since the run started
  /// Integrates robot and head up to run time t (no-op when t <= time()). Returns false when the robot was
  /// stopped at an obstacle on the way (only with stop_at_obstacles).
  bool advanceTo(double t);

  RobotModel& robot() { return robot_; }
  const RobotModel& robot() const { return robot_; }
  PanTiltModel& ptu() { return ptu_; }
  const PanTiltModel& ptu() const { return ptu_; }
  const Scene& scene() const { return scene_; }
  const SimulatorConfig& config() const { return config_; }

  /// The true pose: the scene's frame (REP-105 map) to base_footprint.
  Eigen::Isometry3d worldToFootprint() const;
  /// What the drifting odometry says: odom -> base_footprint (odom coincides with map at the start).
  Eigen::Isometry3d odomToFootprint() const;
  /// The localization's correction: map -> odom = map -> footprint * (odom -> footprint)^-1.
  Eigen::Isometry3d mapToOdom() const;
  const Pose2& odometryPose() const { return odom_pose_; }
  Eigen::Isometry3d baseLinkToLaser() const;
  /// world_T_optical = world_T_footprint * RobotGeometry::opticalInFootprint(pan, reported tilt).
  Eigen::Isometry3d worldToOptical() const;
  Shapes shapesNow() const { return scene_.shapesAt(time_); }

  /// The Kinect frame now: 16-bit mm, row-major, 0 = no return. `ideal` (optional) gets the noise-free render
  /// (projector shadows already removed).
  void renderDepth(std::vector<uint16_t>& millimetres, IdealDepth* ideal = nullptr);
  /// The laser scan now, ranges as LaserScan carries them.
  std::vector<float> scan();
  /// True when the robot's disc overlaps an obstacle footprint in the robot's height band.
  bool inCollision() const { return !touching().empty(); }
  /// The name of the object the robot's disc overlaps (in its height band); empty for none.
  std::string touching() const;
  /// The object the last step that advanceTo() undid would have driven into (with stop_at_obstacles).
  const std::string& bumpedInto() const { return bumped_into_; }

 private:
  Scene scene_;
  SimulatorConfig config_;
  RobotModel robot_;
  PanTiltModel ptu_;
  DepthRenderer renderer_;
  KinectErrorModel kinect_;
  LaserScanner laser_;
  std::mt19937 depth_rng_, laser_rng_;
  IdealDepth scratch_, projector_view_;
  Pose2 odom_pose_;
  std::string bumped_into_;
  double time_ = 0.0;
};

}  // namespace depth_polygon_nav::sim
