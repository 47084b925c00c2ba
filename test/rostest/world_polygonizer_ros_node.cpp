// Constructs WorldModelRos and PolygonizerRos in this process (world_polygonizer_ros.test) and checks what the
// nodelets cannot show from outside: the settings in use after load-time and live values, that a live change
// keeps the stored points, and that a bad value at load keeps the stage from starting.
#include <dynamic_reconfigure/Reconfigure.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>

#include <functional>
#include <string>
#include <type_traits>

#include "depth_polygon_nav/ros/conversions.hpp"
#include "depth_polygon_nav/ros/polygonizer_ros.hpp"
#include "depth_polygon_nav/ros/world_model_ros.hpp"

using namespace depth_polygon_nav;

namespace {

bool waitFor(const std::function<bool()>& done, double seconds = 10.0) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
  while (ros::ok() && ros::WallTime::now() < end) {
    if (done()) return true;
    ros::WallDuration(0.02).sleep();
  }
  return done();
}

/// Sends one value to `ns`/set_parameters; returns whether the service answered.
template <class Value>
bool reconfigure(const std::string& ns, const std::string& name, const Value& value) {
  dynamic_reconfigure::Reconfigure srv;
  if constexpr (std::is_same_v<Value, std::string>) {
    dynamic_reconfigure::StrParameter p;
    p.name = name;
    p.value = value;
    srv.request.config.strs.push_back(p);
  } else {
    dynamic_reconfigure::DoubleParameter p;
    p.name = name;
    p.value = value;
    srv.request.config.doubles.push_back(p);
  }
  return ros::service::waitForService(ns + "/set_parameters", ros::Duration(5.0)) &&
         ros::service::call(ns + "/set_parameters", srv);
}

TEST(WorldModelRos, LoadTimeAndLiveValuesAndAModeChangeKeepsThePoints) {
  ros::NodeHandle nh("wm"), pnh("~wm");
  pnh.setParam("mode", "AWR");
  pnh.setParam("resolution", 0.02);
  pnh.setParam("tf_timeout", 0.05);  // no robot tf in this test: frames are placed at the last known position
  WorldModelRos stage(nh, pnh, "/wm");
  EXPECT_TRUE(stage.diagnostics().configured());
  EXPECT_EQ(stage.params().mode, WorldUpdateMode::kAWR);
  EXPECT_DOUBLE_EQ(stage.params().resolution, 0.02);

  ros::Publisher pub = nh.advertise<sensor_msgs::PointCloud2>("obstacle_points", 1);
  ASSERT_TRUE(waitFor([&] { return pub.getNumSubscribers() > 0; }));
  Points2 row;
  for (int i = 0; i < 50; ++i) row.emplace_back(1.0 + 0.04 * i, 0.5);
  std_msgs::Header h;
  h.stamp = ros::Time::now();
  h.frame_id = "odom";
  pub.publish(ros_conv::toCloud(row, h));
  ASSERT_TRUE(waitFor([&] { return stage.size() == row.size(); })) << stage.size() << " points stored";

  ASSERT_TRUE(reconfigure(pnh.getNamespace(), "mode", std::string("FRA")));
  EXPECT_EQ(stage.params().mode, WorldUpdateMode::kFRA);
  EXPECT_DOUBLE_EQ(stage.params().resolution, 0.02);
  EXPECT_EQ(stage.size(), row.size());
  // FRA integrates a cloud only with its footprint: the cloud alone changes nothing now.
  h.stamp = ros::Time::now();
  pub.publish(ros_conv::toCloud(Points2{Point2(-3.0, -3.0)}, h));
  ros::WallDuration(0.3).sleep();
  EXPECT_EQ(stage.size(), row.size());
}

TEST(WorldModelRos, ABadValueAtLoadKeepsItFromStarting) {
  ros::NodeHandle nh("wm_bad"), pnh("~wm_bad");
  pnh.setParam("window_radius", -2.0);  // outside the cfg range too: refused, not clamped to 0
  WorldModelRos stage(nh, pnh, "/wm_bad");
  EXPECT_FALSE(stage.diagnostics().configured());
  ros::Publisher pub = nh.advertise<sensor_msgs::PointCloud2>("obstacle_points", 1);
  EXPECT_FALSE(waitFor([&] { return pub.getNumSubscribers() > 0; }, 0.5)) << "it subscribed with a bad parameter";
  ASSERT_TRUE(reconfigure(pnh.getNamespace(), "window_radius", 3.0));
  EXPECT_TRUE(stage.diagnostics().configured());
  EXPECT_DOUBLE_EQ(stage.params().window_radius, 3.0);
  EXPECT_TRUE(waitFor([&] { return pub.getNumSubscribers() > 0; }));
}

TEST(PolygonizerRos, StrategySettingsSeededFromTheirNamespaceAndARefusedChangeKeepsTheOldOnes) {
  ros::NodeHandle nh("poly"), pnh("~poly");
  pnh.setParam("concave_hull/max_edge", 0.3);
  pnh.setParam("smoothing/douglas_peucker_tolerance", 0.02);
  pnh.setParam("min_cluster_size", 4);
  PolygonizerRos stage(nh, pnh, "/poly");
  ASSERT_TRUE(stage.diagnostics().configured());
  double seeded = 0.0;
  EXPECT_TRUE(pnh.getParam("max_edge", seeded));
  EXPECT_DOUBLE_EQ(seeded, 0.3);
  EXPECT_EQ(stage.params().min_cluster_size, 4u);
  EXPECT_DOUBLE_EQ(stage.params().max_polygon_extent, 1.5);
  EXPECT_DOUBLE_EQ(stage.params().smoothing.douglas_peucker_tolerance, 0.02);

  ASSERT_TRUE(reconfigure(pnh.getNamespace(), "max_polygon_extent", 0.7));
  EXPECT_DOUBLE_EQ(stage.params().max_polygon_extent, 0.7);
  ASSERT_TRUE(reconfigure(pnh.getNamespace(), "max_rate", 0.0));  // must be > 0: refused
  ASSERT_TRUE(reconfigure(pnh.getNamespace(), "max_edge", 0.0));  // ConcaveHull: must be > 0: refused
  EXPECT_DOUBLE_EQ(stage.params().max_polygon_extent, 0.7);
  EXPECT_EQ(stage.params().min_cluster_size, 4u);
  EXPECT_TRUE(pnh.getParam("max_edge", seeded));
  EXPECT_DOUBLE_EQ(seeded, 0.3);
}

TEST(PolygonizerRos, ABadValueAtLoadKeepsItFromStarting) {
  ros::NodeHandle nh("poly_bad"), pnh("~poly_bad");
  pnh.setParam("max_polygon_extent", -1.0);
  PolygonizerRos stage(nh, pnh, "/poly_bad");
  EXPECT_FALSE(stage.diagnostics().configured());
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "world_polygonizer_ros_test");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int result = RUN_ALL_TESTS();
  ros::shutdown();
  return result;
}
