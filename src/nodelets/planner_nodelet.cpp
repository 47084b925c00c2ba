// Planner nodelet: keeps the latest polygons, plans from the robot's tf pose to the latest goal with the
// configured planner plugin, and replans whenever new polygons or a new goal arrive. The service ~plan runs
// one request (optionally with another planner) without changing the goal.
//
// Subscribes: polygons (ObstaclePolygonArray), goal (geometry_msgs/PoseStamped, e.g. rviz 2D Nav Goal)
// Publishes:  plan (nav_msgs/Path), plan_segments (LineArcPath), planner_markers (MarkerArray)
// Service:    ~plan (PlanPath)
// Parameters: ~planner (plugin name), ~robot_radius, ~safety_radius, ~time_budget (s), ~path_spacing (m),
//             ~robot_frame, ~tf_timeout (s), ~show_graph; the planner's own settings in ~<PlannerName>/.
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <map>
#include <memory>
#include <mutex>
#include <optional>

#include "depth_polygon_nav/ObstaclePolygonArray.h"
#include "depth_polygon_nav/PlanPath.h"
#include "depth_polygon_nav/ros/conversions.hpp"
#include "depth_polygon_nav/ros/planner_conversions.hpp"
#include "depth_polygon_nav/ros/ros_parameter_source.hpp"
#include "depth_polygon_nav/ros/strategy_loader.hpp"
#include "depth_polygon_nav/planning/planner_strategy.hpp"

namespace depth_polygon_nav {

class PlannerNodelet : public nodelet::Nodelet {
 public:
  PlannerNodelet() : loader_("depth_polygon_nav::PlannerStrategy") {}

 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    default_planner_ = pnh.param<std::string>("planner", "depth_polygon_nav/TangentVisibilityPlanner");
    radius_ = pnh.param("robot_radius", 0.2);
    safety_ = pnh.param("safety_radius", 0.0);
    budget_ = pnh.param("time_budget", 1.0);
    spacing_ = pnh.param("path_spacing", 0.05);
    robot_frame_ = pnh.param<std::string>("robot_frame", "base_footprint");
    tf_timeout_ = pnh.param("tf_timeout", 0.2);
    show_graph_ = pnh.param("show_graph", false);
    if (!(radius_ >= 0.0) || !(spacing_ > 0.0) || !(budget_ > 0.0)) {
      NODELET_ERROR("robot_radius must be >= 0, path_spacing and time_budget > 0; using 0.2, 0.05, 1.0");
      radius_ = 0.2;
      spacing_ = 0.05;
      budget_ = 1.0;
    }
    std::string error;
    if (!planner(default_planner_, error)) NODELET_ERROR("%s", error.c_str());

    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(tf_buffer_, nh);
    path_pub_ = nh.advertise<nav_msgs::Path>("plan", 1, true);
    segments_pub_ = nh.advertise<LineArcPath>("plan_segments", 1, true);
    markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("planner_markers", 1, true);
    polygons_sub_ = nh.subscribe("polygons", 1, &PlannerNodelet::onPolygons, this);
    goal_sub_ = nh.subscribe("goal", 1, &PlannerNodelet::onGoal, this);
    service_ = pnh.advertiseService("plan", &PlannerNodelet::onPlan, this);
  }

  /// The planner of that name, created on first use with its settings from ~<Name>/.
  std::shared_ptr<PlannerStrategy> planner(const std::string& type, std::string& error) {
    auto it = planners_.find(type);
    if (it != planners_.end()) return it->second;
    const std::string instance = type.substr(type.find('/') + 1);
    try {
      auto p = loader_.create(type, instance, RosParameterSource(ros::NodeHandle(getPrivateNodeHandle(), instance)));
      planners_[type] = p;
      return p;
    } catch (const std::exception& e) {
      error = e.what();
      return nullptr;
    }
  }

  void onPolygons(const ObstaclePolygonArray::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    polygons_ = ros_conv::fromMsg(*msg);
    header_ = msg->header;
    have_polygons_ = true;
    if (goal_) replan();
  }

  void onGoal(const geometry_msgs::PoseStamped::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    goal_ = *msg;
    if (have_polygons_)
      replan();
    else
      NODELET_INFO("goal stored; planning starts when polygons arrive");
  }

  /// A pose in the polygons' frame (latest transform); nullopt with a warning when tf cannot provide it.
  std::optional<Point2> inPolygonFrame(const geometry_msgs::PoseStamped& pose, std::string& error) {
    try {
      geometry_msgs::PoseStamped p = pose;
      p.header.stamp = ros::Time(0);
      const auto out = tf_buffer_.transform(p, header_.frame_id, ros::Duration(tf_timeout_));
      return Point2(out.pose.position.x, out.pose.position.y);
    } catch (const tf2::TransformException& e) {
      error = "no transform from '" + pose.header.frame_id + "' to '" + header_.frame_id + "': " + e.what();
      return std::nullopt;
    }
  }

  std::optional<Point2> robotPosition(std::string& error) {
    geometry_msgs::PoseStamped origin;
    origin.header.frame_id = robot_frame_;
    origin.pose.orientation.w = 1.0;
    return inPolygonFrame(origin, error);
  }

  /// Plans and fills the reply; the status is invalid_input when a frame or the planner is missing.
  PlanResult planOnce(const std::optional<geometry_msgs::PoseStamped>& start_pose, const geometry_msgs::PoseStamped& goal,
                      const std::string& type) {
    std::string error;
    auto p = planner(type, error);
    if (!p) return invalid(error);
    if (!have_polygons_) return invalid("no polygons received yet");
    const auto start = start_pose && !start_pose->header.frame_id.empty() ? inPolygonFrame(*start_pose, error)
                                                                         : robotPosition(error);
    if (!start) return invalid(error);
    const auto g = inPolygonFrame(goal, error);
    if (!g) return invalid(error);
    PlanRequest req;
    req.polygons = polygons_;
    req.start = *start;
    req.goal = *g;
    req.radius = radius_;
    req.safety_radius = safety_;
    req.time_budget = budget_;
    req.collect_debug = true;
    PlanResult r = p->plan(req);
    if (!show_graph_) r.explored.clear();
    return r;
  }

  static PlanResult invalid(const std::string& message) {
    PlanResult r;
    r.status = PlanStatus::invalid_input;
    r.message = message;
    return r;
  }

  std_msgs::Header outHeader() const {
    std_msgs::Header h = header_;
    h.stamp = ros::Time::now();
    return h;
  }

  void replan() {
    const PlanResult r = planOnce(std::nullopt, *goal_, default_planner_);
    publish(r);
    if (r.status == PlanStatus::ok)
      NODELET_DEBUG("planned %.2f m in %.2f ms", r.length, r.stats.count("time_ms") ? r.stats.at("time_ms") : 0.0);
    else
      NODELET_WARN_THROTTLE(1.0, "planning failed: %s (%s)", toString(r.status).c_str(), r.message.c_str());
  }

  void publish(const PlanResult& r) {
    const std_msgs::Header h = outHeader();
    // A failed plan publishes an empty path: followers must not keep driving an outdated one.
    path_pub_.publish(ros_conv::toNavPath(r.path, h, spacing_));
    segments_pub_.publish(ros_conv::toMsg(r.path, h, r.length, r.clearance));
    markers_pub_.publish(ros_conv::plannerMarkers(r, h, spacing_));
  }

  bool onPlan(PlanPath::Request& req, PlanPath::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    const PlanResult r = planOnce(req.start, req.goal, req.planner.empty() ? default_planner_ : req.planner);
    const std_msgs::Header h = outHeader();
    res.status = toString(r.status);
    res.message = r.message;
    res.path = ros_conv::toNavPath(r.path, h, spacing_);
    res.segments = ros_conv::toMsg(r.path, h, r.length, r.clearance);
    res.length = r.length;
    res.clearance = r.clearance;
    return true;
  }

  StrategyLoader<PlannerStrategy> loader_;
  std::map<std::string, std::shared_ptr<PlannerStrategy>> planners_;
  std::string default_planner_, robot_frame_;
  double radius_ = 0.2, safety_ = 0.0, budget_ = 1.0, spacing_ = 0.05, tf_timeout_ = 0.2;
  bool show_graph_ = false;

  tf2_ros::Buffer tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  ros::Publisher path_pub_, segments_pub_, markers_pub_;
  ros::Subscriber polygons_sub_, goal_sub_;
  ros::ServiceServer service_;

  std::mutex mutex_;
  Polygons polygons_;
  std_msgs::Header header_;
  bool have_polygons_ = false;
  std::optional<geometry_msgs::PoseStamped> goal_;
};

}  // namespace depth_polygon_nav

PLUGINLIB_EXPORT_CLASS(depth_polygon_nav::PlannerNodelet, nodelet::Nodelet)
