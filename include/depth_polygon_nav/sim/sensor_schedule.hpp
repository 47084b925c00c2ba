// When each simulated stream produces a message: periodic streams with a phase (so stamps of different
// sensors never coincide, as on a real robot) plus one-off events, popped in time order.
#pragma once

#include <limits>
#include <vector>

namespace depth_polygon_nav::sim {

enum class Stream { kClock, kPose, kJointStates, kScan, kDepth };

struct SensorEvent {
  double time = 0;  ///< s, run time
  Stream stream = Stream::kPose;
};

class SensorSchedule {
 public:
  /// Events at begin + phase + k / rate for k = 0, 1, ... while < end. rate <= 0 adds nothing.
  void addPeriodic(Stream stream, double rate, double phase, double begin = 0.0,
                   double end = std::numeric_limits<double>::infinity());
  void addAt(Stream stream, double time);
  bool empty() const;
  /// The earliest pending event (ties: the order they were added); call only when !empty().
  SensorEvent pop();

 private:
  struct Periodic {
    Stream stream;
    double period, first, end;
    long next = 0;
    double nextTime() const { return first + static_cast<double>(next) * period; }
  };
  std::vector<Periodic> periodic_;
  std::vector<SensorEvent> once_;  ///< kept sorted by time
};

}  // namespace depth_polygon_nav::sim
