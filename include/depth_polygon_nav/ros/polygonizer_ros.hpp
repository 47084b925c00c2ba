// The ROS side of the polygonizer (nodelet depth_polygon_nav/Polygonizer, thesis 3.1.4-3.1.6), as a class gtest
// can construct: the world model's points -> clusters -> hulls -> smoothed polygons through the core
// Polygonizer, the same class `dpn polygonize` runs.
//   subscribes  world_points (sensor_msgs/PointCloud2)
//   publishes   polygons (depth_polygon_nav/ObstaclePolygonArray, the cloud's header, latched)
//               polygon_markers (visualization_msgs/MarkerArray, latched; computed only while subscribed)
//   parameters  ~clustering, ~hull (plugin names, "depth_polygon_nav/<ClassName>"), each strategy's own under
//               ~<class_name_in_snake_case>/ (~dbscan_clustering/eps, ~concave_hull/max_edge);
//               ~expected_rate (Hz, diagnostics);
//               live (cfg/Polygonizer.cfg): ~eps, ~min_points, ~max_edge (layered over the strategies'
//               namespaces, seeded from them), ~min_cluster_size, ~max_polygon_extent (m; larger clusters are
//               hulled per tile of that size, 0 = never), ~min_vertex_distance, ~collinear_tolerance,
//               ~douglas_peucker_tolerance (seeded from ~smoothing/...), ~max_rate (Hz; a run happens only
//               when a new cloud arrived, at once while the average stays within max_rate (a burst of two
//               absorbs a sensor's jitter at that very rate), else at the next tick)
// A change re-creates the strategies with the new values; the running pipeline is swapped only when the
// whole new one could be built, so a refused change leaves the old one working. When ROS time jumps back (a
// looped bag) the cloud waiting for the next run is forgotten (ros/time_jump_watch.hpp).
#pragma once

#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>

#include <memory>
#include <mutex>
#include <string>

#include "depth_polygon_nav/PolygonizerConfig.h"
#include "depth_polygon_nav/common/rate_budget.hpp"
#include "depth_polygon_nav/polygon/polygonizer.hpp"
#include "depth_polygon_nav/ros/live_parameters.hpp"
#include "depth_polygon_nav/ros/stage_diagnostics.hpp"
#include "depth_polygon_nav/ros/strategy_loader.hpp"
#include "depth_polygon_nav/ros/time_jump_watch.hpp"

namespace depth_polygon_nav {

class PolygonizerRos {
 public:
  PolygonizerRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name);

  /// The pipeline settings in use (after the last accepted change).
  PolygonizerParams params() const;
  const StageDiagnostics& diagnostics() const { return diagnostics_; }

 private:
  void applyParameters(const ParameterSource& source);
  void start();  ///< subscribes and advertises, once, after the first accepted parameters
  void onCloud(const sensor_msgs::PointCloud2::ConstPtr& cloud);
  void onTimer(const ros::TimerEvent&);
  void run();                                      ///< polygonizes the pending cloud, if any
  static constexpr double kDefaultMaxRate = 30.0;  ///< Hz: the Kinect's frame rate

  ros::NodeHandle nh_, pnh_;
  std::string name_, clustering_type_, hull_type_, clustering_ns_, hull_ns_;

  // The loaders own the plugin libraries: declared before the strategies so they are destroyed after.
  StrategyLoader<ClusteringStrategy> clustering_loader_{"depth_polygon_nav::ClusteringStrategy"};
  StrategyLoader<HullStrategy> hull_loader_{"depth_polygon_nav::HullStrategy"};

  std::mutex run_mutex_;
  PolygonizerMemo memo_;                            ///< under run_mutex_
  mutable std::mutex mutex_;                        // guards everything below that callbacks touch
  std::shared_ptr<const Polygonizer> polygonizer_;  ///< a run keeps its copy while a change swaps this one
  PolygonizerParams params_;
  double max_rate_ = kDefaultMaxRate;
  RateBudget budget_{kDefaultMaxRate};                       ///< runs per second, at most max_rate_ on average
  sensor_msgs::PointCloud2::ConstPtr pending_, last_cloud_;  ///< the next to run; the newest seen
  size_t last_points_ = 0;
  uint64_t unchanged_worlds_ = 0;  ///< runs that reused the last polygons
  PolygonizerResult last_;

  StageDiagnostics diagnostics_;
  TimeJumpWatch time_jumps_{nh_, diagnostics_, name_};
  ros::Subscriber cloud_sub_;
  ros::Publisher polygons_pub_, markers_pub_;
  ros::Timer timer_;
  std::unique_ptr<LiveParameters<PolygonizerConfig>> live_;
};

}  // namespace depth_polygon_nav
