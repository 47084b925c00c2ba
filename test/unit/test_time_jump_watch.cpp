// ROS time jumping back (a looped bag): noticed from the clock or from a stream's stamps, once per jump, with
// the old time's late messages refused and a steady clock across the jump.
#include <gtest/gtest.h>
#include <ros/time.h>
#include <tf2_ros/buffer.h>

#include <chrono>
#include <thread>

#include "depth_polygon_nav/ros/tf_wait_queue.hpp"
#include "depth_polygon_nav/ros/time_jump_watch.hpp"

using depth_polygon_nav::TimeJumpWatch;

namespace {

ros::Time at(double s) { return ros::Time(s); }

struct Watched {
  TimeJumpWatch watch{"test"};
  int resets = 0;
  Watched() {
    watch.onJump([this] { ++resets; });
  }
};

}  // namespace

TEST(TimeJumpWatch, TheClockRunningBackIsOneJumpAndTheSteadyClockGoesOn) {
  ros::Time::setNow(at(100.0));
  Watched w;
  EXPECT_FALSE(w.watch.poll());
  ros::Time::setNow(at(101.0));
  EXPECT_FALSE(w.watch.poll());
  EXPECT_DOUBLE_EQ(w.watch.steady(at(101.0)), 101.0);
  ros::Time::setNow(at(95.0));  // the bag starts over
  EXPECT_TRUE(w.watch.poll());
  EXPECT_FALSE(w.watch.poll());
  EXPECT_EQ(w.resets, 1);
  EXPECT_EQ(w.watch.jumps(), 1u);
  EXPECT_DOUBLE_EQ(w.watch.steady(at(95.0)), 101.0);  // 6 s went back
  EXPECT_DOUBLE_EQ(w.watch.steady(at(96.5)), 102.5);
}

TEST(TimeJumpWatch, AStreamWhoseStampsGoBackIsAJumpWithoutTheClock) {
  ros::Time::setNow(at(5000.0));  // a bag played on the wall clock, without --clock
  Watched w;
  EXPECT_TRUE(w.watch.admit(at(100.0), "depth"));
  EXPECT_TRUE(w.watch.admit(at(100.5), "depth"));
  EXPECT_TRUE(w.watch.admit(at(100.1), "scan"));
  EXPECT_EQ(w.resets, 0);
  EXPECT_TRUE(w.watch.admit(at(99.8), "depth"));  // out of order by less than kStampJump: no jump
  EXPECT_EQ(w.resets, 0);
  EXPECT_TRUE(w.watch.admit(at(90.0), "depth"));  // the first message of the new loop is taken
  EXPECT_EQ(w.resets, 1);
  EXPECT_TRUE(w.watch.admit(at(90.05), "scan"));  // every stream started over: no second jump
  EXPECT_TRUE(w.watch.admit(at(90.1), "depth"));
  EXPECT_EQ(w.resets, 1);
  EXPECT_TRUE(w.watch.admit(ros::Time(), "depth"));  // a zero stamp says nothing
  EXPECT_EQ(w.resets, 1);
}

TEST(TimeJumpWatch, TheSameJumpSeenByTheClockAfterTheMessagesResetsOnce) {
  ros::Time::setNow(at(200.0));
  Watched w;
  EXPECT_TRUE(w.watch.admit(at(199.9), "odom"));
  EXPECT_TRUE(w.watch.admit(at(150.0), "odom"));  // the new loop's tf overtakes its /clock
  EXPECT_EQ(w.resets, 1);
  ros::Time::setNow(at(200.02));  // the old clock still ticks once
  EXPECT_FALSE(w.watch.poll());
  ros::Time::setNow(at(150.05));  // then /clock jumps too
  EXPECT_FALSE(w.watch.poll());
  EXPECT_EQ(w.resets, 1);
  EXPECT_EQ(w.watch.jumps(), 1u);
  EXPECT_NEAR(w.watch.steady(at(150.0)), 199.9, 1e-9);
}

TEST(TimeJumpWatch, MessagesOfTheOldTimeThatArriveAfterTheJumpAreRefused) {
  ros::Time::setNow(at(60.0));
  Watched w;
  EXPECT_TRUE(w.watch.admit(at(59.9), "depth"));
  ros::Time::setNow(at(10.0));
  EXPECT_TRUE(w.watch.poll());
  EXPECT_FALSE(w.watch.admit(at(59.95), "depth"));  // sent before the jump, received after it
  EXPECT_FALSE(w.watch.admit(at(59.9), "odom"));
  EXPECT_TRUE(w.watch.admit(at(10.02), "depth"));
  EXPECT_FALSE(w.watch.admit(at(59.97), "depth"));  // still old, and not a second jump
  ros::Time::setNow(at(10.5));
  EXPECT_TRUE(w.watch.admit(at(10.5), "odom"));
  EXPECT_EQ(w.resets, 1);
}

TEST(TimeJumpWatch, EveryLoopOfABagIsAJumpOfItsOwn) {
  ros::Time::setNow(at(30.0));
  Watched w;
  w.watch.poll();
  for (int loop = 0; loop < 2; ++loop) {
    for (double t = 10.0; t <= 14.0; t += 1.0) {
      ros::Time::setNow(at(t));
      w.watch.poll();
      EXPECT_TRUE(w.watch.admit(at(t), "depth"));
    }
    // Past the settling time, the next loop is not mistaken for this one.
    std::this_thread::sleep_for(std::chrono::duration<double>(TimeJumpWatch::kSettle + 0.1));
  }
  EXPECT_EQ(w.resets, 2);  // 30 -> 10, then 14 -> 10
  EXPECT_DOUBLE_EQ(w.watch.steady(at(10.0)), 10.0 + 20.0 + 4.0);
}

// What the stages' resets rely on: a cleared tf buffer keeps the static transforms (robot geometry from
// /tf_static) and forgets the moving ones; a cleared wait queue hands nothing on.
TEST(TimeJumpWatch, AClearedBufferKeepsStaticTransformsAndAClearedQueueHandsNothingOn) {
  ros::Time::setNow(at(50.0));
  tf2_ros::Buffer tf;
  geometry_msgs::TransformStamped t;
  t.header.frame_id = "base_link";
  t.child_frame_id = "laser";
  t.transform.rotation.w = 1.0;
  t.header.stamp = at(1.0);
  tf.setTransform(t, "test", true);
  t.header.frame_id = "odom";
  t.child_frame_id = "base_link";
  t.header.stamp = at(50.0);
  tf.setTransform(t, "test", false);
  ASSERT_TRUE(tf.canTransform("odom", "laser", at(50.0)));
  tf.clear();
  EXPECT_TRUE(tf.canTransform("base_link", "laser", at(7.0)));
  EXPECT_FALSE(tf.canTransform("odom", "laser", at(50.0)));

  int ready = 0, dropped = 0;
  depth_polygon_nav::ros_conv::TfWaitQueue<int> q(
      tf, "odom", 5, 1.0, [&](const int&, const geometry_msgs::TransformStamped&) { ++ready; },
      [&](const int&, const std::string&, bool) { ++dropped; });
  q.push(1, "laser", at(50.0));
  EXPECT_EQ(q.size(), 1u);
  q.clear();
  tf.setTransform(t, "test", false);
  q.process();
  EXPECT_EQ(q.size(), 0u);
  EXPECT_EQ(ready + dropped, 0);
}

int main(int argc, char** argv) {
  ros::Time::init();  // then setNow() runs a simulated clock
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
