// Messages that wait until tf can place them at their stamp, instead of blocking a nodelet manager thread
// in lookupTransform(..., timeout): a blocked worker also holds up the other nodelets of the manager
// (HeadTf's joint transforms among them, which the waiting message may need).
#pragma once

#include <ros/time.h>
#include <tf2/exceptions.h>
#include <tf2_ros/buffer.h>

#include <deque>
#include <functional>
#include <string>

namespace depth_polygon_nav::ros_conv {

template <class Item>
class TfWaitQueue {
 public:
  using Ready = std::function<void(const Item&, const geometry_msgs::TransformStamped&)>;
  /// `why` says what tf answered; `overflow` when the queue was full rather than the wait too long.
  using Dropped = std::function<void(const Item&, const std::string& why, bool overflow)>;

  TfWaitQueue(size_t capacity, double timeout) : capacity_(capacity < 1 ? 1 : capacity), timeout_(timeout) {}

  /// Queues an item whose `frame` is to be placed in the target frame at `stamp`; the oldest is dropped
  /// when the queue is full.
  void push(const Item& item, const std::string& frame, const ros::Time& stamp, const Dropped& dropped) {
    pending_.push_back({item, frame, stamp});
    if (pending_.size() > capacity_) {
      dropped(pending_.front().item, "too many messages wait for their transform", true);
      pending_.pop_front();
    }
  }

  /// In arrival order: hands every item tf can place now to `ready`; drops one still unplaceable
  /// `timeout` seconds after its stamp. Stops at the first item that may still get its transform.
  void process(const tf2_ros::Buffer& tf, const std::string& target, const Ready& ready, const Dropped& dropped) {
    while (!pending_.empty()) {
      const Entry e = pending_.front();
      std::string error;
      if (tf.canTransform(target, e.frame, e.stamp, &error)) {
        pending_.pop_front();
        try {
          ready(e.item, tf.lookupTransform(target, e.frame, e.stamp));
        } catch (const tf2::TransformException& ex) {  // the buffer was cleared in between (time jumped back)
          dropped(e.item, ex.what(), false);
        }
        continue;
      }
      if ((ros::Time::now() - e.stamp).toSec() <= timeout_) return;  // tf may still come
      pending_.pop_front();
      dropped(e.item, error, false);
    }
  }

  size_t size() const { return pending_.size(); }

 private:
  struct Entry {
    Item item;
    std::string frame;
    ros::Time stamp;
  };
  std::deque<Entry> pending_;
  size_t capacity_;
  double timeout_;
};

}  // namespace depth_polygon_nav::ros_conv
