// The ROS side of grid fusion (nodelet depth_polygon_nav/GridFusion, thesis 5.2, tables 5.3/5.4), as a class
// gtest can construct: the Kinect's obstacles and the 2D laser fused into one occupancy grid, and a virtual
// laser scan from it for any laser-based local planner.
//   subscribes  scan (sensor_msgs/LaserScan), tf
//               obstacle_points (sensor_msgs/PointCloud2, world frame) + view_footprint
//               (depth_polygon_nav/ViewFootprintStamped), exactly time-synchronized
//   publishes   virtual_scan (sensor_msgs/LaserScan, the scan's frame and stamp), one per scan
//               fused_grid, kinect_grid, laser_grid (nav_msgs/OccupancyGrid, world frame; at most every
//               ~grid_period and only while subscribed)
//   parameters  ~fixed_frame, ~tf_timeout (s), ~queue_size, ~expected_rate (Hz of scans, diagnostics), and
//               GridFusionParams::from's / VirtualScanParams::from's (grid/grid_fusion.hpp); live
//               (cfg/GridFusion.cfg): ~grid_period, ~laser_max_range, ~unknown_is_obstacle, the sensor
//               models' hit/miss probabilities, the virtual scan's range_max
// Each sensor is placed at its own capture time: the Kinect points arrive in the world frame (DepthToPoints
// looked up the camera at the image stamp); a scan waits in a queue (not blocking a manager thread) for the
// laser pose at its stamp and is dropped and counted when there is none ~tf_timeout after it. When ROS time jumps
// back (a looped bag) the tf buffer, the waiting scans and the grid publication time are reset; the grids stay
// (ros/time_jump_watch.hpp).
#pragma once

#include <message_filters/subscriber.h>
#include <message_filters/time_synchronizer.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "depth_polygon_nav/GridFusionConfig.h"
#include "depth_polygon_nav/ViewFootprintStamped.h"
#include "depth_polygon_nav/grid/grid_fusion.hpp"
#include "depth_polygon_nav/ros/live_parameters.hpp"
#include "depth_polygon_nav/ros/stage_diagnostics.hpp"
#include "depth_polygon_nav/ros/tf_wait_queue.hpp"
#include "depth_polygon_nav/ros/time_jump_watch.hpp"

namespace depth_polygon_nav {

class GridFusionRos {
 public:
  GridFusionRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name);

  /// The settings in use (after the last accepted change).
  GridFusionParams params() const;
  VirtualScanParams virtualScanParams() const;
  const StageDiagnostics& diagnostics() const { return diagnostics_; }

 private:
  using KinectSync = message_filters::TimeSynchronizer<sensor_msgs::PointCloud2, ViewFootprintStamped>;

  void applyParameters(const ParameterSource& source);
  void start();  ///< subscribes and advertises, once, after the first accepted parameters
  void onKinect(const sensor_msgs::PointCloud2ConstPtr& cloud, const ViewFootprintStamped::ConstPtr& footprint);
  void onScan(const sensor_msgs::LaserScanConstPtr& msg);
  void onTimer(const ros::TimerEvent&);
  void dropScan(const sensor_msgs::LaserScanConstPtr& msg, const std::string& why);
  void fuseScan(const sensor_msgs::LaserScan& msg, const geometry_msgs::TransformStamped& pose);
  void publishGrids(const ros::Time& stamp);
  double virtualScanRate() const;  ///< Hz over the last virtual scans

  ros::NodeHandle nh_, pnh_;
  std::string name_, fixed_frame_;
  double tf_timeout_ = 0.1, grid_period_ = 0.2;
  int queue_size_ = 10;
  mutable std::mutex mutex_;  // guards the fusion, its settings, the queue and the counters
  std::unique_ptr<GridFusion> fusion_;
  VirtualScanParams virtual_params_;
  StageDiagnostics diagnostics_;
  tf2_ros::Buffer tf_buffer_{ros::Duration(30.0)};
  TimeJumpWatch time_jumps_;  // after what its reset clears
  std::unique_ptr<ros_conv::TfWakeListener> tf_listener_;
  ros::Subscriber scan_sub_;
  message_filters::Subscriber<sensor_msgs::PointCloud2> points_sub_;
  message_filters::Subscriber<ViewFootprintStamped> footprint_sub_;
  std::unique_ptr<KinectSync> sync_;
  ros::Publisher virtual_pub_, fused_pub_, kinect_pub_, laser_pub_;
  nav_msgs::OccupancyGrid grid_msg_;  ///< reused
  std::vector<int8_t> states_;        ///< reused
  ros::Time last_grid_;
  std::unique_ptr<ros_conv::TfWaitQueue<sensor_msgs::LaserScanConstPtr>> pending_;  ///< scans waiting for tf
  ros::Timer timer_;
  size_t frames_ = 0, dropped_frames_ = 0, virtual_scans_ = 0;
  std::deque<ros::Time> virtual_times_;  ///< of the last virtual scans, for their rate
  std::unique_ptr<LiveParameters<GridFusionConfig>> live_;
};

}  // namespace depth_polygon_nav
