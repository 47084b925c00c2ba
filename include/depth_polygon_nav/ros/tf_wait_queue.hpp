// Messages that wait until tf can place them at their stamp, instead of blocking a nodelet manager thread
// in lookupTransform(..., timeout): a blocked worker also holds up the other nodelets of the manager
// (HeadTf's joint transforms among them, which the waiting message may need).
#pragma once

#include <ros/message_event.h>
#include <ros/node_handle.h>
#include <ros/time.h>
#include <tf2/exceptions.h>
#include <tf2_msgs/TFMessage.h>
#include <tf2_ros/buffer.h>

#include <algorithm>
#include <deque>
#include <functional>
#include <string>
#include <utility>

#include "depth_polygon_nav/ros/time_jump_watch.hpp"

namespace depth_polygon_nav::ros_conv {

template <class Item>
class TfWaitQueue {
 public:
  using Ready = std::function<void(const Item&, const geometry_msgs::TransformStamped&)>;
  /// `why` says what tf answered; `overflow` when the queue was full rather than the wait too long.
  using Dropped = std::function<void(const Item&, const std::string& why, bool overflow)>;

  /// Items are placed in `target`; `ready` gets each one with its transform, `dropped` the ones given up.
  TfWaitQueue(const tf2_ros::Buffer& tf, std::string target, size_t capacity, double timeout, Ready ready,
              Dropped dropped)
      : tf_(tf),
        target_(std::move(target)),
        capacity_(capacity < 1 ? 1 : capacity),
        timeout_(timeout),
        ready_(std::move(ready)),
        dropped_(std::move(dropped)) {}

  /// Queues an item whose `frame` is to be placed at `stamp` (the oldest is dropped when the queue is
  /// full), then processes the queue.
  void push(const Item& item, const std::string& frame, const ros::Time& stamp) {
    // The wait starts when the item is handed over, if that is after its stamp: an item whose callback ran late
    // (a busy CPU) would otherwise be given up at once, although its transform sits next in the callback queue.
    pending_.push_back({item, frame, stamp, std::max(stamp, ros::Time::now())});
    if (pending_.size() > capacity_) {
      dropped_(pending_.front().item, "too many messages wait for their transform", true);
      pending_.pop_front();
    }
    process();
  }

  /// In arrival order: hands every item tf can place now to `ready`; drops one still unplaceable
  /// `timeout` seconds after its stamp or, if it was pushed later than that, after it was pushed.
  /// Stops at the first item that may still get its transform.
  /// Call it whenever tf changes (TfWakeListener), and periodically for the timeouts.
  void process() {
    while (!pending_.empty()) {
      const Entry e = pending_.front();
      std::string error;
      if (tf_.canTransform(target_, e.frame, e.stamp, &error)) {
        pending_.pop_front();
        try {
          ready_(e.item, tf_.lookupTransform(target_, e.frame, e.stamp));
        } catch (const tf2::TransformException& ex) {  // the buffer was cleared in between (time jumped back)
          dropped_(e.item, ex.what(), false);
        }
        continue;
      }
      // Time ran back since the push (a looped bag; the item came before its node saw the new clock): its push
      // time is of the old time and says nothing; the wait counts from its stamp, as before.
      const ros::Time now = ros::Time::now();
      const ros::Time since = now < e.waits_since ? e.stamp : e.waits_since;
      if ((now - since).toSec() <= timeout_) return;  // tf may still come
      pending_.pop_front();
      dropped_(e.item, error, false);
    }
  }

  size_t size() const { return pending_.size(); }
  /// Forgets every waiting item without handing it on (time jumped back: their transforms will not come).
  void clear() { pending_.clear(); }

 private:
  struct Entry {
    Item item;
    std::string frame;
    ros::Time stamp;
    ros::Time waits_since;  ///< the later of the stamp and the push
  };
  const tf2_ros::Buffer& tf_;
  std::string target_;
  std::deque<Entry> pending_;
  size_t capacity_;
  double timeout_;
  Ready ready_;
  Dropped dropped_;
};

/// Puts every transform of a /tf or /tf_static message into `buffer`; a bad one is skipped (tf2 logs it).
inline void feedBuffer(tf2_ros::Buffer& buffer, const tf2_msgs::TFMessage& msg, const std::string& authority,
                       bool is_static) {
  for (const auto& t : msg.transforms) {
    try {
      buffer.setTransform(t, authority, is_static);
    } catch (const tf2::TransformException&) {
    }
  }
}

/// Fills `buffer` from /tf and /tf_static as tf2_ros::TransformListener does, then calls `changed`, so a
/// TfWaitQueue is processed the moment the transform its oldest message waits for arrives, instead of at
/// the next tick of a polling timer. Callbacks run on `nh`'s queue (the nodelet manager's threads), never block.
/// Every /tf transform's stamp goes through the stage's TimeJumpWatch (one stream per child frame): a jump back
/// resets the stage (its reset clears `buffer`) before the new time's transforms go in, and a transform still
/// stamped in the old time is left out, so it cannot pose as the newest.
class TfWakeListener {
 public:
  TfWakeListener(tf2_ros::Buffer& buffer, ros::NodeHandle nh, TimeJumpWatch& jumps, std::function<void()> changed)
      : buffer_(buffer), jumps_(jumps), changed_(std::move(changed)) {
    tf_sub_ = nh.subscribe("/tf", 100, &TfWakeListener::onTf, this, ros::TransportHints().tcpNoDelay());
    static_sub_ =
        nh.subscribe("/tf_static", 100, &TfWakeListener::onTfStatic, this, ros::TransportHints().tcpNoDelay());
  }

 private:
  void onTf(const ros::MessageEvent<tf2_msgs::TFMessage const>& e) {
    tf2_msgs::TFMessage admitted;
    for (const auto& t : e.getConstMessage()->transforms)
      if (jumps_.admit(t.header.stamp, t.child_frame_id)) admitted.transforms.push_back(t);
    feedBuffer(buffer_, admitted, e.getPublisherName(), false);
    changed_();
  }
  void onTfStatic(const ros::MessageEvent<tf2_msgs::TFMessage const>& e) {
    // Static transforms hold at any time (tf2 keeps them through a clear): their stamps say nothing.
    feedBuffer(buffer_, *e.getConstMessage(), e.getPublisherName(), true);
    changed_();
  }

  tf2_ros::Buffer& buffer_;
  TimeJumpWatch& jumps_;
  std::function<void()> changed_;
  ros::Subscriber tf_sub_, static_sub_;
};

}  // namespace depth_polygon_nav::ros_conv
