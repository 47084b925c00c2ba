#include "depth_polygon_nav/sim/sensor_schedule.hpp"

#include <algorithm>

namespace depth_polygon_nav::sim {

void SensorSchedule::addPeriodic(Stream stream, double rate, double phase, double begin, double end) {
  if (!(rate > 0) || begin + phase >= end) return;
  periodic_.push_back(Periodic{stream, 1.0 / rate, begin + phase, end});
}

void SensorSchedule::addAt(Stream stream, double time) {
  auto it =
      std::upper_bound(once_.begin(), once_.end(), time, [](double t, const SensorEvent& e) { return t < e.time; });
  once_.insert(it, SensorEvent{time, stream});
}

bool SensorSchedule::empty() const {
  if (!once_.empty()) return false;
  for (const auto& p : periodic_)
    if (p.nextTime() < p.end) return false;
  return true;
}

SensorEvent SensorSchedule::pop() {
  Periodic* best = nullptr;
  for (auto& p : periodic_)
    if (p.nextTime() < p.end && (!best || p.nextTime() < best->nextTime())) best = &p;
  if (!once_.empty() && (!best || once_.front().time < best->nextTime())) {
    SensorEvent e = once_.front();
    once_.erase(once_.begin());
    return e;
  }
  SensorEvent e{best->nextTime(), best->stream};
  ++best->next;
  return e;
}

}  // namespace depth_polygon_nav::sim
