// Messages waiting for tf: handed on in order once their transform exists, dropped after the timeout (from
// the stamp, or from the push when that came later) or when too many wait.
#include <gtest/gtest.h>
#include <ros/time.h>
#include <tf2_ros/buffer.h>

#include <vector>

#include "depth_polygon_nav/ros/tf_wait_queue.hpp"

using depth_polygon_nav::ros_conv::TfWaitQueue;

namespace {

geometry_msgs::TransformStamped transform(const std::string& parent, const std::string& child, const ros::Time& t) {
  geometry_msgs::TransformStamped m;
  m.header.frame_id = parent;
  m.header.stamp = t;
  m.child_frame_id = child;
  m.transform.rotation.w = 1.0;
  m.transform.translation.x = 1.5;
  return m;
}

struct Log {
  std::vector<int> ready, dropped, overflow;
  double x = 0.0;
  TfWaitQueue<int>::Ready onReady() {
    return [this](const int& i, const geometry_msgs::TransformStamped& t) {
      ready.push_back(i);
      x = t.transform.translation.x;
    };
  }
  TfWaitQueue<int>::Dropped onDropped() {
    return [this](const int& i, const std::string&, bool full) { (full ? overflow : dropped).push_back(i); };
  }
};

}  // namespace

TEST(TfWaitQueue, WaitsForTheTransformThenHandsOnInOrder) {
  tf2_ros::Buffer tf;
  Log log;
  TfWaitQueue<int> q(tf, "world", 10, 5.0, log.onReady(), log.onDropped());
  const ros::Time t = ros::Time::now();
  q.push(1, "camera", t);
  q.push(2, "camera", t + ros::Duration(0.1));
  EXPECT_TRUE(log.ready.empty());
  EXPECT_EQ(q.size(), 2u);
  tf.setTransform(transform("world", "camera", t), "test");
  q.process();
  EXPECT_EQ(log.ready, std::vector<int>({1}));  // 2 needs a transform at t + 0.1: extrapolation is refused
  EXPECT_DOUBLE_EQ(log.x, 1.5);
  tf.setTransform(transform("world", "camera", t + ros::Duration(0.2)), "test");
  q.process();
  EXPECT_EQ(log.ready, std::vector<int>({1, 2}));
  EXPECT_TRUE(log.dropped.empty());
  EXPECT_EQ(q.size(), 0u);
}

TEST(TfWaitQueue, DropsWhatStaysUnplaceablePastTheTimeout) {
  tf2_ros::Buffer tf;
  Log log;
  TfWaitQueue<int> q(tf, "world", 10, 0.5, log.onReady(), log.onDropped());
  const ros::Time t(100.0);
  ros::Time::setNow(t);
  q.push(7, "nowhere", t);
  ros::Time::setNow(t + ros::Duration(0.3));
  q.push(8, "nowhere", t + ros::Duration(0.3));
  q.process();
  EXPECT_TRUE(log.dropped.empty());
  ros::Time::setNow(t + ros::Duration(0.6));  // 7 waited 0.6 s, 8 0.3 s
  q.process();
  EXPECT_EQ(log.dropped, std::vector<int>({7}));
  EXPECT_EQ(q.size(), 1u);  // 8 may still get its transform
}

TEST(TfWaitQueue, AnItemPushedLateStillWaitsTheTimeoutForItsTransform) {
  tf2_ros::Buffer tf;
  Log log;
  TfWaitQueue<int> q(tf, "world", 10, 0.5, log.onReady(), log.onDropped());
  const ros::Time t(200.0);
  ros::Time::setNow(t + ros::Duration(1.0));  // its callback ran 1 s after the stamp (a busy CPU)
  q.push(5, "camera", t);
  EXPECT_TRUE(log.dropped.empty());
  tf.setTransform(transform("world", "camera", t), "test");  // the transform, right behind it
  q.process();
  EXPECT_EQ(log.ready, std::vector<int>({5}));
  q.push(6, "nowhere", t + ros::Duration(0.1));
  ros::Time::setNow(t + ros::Duration(1.4));
  q.process();
  EXPECT_TRUE(log.dropped.empty());  // 0.4 s since it came
  ros::Time::setNow(t + ros::Duration(1.6));
  q.process();
  EXPECT_EQ(log.dropped, std::vector<int>({6}));
  EXPECT_TRUE(log.overflow.empty());
}

TEST(TfWaitQueue, AnItemOfTheNewTimePushedBeforeTheClockJumpedBackWaitsFromItsStamp) {
  // A looped bag: the first frame of the new time (stamp 10 s) reaches the node while its clock still reads the
  // old 64 s. Its transform never comes (the buffer was cleared at the jump): it must be dropped after the
  // timeout of the new time, not block the frames behind it until the clock is back at 64 s.
  tf2_ros::Buffer tf;
  Log log;
  TfWaitQueue<int> q(tf, "world", 10, 0.5, log.onReady(), log.onDropped());
  const ros::Time t(10.0);
  ros::Time::setNow(ros::Time(64.0));
  q.push(1, "camera", t);
  ros::Time::setNow(t + ros::Duration(0.3));  // the jump back has reached the node
  q.push(2, "camera", t + ros::Duration(0.2));
  q.process();
  EXPECT_TRUE(log.dropped.empty());  // 0.3 s after its stamp
  ros::Time::setNow(t + ros::Duration(0.6));
  tf.setTransform(transform("world", "camera", t + ros::Duration(0.2)), "test");
  q.process();
  EXPECT_EQ(log.dropped, std::vector<int>({1}));
  EXPECT_EQ(log.ready, std::vector<int>({2}));
}

TEST(TfWaitQueue, DropsTheOldestWhenFull) {
  tf2_ros::Buffer tf;
  Log log;
  TfWaitQueue<int> q(tf, "world", 2, 5.0, log.onReady(), log.onDropped());
  for (int i = 0; i < 4; ++i) q.push(i, "camera", ros::Time::now());
  EXPECT_EQ(log.overflow, std::vector<int>({0, 1}));
  EXPECT_EQ(q.size(), 2u);
}

TEST(TfWaitQueue, AFedTfMessageCompletesTheWaitingFrame) {
  tf2_ros::Buffer tf;
  Log log;
  TfWaitQueue<int> q(tf, "world", 10, 5.0, log.onReady(), log.onDropped());
  const ros::Time t = ros::Time::now();
  q.push(3, "camera", t);
  tf2_msgs::TFMessage msg;
  msg.transforms.push_back(transform("world", "base", t));
  depth_polygon_nav::ros_conv::feedBuffer(tf, msg, "test", false);
  q.process();
  EXPECT_TRUE(log.ready.empty());  // the chain is not complete yet
  msg.transforms = {transform("base", "camera", t)};
  geometry_msgs::TransformStamped bad = transform("", "camera", t);  // refused by tf2, must not throw
  msg.transforms.push_back(bad);
  EXPECT_NO_THROW(depth_polygon_nav::ros_conv::feedBuffer(tf, msg, "test", true));
  q.process();
  EXPECT_EQ(log.ready, std::vector<int>({3}));
  EXPECT_DOUBLE_EQ(log.x, 3.0);
}

int main(int argc, char** argv) {
  ros::Time::init();
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
