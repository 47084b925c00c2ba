// The ROS side of the planner (nodelet depth_polygon_nav/Planner), as a class gtest can construct: keeps the
// newest polygons and goal and plans from the robot's tf pose to the goal on a thread of its own.
//   subscribes  polygons (ObstaclePolygonArray), goal (geometry_msgs/PoseStamped, e.g. rviz 2D Nav Goal; the
//               Planner gives it an id of its own), action_goal (move_base_msgs/MoveBaseActionGoal: a goal with
//               its id, goal_id.id; the Avoidance nodelet sends each accepted move_base goal here), clear_goal
//               (actionlib_msgs/GoalID: the goal that ended; when its id is the stored goal's, or empty, the goal
//               is forgotten, replanning stops and an empty path is published; the Avoidance nodelet sends each
//               move_base goal's id here when it ends), path_blockers (PointCloud2 in
//               the polygons' frame, at most 500 points: what stopped the robot, planned around as 0.14 m
//               squares until the goal ends, a new goal comes or an empty cloud clears them; the Avoidance
//               nodelet sends them), tf
//   publishes   plan (nav_msgs/Path), plan_segments (LineArcPath with the goal's id), planner_markers
//               (MarkerArray; computed only while someone subscribes), plan_status (PlanStatusStamped, latched: the
//               goal's id, the PlanStatus name of its last plan and its message; the Avoidance nodelet's move_base
//               action aborts on it)
//   service     ~plan (PlanPath): one request, optionally with another planner, on the caller's thread
//   parameters  ~planner (plugin name), ~robot_frame, ~tf_timeout (s), ~show_graph, ~expected_rate (Hz, of the
//               polygons, for diagnostics); live (cfg/Planner.cfg, a change replans the current goal):
//               ~robot_radius, ~safety_radius, ~time_budget (s), ~path_spacing (m); each planner's own settings
//               under ~<class_name_in_snake_case>/ (strategyNamespace)
// Callbacks only store their input and wake the planning thread; inputs that arrive while it plans are
// planned with as soon as the current plan ends. Pose lookups never wait: when tf cannot place the robot or
// the goal yet, planning is retried on every wake, and a goal still unplaceable ~tf_timeout later is counted as
// dropped for tf and answered with an empty path (followers must not drive an outdated one). When ROS time jumps
// back (a looped bag) the tf buffer is reset and the stored goal planned again (ros/time_jump_watch.hpp).
#pragma once

#include <actionlib_msgs/GoalID.h>
#include <geometry_msgs/PoseStamped.h>
#include <move_base_msgs/MoveBaseActionGoal.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>

#include <chrono>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "depth_polygon_nav/ObstaclePolygonArray.h"
#include "depth_polygon_nav/PlanPath.h"
#include "depth_polygon_nav/PlannerConfig.h"
#include "depth_polygon_nav/planning/planner_settings.hpp"
#include "depth_polygon_nav/planning/planner_strategy.hpp"
#include "depth_polygon_nav/ros/live_parameters.hpp"
#include "depth_polygon_nav/ros/stage_diagnostics.hpp"
#include "depth_polygon_nav/ros/strategy_loader.hpp"
#include "depth_polygon_nav/ros/tf_wait_queue.hpp"
#include "depth_polygon_nav/ros/time_jump_watch.hpp"

namespace depth_polygon_nav {

class PlannerRos {
 public:
  PlannerRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name);
  ~PlannerRos();
  PlannerRos(const PlannerRos&) = delete;
  PlannerRos& operator=(const PlannerRos&) = delete;

  /// The settings in use (after the last accepted change).
  PlannerSettings settings() const;
  const StageDiagnostics& diagnostics() const { return diagnostics_; }

 private:
  /// What one plan is made from, copied out of the shared state so planning runs without the lock.
  struct Inputs {
    Polygons polygons;
    std_msgs::Header header;  ///< the polygons' frame
    PlannerSettings settings;
  };
  struct LastPlan {
    std::string status = "none";
    double length = 0.0, ms = 0.0;
  };

  void applyParameters(const ParameterSource& source);
  void start();  ///< subscribes, advertises and starts the planning thread, once
  void onPolygons(const ObstaclePolygonArray::ConstPtr& msg);
  void onGoal(const geometry_msgs::PoseStamped::ConstPtr& msg);
  void onActionGoal(const move_base_msgs::MoveBaseActionGoal::ConstPtr& msg);
  /// Stores a goal with its id (empty: the Planner makes one) after checking it; both goal topics end here.
  void storeGoal(const geometry_msgs::PoseStamped& pose, const std::string& id);
  void onClearGoal(const actionlib_msgs::GoalID::ConstPtr& msg);
  void onBlockers(const sensor_msgs::PointCloud2::ConstPtr& msg);
  bool onPlan(PlanPath::Request& req, PlanPath::Response& res);
  void wakeLocked();
  void planningLoop();
  /// Plans the stored goal once; returns false when tf cannot place the robot or the goal yet.
  bool planStoredGoal();
  /// Notes that the stored goal waits for tf; true once, when the wait passes ~tf_timeout (counted as a drop).
  bool waitForTf(const std::string& why);

  std::shared_ptr<PlannerStrategy> planner(const std::string& type, std::string& error);
  /// `pose` in `frame` at the newest transform tf has; nullopt (and why) when it has none. Never waits.
  std::optional<Point2> inFrame(const geometry_msgs::PoseStamped& pose, const std::string& frame,
                                std::string& error) const;
  /// Plans under plan_mutex_; `tf_missing` says whether an invalid_input result is only waiting for tf.
  PlanResult planOnce(const Inputs& in, const std::optional<geometry_msgs::PoseStamped>& start,
                      const geometry_msgs::PoseStamped& goal, const std::string& type, bool debug, bool& tf_missing);
  void publish(const PlanResult& r, const std_msgs::Header& frame, double spacing, const std::string& goal_id);
  static std_msgs::Header outHeader(const std_msgs::Header& frame);

  ros::NodeHandle nh_, pnh_;
  std::string name_, default_planner_, robot_frame_;
  double tf_timeout_ = 0.2;
  bool show_graph_ = false;
  tf2_ros::Buffer tf_buffer_{ros::Duration(30.0)};
  std::unique_ptr<ros_conv::TfWakeListener> tf_listener_;
  ros::Publisher path_pub_, segments_pub_, markers_pub_, status_pub_;
  ros::Subscriber polygons_sub_, goal_sub_, action_goal_sub_, clear_goal_sub_, blockers_sub_;
  ros::ServiceServer service_;

  std::mutex plan_mutex_;     // guards loader_ and planners_; held while a plan runs
  std::mutex publish_mutex_;  // a stored goal's plan is published whole, and never after its goal was cleared
  StrategyLoader<PlannerStrategy> loader_{"depth_polygon_nav::PlannerStrategy"};
  std::map<std::string, std::shared_ptr<PlannerStrategy>> planners_;

  mutable std::mutex mutex_;  // guards everything below
  std::condition_variable wake_;
  PlannerSettings settings_;
  Polygons polygons_;
  Points2 blockers_;  ///< from path_blockers: planned around as small squares until the goal ends
  /// m: the Avoidance sends one point per 0.1 m cell, and checks robot_radius + margin (0.05) around the path:
  /// a path planned past a square keeps that from its point with 2 cm to spare.
  static constexpr double kBlockerHalfSize = 0.07;
  static constexpr int kBlockerFirstId = 1 << 24;  ///< above every polygon id the Polygonizer gives
  std_msgs::Header header_;
  bool have_polygons_ = false;
  struct Goal {
    geometry_msgs::PoseStamped pose;
    std::string id;  ///< named by every plan and status of it
  };
  std::optional<Goal> goal_;
  uint64_t goal_seq_ = 0;     ///< counts goals set and cleared: a plan of an older one is not published
  uint64_t plain_goals_ = 0;  ///< goals that came without an id
  bool dirty_ = false, stop_ = false, started_ = false;
  std::optional<std::chrono::steady_clock::time_point> waiting_since_;  ///< the stored goal waits for tf
  bool wait_counted_ = false;
  std::string waiting_for_;
  LastPlan last_;
  std::thread thread_;

  // After what its state callback reads, so its timer stops before those are destroyed.
  StageDiagnostics diagnostics_;
  TimeJumpWatch time_jumps_{nh_, diagnostics_, name_};
  std::unique_ptr<LiveParameters<PlannerConfig>> live_;  // last: its callback uses everything above
};

}  // namespace depth_polygon_nav
