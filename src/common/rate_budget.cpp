#include "depth_polygon_nav/common/rate_budget.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "depth_polygon_nav/common/errors.hpp"

namespace depth_polygon_nav {

void RateBudget::setRate(double rate, double burst) {
  if (!(rate > 0.0) || !std::isfinite(rate))
    throw ParameterError("rate must be > 0 Hz and finite, got " + std::to_string(rate));
  if (!(burst >= 1.0) || !std::isfinite(burst))
    throw ParameterError("burst must be >= 1 run and finite, got " + std::to_string(burst));
  rate_ = rate;
  burst_ = burst;
  tokens_ = std::min(tokens_, burst_);
}

void RateBudget::refill(double now) {
  if (!std::isfinite(now)) return;
  if (started_ && now > last_) tokens_ = std::min(burst_, tokens_ + (now - last_) * rate_);
  if (!started_ || now > last_) last_ = now;  // a clock that runs back adds nothing until it is past last_ again
  started_ = true;
}

bool RateBudget::take(double now) {
  refill(now);
  if (tokens_ < 1.0) return false;
  tokens_ -= 1.0;
  return true;
}

}  // namespace depth_polygon_nav
