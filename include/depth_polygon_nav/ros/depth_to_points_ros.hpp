// The ROS side of the depth front end (nodelet depth_polygon_nav/DepthToPoints), as a class gtest can
// construct: depth image + camera_info -> obstacle points and view footprint in the fixed frame.
//   subscribes  depth/image_raw + depth/camera_info (image_transport, synchronized), tf
//   publishes   obstacle_points (sensor_msgs/PointCloud2, fixed frame, z = 0)
//               view_footprint  (depth_polygon_nav/ViewFootprintStamped, same stamp)
//               view_footprint_outline (geometry_msgs/PolygonStamped, for rviz; only while subscribed)
//   parameters  ~fixed_frame, ~tf_timeout (s), ~queue_size, ~expected_rate (Hz, diagnostics),
//               ~image_transport (raw | compressedDepth | any installed transport; unknown: parameter error);
//               live (cfg/DepthToPoints.cfg): ~min_range, ~max_range, ~h_min, ~h_max, ~footprint_columns,
//               ~footprint_margin, ~max_image_pixels (a bigger camera's frames are dropped naming it)
// A frame waits (in a queue, not blocking a manager thread) until tf knows the camera pose at its stamp;
// one still unknown ~tf_timeout after its stamp (or after it arrived, if later) is dropped and counted;
// /diagnostics name the stamps of the last dropped frames and count those dropped because more than ~queue_size
// waited. Bad frames are reported (throttled) and dropped; the stage keeps running. When ROS time jumps back (a looped
// bag), the tf buffer and the waiting frames are reset (ros/time_jump_watch.hpp).
#pragma once

#include <geometry_msgs/TransformStamped.h>
#include <image_transport/image_transport.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>

#include "depth_polygon_nav/DepthToPointsConfig.h"
#include "depth_polygon_nav/perception/depth_projection.hpp"
#include "depth_polygon_nav/ros/live_parameters.hpp"
#include "depth_polygon_nav/ros/stage_diagnostics.hpp"
#include "depth_polygon_nav/ros/tf_wait_queue.hpp"
#include "depth_polygon_nav/ros/time_jump_watch.hpp"

namespace depth_polygon_nav {

class DepthToPointsRos {
 public:
  DepthToPointsRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name);

  /// The projection settings in use (after the last accepted change).
  DepthProjectionParams params() const;
  const StageDiagnostics& diagnostics() const { return diagnostics_; }

 private:
  using Frame = std::pair<sensor_msgs::ImageConstPtr, sensor_msgs::CameraInfoConstPtr>;

  void applyParameters(const ParameterSource& source);
  void start();  ///< subscribes and advertises, once, after the first accepted parameters
  void onDepth(const sensor_msgs::ImageConstPtr& image, const sensor_msgs::CameraInfoConstPtr& info);
  void onTimer(const ros::TimerEvent&);
  void dropFrame(const Frame& f, const std::string& why, bool full);
  void projectFrame(const sensor_msgs::Image& image, const sensor_msgs::CameraInfo& info,
                    const geometry_msgs::TransformStamped& pose);
  void publishOutline(const ViewFootprint& footprint, const std_msgs::Header& header);
  const DepthProjector& projectorFor(const sensor_msgs::CameraInfo& info);

  ros::NodeHandle nh_, pnh_;
  std::string name_, fixed_frame_, transport_;
  double tf_timeout_ = 0.1;
  int queue_size_ = 5;
  mutable std::mutex mutex_;  // guards params_, projector_, result_ and the queue
  DepthProjectionParams params_;
  StageDiagnostics diagnostics_;
  tf2_ros::Buffer tf_buffer_{ros::Duration(30.0)};
  TimeJumpWatch time_jumps_{nh_, diagnostics_, name_};  // after what its reset clears
  std::unique_ptr<ros_conv::TfWakeListener> tf_listener_;
  std::unique_ptr<image_transport::ImageTransport> it_;
  image_transport::CameraSubscriber camera_sub_;
  ros::Publisher points_pub_, footprint_pub_, outline_pub_;
  std::unique_ptr<DepthProjector> projector_;
  ProjectionResult result_;
  static constexpr size_t kRecentDrops = 10;               ///< dropped frames named on /diagnostics
  uint64_t dropped_full_ = 0;                              ///< frames given up because too many waited for tf
  std::deque<std::string> recent_drops_;                   ///< "stamp (reason)" of the last kRecentDrops dropped frames
  std::unique_ptr<ros_conv::TfWaitQueue<Frame>> pending_;  ///< frames waiting for their camera pose
  ros::Timer timer_;
  std::unique_ptr<LiveParameters<DepthToPointsConfig>> live_;
};

}  // namespace depth_polygon_nav
