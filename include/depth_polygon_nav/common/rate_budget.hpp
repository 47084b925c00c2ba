// At most `rate` runs per second on average, with a burst of up to `burst` runs: a token bucket. A sensor that
// delivers at exactly the allowed rate arrives a little early half of the time (jitter); a plain "one period
// since the last run" test would make those frames wait for the next timer tick, a whole period late.
#pragma once

namespace depth_polygon_nav {

class RateBudget {
 public:
  explicit RateBudget(double rate, double burst = 2.0) { setRate(rate, burst); }

  /// Throws ParameterError unless rate > 0 and burst >= 1 (both finite).
  void setRate(double rate, double burst = 2.0);
  double rate() const { return rate_; }

  /// Whether a run may start at `now` (s, any clock that does not run back); if so it is counted.
  bool take(double now);

 private:
  void refill(double now);

  double rate_ = 1.0, burst_ = 2.0;
  double tokens_ = 2.0;  ///< runs allowed now; starts full: a frame up to one period early still runs
  double last_ = 0.0;    ///< time of the last refill
  bool started_ = false;
};

}  // namespace depth_polygon_nav
