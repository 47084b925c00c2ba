#include "depth_polygon_nav/ros/stage_diagnostics.hpp"

#include <diagnostic_msgs/DiagnosticStatus.h>

namespace depth_polygon_nav {

namespace {
constexpr double kRateWindow = 5.0;    // s of arrivals the rate is measured over
constexpr size_t kMaxArrivals = 4096;  // bounds the window at any input rate
}  // namespace

StageDiagnostics::StageDiagnostics(const ros::NodeHandle& nh, const ros::NodeHandle& pnh, const std::string& name,
                                   double expected_rate)
    : updater_(nh, pnh, name), name_(name), expected_rate_(expected_rate) {
  updater_.setHardwareID(name);
  updater_.add("status", this, &StageDiagnostics::report);
  ros::NodeHandle timer_nh(nh);
  timer_ = timer_nh.createTimer(ros::Duration(0.5), [this](const ros::TimerEvent&) { updater_.update(); });
}

void StageDiagnostics::setExpectedRate(double hz) {
  std::lock_guard<std::mutex> lock(mutex_);
  expected_rate_ = hz > 0.0 ? hz : 0.0;
}

void StageDiagnostics::setState(StateFunction state) {
  std::lock_guard<std::mutex> lock(mutex_);
  state_ = std::move(state);
}

void StageDiagnostics::received() {
  const ros::Time now = ros::Time::now();
  std::lock_guard<std::mutex> lock(mutex_);
  ++counts_.received;
  // A clock that jumps back (a looped bag) restarts the window.
  if (!arrivals_.empty() && now < arrivals_.back()) arrivals_.clear();
  arrivals_.push_back(now);
  while (arrivals_.size() > kMaxArrivals) arrivals_.pop_front();
  last_arrival_ = now;
}

void StageDiagnostics::processed(double ms) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++counts_.processed;
  last_ms_ = ms;
  cpu_.frameDone();
}

void StageDiagnostics::droppedTf(const std::string& why) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++counts_.dropped_tf;
  last_drop_ = "tf: " + why;
}

void StageDiagnostics::droppedBadInput(const std::string& why) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++counts_.dropped_bad_input;
  last_drop_ = "bad input: " + why;
}

void StageDiagnostics::timeJumped() {
  {
    const ros::Time now = ros::Time::now();
    std::lock_guard<std::mutex> lock(mutex_);
    ++counts_.time_jumps;
    arrivals_.clear();
    if (counts_.received > 0) last_arrival_ = now;  // the wait for input starts over at the new time
  }
  publishNow();  // also sets the updater's next report time from the new time
}

void StageDiagnostics::setConfigError(const std::string& why) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    config_error_ = why;
  }
  publishNow();
}

void StageDiagnostics::clearConfigError() {
  std::lock_guard<std::mutex> lock(mutex_);
  config_error_.clear();
}

bool StageDiagnostics::configured() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return config_error_.empty();
}

void StageDiagnostics::publishNow() { updater_.force_update(); }

StageDiagnostics::Counts StageDiagnostics::counts() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counts_;
}

double StageDiagnostics::rateLocked(const ros::Time& now) const {
  size_t n = 0;
  for (auto it = arrivals_.rbegin(); it != arrivals_.rend() && (now - *it).toSec() <= kRateWindow; ++it) ++n;
  return static_cast<double>(n) / kRateWindow;
}

void StageDiagnostics::report(diagnostic_updater::DiagnosticStatusWrapper& status) {
  using diagnostic_msgs::DiagnosticStatus;
  const ros::Time now = ros::Time::now();
  std::unique_lock<std::mutex> lock(mutex_);
  const double rate = rateLocked(now);
  const bool new_drops =
      counts_.dropped_tf > reported_.dropped_tf || counts_.dropped_bad_input > reported_.dropped_bad_input;
  if (!config_error_.empty()) {
    status.summary(DiagnosticStatus::ERROR, "not running: " + config_error_);
  } else if (new_drops) {
    status.summary(DiagnosticStatus::WARN, "dropped input (" + last_drop_ + ")");
  } else if (counts_.received == 0) {
    status.summary(DiagnosticStatus::OK, "waiting for input");
  } else if ((now - last_arrival_).toSec() > stale_after_) {
    status.summaryf(DiagnosticStatus::WARN, "no input for %.1f s", (now - last_arrival_).toSec());
  } else if (expected_rate_ > 0.0 && (rate < 0.5 * expected_rate_ || rate > 2.0 * expected_rate_)) {
    status.summaryf(DiagnosticStatus::WARN, "input at %.1f Hz, expected %.1f Hz", rate, expected_rate_);
  } else {
    status.summary(DiagnosticStatus::OK, "ok");
  }
  status.add("input rate (Hz)", rate);
  if (expected_rate_ > 0.0) status.add("expected rate (Hz)", expected_rate_);
  status.add("received", counts_.received);
  status.add("processed", counts_.processed);
  status.add("dropped for tf", counts_.dropped_tf);
  status.add("dropped for bad input", counts_.dropped_bad_input);
  status.add("time jumps back", counts_.time_jumps);
  if (!last_drop_.empty()) status.add("last drop", last_drop_);
  if (last_ms_ >= 0.0) status.add("last processing time (ms)", last_ms_);
  status.add("CPU load (% of one core)", 100.0 * cpu_.load(kRateWindow));
  status.add("CPU time (s)", cpu_.totalSeconds());
  if (cpu_.lastFrameMs() >= 0.0) status.add("last CPU time (ms)", cpu_.lastFrameMs());
  if (!config_error_.empty()) status.add("parameter error", config_error_);
  reported_ = counts_;
  const StateFunction state = state_;
  lock.unlock();  // the stage's callback may take its own locks
  if (state) state(status);
}

}  // namespace depth_polygon_nav
