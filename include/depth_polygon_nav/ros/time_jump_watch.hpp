// ROS time that runs backwards: a looped or restarted bag (`rosbag play --clock --loop`), a simulator reset, a
// clock stepped back. A stage's tf buffer would then answer new messages with transforms of the old time
// (or refuse the new ones as TF_OLD_DATA), its queues would wait for transforms that never come, and the stamps
// it keeps would make new data look old. The watch notices the jump and calls the stage's reset callbacks once
// per jump, so the stage starts over at the new time and goes on.
//
// A jump is noticed when
//   - ros::Time::now() is earlier than at the last look (polled on a wall timer and at every admit()), or
//   - a message stamp is more than kStampJump earlier than the newest of its stream (a bag looped without
//     --clock; the new loop's messages that overtake its /clock).
// Within kSettle (wall time) of a jump, the same jump seen again (the clock after the messages, another
// stream) does not reset again, and messages still stamped in the old time (sent before the jump, received
// after it) are refused by admit(): a stage that took one would wait for its transform or keep it as newest.
//
// steady() maps a ROS time onto seconds that never run backwards (each jump adds its size), for core classes
// that measure durations between stamps (the world model's decay, the avoidance supervisor's timers).
// Thread-safe. The reset callbacks run on the thread that noticed the jump, without the watch's lock: call
// admit() and poll() without holding a lock the callbacks take.
#pragma once

#include <ros/ros.h>

#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace depth_polygon_nav {

class StageDiagnostics;

class TimeJumpWatch {
 public:
  using Reset = std::function<void()>;
  static constexpr double kStampJump = 1.0;  ///< s a stream's stamp may go back before it counts as a jump
  static constexpr double kSettle = 2.0;     ///< s (wall) after a jump in which it is not noticed again
  static constexpr double kPollPeriod = 0.05;

  /// A watch without a timer: poll() and admit() look at the clock (unit tests, callers with their own timer).
  explicit TimeJumpWatch(std::string name);
  /// Polls the clock every kPollPeriod on a wall timer of `nh`'s callback queue; counts each jump on
  /// `diagnostics` ("time jumps back") and logs it.
  TimeJumpWatch(const ros::NodeHandle& nh, StageDiagnostics& diagnostics, std::string name);

  /// Called, in registration order, once per jump.
  void onJump(Reset reset);

  /// Looks at ros::Time::now(); true when that noticed a new jump (the resets have run).
  bool poll();
  /// Looks at the clock and at `stamp` of `stream` (a topic, or a tf child frame). False for a message stamped
  /// before the last jump: drop it. A zero stamp is not looked at.
  bool admit(const ros::Time& stamp, const std::string& stream);

  /// `t` in seconds on a clock that does not run backwards: t + the sizes of the jumps so far.
  double steady(const ros::Time& t) const;
  uint64_t jumps() const;

 private:
  /// Notes a backward step from `from` to `to`; true when it is a new jump (caller holds mutex_).
  bool noteLocked(const ros::Time& from, const ros::Time& to, const char* seen_in);
  void runResets();

  std::string name_;
  StageDiagnostics* diagnostics_ = nullptr;
  ros::WallTimer timer_;
  mutable std::mutex mutex_;
  std::vector<Reset> resets_;
  ros::Time last_now_;
  std::map<std::string, ros::Time> newest_;  ///< per stream, since the last jump
  bool jumped_ = false;
  ros::WallTime jump_wall_;  ///< when the last jump was noticed
  ros::Time jump_from_;      ///< the time it left
  ros::Time newest_after_;   ///< the newest time seen since it (its target, then admitted stamps)
  double offset_ = 0.0;      ///< s the jumps went back in all
  uint64_t jumps_ = 0;
};

}  // namespace depth_polygon_nav
