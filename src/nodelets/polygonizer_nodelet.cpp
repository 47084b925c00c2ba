// Nodelet depth_polygon_nav/Polygonizer: the world model's points -> clusters -> hulls -> smoothed polygons
// (thesis 3.1.4-3.1.6) through the core Polygonizer, the same class `dpn polygonize` runs.
//   in:  world_points (sensor_msgs/PointCloud2)
//   out: polygons (depth_polygon_nav/ObstaclePolygonArray, the cloud's header), polygon_markers (MarkerArray)
//   parameters (private): clustering, hull (pluginlib names), clustering_ns / hull_ns (the strategies'
//   parameter namespaces, by default the class name in snake case: ~dbscan_clustering/eps, ~concave_hull/max_edge),
//   smoothing/{min_vertex_distance, collinear_tolerance, douglas_peucker_tolerance}, min_cluster_size,
//   max_polygon_extent (m; larger clusters are hulled per tile of that size, 0 = never),
//   max_rate (Hz: at most this many runs per second; a run happens only when a new cloud arrived).
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <visualization_msgs/MarkerArray.h>

#include <memory>
#include <mutex>

#include "depth_polygon_nav/ObstaclePolygonArray.h"
#include "depth_polygon_nav/polygon/polygonizer.hpp"
#include "depth_polygon_nav/ros/conversions.hpp"
#include "depth_polygon_nav/ros/polygon_markers.hpp"
#include "depth_polygon_nav/ros/ros_parameter_source.hpp"
#include "depth_polygon_nav/ros/strategy_loader.hpp"
#include "depth_polygon_nav/ros/strategy_namespace.hpp"

namespace depth_polygon_nav {

class PolygonizerNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    const std::string clustering_type = pnh.param<std::string>("clustering", "depth_polygon_nav/DbscanClustering");
    const std::string hull_type = pnh.param<std::string>("hull", "depth_polygon_nav/ConcaveHull");
    const std::string clustering_ns = pnh.param("clustering_ns", strategyNamespace(clustering_type));
    const std::string hull_ns = pnh.param("hull_ns", strategyNamespace(hull_type));
    try {
      auto clustering = clustering_loader_.create(clustering_type, clustering_ns,
                                                  RosParameterSource(ros::NodeHandle(pnh, clustering_ns)));
      auto hull = hull_loader_.create(hull_type, hull_ns, RosParameterSource(ros::NodeHandle(pnh, hull_ns)));
      const SmoothingParams smoothing =
          SmoothingParams::fromParameters(RosParameterSource(ros::NodeHandle(pnh, "smoothing")));
      const int min_cluster_size = pnh.param("min_cluster_size", 3);
      if (min_cluster_size < 1)
        throw ParameterError("min_cluster_size: must be >= 1, got " + std::to_string(min_cluster_size));
      polygonizer_ = std::make_unique<Polygonizer>(clustering, hull, smoothing,
                                                   static_cast<size_t>(min_cluster_size),
                                                   pnh.param("max_polygon_extent", 1.5));
    } catch (const std::exception& e) {
      NODELET_ERROR("cannot set up the polygonizer (%s); it stays inactive", e.what());
      return;
    }
    const double max_rate = pnh.param("max_rate", 2.0);
    if (!(max_rate > 0.0)) {
      NODELET_ERROR("max_rate: must be > 0 Hz, got %g; the polygonizer stays inactive", max_rate);
      return;
    }

    polygons_pub_ = nh.advertise<ObstaclePolygonArray>("polygons", 1, /*latch=*/true);
    markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("polygon_markers", 1, /*latch=*/true);
    cloud_sub_ = nh.subscribe("world_points", 1, &PolygonizerNodelet::onCloud, this);
    timer_ = nh.createTimer(ros::Duration(1.0 / max_rate), &PolygonizerNodelet::onTimer, this);
    NODELET_INFO("polygonizer: %s (~%s) -> %s (~%s), at most %.1f Hz", clustering_type.c_str(),
                 clustering_ns.c_str(), hull_type.c_str(), hull_ns.c_str(), max_rate);
  }

  void onCloud(const sensor_msgs::PointCloud2::ConstPtr& cloud) {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_ = cloud;  // only the newest counts
  }

  void onTimer(const ros::TimerEvent&) {
    sensor_msgs::PointCloud2::ConstPtr cloud;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      cloud.swap(pending_);
    }
    if (!cloud) return;  // nothing new since the last run
    Points2 points;
    try {
      points = ros_conv::fromCloud(*cloud);
    } catch (const std::invalid_argument& e) {
      NODELET_ERROR_THROTTLE(5.0, "world_points: %s; skipped", e.what());
      return;
    }
    PolygonizerResult result;
    try {
      result = polygonizer_->run(points);
    } catch (const std::exception& e) {  // e.g. a strategy refusing too many points
      NODELET_ERROR_THROTTLE(5.0, "polygonizing %zu points failed: %s", points.size(), e.what());
      return;
    }
    polygons_pub_.publish(ros_conv::toMsg(result.polygons, cloud->header));
    markers_pub_.publish(ros_conv::polygonMarkers(points, result, cloud->header));
    NODELET_DEBUG("%zu points -> %d clusters -> %zu polygons in %.1f + %.1f + %.1f ms", points.size(),
                  result.clustering.clusters, result.polygons.size(), result.time_ms.cluster_ms,
                  result.time_ms.hull_ms, result.time_ms.smooth_ms);
  }

  // The loaders own the plugin libraries: declared before the strategies so they are destroyed after.
  StrategyLoader<ClusteringStrategy> clustering_loader_{"depth_polygon_nav::ClusteringStrategy"};
  StrategyLoader<HullStrategy> hull_loader_{"depth_polygon_nav::HullStrategy"};
  std::unique_ptr<Polygonizer> polygonizer_;

  std::mutex mutex_;
  sensor_msgs::PointCloud2::ConstPtr pending_;
  ros::Subscriber cloud_sub_;
  ros::Publisher polygons_pub_, markers_pub_;
  ros::Timer timer_;
};

}  // namespace depth_polygon_nav

PLUGINLIB_EXPORT_CLASS(depth_polygon_nav::PolygonizerNodelet, nodelet::Nodelet)
