#include "depth_polygon_nav/ros/polygonizer_ros.hpp"

#include <visualization_msgs/MarkerArray.h>
#include <xmlrpcpp/XmlRpcValue.h>

#include <chrono>
#include <cmath>
#include <set>
#include <utility>

#include "depth_polygon_nav/ObstaclePolygonArray.h"
#include "depth_polygon_nav/ros/conversions.hpp"
#include "depth_polygon_nav/ros/polygon_markers.hpp"
#include "depth_polygon_nav/ros/ros_parameter_source.hpp"
#include "depth_polygon_nav/ros/strategy_namespace.hpp"

namespace depth_polygon_nav {

namespace {

double steadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The cfg names each strategy may read, and where they are seeded from.
const std::set<std::string> kClusteringKeys{"eps", "min_points"};
const std::set<std::string> kHullKeys{"max_edge"};
const std::set<std::string> kSmoothingKeys{"min_vertex_distance", "collinear_tolerance", "douglas_peucker_tolerance"};

/// Only `keys` of `source`: the live values a strategy gets over its own namespace, so a pipeline setting
/// (min_cluster_size) never reaches a strategy that reads a setting of the same name.
class SelectedKeys : public ParameterSource {
 public:
  SelectedKeys(const ParameterSource& source, const std::set<std::string>& keys) : source_(source), keys_(keys) {}
  std::optional<double> getDouble(const std::string& key) const override {
    return keys_.count(key) ? source_.getDouble(key) : std::nullopt;
  }
  std::optional<int> getInt(const std::string& key) const override {
    return keys_.count(key) ? source_.getInt(key) : std::nullopt;
  }
  std::optional<bool> getBool(const std::string& key) const override {
    return keys_.count(key) ? source_.getBool(key) : std::nullopt;
  }
  std::optional<std::string> getString(const std::string& key) const override {
    return keys_.count(key) ? source_.getString(key) : std::nullopt;
  }

 private:
  const ParameterSource& source_;
  const std::set<std::string>& keys_;
};

/// Seeds the cfg names `keys` from ~<ns>/<key> where only the namespaced one is set, so the yaml's strategy
/// settings are the live values' starting point.
void seedFromNamespace(const ros::NodeHandle& pnh, const std::string& ns, const std::set<std::string>& keys) {
  for (const std::string& key : keys) {
    XmlRpc::XmlRpcValue value;
    if (!pnh.hasParam(key) && pnh.getParam(ns + "/" + key, value)) pnh.setParam(key, value);
  }
}

}  // namespace

PolygonizerRos::PolygonizerRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name)
    : nh_(nh), pnh_(pnh), name_(name), diagnostics_(nh, pnh, name, pnh.param("expected_rate", 0.0)) {
  time_jumps_.onJump([this] {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_.reset();
    last_cloud_.reset();
  });
  pnh_.param<std::string>("clustering", clustering_type_, "depth_polygon_nav/DbscanClustering");
  pnh_.param<std::string>("hull", hull_type_, "depth_polygon_nav/ConcaveHull");
  clustering_ns_ = strategyNamespace(clustering_type_);
  hull_ns_ = strategyNamespace(hull_type_);
  seedFromNamespace(pnh_, clustering_ns_, kClusteringKeys);
  seedFromNamespace(pnh_, hull_ns_, kHullKeys);
  seedFromNamespace(pnh_, "smoothing", kSmoothingKeys);
  using Live = LiveParameters<PolygonizerConfig>;
  Live::seed(pnh_, "max_polygon_extent", 1.5);  // the nodelet tiles the walls around the robot by default
  Live::seed(pnh_, "max_rate", kDefaultMaxRate);
  diagnostics_.setState([this](diagnostic_updater::DiagnosticStatusWrapper& status) {
    std::lock_guard<std::mutex> lock(mutex_);
    status.add("clustering", clustering_type_);
    status.add("hull", hull_type_);
    status.add("points in", last_points_);
    status.add("clusters", last_.clustering.clusters);
    status.add("eps used (m)", last_.clustering.eps);
    status.add("polygons", last_.polygons.size());
    status.add("cluster time (ms)", last_.time_ms.cluster_ms);
    status.add("hull time (ms)", last_.time_ms.hull_ms);
    status.add("smooth time (ms)", last_.time_ms.smooth_ms);  // of the run that made the polygons
    status.add("unchanged worlds (polygons reused)", unchanged_worlds_);
  });
  live_ = std::make_unique<Live>(pnh_, diagnostics_, [this](const ParameterSource& s) { applyParameters(s); });
}

PolygonizerParams PolygonizerRos::params() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return params_;
}

void PolygonizerRos::applyParameters(const ParameterSource& source) {
  // Everything is built before anything is swapped: a throw here leaves the running pipeline as it was.
  const PolygonizerParams params = PolygonizerParams::from(source);
  const double max_rate = source.get("max_rate", kDefaultMaxRate);
  if (!(max_rate > 0.0) || !std::isfinite(max_rate))
    throw ParameterError("max_rate: must be > 0 Hz and finite, got " + std::to_string(max_rate));
  const RosParameterSource clustering_stored(ros::NodeHandle(pnh_, clustering_ns_));
  const RosParameterSource hull_stored(ros::NodeHandle(pnh_, hull_ns_));
  auto polygonizer = std::make_shared<const Polygonizer>(
      clustering_loader_.create(clustering_type_, clustering_ns_,
                                LayeredParameterSource(SelectedKeys(source, kClusteringKeys), clustering_stored)),
      hull_loader_.create(hull_type_, hull_ns_, LayeredParameterSource(SelectedKeys(source, kHullKeys), hull_stored)),
      params);
  std::lock_guard<std::mutex> lock(mutex_);
  polygonizer_ = std::move(polygonizer);
  params_ = params;
  if (timer_ && max_rate != max_rate_) timer_.setPeriod(ros::Duration(1.0 / max_rate));
  max_rate_ = max_rate;
  budget_.setRate(max_rate);
  if (!pending_) pending_ = last_cloud_;  // the world may not change for a while: show the new settings now
  ROS_INFO("%s: %s (~%s) -> %s (~%s), at most %.1f Hz", name_.c_str(), clustering_type_.c_str(), clustering_ns_.c_str(),
           hull_type_.c_str(), hull_ns_.c_str(), max_rate);
  start();
}

void PolygonizerRos::start() {
  if (cloud_sub_) return;
  polygons_pub_ = nh_.advertise<ObstaclePolygonArray>("polygons", 1, /*latch=*/true);
  markers_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("polygon_markers", 1, /*latch=*/true);
  cloud_sub_ = nh_.subscribe("world_points", 1, &PolygonizerRos::onCloud, this);
  timer_ = nh_.createTimer(ros::Duration(1.0 / max_rate_), &PolygonizerRos::onTimer, this);
}

void PolygonizerRos::onCloud(const sensor_msgs::PointCloud2::ConstPtr& cloud) {
  diagnostics_.received();
  // A world of the old time that arrives after the jump is polygonized like any other (nothing waits on its stamp,
  // and the next world replaces it), so the answer is not used.
  time_jumps_.admit(cloud->header.stamp, "world_points");
  bool due = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_ = cloud;  // only the newest counts
    last_cloud_ = cloud;
    due = budget_.take(steadySeconds());
  }
  // Within the rate a cloud is polygonized as it arrives (no wait for a timer tick); faster ones wait for the timer.
  if (due) run();
}

void PolygonizerRos::onTimer(const ros::TimerEvent&) {
  bool due = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    due = pending_ && budget_.take(steadySeconds());
  }
  if (due) run();
}

void PolygonizerRos::run() {
  const auto cpu = diagnostics_.cpuScope();
  std::lock_guard<std::mutex> running(run_mutex_);  // one run at a time, so polygons go out in order
  sensor_msgs::PointCloud2::ConstPtr cloud;
  std::shared_ptr<const Polygonizer> polygonizer;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    cloud.swap(pending_);
    polygonizer = polygonizer_;
  }
  if (!cloud) return;  // nothing new since the last run
  const auto t0 = std::chrono::steady_clock::now();
  Points2 points;
  try {
    points = ros_conv::fromCloud(*cloud);
  } catch (const std::invalid_argument& e) {
    diagnostics_.droppedBadInput(e.what());
    ROS_ERROR_THROTTLE(5.0, "%s: world_points: %s; skipped", name_.c_str(), e.what());
    return;
  }
  const PolygonizerResult* ran = nullptr;
  try {
    ran = &memo_.run(polygonizer, points);  // an unchanged world gives the last polygons back at once
  } catch (const std::exception& e) {       // e.g. a strategy refusing too many points
    diagnostics_.droppedBadInput(e.what());
    ROS_ERROR_THROTTLE(5.0, "%s: polygonizing %zu points failed: %s", name_.c_str(), points.size(), e.what());
    return;
  }
  const PolygonizerResult& result = *ran;
  polygons_pub_.publish(ros_conv::toMsg(result.polygons, cloud->header));
  if (markers_pub_.getNumSubscribers() > 0)
    markers_pub_.publish(ros_conv::polygonMarkers(points, result, cloud->header));
  ROS_DEBUG("%s: %zu points -> %d clusters -> %zu polygons in %.1f + %.1f + %.1f ms", name_.c_str(), points.size(),
            result.clustering.clusters, result.polygons.size(), result.time_ms.cluster_ms, result.time_ms.hull_ms,
            result.time_ms.smooth_ms);
  diagnostics_.processed(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  std::lock_guard<std::mutex> lock(mutex_);
  last_points_ = points.size();
  last_ = result;
  unchanged_worlds_ = memo_.reuses();
}

}  // namespace depth_polygon_nav
