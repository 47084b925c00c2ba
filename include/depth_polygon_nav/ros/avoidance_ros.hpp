// The ROS side of the avoidance loop (nodelet depth_polygon_nav/Avoidance, thesis 4.4.5), as a class gtest
// can construct: drives the Planner's line/arc path with the AvoidanceSupervisor, checking it against every
// sensor's obstacle points; stops in front of a blockage and waits for the Planner's next plan, or drives the
// old path on once the blockage has gone (table 4.2).
//
// Goals: a move_base_msgs/MoveBaseAction server `move_base` (the standard interface; rviz and scripts send
// goals in `map` or any frame tf knows). `move_base_simple/goal` is republished as an action goal on
// `move_base/goal`, as move_base does, so both go through the same server. An accepted goal is handed to the
// Planner with its id (the action's goal_id) on `move_base/accepted_goal` (MoveBaseActionGoal, latched; the
// Planner's `action_goal` is remapped to it): the Planner keeps its own thread and replans on every new polygons
// message, and this class calls nothing. `move_base/current_goal` (PoseStamped, latched) shows it in rviz. When a
// goal ends (in any way) its id is sent on `move_base/goal_ended` (actionlib_msgs/GoalID; the Planner's
// `clear_goal`), so the Planner stops replanning it. The goal's life is GoalLifecycle's (avoidance/).
// A goal ends
//   SUCCEEDED  within xy_goal_tolerance of the goal, turned on the spot to its yaw (yaw_goal_tolerance), at rest,
//   ABORTED    no path (or start in collision) in ~max_plan_failures plans in a row before a first path; no new
//              plan within replan_timeout while blocked (timeout); a goal tf cannot place; bad goal,
//   PREEMPTED  cancelled (the robot brakes within its deceleration limits) or replaced by a new goal.
// While a goal is active only paths that name its id are driven (a plan of a previous goal still on its way is
// not, and its failed plans do not count); paths that arrive without any action goal ever sent (a Planner driven
// directly) are followed as before.
//
// Replanning: after a stop this class waits for the Planner's next plan_segments message. An empty plan (the
// Planner found none, e.g. a person stands in the way) is not a new plan: the old path is kept and driven again
// once it is clear for ~clear_time; a path around the blocker is held back for ~wait_time so someone walking
// past clears the old path first.
//
// Blocking check: the obstacle points of the current depth frame, the laser `scan` and the `virtual_scan`
// (each placed in the fixed frame at its stamp through the tf wait queue) together (ObstacleSources); a source
// whose newest frame is older than its timeout (~obstacle_points_timeout, ~scan_timeout, ~virtual_scan_timeout;
// each defaults to ~obstacle_timeout) no longer counts. A depth frame is thinned to one point per 2 cm cell first.
//
//   subscribes  plan_segments (LineArcPath), plan_status (PlanStatusStamped), obstacle_points (PointCloud2,
//               fixed frame), scan, virtual_scan (LaserScan), move_base_simple/goal (PoseStamped), tf
//   publishes   cmd_vel (Twist) at ~rate only while driving, plus one zero Twist when the robot has stopped
//               (done, cancelled, failed, blocked); silent otherwise so teleop or a twist mux can take over.
//               ~state (std_msgs/String, latched, on change), move_base/accepted_goal, move_base/current_goal,
//               move_base/goal_ended, path_blockers
//               (PointCloud2, fixed frame: on each stop for a static blocker, the static points within
//               check_distance + 1 m, one per 0.1 m, the nearest 500, for the Planner to plan around; an
//               empty cloud when the robot drives on along the path it stopped on, the blockage gone)
//   action      move_base (move_base_msgs/MoveBaseAction; feedback: the robot's pose in the fixed frame)
//   parameters  ~rate (Hz), ~fixed_frame, ~robot_frame, ~expected_rate (Hz of obstacle_points, diagnostics),
//               ~max_plan_failures, ~obstacle_timeout (s) and the per-source ones, and SupervisorParams::from's
//               (avoidance/avoidance_supervisor.hpp); live (cfg/Avoidance.cfg): the speeds and accelerations,
//               ~lookahead, ~check_distance, ~margin, ~clear_time, ~replan_timeout, ~wait_time,
//               ~xy_goal_tolerance, ~yaw_goal_tolerance
// The robot pose is the latest tf knows (canTransform without waiting); a control step without one stops
// the robot and is counted as dropped for tf. With a bad parameter nothing is advertised (no cmd_vel, no
// action server) and /diagnostics says ERROR naming it. When ROS time jumps back (a looped bag) the tf buffer and
// the scan queues are reset, the obstacle points count from the new time and the supervisor's timers go on
// (ros/time_jump_watch.hpp).
#pragma once

#include <actionlib/server/action_server.h>
#include <geometry_msgs/PoseStamped.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>

#include <array>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "depth_polygon_nav/AvoidanceConfig.h"
#include "depth_polygon_nav/LineArcPath.h"
#include "depth_polygon_nav/PlanStatusStamped.h"
#include "depth_polygon_nav/avoidance/avoidance_supervisor.hpp"
#include "depth_polygon_nav/avoidance/goal_lifecycle.hpp"
#include "depth_polygon_nav/avoidance/obstacle_sources.hpp"
#include "depth_polygon_nav/avoidance/point_thinning.hpp"
#include "depth_polygon_nav/ros/live_parameters.hpp"
#include "depth_polygon_nav/ros/stage_diagnostics.hpp"
#include "depth_polygon_nav/ros/tf_wait_queue.hpp"
#include "depth_polygon_nav/ros/time_jump_watch.hpp"

namespace depth_polygon_nav {

class AvoidanceRos {
 public:
  AvoidanceRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name);
  ~AvoidanceRos();
  AvoidanceRos(const AvoidanceRos&) = delete;
  AvoidanceRos& operator=(const AvoidanceRos&) = delete;

  /// The supervisor's settings in use (after the last accepted change).
  SupervisorParams params() const;
  AvoidanceState state() const;
  const StageDiagnostics& diagnostics() const { return diagnostics_; }

 private:
  using Server = actionlib::ActionServer<move_base_msgs::MoveBaseAction>;
  using GoalHandle = Server::GoalHandle;
  enum Source { kDepth, kScan, kVirtualScan, kMemory };  ///< ObstacleSources' indices
  using ScanQueue = ros_conv::TfWaitQueue<sensor_msgs::LaserScan::ConstPtr>;
  /// A goal that ended, decided under the lock and reported to the action server after it.
  struct Ending {
    GoalOutcome outcome;
    GoalHandle handle;
  };
  /// What a control step decided under the lock, published after it.
  struct Step {
    VelocityCommand command;
    bool publish = false;
    std::optional<move_base_msgs::MoveBaseFeedback> feedback;
    GoalHandle handle;  ///< the feedback's goal
    std::vector<Ending> endings;
  };

  void applyParameters(const ParameterSource& source);
  void start();  ///< subscribes and advertises, once, after the first accepted parameters
  void makeScanQueues();
  bool inFixedFrame(const std_msgs::Header& h, const char* what);
  void onPath(const LineArcPath::ConstPtr& msg);
  void onPlanStatus(const PlanStatusStamped::ConstPtr& msg);
  void onPoints(const sensor_msgs::PointCloud2::ConstPtr& msg);
  /// The world model's stored points near the robot: what the sensors saw and no longer see (a table top
  /// beside or below the view) still blocks.
  void onWorldPoints(const sensor_msgs::PointCloud2::ConstPtr& msg);
  /// The cloud's points in the fixed frame, or nothing (counted as bad input) when it cannot be read.
  std::optional<Points2> readCloud(const sensor_msgs::PointCloud2& msg, const char* what);
  void onScan(Source source, const sensor_msgs::LaserScan::ConstPtr& msg);
  /// A scan whose transform came: its returns are the source's points.
  void storeScan(Source source, const sensor_msgs::LaserScan& scan, const geometry_msgs::TransformStamped& t);
  void onSimpleGoal(const geometry_msgs::PoseStamped::ConstPtr& msg);
  void onGoal(GoalHandle handle);
  void onCancel(GoalHandle handle);
  void onTimer(const ros::TimerEvent&);
  /// One control step: obstacles, supervisor, cmd_vel, the goal's outcome. On the timer, and at once for a
  /// depth frame that puts something on the path.
  void controlStep();
  /// The control step's decisions, under the lock.
  Step stepLocked(const std::optional<PlanarPose>& pose, const ros::Time& now);
  /// The supervisor's step at `pose`: its command; asks the Planner to plan around what blocks.
  VelocityCommand superviseLocked(const PlanarPose& pose, const ros::Time& now);
  void publishStep(Step& step);
  std::optional<PlanarPose> robotPose();
  /// The active goal in the fixed frame at the newest transform; nullopt (and why) when tf cannot place it.
  std::optional<PlanarPose> goalInFixedFrame(std::string& why) const;
  /// A goal ended: the supervisor brakes (unless it reached it), the Planner is told (move_base/goal_ended).
  Ending endingLocked(const GoalOutcome& outcome, const GoalHandle& handle);
  /// Sets the ended goal's state on the action server (outside the lock).
  void report(Ending& ending);
  void publishState(AvoidanceState s);
  /// Sends the static points around the robot to the Planner (path_blockers), which plans around them.
  void publishBlockersLocked(const Point2& robot, const ros::Time& now);
  /// Publishes `blockers` on path_blockers (an empty cloud takes the last ones back).
  void sendBlockersLocked(const Points2& blockers, const ros::Time& now);
  /// For the log: where the path is blocked and by which sensor ("none" when it is not).
  std::string blockersLocked() const;

  ros::NodeHandle nh_, pnh_;
  std::string name_, fixed_frame_, robot_frame_;
  static constexpr double kObstacleCell = 0.02;  ///< m; the blocking check errs by at most one cell
  double rate_ = 10.0;
  tf2_ros::Buffer tf_buffer_;
  std::unique_ptr<ros_conv::TfWakeListener> tf_listener_;

  std::mutex step_mutex_;     // serialises controlStep (timer and depth frames)
  mutable std::mutex mutex_;  // guards everything below up to the publishers
  std::unique_ptr<AvoidanceSupervisor> supervisor_;
  AvoidanceState state_ = AvoidanceState::kIdle;
  ObstacleSources sources_{{"obstacle_points", "scan", "virtual_scan", "world_points"}};
  bool check_virtual_scan_ = false;               ///< the virtual scan is a source too (its 5 cm grid errs by a cell)
  static constexpr double kMemorySlack = 0.5;     ///< m beyond the checked reach of the stored points kept
  PointThinning thinning_{kObstacleCell};         ///< onPoints' only (outside the lock)
  PointThinning memory_thinning_{kObstacleCell};  ///< onWorldPoints' only
  static constexpr double kBlockerMargin = 1.0;   ///< m beyond check_distance whose points go to the planner
  PointThinning blocker_thinning_{0.1};           ///< one point per 0.1 m cell, the Planner's squares' size
  bool blockers_sent_ = false;                    ///< path_blockers holds points the Planner plans around
  std::array<std::unique_ptr<ScanQueue>, 2> scan_queues_;  ///< scan, virtual_scan
  GoalLifecycle goals_;
  GoalHandle handle_;                ///< the action server's handle of the goal goals_ holds
  geometry_msgs::PoseStamped goal_;  ///< its target pose
  bool moving_ = false;              ///< the last published command was not zero: one zero follows when it is

  StageDiagnostics diagnostics_;
  TimeJumpWatch time_jumps_{nh_, diagnostics_, name_};
  ros::Publisher cmd_pub_, state_pub_, goal_pub_, planner_goal_pub_, goal_ended_pub_, action_goal_pub_, blockers_pub_;
  ros::Subscriber path_sub_, status_sub_, points_sub_, world_points_sub_, scan_sub_, virtual_scan_sub_,
      simple_goal_sub_;
  ros::Timer timer_;
  std::unique_ptr<Server> server_;
  std::unique_ptr<LiveParameters<AvoidanceConfig>> live_;  // last: its callback uses everything above
};

}  // namespace depth_polygon_nav
