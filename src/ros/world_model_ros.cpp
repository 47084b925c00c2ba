#include "depth_polygon_nav/ros/world_model_ros.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "depth_polygon_nav/io/json_io.hpp"
#include "depth_polygon_nav/io/world_file.hpp"
#include "depth_polygon_nav/ros/conversions.hpp"
#include "depth_polygon_nav/ros/grid_conversions.hpp"

namespace depth_polygon_nav {

WorldModelRos::WorldModelRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name)
    : nh_(nh), pnh_(pnh), name_(name), diagnostics_(nh, pnh, name, pnh.param("expected_rate", 0.0)) {
  time_jumps_.onJump([this] {
    std::lock_guard<std::mutex> lock(mutex_);
    tf_buffer_.clear();
    if (pending_) pending_->clear();
    if (pending_scans_) pending_scans_->clear();
    tracker_.reset();  // a replayed bag puts the same objects elsewhere
    last_stamp_ = ros::Time();
  });
  pnh_.param<std::string>("fixed_frame", fixed_frame_, "odom");
  pnh_.param<std::string>("robot_frame", robot_frame_, "base_footprint");
  pnh_.param("tf_timeout", tf_timeout_, 0.05);
  pnh_.param("publish_rate", publish_rate_, 0.0);
  queue_size_ = std::max(1, pnh_.param("queue_size", 10));
  pnh_.param("laser_clear_margin", laser_clear_margin_, 0.05);
  pnh_.param("clear_with_scan", clear_with_scan_, false);
  pnh_.param("ignore_moving", ignore_moving_, true);

  const WorldModelParams defaults;
  using Live = LiveParameters<WorldModelConfig>;
  Live::seed(pnh_, "mode", std::string(toString(defaults.mode)));
  Live::seed(pnh_, "resolution", defaults.resolution);
  Live::seed(pnh_, "window_radius", defaults.window_radius);
  Live::seed(pnh_, "max_points", static_cast<int>(defaults.max_points));
  Live::seed(pnh_, "decay_time", defaults.decay_time);
  const TrackerParams tracking;
  Live::seed(pnh_, "tracker_cell_size", tracking.cell_size);
  Live::seed(pnh_, "tracker_min_speed", tracking.min_speed);
  Live::seed(pnh_, "tracker_max_object_size", tracking.max_object_size);
  diagnostics_.setState([this](diagnostic_updater::DiagnosticStatusWrapper& status) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!model_) return;
    status.add("points stored", model_->size());
    status.add("mode", toString(model_->params().mode));
    status.add("resolution (m)", model_->params().resolution);
    status.add("window radius (m)", model_->params().window_radius);
    status.add("decay time (s)", model_->params().decay_time);
    status.add("scans clearing free space", scans_used_);
    status.add("points forgotten by the laser", removed_by_laser_);
    status.add("last update (s ago)", last_update_.isZero() ? -1.0 : (ros::WallTime::now() - last_update_).toSec());
    status.add("frames waiting for tf", pending_ ? pending_->size() : 0u);
    status.add("frames placed at the last known robot position", placed_at_last_position_);
    status.add("clouds without a footprint of their stamp (FRA)", clouds_received_ - clouds_paired_);
  });
  live_ = std::make_unique<Live>(pnh_, diagnostics_, [this](const ParameterSource& s) { applyParameters(s); });
}

WorldModelParams WorldModelRos::params() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return model_ ? model_->params() : WorldModelParams{};
}

size_t WorldModelRos::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return model_ ? model_->size() : 0u;
}

void WorldModelRos::applyParameters(const ParameterSource& source) {
  const WorldModelParams next = WorldModelParams::from(source);  // throws ParameterError
  const TrackerParams tracking = TrackerParams::from(source);    // throws ParameterError
  std::lock_guard<std::mutex> lock(mutex_);
  tracker_.setParams(tracking);  // keeps the tracks
  if (model_) {
    model_->setParams(next);  // keeps the points; re-bins them for a new resolution
    if (published_) publishIfChanged();
  } else {
    model_ = std::make_unique<WorldModel>(next);
  }
  ROS_INFO("%s: mode %s, resolution %.3f m, window %.1f m, at most %zu points, frame %s", name_.c_str(),
           toString(next.mode), next.resolution, next.window_radius, next.max_points, fixed_frame_.c_str());
  start();
}

void WorldModelRos::start() {
  if (world_pub_) return;
  // A frame waiting for tf is handed on by the /tf message that completes it; the timer only drops late ones.
  tf_listener_ = std::make_unique<ros_conv::TfWakeListener>(tf_buffer_, nh_, time_jumps_, [this] {
    std::lock_guard<std::mutex> lock(mutex_);
    if (pending_) pending_->process();
    if (pending_scans_) pending_scans_->process();
  });
  robot_ = std::make_unique<RobotPosition>(tf_buffer_, fixed_frame_, robot_frame_);
  // Ready or not, a frame is integrated: without the robot pose at its stamp, around the last known one.
  pending_ = std::make_unique<ros_conv::TfWaitQueue<Frame>>(
      tf_buffer_, fixed_frame_, static_cast<size_t>(queue_size_), tf_timeout_,
      [this](const Frame& f, const geometry_msgs::TransformStamped&) { integrate(f); },
      [this](const Frame& f, const std::string& why, bool overflow) {
        if (overflow) {
          diagnostics_.droppedTf(why);
          ROS_WARN_THROTTLE(5.0, "%s: frame %.3f dropped: %s", name_.c_str(), f.stamp.toSec(), why.c_str());
          return;
        }
        ++placed_at_last_position_;
        integrate(f);
      });
  // A scan without its laser pose frees nothing: clearing at a guessed pose would erase real obstacles.
  pending_scans_ = std::make_unique<ros_conv::TfWaitQueue<sensor_msgs::LaserScan::ConstPtr>>(
      tf_buffer_, fixed_frame_, static_cast<size_t>(queue_size_), tf_timeout_,
      [this](const sensor_msgs::LaserScan::ConstPtr& m, const geometry_msgs::TransformStamped& pose) {
        clearAlongScan(*m, pose);
      },
      [this](const sensor_msgs::LaserScan::ConstPtr& m, const std::string& why, bool) {
        diagnostics_.droppedTf("scan: " + why);
        ROS_WARN_THROTTLE(5.0, "%s: scan %.3f dropped: %s", name_.c_str(), m->header.stamp.toSec(), why.c_str());
      });

  world_pub_ = nh_.advertise<Cloud>("world_points", 1, /*latch=*/true);
  polygons_sub_ = nh_.subscribe("polygons", 1, &WorldModelRos::onPolygons, this);
  if (clear_with_scan_)
    scan_sub_ = nh_.subscribe("scan", static_cast<uint32_t>(queue_size_), &WorldModelRos::onScan, this);
  clear_srv_ = pnh_.advertiseService("clear", &WorldModelRos::onClear, this);
  save_srv_ = pnh_.advertiseService("save", &WorldModelRos::onSave, this);
  load_srv_ = pnh_.advertiseService("load", &WorldModelRos::onLoad, this);

  cloud_sub_.subscribe(nh_, "obstacle_points", static_cast<uint32_t>(queue_size_));
  footprint_sub_.subscribe(nh_, "view_footprint", static_cast<uint32_t>(queue_size_));
  sync_ =
      std::make_unique<message_filters::Synchronizer<SyncPolicy>>(SyncPolicy(queue_size_), cloud_sub_, footprint_sub_);
  sync_->setReset(true);  // a jump of the simulated clock drops pairs waiting with stamps of the old time
  sync_->registerCallback(&WorldModelRos::onCloudWithFootprint, this);
  cloud_sub_.registerCallback(&WorldModelRos::onCloud, this);
  timer_ = nh_.createTimer(ros::Duration(0.02), &WorldModelRos::onTimer, this);
  if (publish_rate_ > 0.0)
    publish_timer_ = nh_.createTimer(ros::Duration(1.0 / publish_rate_), [this](const ros::TimerEvent&) {
      std::lock_guard<std::mutex> lock(mutex_);
      publishIfChanged();
    });
  publishIfChanged();  // an empty world, so subscribers know the node is there
}

bool WorldModelRos::inWorldFrame(const std_msgs::Header& h, const char* what) {
  if (h.frame_id == fixed_frame_ || h.frame_id.empty()) return true;
  diagnostics_.droppedBadInput(std::string(what) + " in frame '" + h.frame_id + "'");
  ROS_ERROR_THROTTLE(5.0, "%s: %s is in frame '%s', expected the world frame '%s'; dropped", name_.c_str(), what,
                     h.frame_id.c_str(), fixed_frame_.c_str());
  return false;
}

void WorldModelRos::onCloud(const Cloud::ConstPtr& cloud) {
  diagnostics_.received();
  if (!time_jumps_.admit(cloud->header.stamp, "obstacle_points")) return;  // sent before time jumped back
  std::lock_guard<std::mutex> lock(mutex_);
  if (model_->params().mode == WorldUpdateMode::kAWR) {
    queue(*cloud, ViewFootprint{});
    return;
  }
  ++clouds_received_;
  if (clouds_received_ > 20 && clouds_paired_ == 0)
    ROS_WARN_THROTTLE(10.0,
                      "%s: FRA mode: %zu clouds on %s but none with a view_footprint of the same stamp; nothing is "
                      "integrated (use mode AWR for clouds without footprint)",
                      name_.c_str(), clouds_received_, cloud_sub_.getTopic().c_str());
}

void WorldModelRos::onCloudWithFootprint(const Cloud::ConstPtr& cloud, const Footprint::ConstPtr& footprint) {
  if (!time_jumps_.admit(cloud->header.stamp, "obstacle_points")) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (model_->params().mode != WorldUpdateMode::kFRA) return;  // AWR took the cloud alone
  if (!inWorldFrame(footprint->header, "view_footprint")) return;
  ViewFootprint f;
  try {
    f = ros_conv::fromMsg(*footprint);
    checkFootprint(f);  // also refuses non-finite values
  } catch (const std::invalid_argument& e) {
    diagnostics_.droppedBadInput(e.what());
    ROS_ERROR_THROTTLE(5.0, "%s: %s; frame dropped", name_.c_str(), e.what());
    return;
  }
  ++clouds_paired_;
  queue(*cloud, f);
}

void WorldModelRos::queue(const Cloud& cloud, const ViewFootprint& footprint) {
  const auto cpu = diagnostics_.cpuScope();
  if (!inWorldFrame(cloud.header, "obstacle_points")) return;
  Frame frame;
  try {
    frame.points = ros_conv::fromCloud(cloud);
  } catch (const std::invalid_argument& e) {
    diagnostics_.droppedBadInput(e.what());
    ROS_ERROR_THROTTLE(5.0, "%s: obstacle_points: %s; dropped", name_.c_str(), e.what());
    return;
  }
  frame.footprint = footprint;
  frame.stamp = cloud.header.stamp;
  pending_->push(frame, robot_frame_, frame.stamp);
}

void WorldModelRos::integrate(const Frame& frame) {
  const auto cpu = diagnostics_.cpuScope();
  const auto t0 = std::chrono::steady_clock::now();
  const Point2 robot = robot_->at(frame.stamp);  // tf knows it now, or the last known position
  Points2 points;
  if (ignore_moving_) {
    tracker_.update(frame.points, time_jumps_.steady(frame.stamp));
    points.reserve(frame.points.size());
    for (size_t i = 0; i < frame.points.size(); ++i)
      if (tracker_.settled()[i]) points.push_back(frame.points[i]);
  }
  const WorldUpdateStats s =
      model_->update(ignore_moving_ ? points : frame.points, frame.footprint, robot, time_jumps_.steady(frame.stamp));
  last_stamp_ = frame.stamp;
  last_update_ = ros::WallTime::now();
  ROS_DEBUG("%s: frame %.3f: %zu in, %zu added, %zu dedup, %zu removed in view, %zu left window, total %zu",
            name_.c_str(), frame.stamp.toSec(), s.input, s.added, s.deduplicated, s.removed_in_view,
            s.removed_outside_window + s.removed_over_capacity, s.total);
  if (publish_rate_ <= 0.0) publishIfChanged();
  diagnostics_.processed(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
}

void WorldModelRos::onScan(const sensor_msgs::LaserScan::ConstPtr& scan) {
  if (!time_jumps_.admit(scan->header.stamp, "scan")) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (model_->params().mode != WorldUpdateMode::kFRA) return;  // AWR never forgets
  pending_scans_->push(scan, scan->header.frame_id, scan->header.stamp);
}

void WorldModelRos::clearAlongScan(const sensor_msgs::LaserScan& scan, const geometry_msgs::TransformStamped& pose) {
  const auto cpu = diagnostics_.cpuScope();
  const auto t0 = std::chrono::steady_clock::now();
  ViewFootprint free;
  try {
    // The scan plane is horizontal (REP-103 laser frames): its origin and bearing in the world are all that count.
    free = laserFreeSpace(ros_conv::fromMsg(scan), ros_conv::toScanPose(ros_conv::toEigen(pose.transform)),
                          laser_clear_margin_);
  } catch (const std::invalid_argument& e) {
    diagnostics_.droppedBadInput(std::string("scan: ") + e.what());
    ROS_ERROR_THROTTLE(5.0, "%s: scan: %s; dropped", name_.c_str(), e.what());
    return;
  }
  removed_by_laser_ += model_->forget(free, time_jumps_.steady(scan.header.stamp));
  ++scans_used_;
  last_update_ = ros::WallTime::now();
  if (publish_rate_ <= 0.0) publishIfChanged();
  ROS_DEBUG("%s: scan %.3f cleared in %.2f ms", name_.c_str(), scan.header.stamp.toSec(),
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
}

void WorldModelRos::onTimer(const ros::TimerEvent&) {
  std::lock_guard<std::mutex> lock(mutex_);
  pending_->process();
  pending_scans_->process();
}

void WorldModelRos::onPolygons(const ObstaclePolygonArray::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  polygons_ = ros_conv::fromMsg(*msg);
}

void WorldModelRos::publishIfChanged() {
  if (published_ && model_->revision() == published_revision_) return;
  std_msgs::Header header;
  header.frame_id = fixed_frame_;
  header.stamp = last_stamp_.isZero() ? ros::Time::now() : last_stamp_;
  world_pub_.publish(ros_conv::toCloud(model_->points(), header));
  published_revision_ = model_->revision();
  published_ = true;
}

bool WorldModelRos::onClear(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  const size_t n = model_->size();
  model_->clear();
  polygons_.clear();
  last_stamp_ = ros::Time::now();
  publishIfChanged();
  res.success = true;
  res.message = "cleared " + std::to_string(n) + " points";
  return true;
}

template <class Response, class Action>
bool WorldModelRos::answer(Response& res, const char* what, Action action) {
  std::lock_guard<std::mutex> lock(mutex_);
  try {
    res.message = action();
    res.success = true;
  } catch (const std::exception& e) {
    res.success = false;
    res.message = e.what();
    ROS_WARN("%s: %s failed, world unchanged: %s", name_.c_str(), what, e.what());
  }
  return true;
}

std::string WorldModelRos::summary(const std::string& preposition, const std::string& path) const {
  return std::to_string(model_->size()) + " points and " + std::to_string(polygons_.size()) + " polygons " +
         preposition + " " + path;
}

bool WorldModelRos::onSave(SaveWorld::Request& req, SaveWorld::Response& res) {
  return answer(res, "save", [&] {
    if (req.path.empty()) throw io::FileError("path is empty");
    io::saveWorld(req.path, *model_, polygons_, fixed_frame_);
    return "saved " + summary("to", req.path);
  });
}

bool WorldModelRos::onLoad(LoadWorld::Request& req, LoadWorld::Response& res) {
  return answer(res, "load", [&] {
    if (req.path.empty()) throw io::FileError("path is empty");
    const io::WorldFile file = io::readWorldFile(req.path);
    if (file.frame != fixed_frame_)
      throw io::FileError("'" + req.path + "' is in frame '" + file.frame + "', this world is in '" + fixed_frame_ +
                          "'");
    model_->replace(file.points);
    polygons_ = file.polygons;
    last_stamp_ = ros::Time::now();
    publishIfChanged();
    return "loaded " + summary("from", req.path);
  });
}

}  // namespace depth_polygon_nav
