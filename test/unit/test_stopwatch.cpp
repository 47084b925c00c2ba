// The avoidance loop's one timer: stopped until started, elapsed from its start, restarted or kept.
#include <gtest/gtest.h>

#include "depth_polygon_nav/avoidance/stopwatch.hpp"

using namespace depth_polygon_nav;

TEST(Stopwatch, StoppedUntilStartedAndAfterReset) {
  Stopwatch w;
  EXPECT_FALSE(w.running());
  EXPECT_FALSE(w.since().has_value());
  EXPECT_FALSE(w.elapsed(5.0).has_value());
  EXPECT_FALSE(w.ranFor(0.0, 5.0));  // a stopped watch has run for nothing, not even 0 s
  w.start(2.0);
  EXPECT_TRUE(w.running());
  EXPECT_EQ(*w.since(), 2.0);
  w.reset();
  EXPECT_FALSE(w.running());
  EXPECT_FALSE(w.ranFor(0.0, 5.0));
}

TEST(Stopwatch, ElapsedAndRanForFromTheStart) {
  Stopwatch w;
  w.start(-3.0);  // times before zero are times like any other (no sentinel)
  EXPECT_DOUBLE_EQ(*w.elapsed(-1.0), 2.0);
  EXPECT_DOUBLE_EQ(*w.elapsed(-4.0), -1.0);  // a clock behind the start
  EXPECT_TRUE(w.ranFor(2.0, -1.0));
  EXPECT_FALSE(w.ranFor(2.0 + 1e-9, -1.0));
  EXPECT_TRUE(w.ranFor(0.0, -3.0));
}

TEST(Stopwatch, KeepOrStartKeepsARunningStartAndStartRestarts) {
  Stopwatch w;
  w.keepOrStart(1.0);
  EXPECT_EQ(*w.since(), 1.0);
  w.keepOrStart(4.0);
  EXPECT_EQ(*w.since(), 1.0);
  w.start(4.0);
  EXPECT_EQ(*w.since(), 4.0);
  w.reset();
  w.keepOrStart(7.0);
  EXPECT_EQ(*w.since(), 7.0);
}
