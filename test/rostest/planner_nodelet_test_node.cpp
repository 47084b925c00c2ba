// rostest client of the Planner nodelet: publishes tf (world -> base_footprint, world -> map), polygons in
// "odom" and a goal in "map"; checks the published path with the PathChecker and exercises ~plan, live
// parameters (dynamic_reconfigure), a planner whose robot frame tf never has, and one with a bad parameter.
#include <actionlib_msgs/GoalID.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <dynamic_reconfigure/Reconfigure.h>
#include <geometry_msgs/TransformStamped.h>
#include <gtest/gtest.h>
#include <move_base_msgs/MoveBaseActionGoal.h>
#include <ros/ros.h>
#include <tf2_ros/transform_broadcaster.h>

#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <optional>

#include "depth_polygon_nav/ObstaclePolygonArray.h"
#include "depth_polygon_nav/PlanPath.h"
#include "depth_polygon_nav/PlanStatusStamped.h"
#include "depth_polygon_nav/planning/blocker_polygons.hpp"
#include "depth_polygon_nav/planning/path_checker.hpp"
#include "depth_polygon_nav/ros/conversions.hpp"
#include "depth_polygon_nav/ros/planner_conversions.hpp"

using namespace depth_polygon_nav;

namespace {

Polygons world() {
  return {Polygon{0, {Point2(1, -1), Point2(2, -1), Point2(2, 0.5), Point2(1, 0.5)}},
          Polygon{1, {Point2(3, -0.4), Point2(3, 1.5), Point2(4, 1.5), Point2(4, -0.4)}},  // clockwise
          Polygon{2, {Point2(2.5, -2.5), Point2(2.5, -1.8)}}};                             // a wall segment
}

class PlannerNodeletTest : public ::testing::Test {
 protected:
  void SetUp() override {
    polygons_pub_ = nh_.advertise<ObstaclePolygonArray>("polygons", 1, true);
    goal_pub_ = nh_.advertise<geometry_msgs::PoseStamped>("goal", 1, true);
    segments_sub_ = nh_.subscribe("plan_segments", 1, &PlannerNodeletTest::onSegments, this);
    path_sub_ = nh_.subscribe("plan", 1, &PlannerNodeletTest::onPath, this);
    markers_sub_ = nh_.subscribe("planner_markers", 1, &PlannerNodeletTest::onMarkers, this);
    blind_segments_sub_ = nh_.subscribe("blind/plan_segments", 1, &PlannerNodeletTest::onBlindSegments, this);
    diagnostics_sub_ = nh_.subscribe("/diagnostics", 50, &PlannerNodeletTest::onDiagnostics, this);
    tf_timer_ = nh_.createTimer(ros::Duration(0.05), [this](const ros::TimerEvent&) { publishTf(); });
    client_ = nh_.serviceClient<PlanPath>("planner/plan");
    ASSERT_TRUE(client_.waitForExistence(ros::Duration(20.0)));
  }

  // Callbacks (subscriptions, the tf timer) write members declared after them: end them first.
  void TearDown() override {
    for (ros::Subscriber* sub : {&segments_sub_, &path_sub_, &markers_sub_, &blind_segments_sub_, &diagnostics_sub_})
      sub->shutdown();
    tf_timer_.stop();
  }

  void publishTf() {
    std::lock_guard<std::mutex> lock(mutex_);
    geometry_msgs::TransformStamped robot, map;
    robot.header.stamp = map.header.stamp = ros::Time::now();
    robot.header.frame_id = map.header.frame_id = "odom";
    robot.child_frame_id = "base_footprint";
    robot.transform.translation.x = robot_.x();
    robot.transform.translation.y = robot_.y();
    robot.transform.rotation.w = 1.0;
    map.child_frame_id = "map";
    map.transform.translation.x = 1.0;  // map = world shifted by +1 m in x
    map.transform.rotation.w = 1.0;
    tf_.sendTransform({robot, map});
  }

  void publishWorld(ros::Publisher* to = nullptr) {
    std_msgs::Header h;
    h.frame_id = "odom";
    h.stamp = ros::Time::now();
    (to ? *to : polygons_pub_).publish(ros_conv::toMsg(world(), h));
  }

  /// Sends one double through the planner's ~set_parameters; returns the configuration the server kept.
  dynamic_reconfigure::Config reconfigure(const std::string& name, double value) {
    dynamic_reconfigure::Reconfigure srv;
    dynamic_reconfigure::DoubleParameter p;
    p.name = name;
    p.value = value;
    srv.request.config.doubles.push_back(p);
    EXPECT_TRUE(ros::service::call("planner/set_parameters", srv));
    return srv.response.config;
  }

  static double valueOf(const dynamic_reconfigure::Config& c, const std::string& name) {
    for (const auto& d : c.doubles)
      if (d.name == name) return d.value;
    ADD_FAILURE() << "no " << name << " in the configuration";
    return std::nan("");
  }

  /// The newest /diagnostics status whose name contains `nodelet`, if one came.
  std::optional<diagnostic_msgs::DiagnosticStatus> statusOf(const std::string& nodelet) const {
    auto it = statuses_.find(nodelet);
    if (it == statuses_.end()) return std::nullopt;
    return it->second;
  }

  static std::string valueOf(const diagnostic_msgs::DiagnosticStatus& s, const std::string& key) {
    for (const auto& kv : s.values)
      if (kv.key == key) return kv.value;
    return "";
  }

  geometry_msgs::PoseStamped pose(const std::string& frame, double x, double y) {
    geometry_msgs::PoseStamped p;
    p.header.frame_id = frame;
    p.pose.position.x = x;
    p.pose.position.y = y;
    p.pose.orientation.w = 1.0;
    return p;
  }

  template <class Pred>
  bool waitFor(Pred pred, double seconds) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
    while (ros::ok() && ros::WallTime::now() < end) {
      ros::spinOnce();
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (pred()) return true;
      }
      ros::WallDuration(0.02).sleep();
    }
    return false;
  }

  void onSegments(const LineArcPath::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    segments_ = *m;
    ++segments_count_;
  }
  void onPath(const nav_msgs::Path::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    path_ = *m;
  }
  void onMarkers(const visualization_msgs::MarkerArray::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    markers_ = *m;
  }
  void onBlindSegments(const LineArcPath::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    blind_segments_ = *m;
    ++blind_segments_count_;
  }
  void onDiagnostics(const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& s : m->status)
      for (const char* nodelet : {"planner_bad", "planner_blind"})
        if (s.name.find(nodelet) != std::string::npos) statuses_[nodelet] = s;
  }

  ros::NodeHandle nh_;
  ros::Publisher polygons_pub_, goal_pub_;
  ros::Subscriber segments_sub_, path_sub_, markers_sub_, blind_segments_sub_, diagnostics_sub_;
  ros::Timer tf_timer_;
  ros::ServiceClient client_;
  tf2_ros::TransformBroadcaster tf_;
  std::mutex mutex_;
  Point2 robot_ = Point2(0.0, 0.0);
  LineArcPath segments_;
  int segments_count_ = 0;
  nav_msgs::Path path_;
  visualization_msgs::MarkerArray markers_;
  LineArcPath blind_segments_;
  int blind_segments_count_ = 0;
  std::map<std::string, diagnostic_msgs::DiagnosticStatus> statuses_;
};

TEST_F(PlannerNodeletTest, PublishesACollisionFreePathAndAnswersTheService) {
  publishWorld();
  ros::WallDuration(0.5).sleep();            // let tf reach the nodelet's buffer
  goal_pub_.publish(pose("map", 4.0, 0.3));  // (5.0, 0.3) in world
  ASSERT_TRUE(waitFor([&] { return segments_count_ > 0 && !segments_.pieces.empty(); }, 20.0));

  PathChecker checker(world());
  {
    std::lock_guard<std::mutex> lock(mutex_);
    EXPECT_EQ(segments_.header.frame_id, "odom");
    const Path p = ros_conv::fromMsg(segments_);
    const auto rep = checker.check(p, Point2(0, 0), Point2(5.0, 0.3), 0.2);
    EXPECT_TRUE(rep.valid) << rep.problem;
    EXPECT_NEAR(segments_.length, p.length(), 1e-6);
    ASSERT_GE(path_.poses.size(), 2u);
    for (const auto& ps : path_.poses)
      EXPECT_GE(checker.clearance(Point2(ps.pose.position.x, ps.pose.position.y)), 0.2 - 1e-6);
    EXPECT_NEAR(path_.poses.back().pose.position.x, 5.0, 1e-6);
    EXPECT_NEAR(path_.poses.back().pose.position.y, 0.3, 1e-6);
    bool circles = false;
    for (const auto& m : markers_.markers) circles |= m.ns == "grown_circles" && !m.points.empty();
    EXPECT_TRUE(circles);
  }

  // Service: start from tf, another planner by name.
  PlanPath srv;
  srv.request.goal = pose("odom", 5.0, 0.3);
  srv.request.planner = "depth_polygon_nav/GridAStarPlanner";
  ASSERT_TRUE(client_.call(srv));
  EXPECT_EQ(srv.response.status, "ok") << srv.response.message;
  const auto rep = checker.check(ros_conv::fromMsg(srv.response.segments), Point2(0, 0), Point2(5.0, 0.3), 0.2);
  EXPECT_TRUE(rep.valid) << rep.problem;

  // Explicit start inside an obstacle.
  srv.request.planner = "";
  srv.request.start = pose("odom", 1.5, 0.0);
  ASSERT_TRUE(client_.call(srv));
  EXPECT_EQ(srv.response.status, "start_in_collision");
  EXPECT_TRUE(srv.response.segments.pieces.empty());

  // Goal in an unknown frame, unknown planner: defined answers, the nodelet keeps running.
  srv.request.start = pose("", 0, 0);
  srv.request.goal = pose("no_such_frame", 1, 1);
  ASSERT_TRUE(client_.call(srv));
  EXPECT_EQ(srv.response.status, "invalid_input");
  srv.request.goal = pose("odom", 5.0, 0.3);
  srv.request.planner = "depth_polygon_nav/NoSuchPlanner";
  ASSERT_TRUE(client_.call(srv));
  EXPECT_EQ(srv.response.status, "invalid_input");
  EXPECT_NE(srv.response.message.find("NoSuchPlanner"), std::string::npos);

  // The robot drives into an obstacle: replanning on new polygons reports it and publishes an empty path.
  {
    std::lock_guard<std::mutex> lock(mutex_);
    robot_ = Point2(1.5, -0.5);
  }
  ros::WallDuration(0.5).sleep();
  const int before = segments_count_;
  publishWorld();
  ASSERT_TRUE(waitFor([&] { return segments_count_ > before; }, 10.0));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    EXPECT_TRUE(segments_.pieces.empty());
  }
  srv.request.planner = "";
  ASSERT_TRUE(client_.call(srv));
  EXPECT_EQ(srv.response.status, "start_in_collision");
}

TEST_F(PlannerNodeletTest, LiveRobotRadiusReplansAndInvalidChangesAreRefused) {
  publishWorld();
  ros::WallDuration(0.5).sleep();  // let tf reach the nodelet's buffer
  goal_pub_.publish(pose("odom", 5.0, 0.3));
  ASSERT_TRUE(waitFor([&] { return !segments_.pieces.empty(); }, 20.0));
  double before_clearance;
  int before;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    before_clearance = segments_.clearance;
    before = segments_count_;
  }
  // The robot at 0.2 m passes closer than 0.45 m to some obstacle: the change below must show.
  EXPECT_LT(before_clearance, 0.45);

  // A live robot radius replans the current goal, and the new plan keeps the new clearance.
  const dynamic_reconfigure::Config wide = reconfigure("robot_radius", 0.45);
  EXPECT_DOUBLE_EQ(valueOf(wide, "robot_radius"), 0.45);
  ASSERT_TRUE(waitFor([&] { return segments_count_ > before && !segments_.pieces.empty(); }, 20.0));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    EXPECT_GE(segments_.clearance, 0.45 - 1e-6);
    const auto rep = PathChecker(world()).check(ros_conv::fromMsg(segments_), Point2(0, 0), Point2(5.0, 0.3), 0.45);
    EXPECT_TRUE(rep.valid) << rep.problem;
  }
  PlanPath srv;
  srv.request.goal = pose("odom", 5.0, 0.3);
  ASSERT_TRUE(client_.call(srv));
  ASSERT_EQ(srv.response.status, "ok") << srv.response.message;
  EXPECT_GE(srv.response.clearance, 0.45 - 1e-6);

  // A zero time budget is inside the cfg's range but not valid: refused, the old values kept, still planning.
  const dynamic_reconfigure::Config refused = reconfigure("time_budget", 0.0);
  EXPECT_DOUBLE_EQ(valueOf(refused, "time_budget"), 1.0);
  EXPECT_DOUBLE_EQ(valueOf(refused, "robot_radius"), 0.45);
  double stored = 0.0;
  EXPECT_TRUE(ros::param::get("planner/time_budget", stored));
  EXPECT_DOUBLE_EQ(stored, 1.0);
  ASSERT_TRUE(client_.call(srv));
  EXPECT_EQ(srv.response.status, "ok") << srv.response.message;

  const dynamic_reconfigure::Config back = reconfigure("robot_radius", 0.2);
  EXPECT_DOUBLE_EQ(valueOf(back, "robot_radius"), 0.2);
  ASSERT_TRUE(client_.call(srv));
  EXPECT_EQ(srv.response.status, "ok") << srv.response.message;
  EXPECT_NEAR(srv.response.clearance, before_clearance, 1e-6);
}

TEST_F(PlannerNodeletTest, WithoutTfForTheRobotTheGoalWaitsAndTheServiceStillAnswers) {
  // planner_blind (namespace blind) plans for a robot frame nobody publishes.
  ros::Publisher polygons = nh_.advertise<ObstaclePolygonArray>("blind/polygons", 1, true);
  ros::Publisher goal = nh_.advertise<geometry_msgs::PoseStamped>("blind/goal", 1, true);
  ros::ServiceClient blind = nh_.serviceClient<PlanPath>("blind/planner_blind/plan");
  ASSERT_TRUE(blind.waitForExistence(ros::Duration(20.0)));
  publishWorld(&polygons);
  goal.publish(pose("odom", 5.0, 0.3));
  ros::WallDuration(0.3).sleep();  // the goal is waiting for tf by now

  PlanPath srv;
  srv.request.start = pose("odom", 0.0, 0.0);
  srv.request.goal = pose("odom", 5.0, 0.3);
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(blind.call(srv));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(srv.response.status, "ok") << srv.response.message;
  EXPECT_LT(seconds, 1.0);
  // Without a start the robot's pose is needed: a defined answer at once, not a wait.
  srv.request.start = pose("", 0.0, 0.0);
  ASSERT_TRUE(blind.call(srv));
  EXPECT_EQ(srv.response.status, "invalid_input");
  EXPECT_NE(srv.response.message.find("no_such_robot"), std::string::npos) << srv.response.message;

  // Past ~tf_timeout the goal counts as dropped for tf, and followers get an empty path.
  ASSERT_TRUE(waitFor([&] { return blind_segments_count_ > 0; }, 10.0));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    EXPECT_TRUE(blind_segments_.pieces.empty());
  }
  ASSERT_TRUE(waitFor(
      [&] {
        const auto s = statusOf("planner_blind");
        return s && !valueOf(*s, "dropped for tf").empty() && valueOf(*s, "dropped for tf") != "0";
      },
      10.0));
  std::lock_guard<std::mutex> lock(mutex_);
  EXPECT_EQ(valueOf(*statusOf("planner_blind"), "goal set"), "True");
  EXPECT_NE(valueOf(*statusOf("planner_blind"), "waiting for tf"), "no");
}

TEST_F(PlannerNodeletTest, ABadParameterAtLoadIsAnErrorOnDiagnosticsAndTheManagerKeepsRunning) {
  ASSERT_TRUE(waitFor([&] { return statusOf("planner_bad").has_value(); }, 20.0));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto s = *statusOf("planner_bad");
    EXPECT_EQ(s.level, diagnostic_msgs::DiagnosticStatus::ERROR);
    EXPECT_NE(s.message.find("robot_radius"), std::string::npos) << s.message;
  }
  // The bad one does not process (no service), the good one in the same manager still answers.
  EXPECT_FALSE(ros::service::exists("planner_bad/plan", false));
  publishWorld();
  ros::WallDuration(0.5).sleep();
  PlanPath srv;
  srv.request.goal = pose("odom", 5.0, 0.3);
  ASSERT_TRUE(client_.call(srv));
  EXPECT_EQ(srv.response.status, "ok") << srv.response.message;
}

}  // namespace

TEST_F(PlannerNodeletTest, PlansNameTheirGoalAndAClearedGoalIsNoLongerReplanned) {
  ros::Publisher clear = nh_.advertise<actionlib_msgs::GoalID>("clear_goal", 1);
  ros::Publisher action_goal = nh_.advertise<move_base_msgs::MoveBaseActionGoal>("action_goal", 1, true);
  std::optional<PlanStatusStamped> status;
  ros::Subscriber status_sub =
      nh_.subscribe<PlanStatusStamped>("plan_status", 5, [&](const PlanStatusStamped::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex_);
        status = *m;
      });
  publishWorld();
  ros::WallDuration(0.5).sleep();
  move_base_msgs::MoveBaseActionGoal goal;
  goal.goal_id.id = "goal-a";
  goal.goal.target_pose = pose("odom", 5.0, 0.3);
  action_goal.publish(goal);
  ASSERT_TRUE(waitFor([&] { return !segments_.pieces.empty() && segments_.goal_id == "goal-a"; }, 20.0));
  ASSERT_TRUE(waitFor([&] { return status && status->goal_id == "goal-a"; }, 10.0));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    EXPECT_EQ(status->status, "ok");
    EXPECT_EQ(status->header.frame_id, "odom");
  }
  ASSERT_TRUE(waitFor([&] { return clear.getNumSubscribers() > 0; }, 10.0));

  // Another goal's end (it came first on its own topic) leaves this one planned on new polygons.
  actionlib_msgs::GoalID other;
  other.id = "goal-b";
  clear.publish(other);
  ros::WallDuration(0.3).sleep();
  int before;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    before = segments_count_;
  }
  publishWorld();
  ASSERT_TRUE(waitFor([&] { return segments_count_ > before && !segments_.pieces.empty(); }, 10.0));

  // Its own end: one empty path naming it, then nothing more on new polygons.
  actionlib_msgs::GoalID own;
  own.id = "goal-a";
  clear.publish(own);
  ASSERT_TRUE(waitFor([&] { return segments_.pieces.empty() && path_.poses.empty(); }, 10.0));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    EXPECT_EQ(segments_.goal_id, "goal-a");
    before = segments_count_;
  }
  publishWorld();
  EXPECT_FALSE(waitFor([&] { return segments_count_ > before; }, 1.5));

  // The next goal, a plain one, plans again under an id the Planner gives it.
  goal_pub_.publish(pose("odom", 5.0, 0.3));
  EXPECT_TRUE(waitFor([&] { return segments_count_ > before && !segments_.pieces.empty(); }, 10.0));
  std::string plain;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    plain = segments_.goal_id;
  }
  EXPECT_FALSE(plain.empty());
  EXPECT_NE(plain, "goal-a");
  // A clear without an id ends whatever goal is stored.
  clear.publish(actionlib_msgs::GoalID());
  ASSERT_TRUE(waitFor([&] { return segments_.pieces.empty(); }, 10.0));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    EXPECT_EQ(segments_.goal_id, plain);
  }
  status_sub.shutdown();
}

TEST_F(PlannerNodeletTest, PathBlockersArePlannedAroundUntilTheNextGoal) {
  ros::Publisher blockers = nh_.advertise<sensor_msgs::PointCloud2>("path_blockers", 1);
  publishWorld();
  ros::WallDuration(0.5).sleep();
  goal_pub_.publish(pose("odom", 5.0, 0.3));
  ASSERT_TRUE(waitFor([&] { return !segments_.pieces.empty(); }, 20.0));
  ASSERT_TRUE(waitFor([&] { return blockers.getNumSubscribers() > 0; }, 10.0));
  Path first;
  int before;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    first = ros_conv::fromMsg(segments_);
    before = segments_count_;
  }
  // A row of points across the path's middle, as the Avoidance nodelet sends what stopped the robot.
  const Points2 along = first.sample(0.05);
  const Point2 mid = along[along.size() / 2];
  Points2 row;
  for (double dy = -0.6; dy <= 0.6; dy += 0.1) row.emplace_back(mid.x(), mid.y() + dy);
  std_msgs::Header h;
  h.frame_id = "odom";
  h.stamp = ros::Time::now();
  blockers.publish(ros_conv::toCloud(row, h));
  // A plan already under way when they came may still arrive first: wait for the one around them.
  const auto longer = [&] { return ros_conv::fromMsg(segments_).length() > first.length() + 0.05; };
  ASSERT_TRUE(waitFor(longer, 10.0));
  Polygons with_blockers = world();
  const Polygons squares = blockerPolygons(row, 0.07, 100);
  with_blockers.insert(with_blockers.end(), squares.begin(), squares.end());
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const Path around = ros_conv::fromMsg(segments_);
    const auto rep = PathChecker(with_blockers).check(around, Point2(0, 0), Point2(5.0, 0.3), 0.2);
    EXPECT_TRUE(rep.valid) << rep.problem;
  }
  // In another frame than the polygons: refused, the blockers already sent stay.
  h.frame_id = "map";
  {
    std::lock_guard<std::mutex> lock(mutex_);
    before = segments_count_;
  }
  blockers.publish(ros_conv::toCloud({Point2(0.5, 2.0)}, h));
  publishWorld();
  ASSERT_TRUE(waitFor([&] { return segments_count_ > before && !segments_.pieces.empty(); }, 10.0));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    EXPECT_GT(ros_conv::fromMsg(segments_).length(), first.length() + 0.05);
  }
  // A new goal starts without them.
  goal_pub_.publish(pose("odom", 5.0, 0.3));
  EXPECT_TRUE(waitFor([&] { return std::abs(ros_conv::fromMsg(segments_).length() - first.length()) < 1e-6; }, 10.0));
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "planner_nodelet_test");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
