// The polygonizer's rate limit: a sensor at exactly the allowed rate, with jitter, is never held back, and a
// faster one is held to the rate on average.
#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "depth_polygon_nav/common/errors.hpp"
#include "depth_polygon_nav/common/rate_budget.hpp"

using depth_polygon_nav::ParameterError;
using depth_polygon_nav::RateBudget;

TEST(RateBudget, FramesAtTheRateWithJitterAllRunAtOnce) {
  RateBudget budget(30.0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-0.008, 0.008);  // +-8 ms around a 33 ms period
  int held = 0;
  for (int k = 0; k < 3000; ++k) held += !budget.take(k / 30.0 + jitter(rng));
  EXPECT_EQ(held, 0);
}

TEST(RateBudget, AFasterStreamIsHeldToTheRateOnAverage) {
  RateBudget budget(30.0);
  int runs = 0;
  for (int k = 0; k < 10000; ++k) runs += budget.take(k / 100.0);  // 100 s at 100 Hz
  EXPECT_GE(runs, 2999);
  EXPECT_LE(runs, 3002);  // 30 Hz over 100 s, plus the burst
}

TEST(RateBudget, ABurstIsBoundedAndTimeGoingBackGivesNothing) {
  RateBudget budget(10.0, 2.0);
  EXPECT_TRUE(budget.take(100.0));  // starts with the burst
  EXPECT_TRUE(budget.take(100.0));
  EXPECT_FALSE(budget.take(100.0));  // nothing accrued yet
  EXPECT_TRUE(budget.take(200.0));   // a long quiet spell gives at most the burst
  EXPECT_TRUE(budget.take(200.0));
  EXPECT_FALSE(budget.take(200.0));
  EXPECT_FALSE(budget.take(50.0));  // a clock that runs back adds nothing
  EXPECT_FALSE(budget.take(200.05));
  EXPECT_TRUE(budget.take(200.11));
}

TEST(RateBudget, RefusesARateThatIsNotPositive) {
  EXPECT_THROW(RateBudget(0.0), ParameterError);
  EXPECT_THROW(RateBudget(-1.0), ParameterError);
  EXPECT_THROW(RateBudget(30.0, 0.5), ParameterError);
  RateBudget budget(30.0);
  EXPECT_THROW(budget.setRate(std::numeric_limits<double>::infinity()), ParameterError);
  EXPECT_DOUBLE_EQ(budget.rate(), 30.0);
}
