// gtest node that constructs the Planner and HeadTf wrapper classes in-process against the rostest master:
// their settings, live changes, counters and the bad-parameter policy, without a nodelet manager.
#include <dynamic_reconfigure/Reconfigure.h>
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <functional>
#include <string>

#include "depth_polygon_nav/ros/conversions.hpp"
#include "depth_polygon_nav/ros/head_tf_ros.hpp"
#include "depth_polygon_nav/ros/planner_ros.hpp"

using namespace depth_polygon_nav;

namespace {

bool waitFor(const std::function<bool()>& pred, double seconds) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
  while (ros::ok() && ros::WallTime::now() < end) {
    if (pred()) return true;
    ros::WallDuration(0.02).sleep();
  }
  return pred();
}

/// Sends one double to a dynamic_reconfigure server; returns the configuration it kept.
dynamic_reconfigure::Config reconfigure(const ros::NodeHandle& pnh, const std::string& name, double value) {
  dynamic_reconfigure::Reconfigure srv;
  dynamic_reconfigure::DoubleParameter p;
  p.name = name;
  p.value = value;
  srv.request.config.doubles.push_back(p);
  EXPECT_TRUE(ros::service::call(pnh.resolveName("set_parameters"), srv));
  return srv.response.config;
}

TEST(PlannerRos, ReadsItsSettingsAppliesLiveChangesAndRefusesBadOnes) {
  ros::NodeHandle nh("good"), pnh("~good_planner");
  pnh.setParam("robot_radius", 0.3);
  pnh.setParam("time_budget", 0.5);
  PlannerRos stage(nh, pnh, "good_planner");
  ASSERT_TRUE(stage.diagnostics().configured());
  EXPECT_DOUBLE_EQ(stage.settings().robot_radius, 0.3);
  EXPECT_DOUBLE_EQ(stage.settings().time_budget, 0.5);
  EXPECT_DOUBLE_EQ(stage.settings().path_spacing, 0.05);  // seeded from PlannerSettings' default

  reconfigure(pnh, "robot_radius", 0.5);
  EXPECT_DOUBLE_EQ(stage.settings().robot_radius, 0.5);
  reconfigure(pnh, "path_spacing", 0.0);  // inside the cfg's range, refused by validate()
  EXPECT_DOUBLE_EQ(stage.settings().path_spacing, 0.05);
  EXPECT_DOUBLE_EQ(stage.settings().robot_radius, 0.5);
  EXPECT_TRUE(stage.diagnostics().configured());

  // Input is counted by the subscriber callbacks.
  ros::Publisher polygons = nh.advertise<ObstaclePolygonArray>("polygons", 1, true);
  std_msgs::Header h;
  h.frame_id = "odom";
  polygons.publish(ros_conv::toMsg(Polygons{Polygon{0, {Point2(1, 0), Point2(2, 0), Point2(2, 1)}}}, h));
  EXPECT_TRUE(waitFor([&] { return stage.diagnostics().counts().received >= 1; }, 10.0));
}

TEST(PlannerRos, ABadValueOrAnUnknownPlannerAtLoadKeepsTheStageStopped) {
  ros::NodeHandle nh("bad"), spacing_pnh("~bad_spacing"), planner_pnh("~bad_plugin"), range_pnh("~bad_range");
  spacing_pnh.setParam("path_spacing", 0.0);
  PlannerRos spacing(nh, spacing_pnh, "bad_spacing");
  EXPECT_FALSE(spacing.diagnostics().configured());
  planner_pnh.setParam("planner", "depth_polygon_nav/NoSuchPlanner");
  PlannerRos plugin(nh, planner_pnh, "bad_plugin");
  EXPECT_FALSE(plugin.diagnostics().configured());
  range_pnh.setParam("time_budget", 100.0);  // beyond the cfg's range: refused, not clamped to 30 s
  PlannerRos range(nh, range_pnh, "bad_range");
  EXPECT_FALSE(range.diagnostics().configured());
  // Nothing is subscribed or offered while stopped.
  EXPECT_FALSE(ros::service::exists(spacing_pnh.resolveName("plan"), false));

  // A good value through dynamic_reconfigure starts it.
  reconfigure(spacing_pnh, "path_spacing", 0.1);
  EXPECT_TRUE(spacing.diagnostics().configured());
  EXPECT_DOUBLE_EQ(spacing.settings().path_spacing, 0.1);
  EXPECT_TRUE(ros::service::waitForService(spacing_pnh.resolveName("plan"), ros::Duration(5.0)));
}

TEST(HeadTfRos, ABadGeometryParameterStopsItAndAGoodOneRuns) {
  ros::NodeHandle nh("head"), bad_pnh("~bad_head"), good_pnh("~good_head");
  bad_pnh.setParam("base_height", std::string("high"));
  HeadTfRos bad(nh, bad_pnh, "bad_head");
  EXPECT_FALSE(bad.running());
  EXPECT_FALSE(bad.diagnostics().configured());
  good_pnh.setParam("base_height", 0.3);
  HeadTfRos good(nh, good_pnh, "good_head");
  EXPECT_TRUE(good.running());
  EXPECT_TRUE(good.diagnostics().configured());
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "stage_wrappers_test");
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(4);  // the wrappers' own servers answer this process's service calls
  spinner.start();
  return RUN_ALL_TESTS();
}
