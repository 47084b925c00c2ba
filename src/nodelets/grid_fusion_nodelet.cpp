// Nodelet depth_polygon_nav/GridFusion (thesis 5.2, tables 5.3/5.4): the Kinect's obstacles and the 2D
// laser fused into one occupancy grid, and a virtual laser scan from it for any laser-based local planner.
//   subscribes  scan (sensor_msgs/LaserScan), tf
//               obstacle_points (sensor_msgs/PointCloud2, world frame) + view_footprint
//               (depth_polygon_nav/ViewFootprintStamped), exactly time-synchronized
//   publishes   virtual_scan (sensor_msgs/LaserScan, the scan's frame and stamp), one per scan
//               fused_grid (nav_msgs/OccupancyGrid, world frame), at most every ~grid_period
//               kinect_grid, laser_grid (nav_msgs/OccupancyGrid, only while subscribed)
// Each sensor is placed at its own capture time: the Kinect points arrive in the world frame (DepthToPoints
// looked up the camera at the image stamp); the laser pose is looked up at the scan stamp, and a scan
// without one ~tf_timeout after its stamp is dropped, counted and reported (throttled).
#include <message_filters/subscriber.h>
#include <message_filters/time_synchronizer.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <algorithm>
#include <deque>
#include <memory>
#include <mutex>

#include "depth_polygon_nav/grid/grid_fusion.hpp"
#include "depth_polygon_nav/ros/conversions.hpp"
#include "depth_polygon_nav/ros/grid_conversions.hpp"
#include "depth_polygon_nav/ros/tf_wait_queue.hpp"
#include "depth_polygon_nav/ros/ros_parameter_source.hpp"

namespace depth_polygon_nav {

class GridFusionNodelet : public nodelet::Nodelet {
 private:
  using KinectSync = message_filters::TimeSynchronizer<sensor_msgs::PointCloud2, ViewFootprintStamped>;

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    pnh.param<std::string>("world_frame", world_frame_, "world");
    pnh.param("tf_timeout", tf_timeout_, 0.1);
    pnh.param("grid_period", grid_period_, 0.2);
    int queue = 10;
    pnh.param("queue_size", queue, queue);
    const RosParameterSource source(pnh);
    try {
      fusion_ = std::make_unique<GridFusion>(GridFusionParams::from(source));
    } catch (const InputError& e) {
      NODELET_ERROR("GridFusion: %s; using the defaults", e.what());
      fusion_ = std::make_unique<GridFusion>();
    }
    virtual_params_ = VirtualScanParams::from(source);

    tf_buffer_ = std::make_unique<tf2_ros::Buffer>(ros::Duration(30.0));
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_, nh);
    pending_ = std::make_unique<ros_conv::TfWaitQueue<sensor_msgs::LaserScanConstPtr>>(
        *tf_buffer_, world_frame_, static_cast<size_t>(std::max(1, queue)), tf_timeout_,
        [this](const sensor_msgs::LaserScanConstPtr& m, const geometry_msgs::TransformStamped& pose) { fuseScan(*m, pose); },
        [this](const sensor_msgs::LaserScanConstPtr& m, const std::string& why, bool) { dropScan(m, why); });
    virtual_pub_ = nh.advertise<sensor_msgs::LaserScan>("virtual_scan", 5);
    fused_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("fused_grid", 2);
    kinect_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("kinect_grid", 2);
    laser_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("laser_grid", 2);
    scan_sub_ = nh.subscribe("scan", static_cast<uint32_t>(queue), &GridFusionNodelet::onScan, this);
    points_sub_.subscribe(nh, "obstacle_points", static_cast<uint32_t>(queue));
    footprint_sub_.subscribe(nh, "view_footprint", static_cast<uint32_t>(queue));
    sync_ = std::make_unique<KinectSync>(points_sub_, footprint_sub_, static_cast<uint32_t>(queue));
    sync_->registerCallback(&GridFusionNodelet::onKinect, this);
    timer_ = nh.createTimer(ros::Duration(0.02), &GridFusionNodelet::onTimer, this);
  }

  void onKinect(const sensor_msgs::PointCloud2ConstPtr& cloud, const ViewFootprintStamped::ConstPtr& footprint) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++frames_;
    if (cloud->header.frame_id != world_frame_ || footprint->header.frame_id != world_frame_) {
      ++dropped_frames_;
      NODELET_ERROR_THROTTLE(5.0, "GridFusion: obstacle points in '%s' and footprint in '%s', not world_frame '%s': "
                             "frame dropped (%zu of %zu so far)", cloud->header.frame_id.c_str(),
                             footprint->header.frame_id.c_str(), world_frame_.c_str(), dropped_frames_, frames_);
      return;
    }
    try {
      fusion_->addKinect(ros_conv::fromCloud(*cloud), ros_conv::fromMsg(*footprint));
    } catch (const std::exception& e) {  // a cloud without x/y, a footprint whose arrays do not match
      ++dropped_frames_;
      NODELET_ERROR_THROTTLE(5.0, "GridFusion: Kinect frame dropped: %s", e.what());
    }
  }

  void onScan(const sensor_msgs::LaserScanConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++scans_;
    pending_->push(msg, msg->header.frame_id, msg->header.stamp);
  }

  void onTimer(const ros::TimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_->process();
  }

  void dropScan(const sensor_msgs::LaserScanConstPtr& msg, const std::string& why) {
    ++dropped_scans_;
    NODELET_WARN_THROTTLE(5.0, "GridFusion: scan %s <- %s at %.3f dropped (%zu of %zu so far): %s",
                          world_frame_.c_str(), msg->header.frame_id.c_str(), msg->header.stamp.toSec(),
                          dropped_scans_, scans_, why.c_str());
  }

  void fuseScan(const sensor_msgs::LaserScan& msg, const geometry_msgs::TransformStamped& pose) {
    try {
      const PlanarScan scan = ros_conv::fromMsg(msg);
      const PlanarPose laser = ros_conv::toPlanarPose(ros_conv::toEigen(pose.transform));
      fusion_->addScan(scan, laser);
      fusion_->fuse();
      PlanarScan virtual_scan = virtual_params_.geometryFor(scan);
      fusion_->virtualScan(laser, virtual_scan);
      virtual_pub_.publish(ros_conv::toMsg(virtual_scan, msg.header, msg.scan_time));
    } catch (const InputError& e) {
      ++dropped_scans_;
      NODELET_ERROR_THROTTLE(5.0, "GridFusion: scan dropped: %s", e.what());
      return;
    }
    publishGrids(msg.header.stamp);
  }

  void publishGrids(const ros::Time& stamp) {
    if (!last_grid_.isZero() && stamp >= last_grid_ && (stamp - last_grid_).toSec() < grid_period_) return;
    last_grid_ = stamp;
    std_msgs::Header header;
    header.stamp = stamp;
    header.frame_id = world_frame_;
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

  std::string world_frame_;
  double tf_timeout_ = 0.1, grid_period_ = 0.2;
  std::unique_ptr<GridFusion> fusion_;
  VirtualScanParams virtual_params_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  ros::Subscriber scan_sub_;
  message_filters::Subscriber<sensor_msgs::PointCloud2> points_sub_;
  message_filters::Subscriber<ViewFootprintStamped> footprint_sub_;
  std::unique_ptr<KinectSync> sync_;
  ros::Publisher virtual_pub_, fused_pub_, kinect_pub_, laser_pub_;
  nav_msgs::OccupancyGrid grid_msg_;  ///< reused
  std::vector<int8_t> states_;        ///< reused
  ros::Time last_grid_;
  std::mutex mutex_;
  std::unique_ptr<ros_conv::TfWaitQueue<sensor_msgs::LaserScanConstPtr>> pending_;  ///< scans waiting for tf
  ros::Timer timer_;
  size_t scans_ = 0, dropped_scans_ = 0, frames_ = 0, dropped_frames_ = 0;
};

}  // namespace depth_polygon_nav

PLUGINLIB_EXPORT_CLASS(depth_polygon_nav::GridFusionNodelet, nodelet::Nodelet)
