// gtest node constructing AvoidanceRos and GridFusionRos in-process against the rostest master: the ROS-side
// logic of the two wrappers (pose lookup, frame checks, drop counting, parameter reading, the bad-parameter
// policy, goals and plans matched by id), without a nodelet manager in between.
#include <actionlib_msgs/GoalID.h>
#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <move_base_msgs/MoveBaseActionGoal.h>
#include <move_base_msgs/MoveBaseActionResult.h>
#include <ros/ros.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "depth_polygon_nav/PlanStatusStamped.h"
#include "depth_polygon_nav/ros/avoidance_ros.hpp"
#include "depth_polygon_nav/ros/conversions.hpp"
#include "depth_polygon_nav/ros/grid_conversions.hpp"
#include "depth_polygon_nav/ros/grid_fusion_ros.hpp"
#include "depth_polygon_nav/ros/planner_conversions.hpp"

using namespace depth_polygon_nav;

namespace {

template <class Condition>
bool waitFor(Condition condition, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end && ros::ok()) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return condition();
}

/// world -> base_footprint at the origin and world -> laser, for every test of this process.
void publishStaticTf() {
  static tf2_ros::StaticTransformBroadcaster broadcaster;
  geometry_msgs::TransformStamped robot, laser;
  robot.header.stamp = laser.header.stamp = ros::Time::now();
  robot.header.frame_id = laser.header.frame_id = "odom";
  robot.child_frame_id = "base_footprint";
  robot.transform.rotation.w = 1.0;
  laser.child_frame_id = "laser";
  laser.transform.translation.z = 0.3;
  laser.transform.rotation.w = 1.0;
  broadcaster.sendTransform({robot, laser});
}

bool advertised(const std::string& topic) {
  ros::master::V_TopicInfo topics;
  ros::master::getTopics(topics);
  for (const auto& t : topics)
    if (t.name == topic) return true;
  return false;
}

/// The forward speeds of cmd_vel on `nh`.
class Commands {
 public:
  explicit Commands(ros::NodeHandle& nh)
      : sub_(nh.subscribe<geometry_msgs::Twist>("cmd_vel", 10, [this](const geometry_msgs::Twist::ConstPtr& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          linear_.push_back(m->linear.x);
        })) {}
  ~Commands() { sub_.shutdown(); }
  std::vector<double> linear() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return linear_;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<double> linear_;
  ros::Subscriber sub_;
};

sensor_msgs::LaserScan wallScan(double range, const std::string& frame) {
  PlanarScan scan;
  scan.angle_min = -0.5;
  scan.angle_increment = 0.05;
  scan.range_min = 0.05;
  scan.range_max = 5.0;
  scan.ranges.assign(21, static_cast<float>(range));
  std_msgs::Header header;
  header.stamp = ros::Time::now();
  header.frame_id = frame;
  return ros_conv::toMsg(scan, header, 0.1);
}

}  // namespace

TEST(AvoidanceRos, WithoutARobotPoseItStopsAndCountsTheStep) {
  ros::NodeHandle nh("no_pose"), pnh("~no_pose");
  pnh.setParam("robot_frame", "nowhere");
  pnh.setParam("rate", 20.0);
  AvoidanceRos stage(nh, pnh, "no_pose");
  Commands commands(nh);
  ASSERT_TRUE(waitFor([&] { return stage.diagnostics().counts().dropped_tf >= 5; }, 10.0));
  ASSERT_TRUE(waitFor([&] { return advertised(nh.resolveName("cmd_vel")); }, 5.0));
  // Standing still, cmd_vel is silent (teleop or a twist mux may take over): not even zeros.
  ros::Duration(0.3).sleep();  // several control steps at 20 Hz, in which a command would have come
  EXPECT_TRUE(commands.linear().empty());
  EXPECT_EQ(stage.state(), AvoidanceState::kIdle);
  EXPECT_EQ(stage.diagnostics().counts().processed, 0u);
}

TEST(AvoidanceRos, FollowsAPathAtTheLoadedSpeedAndStopsForPointsOnIt) {
  publishStaticTf();
  ros::NodeHandle nh("follow"), pnh("~follow");
  pnh.setParam("rate", 20.0);
  pnh.setParam("max_linear", 0.3);
  pnh.setParam("max_linear_accel", 2.0);
  pnh.setParam("check_distance", 1.0);
  AvoidanceRos stage(nh, pnh, "follow");
  EXPECT_EQ(stage.params().follower.max_linear, 0.3);
  EXPECT_EQ(stage.params().check_distance, 1.0);
  EXPECT_EQ(stage.params().clear_time, SupervisorParams{}.clear_time);  // the cfg seed keeps the default
  Commands commands(nh);
  ros::Publisher path_pub = nh.advertise<LineArcPath>("plan_segments", 1, true);
  ros::Publisher points_pub = nh.advertise<sensor_msgs::PointCloud2>("obstacle_points", 1);
  Path path;
  path.addSegment(Point2(0, 0), Point2(10, 0));
  std_msgs::Header header;
  header.frame_id = "odom";
  header.stamp = ros::Time::now();
  path_pub.publish(ros_conv::toMsg(path, header, path.length(), 1.0));
  ASSERT_TRUE(waitFor([&] { return stage.state() == AvoidanceState::kFollowing; }, 10.0));
  ASSERT_TRUE(waitFor(
      [&] {
        const auto v = commands.linear();
        return !v.empty() && std::abs(v.back() - 0.3) < 1e-9;
      },
      5.0));
  for (double v : commands.linear()) EXPECT_LE(v, 0.3 + 1e-9);

  // Points in another frame are refused and counted; in the fixed frame on the path they stop the robot.
  ASSERT_TRUE(waitFor([&] { return points_pub.getNumSubscribers() > 0; }, 5.0));
  header.frame_id = "map";  // not the fixed frame
  points_pub.publish(ros_conv::toCloud({Point2(0.5, 0.0)}, header));
  ASSERT_TRUE(waitFor([&] { return stage.diagnostics().counts().dropped_bad_input >= 1; }, 5.0));
  EXPECT_EQ(stage.state(), AvoidanceState::kFollowing);
  header.frame_id = "odom";
  points_pub.publish(ros_conv::toCloud({Point2(0.5, 0.0)}, header));
  ASSERT_TRUE(waitFor([&] { return stage.state() == AvoidanceState::kReplanning; }, 10.0));
  // The state is read from the object; the zero command it published may still be on its way here.
  EXPECT_TRUE(waitFor(
      [&] {
        const auto v = commands.linear();
        return !v.empty() && v.back() == 0.0;
      },
      5.0));
  path_pub.shutdown();
}

/// What the stage says about goals: the ids it hands to the Planner, ends, and the action's results.
class GoalTopics {
 public:
  explicit GoalTopics(ros::NodeHandle& nh)
      : accepted_(nh.subscribe<move_base_msgs::MoveBaseActionGoal>(
            "move_base/accepted_goal", 5,
            [this](const move_base_msgs::MoveBaseActionGoal::ConstPtr& m) { add(accepted_ids_, m->goal_id.id); })),
        ended_(nh.subscribe<actionlib_msgs::GoalID>(
            "move_base/goal_ended", 5, [this](const actionlib_msgs::GoalID::ConstPtr& m) { add(ended_ids_, m->id); })),
        results_(nh.subscribe<move_base_msgs::MoveBaseActionResult>(
            "move_base/result", 5, [this](const move_base_msgs::MoveBaseActionResult::ConstPtr& m) {
              std::lock_guard<std::mutex> lock(mutex_);
              results_by_id_[m->status.goal_id.id] = {m->status.status, m->status.text};
            })) {}
  bool accepted(const std::string& id) const { return has(accepted_ids_, id); }
  bool ended(const std::string& id) const { return has(ended_ids_, id); }
  std::optional<std::pair<int, std::string>> result(const std::string& id) const {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = results_by_id_.find(id);
    if (it == results_by_id_.end()) return std::nullopt;
    return it->second;
  }

 private:
  void add(std::vector<std::string>& to, const std::string& id) {
    std::lock_guard<std::mutex> lock(mutex_);
    to.push_back(id);
  }
  bool has(const std::vector<std::string>& in, const std::string& id) const {
    std::lock_guard<std::mutex> lock(mutex_);
    return std::find(in.begin(), in.end(), id) != in.end();
  }
  mutable std::mutex mutex_;
  std::vector<std::string> accepted_ids_, ended_ids_;
  std::map<std::string, std::pair<int, std::string>> results_by_id_;
  ros::Subscriber accepted_, ended_, results_;
};

TEST(AvoidanceRos, GoalsGoToThePlannerWithTheirIdAndOnlyTheirOwnPlansCount) {
  publishStaticTf();
  ros::NodeHandle nh("ids"), pnh("~ids");
  pnh.setParam("rate", 20.0);
  pnh.setParam("max_plan_failures", 2);
  AvoidanceRos stage(nh, pnh, "ids");
  GoalTopics topics(nh);
  ros::Publisher goal_pub = nh.advertise<move_base_msgs::MoveBaseActionGoal>("move_base/goal", 5);
  ros::Publisher path_pub = nh.advertise<LineArcPath>("plan_segments", 5);
  ros::Publisher status_pub = nh.advertise<PlanStatusStamped>("plan_status", 5);
  ASSERT_TRUE(waitFor(
      [&] {
        return goal_pub.getNumSubscribers() > 0 && path_pub.getNumSubscribers() > 0 &&
               status_pub.getNumSubscribers() > 0;
      },
      10.0));
  const auto sendGoal = [&](const std::string& id) {
    move_base_msgs::MoveBaseActionGoal g;
    g.header.stamp = g.goal_id.stamp = ros::Time::now();
    g.goal_id.id = id;
    g.goal.target_pose.header.frame_id = "odom";
    g.goal.target_pose.pose.position.x = 5.0;
    g.goal.target_pose.pose.orientation.w = 1.0;
    goal_pub.publish(g);
  };
  const auto sendPath = [&](const std::string& id) {
    Path path;
    path.addSegment(Point2(0, 0), Point2(5, 0));
    std_msgs::Header header;
    header.frame_id = "odom";
    header.stamp = ros::Time::now();
    LineArcPath msg = ros_conv::toMsg(path, header, path.length(), 1.0);
    msg.goal_id = id;
    path_pub.publish(msg);
  };
  const auto sendFailure = [&](const std::string& id) {
    PlanStatusStamped st;
    st.goal_id = id;
    st.status = "no_path";
    st.message = "walled in";
    status_pub.publish(st);
  };

  sendGoal("first");
  ASSERT_TRUE(waitFor([&] { return topics.accepted("first"); }, 10.0));
  // Plans of another goal (one before it, still on their way): not driven, and their failures do not count.
  sendPath("earlier");
  for (int i = 0; i < 3; ++i) sendFailure("earlier");
  ros::WallDuration(0.5).sleep();
  EXPECT_EQ(stage.state(), AvoidanceState::kIdle);
  EXPECT_FALSE(topics.result("first"));
  sendPath("first");
  ASSERT_TRUE(waitFor([&] { return stage.state() == AvoidanceState::kFollowing; }, 10.0));

  // A new goal preempts it; the Planner is told that the first one ended.
  sendGoal("second");
  ASSERT_TRUE(waitFor([&] { return topics.result("first").has_value(); }, 10.0));
  EXPECT_EQ(topics.result("first")->first, actionlib_msgs::GoalStatus::PREEMPTED);
  EXPECT_TRUE(waitFor([&] { return topics.ended("first"); }, 5.0));
  ASSERT_TRUE(waitFor([&] { return topics.accepted("second"); }, 10.0));
  // The first goal's failed plan, late, does not count against the second; two of the second's own abort it.
  sendFailure("first");
  sendFailure("second");
  ros::WallDuration(0.5).sleep();
  EXPECT_FALSE(topics.result("second"));
  sendFailure("second");
  ASSERT_TRUE(waitFor([&] { return topics.result("second").has_value(); }, 10.0));
  EXPECT_EQ(topics.result("second")->first, actionlib_msgs::GoalStatus::ABORTED);
  EXPECT_NE(topics.result("second")->second.find("no path after 2 plans"), std::string::npos)
      << topics.result("second")->second;
  EXPECT_TRUE(waitFor([&] { return topics.ended("second"); }, 5.0));
}

TEST(AvoidanceRos, ABadParameterAtLoadAdvertisesNothing) {
  ros::NodeHandle nh("bad_rate"), pnh("~bad_rate");
  pnh.setParam("rate", -1.0);  // not in the cfg: read from the parameter server only
  AvoidanceRos stage(nh, pnh, "bad_rate");
  EXPECT_FALSE(stage.diagnostics().configured());
  EXPECT_FALSE(advertised("/bad_rate/cmd_vel"));
  EXPECT_FALSE(advertised(pnh.resolveName("state")));
}

TEST(GridFusionRos, ReadsTheCoreKeysTheCfgOffersUnderOtherNames) {
  ros::NodeHandle nh("keys"), pnh("~keys");
  pnh.setParam("laser/p_hit", 0.8);
  pnh.setParam("virtual_scan/range_max", 3.0);
  pnh.setParam("resolution", 0.1);
  GridFusionRos stage(nh, pnh, "keys");
  EXPECT_TRUE(stage.diagnostics().configured());
  EXPECT_EQ(stage.params().laser.p_hit, 0.8);
  EXPECT_EQ(stage.params().kinect.p_hit, LogOddsParams{}.p_hit);
  EXPECT_EQ(stage.params().resolution, 0.1);
  EXPECT_EQ(stage.virtualScanParams().range_max, 3.0);
  EXPECT_TRUE(std::isnan(stage.virtualScanParams().angle_min));
}

TEST(GridFusionRos, DropsAndCountsScansWithoutAPoseOrWithBadGeometryAndForeignKinectFrames) {
  publishStaticTf();
  ros::NodeHandle nh("fusion"), pnh("~fusion");
  pnh.setParam("tf_timeout", 0.2);
  GridFusionRos stage(nh, pnh, "fusion");
  std::atomic<int> virtual_scans{0};
  ros::Subscriber virtual_sub = nh.subscribe<sensor_msgs::LaserScan>(
      "virtual_scan", 10, [&](const sensor_msgs::LaserScan::ConstPtr&) { ++virtual_scans; });
  ros::Publisher scan_pub = nh.advertise<sensor_msgs::LaserScan>("scan", 10);
  ros::Publisher points_pub = nh.advertise<sensor_msgs::PointCloud2>("obstacle_points", 10);
  ros::Publisher footprint_pub = nh.advertise<ViewFootprintStamped>("view_footprint", 10);
  ASSERT_TRUE(waitFor(
      [&] {
        return scan_pub.getNumSubscribers() > 0 && points_pub.getNumSubscribers() > 0 &&
               footprint_pub.getNumSubscribers() > 0 && virtual_sub.getNumPublishers() > 0;
      },
      10.0));

  scan_pub.publish(wallScan(1.0, "unplaced_laser"));
  ASSERT_TRUE(waitFor([&] { return stage.diagnostics().counts().dropped_tf >= 1; }, 5.0));
  EXPECT_EQ(virtual_scans.load(), 0);

  sensor_msgs::LaserScan bad = wallScan(1.0, "laser");
  bad.angle_increment = 0.0;
  scan_pub.publish(bad);
  ASSERT_TRUE(waitFor([&] { return stage.diagnostics().counts().dropped_bad_input >= 1; }, 5.0));
  EXPECT_EQ(virtual_scans.load(), 0);

  scan_pub.publish(wallScan(1.0, "laser"));
  ASSERT_TRUE(waitFor([&] { return virtual_scans.load() == 1; }, 5.0));
  EXPECT_EQ(stage.diagnostics().counts().processed, 1u);

  std_msgs::Header header;
  header.stamp = ros::Time::now();
  header.frame_id = "map";  // not the fixed frame
  ViewFootprint footprint;
  footprint.bearings = {-0.5, 0.5};
  footprint.near = {0.1, 0.1};
  footprint.far = {2.0, 2.0};
  const uint64_t before = stage.diagnostics().counts().dropped_bad_input;
  points_pub.publish(ros_conv::toCloud({Point2(1.0, 0.0)}, header));
  footprint_pub.publish(ros_conv::toMsg(footprint, header));
  EXPECT_TRUE(waitFor([&] { return stage.diagnostics().counts().dropped_bad_input == before + 1; }, 5.0));
  virtual_sub.shutdown();
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "avoidance_fusion_ros_test");
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int result = RUN_ALL_TESTS();
  spinner.stop();
  ros::shutdown();
  return result;
}
