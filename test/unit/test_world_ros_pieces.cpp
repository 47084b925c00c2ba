// The ROS-side pieces of the world model and polygonizer nodelets that need no master: rviz markers,
// strategy parameter namespaces, the robot position from tf with its fallback, the point cloud conversions.
#include <gtest/gtest.h>
#include <ros/time.h>
#include <tf2_ros/buffer.h>

#include <cmath>

#include "depth_polygon_nav/ros/conversions.hpp"
#include "depth_polygon_nav/ros/polygon_markers.hpp"
#include "depth_polygon_nav/ros/robot_position.hpp"
#include "depth_polygon_nav/ros/strategy_namespace.hpp"

using namespace depth_polygon_nav;
using visualization_msgs::Marker;

TEST(PolygonMarkers, DeleteAllFirstThenClustersNoiseAndClosedOutlines) {
  const Points2 points = {{0, 0}, {1, 0}, {0, 1}, {5, 5}, {9, 9}, {5, 6}, {6, 5}};
  PolygonizerResult r;
  r.clustering.labels = {0, 0, 0, 1, -1, 1, 1};
  r.clustering.clusters = 2;
  Polygon a, b;
  a.id = 0;
  a.vertices = {{0, 0}, {1, 0}, {0, 1}};
  b.id = 1;
  b.vertices = {{5, 5}, {6, 5}, {5, 6}};
  r.polygons = {a, b};
  std_msgs::Header h;
  h.frame_id = "world";

  const auto m = ros_conv::polygonMarkers(points, r, h).markers;
  ASSERT_EQ(m.size(), 1u + 3u + 2u);  // DELETEALL, clusters 0 and 1 + noise, two outlines
  EXPECT_EQ(m[0].action, Marker::DELETEALL);
  size_t cluster_points = 0, noise_points = 0, strips = 0;
  for (size_t i = 1; i < m.size(); ++i) {
    EXPECT_EQ(m[i].header.frame_id, "world");
    EXPECT_EQ(m[i].action, Marker::ADD);
    if (m[i].ns == "clusters") cluster_points += m[i].points.size();
    if (m[i].ns == "noise") noise_points += m[i].points.size();
    if (m[i].ns == "polygons") {
      ++strips;
      EXPECT_EQ(m[i].type, Marker::LINE_STRIP);
      ASSERT_EQ(m[i].points.size(), 4u);  // closed: the first vertex repeated
      EXPECT_EQ(m[i].points.front(), m[i].points.back());
      EXPECT_EQ(m[i].color, ros_conv::labelColour(m[i].id));
    }
  }
  EXPECT_EQ(cluster_points, 6u);
  EXPECT_EQ(noise_points, 1u);
  EXPECT_EQ(strips, 2u);
  EXPECT_NE(ros_conv::labelColour(0), ros_conv::labelColour(1));
  const auto grey = ros_conv::labelColour(-1);
  EXPECT_TRUE(grey.r == grey.g && grey.g == grey.b);
}

TEST(PolygonMarkers, EmptyResultIsOnlyDeleteAll) {
  const auto m = ros_conv::polygonMarkers({}, PolygonizerResult{}, std_msgs::Header{}).markers;
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].action, Marker::DELETEALL);
}

TEST(CloudConversions, PointsRoundTripAndAnEmptyWorldIsAnEmptyCloud) {
  std_msgs::Header h;
  h.frame_id = "odom";
  const Points2 points{Point2(1.25, -2.5), Point2(0.0, 3.0)};
  const sensor_msgs::PointCloud2 cloud = ros_conv::toCloud(points, h);
  EXPECT_EQ(cloud.width * cloud.height, 2u);
  EXPECT_EQ(ros_conv::fromCloud(cloud), points);  // both exact in float
  // What the world model publishes before its first frame: no points, the same fields.
  const sensor_msgs::PointCloud2 empty = ros_conv::toCloud(Points2{}, h);
  EXPECT_EQ(empty.width * empty.height, 0u);
  EXPECT_EQ(empty.fields.size(), cloud.fields.size());
  EXPECT_TRUE(empty.data.empty());
  EXPECT_TRUE(ros_conv::fromCloud(empty).empty());
}

TEST(StrategyNamespace, ClassNamesInSnakeCase) {
  EXPECT_EQ(strategyNamespace("depth_polygon_nav/DbscanClustering"), "dbscan_clustering");
  EXPECT_EQ(strategyNamespace("depth_polygon_nav/ConcaveHull"), "concave_hull");
  EXPECT_EQ(strategyNamespace("depth_polygon_nav/KMeansClustering"), "k_means_clustering");
  EXPECT_EQ(strategyNamespace("depth_polygon_nav/GridAStarPlanner"), "grid_a_star_planner");
  EXPECT_EQ(strategyNamespace("depth_polygon_nav/TangentVisibilityPlanner"), "tangent_visibility_planner");
  EXPECT_EQ(strategyNamespace("depth_polygon_nav/EuclideanClustering"), "euclidean_clustering");
  EXPECT_EQ(strategyNamespace("my_pkg/DBSCANClustering"), "dbscan_clustering");
  EXPECT_EQ(strategyNamespace("my_pkg/Hull3"), "hull3");
  EXPECT_EQ(strategyNamespace("Plain"), "plain");
}

TEST(RobotPosition, FromTfElseTheLastKnownElseNaN) {
  tf2_ros::Buffer tf;
  RobotPosition robot(tf, "world", "base_footprint");
  bool known = true;
  Point2 p = robot.at(ros::Time(10.0), &known);
  EXPECT_FALSE(known);
  EXPECT_TRUE(std::isnan(p.x()) && std::isnan(p.y()));  // nothing known yet: the world model turns its window off

  geometry_msgs::TransformStamped t;
  t.header.frame_id = "world";
  t.child_frame_id = "base_footprint";
  t.transform.rotation.w = 1.0;
  for (double s : {9.0, 11.0}) {
    t.header.stamp = ros::Time(s);
    t.transform.translation.x = s;  // the robot drives along x at 1 m/s
    tf.setTransform(t, "test");
  }
  p = robot.at(ros::Time(10.0), &known);
  EXPECT_TRUE(known);
  EXPECT_NEAR(p.x(), 10.0, 1e-9);  // interpolated at the stamp

  p = robot.at(ros::Time(30.0), &known);  // beyond the buffer: keep the last position
  EXPECT_FALSE(known);
  EXPECT_NEAR(p.x(), 10.0, 1e-9);
}

int main(int argc, char** argv) {
  ros::Time::init();
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
