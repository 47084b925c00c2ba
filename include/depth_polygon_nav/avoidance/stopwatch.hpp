// The one timer of the avoidance loop: since when something holds (a state, a clear path, a static blockage), or
// nothing while it does not. Times are the caller's clock (s, monotonic); none is read here.
#pragma once

#include <optional>

namespace depth_polygon_nav {

class Stopwatch {
 public:
  /// Runs from `now` (restarts a running one).
  void start(double now) { since_ = now; }
  /// Runs from `now` unless it runs already.
  void keepOrStart(double now) {
    if (!since_) since_ = now;
  }
  /// Stopped: since() and elapsed() are nullopt until the next start.
  void reset() { since_.reset(); }

  bool running() const { return since_.has_value(); }
  std::optional<double> since() const { return since_; }
  /// s from the start to `now` (negative when `now` lies before it); nullopt while stopped.
  std::optional<double> elapsed(double now) const {
    if (!since_) return std::nullopt;
    return now - *since_;
  }
  /// Running, and for at least `duration` s at `now`.
  bool ranFor(double duration, double now) const { return since_ && now - *since_ >= duration; }

 private:
  std::optional<double> since_;
};

}  // namespace depth_polygon_nav
