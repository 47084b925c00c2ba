#include "depth_polygon_nav/ros/grid_fusion_ros.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include "depth_polygon_nav/ros/conversions.hpp"
#include "depth_polygon_nav/ros/grid_conversions.hpp"

namespace depth_polygon_nav {

namespace {

// dynamic_reconfigure names cannot hold '/': the cfg's name for each core key it offers.
const std::pair<const char*, const char*> kCfgNames[] = {{"kinect/p_hit", "kinect_p_hit"},
                                                         {"kinect/p_miss", "kinect_p_miss"},
                                                         {"laser/p_hit", "laser_p_hit"},
                                                         {"laser/p_miss", "laser_p_miss"},
                                                         {"virtual_scan/range_max", "virtual_scan_range_max"}};
constexpr const char* kVirtualRangeMax = "virtual_scan/range_max";

const char* cfgName(const std::string& key) {
  for (const auto& [core, cfg] : kCfgNames)
    if (key == core) return cfg;
  return nullptr;
}

/// The core's keys over a source that has the cfg's names; the cfg's value wins. A virtual scan range_max of
/// 0 in the cfg means "the laser's" (unset), as the cfg cannot hold NaN.
class CfgNameSource : public ParameterSource {
 public:
  explicit CfgNameSource(const ParameterSource& source) : source_(source) {}
  std::optional<double> getDouble(const std::string& key) const override {
    if (const char* cfg = cfgName(key)) {
      if (auto v = source_.getDouble(cfg)) {
        if (key == kVirtualRangeMax && *v == 0.0) return VirtualScanParams::kUnset;
        return v;
      }
    }
    return source_.getDouble(key);
  }
  std::optional<int> getInt(const std::string& key) const override { return source_.getInt(key); }
  std::optional<bool> getBool(const std::string& key) const override { return source_.getBool(key); }
  std::optional<std::string> getString(const std::string& key) const override { return source_.getString(key); }

 private:
  const ParameterSource& source_;
};

bool sameLogOdds(const LogOddsParams& a, const LogOddsParams& b) {
  return a.p_hit == b.p_hit && a.p_miss == b.p_miss && a.p_min == b.p_min && a.p_max == b.p_max &&
         a.p_occupied == b.p_occupied && a.p_free == b.p_free;
}

bool sameGrid(const GridFusionParams& a, const GridFusionParams& b) {
  return a.size_x == b.size_x && a.size_y == b.size_y && a.resolution == b.resolution &&
         a.recentre_distance == b.recentre_distance && a.laser_max_range == b.laser_max_range &&
         a.unknown_is_obstacle == b.unknown_is_obstacle && sameLogOdds(a.kinect, b.kinect) &&
         sameLogOdds(a.laser, b.laser);
}

}  // namespace

GridFusionRos::GridFusionRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name)
    : nh_(nh), pnh_(pnh), name_(name), diagnostics_(nh, pnh, name, pnh.param("expected_rate", 0.0)) {
  time_jumps_.onJump([this] {
    std::lock_guard<std::mutex> lock(mutex_);
    tf_buffer_.clear();
    if (pending_) pending_->clear();
    last_grid_ = ros::Time();
    virtual_times_.clear();
  });
  pnh_.param<std::string>("fixed_frame", fixed_frame_, "odom");
  pnh_.param("tf_timeout", tf_timeout_, 0.1);
  queue_size_ = std::max(1, pnh_.param("queue_size", 10));

  // The cfg's names start from what the parameter server holds under the core's keys (a yaml file's
  // "laser: {p_hit: ...}"), unchecked, so a bad value there is refused by from() and not hidden by a default.
  using Live = LiveParameters<GridFusionConfig>;
  const GridFusionParams defaults;
  Live::seed(pnh_, "grid_period", pnh_.param("grid_period", grid_period_));
  Live::seed(pnh_, "laser_max_range", defaults.laser_max_range);
  Live::seed(pnh_, "unknown_is_obstacle", defaults.unknown_is_obstacle);
  const double fallback[] = {defaults.kinect.p_hit, defaults.kinect.p_miss, defaults.laser.p_hit, defaults.laser.p_miss,
                             0.0};
  for (size_t i = 0; i < std::size(kCfgNames); ++i)
    Live::seed(pnh_, kCfgNames[i].second, pnh_.param(kCfgNames[i].first, fallback[i]));
  diagnostics_.setState([this](diagnostic_updater::DiagnosticStatusWrapper& status) {
    std::lock_guard<std::mutex> lock(mutex_);
    status.add("Kinect frames received", frames_);
    status.add("Kinect frames dropped", dropped_frames_);
    status.add("virtual scans published", virtual_scans_);
    status.add("virtual scan rate (Hz)", virtualScanRate());
    status.add("scans waiting for tf", pending_ ? pending_->size() : 0u);
  });
  // Applies the load-time values at once; with a bad one nothing is subscribed until it is fixed.
  live_ = std::make_unique<Live>(pnh_, diagnostics_, [this](const ParameterSource& s) { applyParameters(s); });
}

void GridFusionRos::applyParameters(const ParameterSource& given) {
  const CfgNameSource source(given);
  const GridFusionParams grid = GridFusionParams::from(source);  // throws ParameterError
  const VirtualScanParams virtual_scan = VirtualScanParams::from(source);
  const double grid_period = source.get("grid_period", grid_period_);
  if (!(grid_period >= 0.0) || !std::isfinite(grid_period))
    throw ParameterError("grid_period must be >= 0 s, got " + std::to_string(grid_period));
  std::lock_guard<std::mutex> lock(mutex_);
  if (!fusion_ || !sameGrid(fusion_->params(), grid)) fusion_ = std::make_unique<GridFusion>(grid);
  virtual_params_ = virtual_scan;
  grid_period_ = grid_period;
  start();
}

void GridFusionRos::start() {
  if (timer_) return;
  const auto queue = static_cast<uint32_t>(queue_size_);
  // A frame waiting for tf is handed on by the /tf message that completes it; the timer only drops late ones.
  tf_listener_ = std::make_unique<ros_conv::TfWakeListener>(tf_buffer_, nh_, time_jumps_, [this] {
    std::lock_guard<std::mutex> lock(mutex_);
    if (pending_) pending_->process();
  });
  pending_ = std::make_unique<ros_conv::TfWaitQueue<sensor_msgs::LaserScanConstPtr>>(
      tf_buffer_, fixed_frame_, static_cast<size_t>(queue_size_), tf_timeout_,
      [this](const sensor_msgs::LaserScanConstPtr& m, const geometry_msgs::TransformStamped& pose) {
        fuseScan(*m, pose);
      },
      [this](const sensor_msgs::LaserScanConstPtr& m, const std::string& why, bool) { dropScan(m, why); });
  virtual_pub_ = nh_.advertise<sensor_msgs::LaserScan>("virtual_scan", 5);
  fused_pub_ = nh_.advertise<nav_msgs::OccupancyGrid>("fused_grid", 2);
  kinect_pub_ = nh_.advertise<nav_msgs::OccupancyGrid>("kinect_grid", 2);
  laser_pub_ = nh_.advertise<nav_msgs::OccupancyGrid>("laser_grid", 2);
  scan_sub_ = nh_.subscribe("scan", queue, &GridFusionRos::onScan, this);
  points_sub_.subscribe(nh_, "obstacle_points", queue);
  footprint_sub_.subscribe(nh_, "view_footprint", queue);
  sync_ = std::make_unique<KinectSync>(points_sub_, footprint_sub_, queue);
  sync_->setReset(true);  // a jump of the simulated clock drops pairs waiting with stamps of the old time
  sync_->registerCallback(&GridFusionRos::onKinect, this);
  timer_ = nh_.createTimer(ros::Duration(0.02), &GridFusionRos::onTimer, this);
}

GridFusionParams GridFusionRos::params() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return fusion_ ? fusion_->params() : GridFusionParams{};
}

VirtualScanParams GridFusionRos::virtualScanParams() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return virtual_params_;
}

void GridFusionRos::onKinect(const sensor_msgs::PointCloud2ConstPtr& cloud,
                             const ViewFootprintStamped::ConstPtr& footprint) {
  const auto cpu = diagnostics_.cpuScope();
  if (!time_jumps_.admit(cloud->header.stamp, "obstacle_points")) return;  // sent before ROS time jumped back
  std::lock_guard<std::mutex> lock(mutex_);
  ++frames_;
  if (cloud->header.frame_id != fixed_frame_ || footprint->header.frame_id != fixed_frame_) {
    ++dropped_frames_;
    diagnostics_.droppedBadInput("Kinect frame in '" + cloud->header.frame_id + "', not fixed_frame '" + fixed_frame_ +
                                 "'");
    ROS_ERROR_THROTTLE(5.0,
                       "%s: obstacle points in '%s' and footprint in '%s', not fixed_frame '%s': "
                       "frame dropped (%zu of %zu so far)",
                       name_.c_str(), cloud->header.frame_id.c_str(), footprint->header.frame_id.c_str(),
                       fixed_frame_.c_str(), dropped_frames_, frames_);
    return;
  }
  try {
    fusion_->addKinect(ros_conv::fromCloud(*cloud), ros_conv::fromMsg(*footprint));
  } catch (const std::exception& e) {  // a cloud without x/y, a footprint whose arrays do not match
    ++dropped_frames_;
    diagnostics_.droppedBadInput(e.what());
    ROS_ERROR_THROTTLE(5.0, "%s: Kinect frame dropped: %s", name_.c_str(), e.what());
  }
}

void GridFusionRos::onScan(const sensor_msgs::LaserScanConstPtr& msg) {
  diagnostics_.received();
  if (!time_jumps_.admit(msg->header.stamp, "scan")) return;
  std::lock_guard<std::mutex> lock(mutex_);
  pending_->push(msg, msg->header.frame_id, msg->header.stamp);
}

void GridFusionRos::onTimer(const ros::TimerEvent&) {
  std::lock_guard<std::mutex> lock(mutex_);
  pending_->process();
}

void GridFusionRos::dropScan(const sensor_msgs::LaserScanConstPtr& msg, const std::string& why) {
  diagnostics_.droppedTf(why);
  const auto counts = diagnostics_.counts();
  ROS_WARN_THROTTLE(5.0, "%s: scan %s <- %s at %.3f dropped (%lu of %lu so far): %s", name_.c_str(),
                    fixed_frame_.c_str(), msg->header.frame_id.c_str(), msg->header.stamp.toSec(),
                    static_cast<unsigned long>(counts.dropped_tf), static_cast<unsigned long>(counts.received),
                    why.c_str());
}

void GridFusionRos::fuseScan(const sensor_msgs::LaserScan& msg, const geometry_msgs::TransformStamped& pose) {
  const auto cpu = diagnostics_.cpuScope();
  const auto t0 = std::chrono::steady_clock::now();
  try {
    const PlanarScan scan = ros_conv::fromMsg(msg);
    const ScanPose laser = ros_conv::toScanPose(ros_conv::toEigen(pose.transform));
    fusion_->addScan(scan, laser);
    fusion_->fuse();
    PlanarScan virtual_scan = virtual_params_.geometryFor(scan);
    fusion_->virtualScan(laser, virtual_scan);
    virtual_pub_.publish(ros_conv::toMsg(virtual_scan, msg.header, msg.scan_time));
  } catch (const InputError& e) {
    diagnostics_.droppedBadInput(e.what());
    ROS_ERROR_THROTTLE(5.0, "%s: scan dropped: %s", name_.c_str(), e.what());
    return;
  }
  ++virtual_scans_;
  virtual_times_.push_back(ros::Time::now());
  if (virtual_times_.size() > 20) virtual_times_.pop_front();
  publishGrids(msg.header.stamp);
  diagnostics_.processed(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
}

double GridFusionRos::virtualScanRate() const {
  if (virtual_times_.size() < 2) return 0.0;
  const double span = (virtual_times_.back() - virtual_times_.front()).toSec();
  return span > 0.0 ? static_cast<double>(virtual_times_.size() - 1) / span : 0.0;
}

void GridFusionRos::publishGrids(const ros::Time& stamp) {
  // The grids are for rviz only: nothing is converted while nobody listens.
  if (fused_pub_.getNumSubscribers() == 0 && kinect_pub_.getNumSubscribers() == 0 &&
      laser_pub_.getNumSubscribers() == 0)
    return;
  if (!last_grid_.isZero() && stamp >= last_grid_ && (stamp - last_grid_).toSec() < grid_period_) return;
  last_grid_ = stamp;
  std_msgs::Header header;
  header.stamp = stamp;
  header.frame_id = fixed_frame_;
  if (fused_pub_.getNumSubscribers() > 0) {
    ros_conv::toMsg(fusion_->fusedWindow(), fusion_->fused(), header, grid_msg_);
    fused_pub_.publish(grid_msg_);
  }
  auto publish = [&](ros::Publisher& pub, const OccupancyGrid2D& grid) {
    if (pub.getNumSubscribers() == 0) return;
    grid.states(states_);
    ros_conv::toMsg(grid.window(), states_, header, grid_msg_);
    pub.publish(grid_msg_);
  };
  publish(kinect_pub_, fusion_->kinectGrid());
  publish(laser_pub_, fusion_->laserGrid());
}

}  // namespace depth_polygon_nav
