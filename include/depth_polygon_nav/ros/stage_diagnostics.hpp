// What every nodelet reports on /diagnostics (diagnostic_updater), one status per nodelet named after it:
// the input rate against the expected one, frames dropped for tf and for bad input (counts and the last
// reason), the processing time of the last frame, the CPU time of the stage's callbacks (share of one core
// over the rate window, total, and for the last frame: where a callback opens cpuScope()), a parameter error
// that keeps the stage from running, and the stage's own values (points stored, polygons, plan status, ...)
// through a callback.
//
// Level: ERROR while a parameter error stands; WARN when frames were dropped since the last report, when no
// input came for `stale_after` seconds, or when the rate is outside [expected / 2, 2 * expected];
// OK otherwise. Thread-safe: the counters are written from subscriber callbacks and read by the timer.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>

#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <string>

#include "depth_polygon_nav/common/cpu_time.hpp"

namespace depth_polygon_nav {

class StageDiagnostics {
 public:
  using StateFunction = std::function<void(diagnostic_updater::DiagnosticStatusWrapper&)>;

  /// `name` is the nodelet's name (getName()), used as the status name and hardware id.
  /// `expected_rate` in Hz; 0 reports the measured rate without judging it.
  StageDiagnostics(const ros::NodeHandle& nh, const ros::NodeHandle& pnh, const std::string& name,
                   double expected_rate = 0.0);

  void setExpectedRate(double hz);
  /// The stage's own values, added to every report; called on the timer thread.
  void setState(StateFunction state);

  void received();            ///< one input message arrived
  void processed(double ms);  ///< one input finished in `ms` milliseconds (wall clock)
  /// Counts the calling thread's CPU time until the scope ends: `const auto cpu = diagnostics_.cpuScope();` first
  /// in every callback that works. processed() inside it makes the scope's CPU the last frame's.
  CpuAccount::Scope cpuScope() { return CpuAccount::Scope(cpu_); }
  void droppedTf(const std::string& why);
  void droppedBadInput(const std::string& why);
  /// ROS time jumped back (TimeJumpWatch): counted, the rate window restarts and a report goes out at once
  /// (the updater would otherwise wait until the new time passes its next report time of the old one).
  void timeJumped();
  /// A parameter the stage cannot run with; the status is ERROR until clearConfigError().
  void setConfigError(const std::string& why);
  void clearConfigError();
  bool configured() const;

  /// Publishes a report now (tests; a state change worth showing at once).
  void publishNow();

  struct Counts {
    uint64_t received = 0, processed = 0, dropped_tf = 0, dropped_bad_input = 0, time_jumps = 0;
  };
  Counts counts() const;

 private:
  void report(diagnostic_updater::DiagnosticStatusWrapper& status);
  double rateLocked(const ros::Time& now) const;

  diagnostic_updater::Updater updater_;
  ros::Timer timer_;
  mutable std::mutex mutex_;
  std::string name_;
  double expected_rate_ = 0.0;
  double stale_after_ = 5.0;
  Counts counts_;
  Counts reported_;                 // counts at the last report, to tell new drops from old
  std::deque<ros::Time> arrivals_;  // within the rate window
  ros::Time last_arrival_;
  double last_ms_ = -1.0;
  std::string last_drop_, config_error_;
  StateFunction state_;
  CpuAccount cpu_;
};

}  // namespace depth_polygon_nav
