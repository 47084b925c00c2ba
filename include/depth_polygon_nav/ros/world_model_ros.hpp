// The ROS side of the world model (nodelet depth_polygon_nav/WorldModel, thesis 3.1.6), as a class gtest can
// construct.
//   subscribes  obstacle_points (sensor_msgs/PointCloud2, world frame) + view_footprint
//               (depth_polygon_nav/ViewFootprintStamped, same stamp), paired exactly; in AWR mode the cloud
//               alone is integrated. polygons (ObstaclePolygonArray): the latest polygons, kept only for ~save.
//               tf world_frame -> robot_frame at the cloud's stamp: the centre of the window.
//               scan (sensor_msgs/LaserScan, FRA, with ~clear_with_scan): the beams' free space up to
//               ~laser_clear_margin before their hits forgets the stored points there (tf world_frame -> laser frame at
//               the scan's stamp).
//   publishes   world_points (PointCloud2, world frame, latched), on every change or at ~publish_rate
//   services    ~clear (std_srvs/Trigger), ~save (SaveWorld), ~load (LoadWorld)
//   parameters  ~fixed_frame, ~robot_frame, ~tf_timeout (s), ~publish_rate (Hz, 0 = on change),
//               ~queue_size, ~expected_rate (Hz, diagnostics), ~laser_clear_margin (m, default 0.05),
//               ~clear_with_scan (default false: a laser passes under tables and chairs the Kinect sees),
//               ~ignore_moving (default true: only points the ObstacleTracker knows to stand still are stored,
//               so a person leaves no trail and the planner no detour around where they were; a new small
//               object joins the map after the tracker's history; the Avoidance nodelet predicts walkers);
//               ~tracker_* (TrackerParams::from: the ObstacleTracker of ~ignore_moving);
//               live (cfg/WorldModel.cfg): ~mode (FRA/AWR), ~resolution, ~window_radius, ~max_points,
//               ~decay_time (s a stored point in sensed free space survives unconfirmed), ~tracker_cell_size,
//               ~tracker_min_speed, ~tracker_max_object_size
// A frame waits in a queue (not in a manager thread) until tf knows the robot at its stamp; one still unknown
// ~tf_timeout after its stamp is integrated around the last known robot position (RobotPosition's answer).
// Both inputs stay subscribed in either mode, so a live mode change needs no new subscriptions.
// When ROS time jumps back (a looped bag) the tf buffer and the queues are reset and the stored points stay: the
// model's clock (the decay times) goes on from where it was (TimeJumpWatch::steady).
#pragma once

#include <message_filters/subscriber.h>
#include <message_filters/sync_policies/exact_time.h>
#include <message_filters/synchronizer.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <memory>
#include <mutex>
#include <string>

#include "depth_polygon_nav/LoadWorld.h"
#include "depth_polygon_nav/ObstaclePolygonArray.h"
#include "depth_polygon_nav/SaveWorld.h"
#include "depth_polygon_nav/ViewFootprintStamped.h"
#include "depth_polygon_nav/WorldModelConfig.h"
#include "depth_polygon_nav/ros/live_parameters.hpp"
#include "depth_polygon_nav/ros/robot_position.hpp"
#include "depth_polygon_nav/ros/stage_diagnostics.hpp"
#include "depth_polygon_nav/ros/tf_wait_queue.hpp"
#include "depth_polygon_nav/tracking/obstacle_tracker.hpp"
#include "depth_polygon_nav/ros/time_jump_watch.hpp"
#include "depth_polygon_nav/world/world_model.hpp"

namespace depth_polygon_nav {

class WorldModelRos {
 public:
  WorldModelRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name);

  /// The settings in use (after the last accepted change).
  WorldModelParams params() const;
  size_t size() const;
  const StageDiagnostics& diagnostics() const { return diagnostics_; }

 private:
  using Cloud = sensor_msgs::PointCloud2;
  using Footprint = depth_polygon_nav::ViewFootprintStamped;
  using SyncPolicy = message_filters::sync_policies::ExactTime<Cloud, Footprint>;
  struct Frame {
    Points2 points;
    ViewFootprint footprint;
    ros::Time stamp;
  };

  void applyParameters(const ParameterSource& source);
  void start();  ///< subscribes, advertises and offers the services, once, after the first accepted parameters
  bool inWorldFrame(const std_msgs::Header& h, const char* what);
  void onCloud(const Cloud::ConstPtr& cloud);
  void onCloudWithFootprint(const Cloud::ConstPtr& cloud, const Footprint::ConstPtr& footprint);
  void queue(const Cloud& cloud, const ViewFootprint& footprint);  ///< caller holds mutex_
  void integrate(const Frame& frame);                              ///< caller holds mutex_
  void onScan(const sensor_msgs::LaserScan::ConstPtr& scan);
  /// Forgets the stored points in the scan's free space; caller holds mutex_.
  void clearAlongScan(const sensor_msgs::LaserScan& scan, const geometry_msgs::TransformStamped& pose);
  void onTimer(const ros::TimerEvent&);
  void onPolygons(const ObstaclePolygonArray::ConstPtr& msg);
  void publishIfChanged();  ///< caller holds mutex_
  bool onClear(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res);
  bool onSave(SaveWorld::Request& req, SaveWorld::Response& res);
  bool onLoad(LoadWorld::Request& req, LoadWorld::Response& res);
  /// Runs `action` (which returns the success message) under the lock; an exception becomes
  /// success = false with its message, and the world stays as it was.
  template <class Response, class Action>
  bool answer(Response& res, const char* what, Action action);
  std::string summary(const std::string& preposition, const std::string& path) const;

  ros::NodeHandle nh_, pnh_;
  std::string name_, fixed_frame_, robot_frame_;
  double tf_timeout_ = 0.05, publish_rate_ = 0.0, laser_clear_margin_ = 0.05;
  int queue_size_ = 10;
  bool clear_with_scan_ = false;
  bool ignore_moving_ = true;
  ObstacleTracker tracker_;  ///< which frame points walk (ignore_moving)

  mutable std::mutex mutex_;  // guards everything below that callbacks touch
  std::unique_ptr<WorldModel> model_;
  Polygons polygons_;
  ros::Time last_stamp_;
  ros::WallTime last_update_;
  uint64_t published_revision_ = 0;
  bool published_ = false;
  size_t clouds_received_ = 0, clouds_paired_ = 0, placed_at_last_position_ = 0;
  size_t scans_used_ = 0, removed_by_laser_ = 0;

  StageDiagnostics diagnostics_;
  tf2_ros::Buffer tf_buffer_{ros::Duration(30.0)};
  TimeJumpWatch time_jumps_{nh_, diagnostics_, name_};  // after what its reset clears
  std::unique_ptr<ros_conv::TfWakeListener> tf_listener_;
  std::unique_ptr<RobotPosition> robot_;
  std::unique_ptr<ros_conv::TfWaitQueue<Frame>> pending_;  ///< frames waiting for the robot pose
  std::unique_ptr<ros_conv::TfWaitQueue<sensor_msgs::LaserScan::ConstPtr>> pending_scans_;  ///< for the laser pose
  message_filters::Subscriber<Cloud> cloud_sub_;
  message_filters::Subscriber<Footprint> footprint_sub_;
  std::unique_ptr<message_filters::Synchronizer<SyncPolicy>> sync_;
  ros::Subscriber polygons_sub_, scan_sub_;
  ros::Publisher world_pub_;
  ros::ServiceServer clear_srv_, save_srv_, load_srv_;
  ros::Timer timer_, publish_timer_;
  std::unique_ptr<LiveParameters<WorldModelConfig>> live_;
};

}  // namespace depth_polygon_nav
