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
#include <utility>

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
    pending_.push_back({item, frame, stamp});
    if (pending_.size() > capacity_) {
      dropped_(pending_.front().item, "too many messages wait for their transform", true);
      pending_.pop_front();
    }
    process();
  }

  /// In arrival order: hands every item tf can place now to `ready`; drops one still unplaceable
  /// `timeout` seconds after its stamp. Stops at the first item that may still get its transform.
  /// Call it periodically too, for transforms that arrive after the last message.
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
      if ((ros::Time::now() - e.stamp).toSec() <= timeout_) return;  // tf may still come
      pending_.pop_front();
      dropped_(e.item, error, false);
    }
  }

  size_t size() const { return pending_.size(); }

 private:
  struct Entry {
    Item item;
    std::string frame;
    ros::Time stamp;
  };
  const tf2_ros::Buffer& tf_;
  std::string target_;
  std::deque<Entry> pending_;
  size_t capacity_;
  double timeout_;
  Ready ready_;
  Dropped dropped_;
};

}  // namespace depth_polygon_nav::ros_conv
