#include "depth_polygon_nav/ros/time_jump_watch.hpp"

#include <utility>

#include "depth_polygon_nav/ros/stage_diagnostics.hpp"

namespace depth_polygon_nav {

TimeJumpWatch::TimeJumpWatch(std::string name) : name_(std::move(name)) {}

TimeJumpWatch::TimeJumpWatch(const ros::NodeHandle& nh, StageDiagnostics& diagnostics, std::string name)
    : name_(std::move(name)), diagnostics_(&diagnostics) {
  // A wall timer: a ROS timer would itself wait for the clock that jumped.
  ros::NodeHandle timer_nh(nh);
  timer_ = timer_nh.createWallTimer(ros::WallDuration(kPollPeriod), [this](const ros::WallTimerEvent&) { poll(); });
}

void TimeJumpWatch::onJump(Reset reset) {
  std::lock_guard<std::mutex> lock(mutex_);
  resets_.push_back(std::move(reset));
}

bool TimeJumpWatch::poll() {
  const ros::Time now = ros::Time::now();
  bool jumped = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (now < last_now_) {
      jumped = noteLocked(last_now_, now, "the clock");
    } else if (jumped_ && now.toSec() < jump_from_.toSec() - kStampJump && now > newest_after_) {
      newest_after_ = now;  // the clock runs in the new time: messages up to it are new
    }
    last_now_ = now;
  }
  if (jumped) runResets();
  return jumped;
}

bool TimeJumpWatch::admit(const ros::Time& stamp, const std::string& stream) {
  poll();
  if (stamp.isZero()) return true;
  bool jumped = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const double t = stamp.toSec();
    const bool settling = jumped_ && (ros::WallTime::now() - jump_wall_).toSec() < kSettle;
    // Far ahead of everything since the jump: sent before it.
    if (settling && t > newest_after_.toSec() + kStampJump) return false;
    const auto it = newest_.find(stream);
    if (it != newest_.end() && t < it->second.toSec() - kStampJump) {
      const ros::Time from = it->second;
      jumped = noteLocked(from, stamp, stream.c_str());  // may clear newest_
      newest_[stream] = stamp;
    } else if (it == newest_.end() || stamp > it->second) {
      newest_[stream] = stamp;
    }
    if (settling && stamp > newest_after_) newest_after_ = stamp;
  }
  if (jumped) runResets();
  return true;
}

bool TimeJumpWatch::noteLocked(const ros::Time& from, const ros::Time& to, const char* seen_in) {
  const ros::WallTime wall = ros::WallTime::now();
  // The same jump seen again (the clock after the messages, or another stream) lands before where it left.
  if (jumped_ && (wall - jump_wall_).toSec() < kSettle && to.toSec() < jump_from_.toSec() - kStampJump) {
    if (to > newest_after_) newest_after_ = to;
    return false;
  }
  jumped_ = true;
  jump_wall_ = wall;
  jump_from_ = from;
  newest_after_ = to;
  offset_ += (from - to).toSec();
  ++jumps_;
  newest_.clear();  // every stream starts over; its first message in the new time is its newest
  ROS_WARN("%s: time jumped back %.3f s (%s: %.3f -> %.3f); tf buffer, queues and stamps reset", name_.c_str(),
           (from - to).toSec(), seen_in, from.toSec(), to.toSec());
  return true;
}

void TimeJumpWatch::runResets() {
  std::vector<Reset> resets;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    resets = resets_;
  }
  for (const Reset& reset : resets) reset();
  if (diagnostics_) diagnostics_->timeJumped();
}

double TimeJumpWatch::steady(const ros::Time& t) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return t.toSec() + offset_;
}

uint64_t TimeJumpWatch::jumps() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return jumps_;
}

}  // namespace depth_polygon_nav
