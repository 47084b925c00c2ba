// Nodelet depth_polygon_nav/WorldModel: the thesis's world model (3.1.6) on the ROS graph.
//   in:  obstacle_points (sensor_msgs/PointCloud2, world frame) + view_footprint
//        (depth_polygon_nav/ViewFootprintStamped, same stamp), synchronized exactly; in AWR mode the cloud
//        alone is enough. polygons (ObstaclePolygonArray): the latest polygons, kept only for ~save.
//        tf world_frame -> robot_frame at the cloud stamp, the centre of the window.
//   out: world_points (PointCloud2, world frame, latched), on every change or at ~publish_rate.
//   services: ~clear (std_srvs/Trigger), ~save (SaveWorld), ~load (LoadWorld).
#include <message_filters/subscriber.h>
#include <message_filters/sync_policies/exact_time.h>
#include <message_filters/synchronizer.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/transform_listener.h>

#include <memory>
#include <mutex>

#include "depth_polygon_nav/LoadWorld.h"
#include "depth_polygon_nav/ObstaclePolygonArray.h"
#include "depth_polygon_nav/SaveWorld.h"
#include "depth_polygon_nav/ViewFootprintStamped.h"
#include "depth_polygon_nav/world/world_model.hpp"
#include "depth_polygon_nav/io/json_io.hpp"
#include "depth_polygon_nav/io/world_file.hpp"
#include "depth_polygon_nav/ros/conversions.hpp"
#include "depth_polygon_nav/ros/robot_position.hpp"
#include "depth_polygon_nav/ros/ros_parameter_source.hpp"

namespace depth_polygon_nav {

class WorldModelNodelet : public nodelet::Nodelet {
 private:
  using Cloud = sensor_msgs::PointCloud2;
  using Footprint = depth_polygon_nav::ViewFootprintStamped;
  using SyncPolicy = message_filters::sync_policies::ExactTime<Cloud, Footprint>;

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    try {
      model_ = std::make_unique<WorldModel>(WorldModelParams::from(RosParameterSource(pnh)));
    } catch (const std::exception& e) {
      NODELET_ERROR("invalid parameters (%s); the world model stays inactive", e.what());
      return;
    }
    world_frame_ = pnh.param<std::string>("world_frame", "world");
    const std::string robot_frame = pnh.param<std::string>("robot_frame", "base_footprint");
    const double tf_timeout = pnh.param("tf_timeout", 0.05);
    const double publish_rate = pnh.param("publish_rate", 0.0);
    const int queue = std::max(1, pnh.param("queue_size", 10));

    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(tf_buffer_, nh);
    robot_ = std::make_unique<RobotPosition>(tf_buffer_, world_frame_, robot_frame, ros::Duration(tf_timeout));

    world_pub_ = nh.advertise<Cloud>("world_points", 1, /*latch=*/true);
    polygons_sub_ = nh.subscribe("polygons", 1, &WorldModelNodelet::onPolygons, this);
    clear_srv_ = pnh.advertiseService("clear", &WorldModelNodelet::onClear, this);
    save_srv_ = pnh.advertiseService("save", &WorldModelNodelet::onSave, this);
    load_srv_ = pnh.advertiseService("load", &WorldModelNodelet::onLoad, this);

    cloud_sub_.subscribe(nh, "obstacle_points", queue);
    if (model_->params().mode == WorldUpdateMode::kAWR) {
      cloud_sub_.registerCallback(&WorldModelNodelet::onCloud, this);
    } else {
      footprint_sub_.subscribe(nh, "view_footprint", queue);
      sync_ = std::make_unique<message_filters::Synchronizer<SyncPolicy>>(SyncPolicy(queue), cloud_sub_,
                                                                          footprint_sub_);
      sync_->registerCallback(&WorldModelNodelet::onCloudWithFootprint, this);
      cloud_sub_.registerCallback(&WorldModelNodelet::countCloud, this);
    }
    if (publish_rate > 0.0)
      publish_timer_ = nh.createTimer(ros::Duration(1.0 / publish_rate), [this](const ros::TimerEvent&) {
        std::lock_guard<std::mutex> lock(mutex_);
        publishIfChanged();
      });
    publish_on_update_ = publish_rate <= 0.0;
    std::lock_guard<std::mutex> lock(mutex_);
    publishIfChanged();  // an empty world, so subscribers know the node is there
    NODELET_INFO("world model: mode %s, resolution %.3f m, window %.1f m, at most %zu points, frame %s",
                 toString(model_->params().mode), model_->params().resolution, model_->params().window_radius,
                 model_->params().max_points, world_frame_.c_str());
  }

  bool inWorldFrame(const std_msgs::Header& h, const char* what) {
    if (h.frame_id == world_frame_ || h.frame_id.empty()) return true;
    NODELET_ERROR_THROTTLE(5.0, "%s is in frame '%s', expected the world frame '%s'; dropped", what,
                           h.frame_id.c_str(), world_frame_.c_str());
    return false;
  }

  void onCloud(const Cloud::ConstPtr& cloud) { integrate(*cloud, ViewFootprint{}); }

  void countCloud(const Cloud::ConstPtr& cloud) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++clouds_received_;
    if (clouds_received_ > 20 && clouds_paired_ == 0)
      NODELET_WARN_THROTTLE(10.0,
                            "FRA mode: %zu clouds on %s but none with a view_footprint of the same stamp; "
                            "nothing is integrated (use mode AWR for clouds without footprint)",
                            clouds_received_, cloud_sub_.getTopic().c_str());
    (void)cloud;
  }

  void onCloudWithFootprint(const Cloud::ConstPtr& cloud, const Footprint::ConstPtr& footprint) {
    if (!inWorldFrame(footprint->header, "view_footprint")) return;
    ViewFootprint f;
    try {
      f = ros_conv::fromMsg(*footprint);
      checkFootprint(f);  // also refuses non-finite values
    } catch (const std::invalid_argument& e) {
      NODELET_ERROR_THROTTLE(5.0, "%s; frame dropped", e.what());
      return;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++clouds_paired_;
    }
    integrate(*cloud, f);
  }

  void integrate(const Cloud& cloud, const ViewFootprint& footprint) {
    if (!inWorldFrame(cloud.header, "obstacle_points")) return;
    Points2 points;
    try {
      points = ros_conv::fromCloud(cloud);
    } catch (const std::invalid_argument& e) {
      NODELET_ERROR_THROTTLE(5.0, "obstacle_points: %s; dropped", e.what());
      return;
    }
    const Point2 robot = robot_->at(cloud.header.stamp);  // outside the lock: it may wait for tf
    std::lock_guard<std::mutex> lock(mutex_);
    const WorldUpdateStats s = model_->update(points, footprint, robot);
    last_stamp_ = cloud.header.stamp;
    NODELET_DEBUG("frame %.3f: %zu in, %zu added, %zu dedup, %zu removed in view, %zu left window, total %zu",
                  cloud.header.stamp.toSec(), s.input, s.added, s.deduplicated, s.removed_in_view,
                  s.removed_outside_window + s.removed_over_capacity, s.total);
    if (publish_on_update_) publishIfChanged();
  }

  void onPolygons(const ObstaclePolygonArray::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    polygons_ = ros_conv::fromMsg(*msg);
  }

  /// Caller holds mutex_.
  void publishIfChanged() {
    if (published_ && model_->revision() == published_revision_) return;
    std_msgs::Header header;
    header.frame_id = world_frame_;
    header.stamp = last_stamp_.isZero() ? ros::Time::now() : last_stamp_;
    world_pub_.publish(ros_conv::toCloud(model_->points(), header));
    published_revision_ = model_->revision();
    published_ = true;
  }

  bool onClear(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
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

  /// Runs `action` (which returns the success message) under the lock; an exception becomes
  /// success = false with its message, and the world stays as it was.
  template <class Response, class Action>
  bool answer(Response& res, const char* what, Action action) {
    std::lock_guard<std::mutex> lock(mutex_);
    try {
      res.message = action();
      res.success = true;
    } catch (const std::exception& e) {
      res.success = false;
      res.message = e.what();
      NODELET_WARN("%s failed, world unchanged: %s", what, e.what());
    }
    return true;
  }

  /// "768 points and 3 polygons to /tmp/w.json"
  std::string summary(const std::string& preposition, const std::string& path) const {
    return std::to_string(model_->size()) + " points and " + std::to_string(polygons_.size()) + " polygons " +
           preposition + " " + path;
  }

  bool onSave(SaveWorld::Request& req, SaveWorld::Response& res) {
    return answer(res, "save", [&] {
      if (req.path.empty()) throw io::FileError("path is empty");
      io::saveWorld(req.path, *model_, polygons_, world_frame_);
      return "saved " + summary("to", req.path);
    });
  }

  bool onLoad(LoadWorld::Request& req, LoadWorld::Response& res) {
    return answer(res, "load", [&] {
      if (req.path.empty()) throw io::FileError("path is empty");
      const io::WorldFile file = io::readWorldFile(req.path);
      if (file.frame != world_frame_)
        throw io::FileError("'" + req.path + "' is in frame '" + file.frame + "', this world is in '" +
                            world_frame_ + "'");
      model_->replace(file.points);
      polygons_ = file.polygons;
      last_stamp_ = ros::Time::now();
      publishIfChanged();
      return "loaded " + summary("from", req.path);
    });
  }

  std::mutex mutex_;  // guards everything below that callbacks touch
  std::unique_ptr<WorldModel> model_;
  Polygons polygons_;
  ros::Time last_stamp_;
  uint64_t published_revision_ = 0;
  bool published_ = false;
  bool publish_on_update_ = true;
  size_t clouds_received_ = 0, clouds_paired_ = 0;

  std::string world_frame_;
  tf2_ros::Buffer tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  std::unique_ptr<RobotPosition> robot_;
  message_filters::Subscriber<Cloud> cloud_sub_;
  message_filters::Subscriber<Footprint> footprint_sub_;
  std::unique_ptr<message_filters::Synchronizer<SyncPolicy>> sync_;
  ros::Subscriber polygons_sub_;
  ros::Publisher world_pub_;
  ros::ServiceServer clear_srv_, save_srv_, load_srv_;
  ros::Timer publish_timer_;
};

}  // namespace depth_polygon_nav

PLUGINLIB_EXPORT_CLASS(depth_polygon_nav::WorldModelNodelet, nodelet::Nodelet)
