#include "depth_polygon_nav/ros/planner_ros.hpp"

#include "depth_polygon_nav/PlanStatusStamped.h"
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>

#include <cmath>

#include "depth_polygon_nav/ros/conversions.hpp"
#include "depth_polygon_nav/ros/planner_conversions.hpp"
#include "depth_polygon_nav/ros/ros_parameter_source.hpp"
#include "depth_polygon_nav/planning/blocker_polygons.hpp"
#include "depth_polygon_nav/planning/start_escape.hpp"
#include "depth_polygon_nav/ros/strategy_namespace.hpp"

namespace depth_polygon_nav {

namespace {
// How often a goal that waits for tf is tried again when no new input wakes the planning thread.
constexpr std::chrono::milliseconds kRetryPeriod(50);

PlanResult invalid(const std::string& message) {
  PlanResult r;
  r.status = PlanStatus::kInvalidInput;
  r.message = message;
  return r;
}

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

PlannerRos::PlannerRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name)
    : nh_(nh), pnh_(pnh), name_(name), diagnostics_(nh, pnh, name, pnh.param("expected_rate", 0.0)) {
  time_jumps_.onJump([this] {
    tf_buffer_.clear();
    std::lock_guard<std::mutex> lock(mutex_);
    waiting_since_.reset();  // the goal's wait for tf starts over at the new time
    wait_counted_ = false;
    wakeLocked();
  });
  default_planner_ = pnh_.param<std::string>("planner", "depth_polygon_nav/TangentVisibilityPlanner");
  robot_frame_ = pnh_.param<std::string>("robot_frame", "base_footprint");
  tf_timeout_ = pnh_.param("tf_timeout", 0.2);
  show_graph_ = pnh_.param("show_graph", false);

  const PlannerSettings defaults;
  using Live = LiveParameters<PlannerConfig>;
  Live::seed(pnh_, "robot_radius", defaults.robot_radius);
  Live::seed(pnh_, "padding", defaults.padding);
  Live::seed(pnh_, "safety_radius", defaults.safety_radius);
  Live::seed(pnh_, "time_budget", defaults.time_budget);
  Live::seed(pnh_, "path_spacing", defaults.path_spacing);
  Live::seed(pnh_, "max_path_length", defaults.max_path_length);
  diagnostics_.setState([this](diagnostic_updater::DiagnosticStatusWrapper& status) {
    std::lock_guard<std::mutex> lock(mutex_);
    status.add("planner", default_planner_);
    status.add("polygons", polygons_.size());
    status.add("goal set", goal_.has_value());
    status.add("goal id", goal_ ? goal_->id : std::string("none"));
    status.add("waiting for tf", waiting_since_ ? waiting_for_ : std::string("no"));
    status.add("last plan status", last_.status);
    status.add("last plan length (m)", last_.length);
    status.add("last planning time (ms)", last_.ms);
  });
  // Applies the load-time values at once; with a bad one nothing is subscribed until it is fixed.
  live_ = std::make_unique<Live>(pnh_, diagnostics_, [this](const ParameterSource& s) { applyParameters(s); });
}

PlannerRos::~PlannerRos() {
  tf_listener_.reset();
  polygons_sub_.shutdown();
  goal_sub_.shutdown();
  action_goal_sub_.shutdown();
  clear_goal_sub_.shutdown();
  blockers_sub_.shutdown();
  service_.shutdown();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

PlannerSettings PlannerRos::settings() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return settings_;
}

void PlannerRos::applyParameters(const ParameterSource& source) {
  const PlannerSettings next = PlannerSettings::from(source);  // throws ParameterError
  bool first;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    first = !started_;
  }
  if (first) {
    // The plugin is a load-time parameter like the others: one that does not load keeps the stage stopped.
    std::string error;
    if (!planner(default_planner_, error)) throw ParameterError("planner: " + error);
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    settings_ = next;
    wakeLocked();  // replans the current goal with the new settings
  }
  start();
}

void PlannerRos::start() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (started_) return;
    started_ = true;
  }
  tf_listener_ = std::make_unique<ros_conv::TfWakeListener>(tf_buffer_, nh_, time_jumps_, [] {});
  path_pub_ = nh_.advertise<nav_msgs::Path>("plan", 1, true);
  segments_pub_ = nh_.advertise<LineArcPath>("plan_segments", 1, true);
  markers_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("planner_markers", 1, true);
  status_pub_ = nh_.advertise<PlanStatusStamped>("plan_status", 1, true);
  thread_ = std::thread(&PlannerRos::planningLoop, this);
  polygons_sub_ = nh_.subscribe("polygons", 1, &PlannerRos::onPolygons, this);
  goal_sub_ = nh_.subscribe("goal", 1, &PlannerRos::onGoal, this);
  action_goal_sub_ = nh_.subscribe("action_goal", 1, &PlannerRos::onActionGoal, this);
  clear_goal_sub_ = nh_.subscribe("clear_goal", 1, &PlannerRos::onClearGoal, this);
  blockers_sub_ = nh_.subscribe("path_blockers", 1, &PlannerRos::onBlockers, this);
  service_ = pnh_.advertiseService("plan", &PlannerRos::onPlan, this);
}

void PlannerRos::wakeLocked() {
  dirty_ = true;
  wake_.notify_one();
}

void PlannerRos::onPolygons(const ObstaclePolygonArray::ConstPtr& msg) {
  diagnostics_.received();
  if (!time_jumps_.admit(msg->header.stamp, "polygons")) return;  // sent before ROS time jumped back
  Polygons polygons;
  try {
    polygons = ros_conv::fromMsg(*msg);
  } catch (const std::exception& e) {
    diagnostics_.droppedBadInput(e.what());
    ROS_ERROR_THROTTLE(5.0, "%s: polygons dropped: %s", name_.c_str(), e.what());
    return;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  polygons_ = std::move(polygons);
  header_ = msg->header;
  have_polygons_ = true;
  if (goal_) wakeLocked();
}

void PlannerRos::onBlockers(const sensor_msgs::PointCloud2::ConstPtr& msg) {
  diagnostics_.received();
  if (!time_jumps_.admit(msg->header.stamp, "path_blockers")) return;
  Points2 points;
  try {
    if (msg->width * static_cast<uint64_t>(msg->height) > kMaxBlockerPoints)
      throw std::invalid_argument("more than " + std::to_string(kMaxBlockerPoints) + " points");
    points = ros_conv::fromCloud(*msg);
  } catch (const std::exception& e) {
    diagnostics_.droppedBadInput(std::string("path_blockers: ") + e.what());
    ROS_ERROR_THROTTLE(5.0, "%s: path_blockers dropped: %s", name_.c_str(), e.what());
    return;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (!points.empty() && have_polygons_ && msg->header.frame_id != header_.frame_id) {
    const std::string why =
        "path_blockers in '" + msg->header.frame_id + "', the polygons in '" + header_.frame_id + "'";
    diagnostics_.droppedBadInput(why);
    ROS_ERROR_THROTTLE(5.0, "%s: %s: dropped", name_.c_str(), why.c_str());
    return;
  }
  if (points.empty() && blockers_.empty()) return;
  blockers_ = std::move(points);
  if (goal_ && have_polygons_) wakeLocked();
}

void PlannerRos::onGoal(const geometry_msgs::PoseStamped::ConstPtr& msg) { storeGoal(*msg, ""); }

void PlannerRos::onActionGoal(const move_base_msgs::MoveBaseActionGoal::ConstPtr& msg) {
  storeGoal(msg->goal.target_pose, msg->goal_id.id);
}

void PlannerRos::storeGoal(const geometry_msgs::PoseStamped& pose, const std::string& id) {
  diagnostics_.received();
  const auto& p = pose.pose.position;
  if (pose.header.frame_id.empty() || !std::isfinite(p.x) || !std::isfinite(p.y)) {
    diagnostics_.droppedBadInput("goal without a frame or with a non-finite position");
    ROS_ERROR_THROTTLE(5.0, "%s: goal ignored: no frame or a non-finite position", name_.c_str());
    return;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  goal_ = Goal{pose, id.empty() ? name_ + "/goal-" + std::to_string(++plain_goals_) : id};
  ++goal_seq_;
  blockers_.clear();       // they stopped the robot on its way to the previous goal
  waiting_since_.reset();  // a new goal starts its own wait for tf
  wait_counted_ = false;
  if (have_polygons_)
    wakeLocked();
  else
    ROS_INFO("%s: goal stored; planning starts when polygons arrive", name_.c_str());
}

void PlannerRos::onClearGoal(const actionlib_msgs::GoalID::ConstPtr& msg) {
  std_msgs::Header header;
  std::string id;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // Only the goal that ended: the next one may have come in first on its own topic. No id: any goal.
    if (!goal_ || (!msg->id.empty() && msg->id != goal_->id)) return;
    id = goal_->id;
    goal_.reset();
    ++goal_seq_;
    blockers_.clear();
    waiting_since_.reset();
    wait_counted_ = false;
    header = header_;
  }
  std::lock_guard<std::mutex> publish_lock(publish_mutex_);
  const std_msgs::Header h = outHeader(header);
  path_pub_.publish(ros_conv::toNavPath(Path{}, h, 1.0));
  LineArcPath empty = ros_conv::toMsg(Path{}, h, 0.0, 0.0);
  empty.goal_id = id;
  segments_pub_.publish(empty);
  ROS_INFO("%s: goal '%s' cleared: no more plans until the next goal", name_.c_str(), id.c_str());
}

void PlannerRos::planningLoop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop_) {
    wake_.wait_for(lock, kRetryPeriod, [this] { return stop_ || dirty_; });
    if (stop_) break;
    if (!dirty_ && !waiting_since_) continue;  // a timed wake with nothing waiting
    dirty_ = false;
    if (!goal_ || !have_polygons_) continue;
    lock.unlock();
    planStoredGoal();
    lock.lock();
  }
}

bool PlannerRos::planStoredGoal() {
  const auto cpu = diagnostics_.cpuScope();
  Inputs in;
  Goal goal;
  uint64_t seq;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    in = Inputs{polygons_, header_, settings_};
    const Polygons squares = blockerPolygons(blockers_, kBlockerHalfSize, kBlockerFirstId);
    in.polygons.insert(in.polygons.end(), squares.begin(), squares.end());
    goal = *goal_;
    seq = goal_seq_;
  }
  const auto t0 = std::chrono::steady_clock::now();
  bool tf_missing = false;
  const PlanResult r =
      planOnce(in, std::nullopt, goal.pose, default_planner_, markers_pub_.getNumSubscribers() > 0, tf_missing);
  if (tf_missing) {
    // Once past the timeout the goal counts as dropped and followers get an empty path; it is still retried.
    if (!waitForTf(r.message)) return false;
  } else {
    std::lock_guard<std::mutex> lock(mutex_);
    waiting_since_.reset();
    wait_counted_ = false;
  }
  const double ms = msSince(t0);
  {
    std::lock_guard<std::mutex> publish_lock(publish_mutex_);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (seq != goal_seq_) return false;  // cleared or replaced meanwhile; a new goal woke the loop again
    }
    publish(r, in.header, in.settings.path_spacing, goal.id);
  }
  if (!tf_missing) diagnostics_.processed(ms);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    last_ = LastPlan{toString(r.status), r.length, ms};
  }
  if (r.status == PlanStatus::kOk)
    ROS_DEBUG("%s: planned %.2f m in %.2f ms", name_.c_str(), r.length, ms);
  else if (!tf_missing)
    ROS_WARN_THROTTLE(1.0, "%s: planning failed: %s (%s)", name_.c_str(), toString(r.status).c_str(),
                      r.message.c_str());
  return !tf_missing;
}

bool PlannerRos::waitForTf(const std::string& why) {
  bool count = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto now = std::chrono::steady_clock::now();
    if (!waiting_since_) waiting_since_ = now;
    waiting_for_ = why;
    const double waited = std::chrono::duration<double>(now - *waiting_since_).count();
    if (!wait_counted_ && waited >= tf_timeout_) count = wait_counted_ = true;
  }
  if (!count) return false;
  diagnostics_.droppedTf(why);
  ROS_WARN_THROTTLE(5.0, "%s: goal waits for tf for more than %.2f s (%s); published an empty path", name_.c_str(),
                    tf_timeout_, why.c_str());
  return true;
}

std::shared_ptr<PlannerStrategy> PlannerRos::planner(const std::string& type, std::string& error) {
  std::lock_guard<std::mutex> lock(plan_mutex_);
  auto it = planners_.find(type);
  if (it != planners_.end()) return it->second;
  const std::string ns = strategyNamespace(type);
  try {
    auto p = loader_.create(type, ns, RosParameterSource(ros::NodeHandle(pnh_, ns)));
    planners_[type] = p;
    return p;
  } catch (const std::exception& e) {
    error = e.what();
    return nullptr;
  }
}

std::optional<Point2> PlannerRos::inFrame(const geometry_msgs::PoseStamped& pose, const std::string& frame,
                                          std::string& error) const {
  std::string why;
  if (!tf_buffer_.canTransform(frame, pose.header.frame_id, ros::Time(0), &why)) {
    error = "no transform from '" + pose.header.frame_id + "' to '" + frame + "'" + (why.empty() ? "" : ": " + why);
    return std::nullopt;
  }
  try {
    geometry_msgs::PoseStamped out;
    tf2::doTransform(pose, out, tf_buffer_.lookupTransform(frame, pose.header.frame_id, ros::Time(0)));
    return Point2(out.pose.position.x, out.pose.position.y);
  } catch (const tf2::TransformException& e) {
    error = "no transform from '" + pose.header.frame_id + "' to '" + frame + "': " + e.what();
    return std::nullopt;
  }
}

PlanResult PlannerRos::planOnce(const Inputs& in, const std::optional<geometry_msgs::PoseStamped>& start_pose,
                                const geometry_msgs::PoseStamped& goal, const std::string& type, bool debug,
                                bool& tf_missing) {
  tf_missing = false;
  std::string error;
  auto p = planner(type, error);
  if (!p) return invalid(error);
  geometry_msgs::PoseStamped robot;
  robot.header.frame_id = robot_frame_;
  robot.pose.orientation.w = 1.0;
  const bool explicit_start = start_pose && !start_pose->header.frame_id.empty();
  const auto start = inFrame(explicit_start ? *start_pose : robot, in.header.frame_id, error);
  if (!start) {
    tf_missing = true;
    return invalid(error);
  }
  const auto g = inFrame(goal, in.header.frame_id, error);
  if (!g) {
    tf_missing = true;
    return invalid(error);
  }
  PlanRequest req;
  req.polygons = in.polygons;
  req.start = *start;
  req.goal = *g;
  in.settings.applyTo(req);
  req.collect_debug = debug;
  std::lock_guard<std::mutex> lock(plan_mutex_);
  PlanResult r = planWithEscape(*p, req, in.settings.robot_radius);
  if (!show_graph_) r.explored.clear();
  return r;
}

std_msgs::Header PlannerRos::outHeader(const std_msgs::Header& frame) {
  std_msgs::Header h = frame;
  h.stamp = ros::Time::now();
  return h;
}

void PlannerRos::publish(const PlanResult& r, const std_msgs::Header& frame, double spacing,
                         const std::string& goal_id) {
  const std_msgs::Header h = outHeader(frame);
  // A failed plan publishes an empty path: followers must not keep driving an outdated one.
  path_pub_.publish(ros_conv::toNavPath(r.path, h, spacing));
  LineArcPath segments = ros_conv::toMsg(r.path, h, r.length, r.clearance);
  segments.goal_id = goal_id;
  segments_pub_.publish(segments);
  if (markers_pub_.getNumSubscribers() > 0) markers_pub_.publish(ros_conv::plannerMarkers(r, h, spacing));
  PlanStatusStamped status;
  status.header = h;
  status.goal_id = goal_id;
  status.status = toString(r.status);
  status.message = r.message;
  status_pub_.publish(status);
}

bool PlannerRos::onPlan(PlanPath::Request& req, PlanPath::Response& res) {
  Inputs in;
  bool have_polygons;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    in = Inputs{polygons_, header_, settings_};
    have_polygons = have_polygons_;
  }
  bool tf_missing = false;
  const PlanResult r = have_polygons ? planOnce(in, req.start, req.goal,
                                                req.planner.empty() ? default_planner_ : req.planner, false, tf_missing)
                                     : invalid("no polygons received yet");
  const std_msgs::Header h = outHeader(in.header);
  res.status = toString(r.status);
  res.message = r.message;
  res.path = ros_conv::toNavPath(r.path, h, in.settings.path_spacing);
  res.segments = ros_conv::toMsg(r.path, h, r.length, r.clearance);
  res.length = r.length;
  res.clearance = r.clearance;
  return true;
}

}  // namespace depth_polygon_nav
