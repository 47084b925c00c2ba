#include "depth_polygon_nav/ros/depth_to_points_ros.hpp"

#include <geometry_msgs/PolygonStamped.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "depth_polygon_nav/ViewFootprintStamped.h"
#include "depth_polygon_nav/common/errors.hpp"
#include "depth_polygon_nav/ros/conversions.hpp"
#include "depth_polygon_nav/ros/ros_parameter_source.hpp"

namespace depth_polygon_nav {

DepthToPointsRos::DepthToPointsRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name)
    : nh_(nh), pnh_(pnh), name_(name), diagnostics_(nh, pnh, name, pnh.param("expected_rate", 0.0)) {
  time_jumps_.onJump([this] {
    std::lock_guard<std::mutex> lock(mutex_);
    tf_buffer_.clear();
    if (pending_) pending_->clear();
  });
  pnh_.param<std::string>("fixed_frame", fixed_frame_, "odom");
  pnh_.param("tf_timeout", tf_timeout_, 0.1);
  queue_size_ = std::max(1, pnh_.param("queue_size", 5));
  pnh_.param<std::string>("image_transport", transport_, "raw");

  // The cfg's names start from what the parameter server says, then every change goes through from().
  const DepthProjectionParams defaults;
  using Live = LiveParameters<DepthToPointsConfig>;
  Live::seed(pnh_, "min_range", defaults.min_range);
  Live::seed(pnh_, "max_range", defaults.max_range);
  Live::seed(pnh_, "h_min", defaults.h_min);
  Live::seed(pnh_, "h_max", defaults.h_max);
  Live::seed(pnh_, "footprint_columns", defaults.footprint_columns);
  Live::seed(pnh_, "footprint_margin", defaults.footprint_margin);
  Live::seed(pnh_, "max_image_pixels", defaults.max_image_pixels);
  diagnostics_.setState([this](diagnostic_updater::DiagnosticStatusWrapper& status) {
    std::lock_guard<std::mutex> lock(mutex_);
    status.add("points in last frame", result_.points.size());
    status.add("frames waiting for tf", pending_ ? pending_->size() : 0u);
    status.add("dropped for a full queue", dropped_full_);
    std::string stamps;  // which frames went, for a reader (or a test) to match against what was sent
    for (const std::string& d : recent_drops_) stamps += (stamps.empty() ? "" : "; ") + d;
    status.add("dropped stamps", stamps);
  });
  // Applies the load-time values at once; with a bad one nothing is subscribed until it is fixed.
  live_ = std::make_unique<Live>(pnh_, diagnostics_, [this](const ParameterSource& s) { applyParameters(s); });
}

void DepthToPointsRos::start() {
  if (camera_sub_) return;
  // The transport first: an unknown one is a parameter error (the stage does not start), not a crash.
  // Callbacks wait on mutex_ (held by the caller) until everything below exists.
  it_ = std::make_unique<image_transport::ImageTransport>(nh_);
  pending_ = std::make_unique<ros_conv::TfWaitQueue<Frame>>(
      tf_buffer_, fixed_frame_, static_cast<size_t>(queue_size_), tf_timeout_,
      [this](const Frame& f, const geometry_msgs::TransformStamped& pose) { projectFrame(*f.first, *f.second, pose); },
      [this](const Frame& f, const std::string& why, bool full) { dropFrame(f, why, full); });
  try {
    camera_sub_ =
        it_->subscribeCamera("depth/image_raw", static_cast<uint32_t>(queue_size_), &DepthToPointsRos::onDepth, this,
                             image_transport::TransportHints(transport_, ros::TransportHints(), pnh_));
  } catch (const image_transport::TransportLoadException& e) {
    throw ParameterError("image_transport: no image transport '" + transport_ + "' (" + e.what() + ")");
  }
  // A frame waiting for tf is handed on by the /tf message that completes it; the timer only drops late ones.
  tf_listener_ = std::make_unique<ros_conv::TfWakeListener>(tf_buffer_, nh_, time_jumps_, [this] {
    std::lock_guard<std::mutex> lock(mutex_);
    if (pending_) pending_->process();
  });
  points_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("obstacle_points", 5);
  footprint_pub_ = nh_.advertise<ViewFootprintStamped>("view_footprint", 5);
  outline_pub_ = nh_.advertise<geometry_msgs::PolygonStamped>("view_footprint_outline", 2);
  timer_ = nh_.createTimer(ros::Duration(0.02), &DepthToPointsRos::onTimer, this);
}

DepthProjectionParams DepthToPointsRos::params() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return params_;
}

void DepthToPointsRos::applyParameters(const ParameterSource& source) {
  const DepthProjectionParams next = DepthProjectionParams::from(source);  // throws ParameterError
  std::lock_guard<std::mutex> lock(mutex_);
  params_ = next;
  projector_.reset();  // rebuilt with the new settings on the next frame
  start();
}

void DepthToPointsRos::onDepth(const sensor_msgs::ImageConstPtr& image, const sensor_msgs::CameraInfoConstPtr& info) {
  diagnostics_.received();
  if (!time_jumps_.admit(image->header.stamp, "depth")) return;  // sent before ROS time jumped back
  std::lock_guard<std::mutex> lock(mutex_);
  pending_->push({image, info}, image->header.frame_id, image->header.stamp);
}

void DepthToPointsRos::onTimer(const ros::TimerEvent&) {
  std::lock_guard<std::mutex> lock(mutex_);
  pending_->process();
}

void DepthToPointsRos::dropFrame(const Frame& f, const std::string& why, bool full) {
  diagnostics_.droppedTf(why);
  if (full) ++dropped_full_;
  char stamp[32];
  std::snprintf(stamp, sizeof stamp, "%.3f", f.first->header.stamp.toSec());
  recent_drops_.push_back(std::string(stamp) + " (" + (full ? "queue full" : why) + ")");
  while (recent_drops_.size() > kRecentDrops) recent_drops_.pop_front();
  const auto counts = diagnostics_.counts();
  ROS_WARN_THROTTLE(5.0, "%s: no transform %s <- %s at %.3f, frame dropped (%lu of %lu so far): %s", name_.c_str(),
                    fixed_frame_.c_str(), f.first->header.frame_id.c_str(), f.first->header.stamp.toSec(),
                    static_cast<unsigned long>(counts.dropped_tf), static_cast<unsigned long>(counts.received),
                    why.c_str());
}

void DepthToPointsRos::projectFrame(const sensor_msgs::Image& image, const sensor_msgs::CameraInfo& info,
                                    const geometry_msgs::TransformStamped& pose) {
  const auto cpu = diagnostics_.cpuScope();
  const auto t0 = std::chrono::steady_clock::now();
  try {
    // The image is checked against its camera info before the projector allocates anything from the info.
    const DepthView depth = ros_conv::toDepthView(image);
    if (image.width != info.width || image.height != info.height)
      throw InputError("depth image is " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                       " but its camera info says " + std::to_string(info.width) + "x" + std::to_string(info.height));
    const DepthProjector& projector = projectorFor(info);
    ProjectionResult& result = result_;  // reused: no allocation per frame, bounded by the current frame
    projector.project(depth, ros_conv::toEigen(pose.transform), result);
    if (result.counts.valid == 0) {
      ROS_WARN_THROTTLE(5.0, "%s: no valid depth in the frame (all 0/NaN or outside [%.2f, %.2f] m)", name_.c_str(),
                        params_.min_range, params_.max_range);
    }
    std_msgs::Header header;
    header.stamp = image.header.stamp;
    header.frame_id = fixed_frame_;
    points_pub_.publish(ros_conv::toCloud(result.points, header));
    footprint_pub_.publish(ros_conv::toMsg(result.footprint, header));
    if (outline_pub_.getNumSubscribers() > 0) publishOutline(result.footprint, header);
    diagnostics_.processed(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  } catch (const InputError& e) {
    diagnostics_.droppedBadInput(e.what());
    ROS_ERROR_THROTTLE(5.0, "%s: frame dropped: %s", name_.c_str(), e.what());
  }
}

void DepthToPointsRos::publishOutline(const ViewFootprint& footprint, const std_msgs::Header& header) {
  geometry_msgs::PolygonStamped outline;
  outline.header = header;
  for (const Point2& p : footprint.outline()) {
    geometry_msgs::Point32 q;
    q.x = static_cast<float>(p.x());
    q.y = static_cast<float>(p.y());
    outline.polygon.points.push_back(q);
  }
  outline_pub_.publish(outline);
}

const DepthProjector& DepthToPointsRos::projectorFor(const sensor_msgs::CameraInfo& info) {
  CameraModel camera = ros_conv::toCameraModel(info);
  // The projector caches per-pixel rays; rebuild it only when the intrinsics or the settings change.
  if (!projector_ || !projector_->camera().sameIntrinsics(camera))
    projector_ = std::make_unique<DepthProjector>(camera, params_);  // throws InputError on bad intrinsics
  return *projector_;
}

}  // namespace depth_polygon_nav
