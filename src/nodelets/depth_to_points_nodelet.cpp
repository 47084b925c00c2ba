// Nodelet depth_polygon_nav/DepthToPoints: depth image + camera_info -> obstacle points in the world frame.
//   subscribes  depth/image_raw + depth/camera_info (image_transport, synchronized), tf
//   publishes   obstacle_points (sensor_msgs/PointCloud2, world frame, z = 0)
//               view_footprint  (depth_polygon_nav/ViewFootprintStamped, same stamp)
//               view_footprint_outline (geometry_msgs/PolygonStamped, for rviz; only when subscribed)
// A frame waits (in a queue, not blocking a manager thread) until tf knows the camera pose at its stamp;
// one still unknown ~tf_timeout after its stamp is dropped and counted. Bad frames are reported
// (throttled) and dropped; the nodelet keeps running.
#include <image_transport/image_transport.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <geometry_msgs/PolygonStamped.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <algorithm>
#include <memory>
#include <mutex>

#include "depth_polygon_nav/core/depth_projection.hpp"
#include "depth_polygon_nav/ros/conversions.hpp"
#include "depth_polygon_nav/ros/tf_wait_queue.hpp"

namespace depth_polygon_nav {

class DepthToPointsNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    pnh.param<std::string>("world_frame", world_frame_, "world");
    pnh.param("min_range", params_.min_range, params_.min_range);
    pnh.param("max_range", params_.max_range, params_.max_range);
    pnh.param("h_min", params_.h_min, params_.h_min);
    pnh.param("h_max", params_.h_max, params_.h_max);
    pnh.param("footprint_columns", params_.footprint_columns, params_.footprint_columns);
    pnh.param("footprint_margin", params_.footprint_margin, params_.footprint_margin);
    pnh.param("tf_timeout", tf_timeout_, 0.1);
    int queue = 5;
    pnh.param("queue_size", queue, queue);
    try {
      params_.validate();
    } catch (const InputError& e) {
      NODELET_ERROR("DepthToPoints: %s; using the defaults", e.what());
      params_ = DepthProjectionParams();
    }
    tf_buffer_ = std::make_unique<tf2_ros::Buffer>(ros::Duration(30.0));
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_, nh);
    points_pub_ = nh.advertise<sensor_msgs::PointCloud2>("obstacle_points", 5);
    footprint_pub_ = nh.advertise<ViewFootprintStamped>("view_footprint", 5);
    outline_pub_ = nh.advertise<geometry_msgs::PolygonStamped>("view_footprint_outline", 2);
    it_ = std::make_unique<image_transport::ImageTransport>(nh);
    pending_ = std::make_unique<ros_conv::TfWaitQueue<Frame>>(
        *tf_buffer_, world_frame_, static_cast<size_t>(std::max(1, queue)), tf_timeout_,
        [this](const Frame& f, const geometry_msgs::TransformStamped& pose) { projectFrame(*f.first, *f.second, pose); },
        [this](const Frame& f, const std::string& why, bool) { dropFrame(f, why); });
    timer_ = nh.createTimer(ros::Duration(0.02), &DepthToPointsNodelet::onTimer, this);
    camera_sub_ = it_->subscribeCamera("depth/image_raw", static_cast<uint32_t>(queue), &DepthToPointsNodelet::onDepth,
                                       this, image_transport::TransportHints("raw", ros::TransportHints(), pnh));
  }

  using Frame = std::pair<sensor_msgs::ImageConstPtr, sensor_msgs::CameraInfoConstPtr>;

  void onDepth(const sensor_msgs::ImageConstPtr& image, const sensor_msgs::CameraInfoConstPtr& info) {
    std::lock_guard<std::mutex> lock(mutex_);  // the projector and the reused result are per nodelet
    ++frames_;
    pending_->push({image, info}, image->header.frame_id, image->header.stamp);
  }

  void onTimer(const ros::TimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_->process();
  }

  void dropFrame(const Frame& f, const std::string& why) {
    ++dropped_tf_;
    NODELET_WARN_THROTTLE(5.0, "DepthToPoints: no transform %s <- %s at %.3f, frame dropped (%zu of %zu so far): %s",
                          world_frame_.c_str(), f.first->header.frame_id.c_str(), f.first->header.stamp.toSec(),
                          dropped_tf_, frames_, why.c_str());
  }

  void projectFrame(const sensor_msgs::Image& image, const sensor_msgs::CameraInfo& info,
                    const geometry_msgs::TransformStamped& pose) {
    try {
      const DepthProjector& projector = projectorFor(info);
      ProjectionResult& result = result_;  // reused: no allocation per frame
      projector.project(ros_conv::toDepthView(image), ros_conv::toEigen(pose.transform), result);
      if (result.counts.valid == 0) {
        NODELET_WARN_THROTTLE(5.0, "DepthToPoints: no valid depth in the frame (all 0/NaN or outside [%.2f, %.2f] m)",
                              params_.min_range, params_.max_range);
      }
      std_msgs::Header header;
      header.stamp = image.header.stamp;
      header.frame_id = world_frame_;
      points_pub_.publish(ros_conv::toCloud(result.points, header));
      footprint_pub_.publish(ros_conv::toMsg(result.footprint, header));
      if (outline_pub_.getNumSubscribers() > 0) publishOutline(result.footprint, header);
    } catch (const InputError& e) {
      ++dropped_bad_;
      NODELET_ERROR_THROTTLE(5.0, "DepthToPoints: frame dropped: %s", e.what());
    }
  }

  void publishOutline(const ViewFootprint& footprint, const std_msgs::Header& header) {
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

  /// The projector caches per-pixel rays; rebuild it only when the intrinsics change.
  const DepthProjector& projectorFor(const sensor_msgs::CameraInfo& info) {
    CameraModel camera = ros_conv::toCameraModel(info);
    if (!projector_ || !projector_->camera().sameIntrinsics(camera))
      projector_ = std::make_unique<DepthProjector>(camera, params_);  // throws InputError on bad intrinsics
    return *projector_;
  }

  std::string world_frame_;
  DepthProjectionParams params_;
  double tf_timeout_ = 0.1;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  std::unique_ptr<image_transport::ImageTransport> it_;
  image_transport::CameraSubscriber camera_sub_;
  ros::Publisher points_pub_, footprint_pub_, outline_pub_;
  std::unique_ptr<DepthProjector> projector_;
  ProjectionResult result_;
  std::unique_ptr<ros_conv::TfWaitQueue<Frame>> pending_;  ///< frames waiting for their camera pose
  ros::Timer timer_;
  std::mutex mutex_;
  size_t frames_ = 0, dropped_tf_ = 0, dropped_bad_ = 0;
};

}  // namespace depth_polygon_nav

PLUGINLIB_EXPORT_CLASS(depth_polygon_nav::DepthToPointsNodelet, nodelet::Nodelet)
