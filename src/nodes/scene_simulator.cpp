// scene_simulator: the simulated robot live. Drives from cmd_vel (geometry_msgs/Twist, differential or
// holonomic), turns the head from ptu/cmd (sensor_msgs/JointState with ptu_pan / ptu_tilt positions, rad,
// reported tilt), moves the scene's obstacles, and publishes what `dpn simulate` writes into bags:
//   /clock (when ~publish_clock), /tf map->odom->base_footprint (odometry drifting by ~odom_scale_error and
//   ~odom_yaw_drift rad/m, corrected by map->odom), /tf_static base_link->laser, joint_states,
//   camera/depth/image_raw + camera/depth/camera_info (rendered only while someone listens), scan,
//   ~ground_truth (ObstaclePolygonArray of footprints in the height band), ~collision (std_msgs/Bool, latched,
//   on change: true while the robot touches an obstacle; with ~stop_at_obstacles (default) it stops there, as
//   on a bumper, instead of driving through).
// Simulated time starts at ~start_time and runs at ~real_time_factor; run the rest with /use_sim_time true.
#include <geometry_msgs/Twist.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <std_msgs/Bool.h>

#include <cmath>
#include <limits>

#include "depth_polygon_nav/ObstaclePolygonArray.h"
#include "depth_polygon_nav/sim/sensor_schedule.hpp"
#include "depth_polygon_nav/sim/sim_yaml.hpp"
#include "depth_polygon_nav/ros/conversions.hpp"
#include "depth_polygon_nav/sim_ros/sim_messages.hpp"

using namespace depth_polygon_nav;

namespace {

class SceneSimulatorNode {
 public:
  SceneSimulatorNode(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh) {
    std::string scene_path;
    if (!pnh_.getParam("scene", scene_path))
      throw std::runtime_error("parameter ~scene (a scene YAML file) is required");
    sim::SimulatorConfig cfg;
    cfg.robot.drive = sim::driveModeFromString(pnh_.param<std::string>("drive", "differential"));
    cfg.seed = static_cast<uint64_t>(std::max(0, pnh_.param("seed", 1)));
    cfg.stop_at_obstacles = pnh_.param("stop_at_obstacles", true);
    cfg.odometry.scale_error = pnh_.param("odom_scale_error", 0.0);
    cfg.odometry.yaw_drift = pnh_.param("odom_yaw_drift", 0.0);
    sim::Pose2 start{pnh_.param("start_x", 0.0), pnh_.param("start_y", 0.0), pnh_.param("start_yaw", 0.0)};
    const double pan = pnh_.param("pan", 0.0), tilt = pnh_.param("tilt", 25.0 * M_PI / 180.0);
    sim_ = std::make_unique<sim::Simulator>(io::loadScene(scene_path), cfg, start, pan, tilt);

    ros_conv::SimFrames f;
    pnh_.param<std::string>("map_frame", f.map, f.map);
    pnh_.param<std::string>("odom_frame", f.odom, f.odom);
    pnh_.param<std::string>("footprint_frame", f.base_footprint, f.base_footprint);
    pnh_.param<std::string>("base_frame", f.base_link, f.base_link);
    pnh_.param<std::string>("laser_frame", f.laser, f.laser);
    pnh_.param<std::string>("optical_frame", f.optical, f.optical);
    pnh_.param<std::string>("pan_joint", f.pan_joint, f.pan_joint);
    pnh_.param<std::string>("tilt_joint", f.tilt_joint, f.tilt_joint);
    factory_ = ros_conv::SimMessageFactory(f);

    rate_factor_ = pnh_.param("real_time_factor", 1.0);
    cmd_timeout_ = pnh_.param("cmd_timeout", 0.5);
    publish_clock_ = pnh_.param("publish_clock", true);
    start_time_ = pnh_.param("start_time", 10.0);
    if (!(rate_factor_ > 0)) throw std::runtime_error("~real_time_factor must be positive");
    if (!publish_clock_) start_time_ = ros::WallTime::now().toSec();  // stamps follow the wall clock

    scan_rate_ = pnh_.param("scan_rate", 10.0);
    schedule_.addPeriodic(sim::Stream::kClock, publish_clock_ ? pnh_.param("clock_rate", 100.0) : 0.0, 0.0);
    schedule_.addPeriodic(sim::Stream::kPose, pnh_.param("pose_rate", 20.0), 0.0);
    schedule_.addPeriodic(sim::Stream::kJointStates, pnh_.param("joint_state_rate", 30.0), 0.004);
    schedule_.addPeriodic(sim::Stream::kScan, scan_rate_, 0.013);
    schedule_.addPeriodic(sim::Stream::kDepth, pnh_.param("depth_rate", 10.0), 0.021);
    ground_truth_period_ = 1.0 / std::max(1e-3, pnh_.param("ground_truth_rate", 1.0));

    clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
    tf_pub_ = nh_.advertise<tf2_msgs::TFMessage>("/tf", 100);
    tf_static_pub_ = nh_.advertise<tf2_msgs::TFMessage>("/tf_static", 1, true);
    joints_pub_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 50);
    depth_pub_ = nh_.advertise<sensor_msgs::Image>("camera/depth/image_raw", 2);
    info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>("camera/depth/camera_info", 2);
    scan_pub_ = nh_.advertise<sensor_msgs::LaserScan>("scan", 10);
    truth_pub_ = pnh_.advertise<ObstaclePolygonArray>("ground_truth", 1, true);
    collision_pub_ = pnh_.advertise<std_msgs::Bool>("collision", 1, true);
    cmd_sub_ = nh_.subscribe("cmd_vel", 10, &SceneSimulatorNode::onCmd, this);
    ptu_sub_ = nh_.subscribe("ptu/cmd", 10, &SceneSimulatorNode::onPtu, this);
  }

  void run() {
    publishClock(0.0);
    tf_static_pub_.publish(factory_.staticTransforms(*sim_, stamp(0.0)));
    const ros::WallTime wall0 = ros::WallTime::now();
    while (ros::ok() && !schedule_.empty()) {
      const sim::SensorEvent e = schedule_.pop();
      // Serve callbacks until the event is due in wall time.
      const ros::WallTime due = wall0 + ros::WallDuration(e.time / rate_factor_);
      for (ros::WallTime now = ros::WallTime::now(); now < due && ros::ok(); now = ros::WallTime::now())
        ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(std::min(0.01, (due - now).toSec())));
      // Behind schedule (a slow machine, the sanitizers) the loop above never waits: cmd_vel is still taken in
      // before every step, or the robot would stop at cmd_timeout while the pipeline keeps commanding it.
      ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0));
      if (sim_->time() - last_cmd_time_ > cmd_timeout_) sim_->robot().setCommand(sim::Twist2{});
      if (!sim_->advanceTo(e.time)) bumped_ = true;
      publish(e);
    }
  }

 private:
  ros::Time stamp(double t) const { return ros::Time(start_time_ + t); }

  void publishClock(double t) {
    if (!publish_clock_) return;
    rosgraph_msgs::Clock c;
    c.clock = stamp(t);
    clock_pub_.publish(c);
  }

  void publish(const sim::SensorEvent& e) {
    const ros::Time t = stamp(e.time);
    switch (e.stream) {
      case sim::Stream::kClock:
        publishClock(e.time);
        break;
      case sim::Stream::kPose:
        tf_pub_.publish(factory_.pose(*sim_, t));
        publishTruth(e.time, t);
        break;
      case sim::Stream::kJointStates:
        joints_pub_.publish(factory_.joints(*sim_, t));
        break;
      case sim::Stream::kScan:
        if (scan_pub_.getNumSubscribers() > 0) scan_pub_.publish(factory_.scan(*sim_, t, 1.0 / scan_rate_));
        break;
      case sim::Stream::kDepth:
        if (depth_pub_.getNumSubscribers() + info_pub_.getNumSubscribers() > 0) {
          sensor_msgs::Image image;
          sensor_msgs::CameraInfo info;
          factory_.depth(*sim_, t, image, info);
          depth_pub_.publish(image);
          info_pub_.publish(info);
        }
        break;
    }
  }

  void publishTruth(double time, const ros::Time& t) {
    // Touching: stopped at an obstacle since the last pose, or overlapping one (without stop_at_obstacles).
    const std::string touched = bumped_ ? sim_->bumpedInto() : sim_->touching();
    const bool hit = !touched.empty();
    bumped_ = false;
    if (hit != in_collision_ || !collision_published_) {
      std_msgs::Bool b;
      b.data = hit;
      collision_pub_.publish(b);
      const sim::Pose2& p = sim_->robot().pose();
      if (hit)
        ROS_WARN("scene_simulator: the robot touches %s at t=%.2f, standing at (%.2f, %.2f) yaw %.2f", touched.c_str(),
                 time, p.x, p.y, p.yaw);
      in_collision_ = hit;
      collision_published_ = true;
    }
    if (time < next_truth_) return;
    next_truth_ = time + ground_truth_period_;
    Polygons polys;
    for (const auto& f : sim::groundTruth(sim_->scene(), time)) polys.push_back(f.polygon);
    std_msgs::Header h;
    h.stamp = t;
    h.frame_id = factory_.frames().map;  // the scene's frame
    truth_pub_.publish(ros_conv::toMsg(polys, h));
  }

  void onCmd(const geometry_msgs::Twist::ConstPtr& msg) {
    const bool finite = std::isfinite(msg->linear.x) && std::isfinite(msg->linear.y) && std::isfinite(msg->angular.z);
    if (!finite) {
      ROS_WARN_THROTTLE(5.0, "scene_simulator: ignoring a cmd_vel with non-finite values");
      return;
    }
    sim_->robot().setCommand(sim::Twist2{msg->linear.x, msg->linear.y, msg->angular.z});
    last_cmd_time_ = sim_->time();
  }

  void onPtu(const sensor_msgs::JointState::ConstPtr& msg) {
    double pan = std::numeric_limits<double>::quiet_NaN(), tilt = pan;
    for (size_t i = 0; i < msg->name.size() && i < msg->position.size(); ++i) {
      if (msg->name[i] == factory_.frames().pan_joint) pan = msg->position[i];
      if (msg->name[i] == factory_.frames().tilt_joint) tilt = msg->position[i];
    }
    if (std::isnan(pan) && std::isnan(tilt))
      ROS_WARN_THROTTLE(5.0, "scene_simulator: ptu/cmd names neither %s nor %s", factory_.frames().pan_joint.c_str(),
                        factory_.frames().tilt_joint.c_str());
    sim_->ptu().setTarget(pan, tilt);
  }

  ros::NodeHandle nh_, pnh_;
  std::unique_ptr<sim::Simulator> sim_;
  ros_conv::SimMessageFactory factory_;
  sim::SensorSchedule schedule_;
  double rate_factor_ = 1.0, cmd_timeout_ = 0.5, start_time_ = 10.0, scan_rate_ = 10.0;
  double last_cmd_time_ = -1e9, ground_truth_period_ = 1.0, next_truth_ = 0.0;
  bool publish_clock_ = true, in_collision_ = false, collision_published_ = false, bumped_ = false;
  ros::Publisher clock_pub_, tf_pub_, tf_static_pub_, joints_pub_, depth_pub_, info_pub_, scan_pub_, truth_pub_,
      collision_pub_;
  ros::Subscriber cmd_sub_, ptu_sub_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "scene_simulator");
  try {
    SceneSimulatorNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    node.run();
  } catch (const std::exception& e) {
    ROS_FATAL("scene_simulator: %s", e.what());
    return 1;
  }
  return 0;
}
