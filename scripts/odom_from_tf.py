#!/usr/bin/env python3
"""nav_msgs/Odometry on odom from the odom -> base_footprint transforms on /tf, for a robot (the scene simulator)
that publishes its odometry only as tf: move_base's local planners read their velocity from this topic.

The twist is the difference of two consecutive poses, in the robot's frame, low-pass filtered (~smoothing: the
weight of the newest difference, 1 = none). Parameters: ~odom_frame (odom), ~robot_frame (base_footprint)."""
import math

import rospy
from nav_msgs.msg import Odometry
from tf2_msgs.msg import TFMessage


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


class OdomFromTf:
    def __init__(self):
        self.odom_frame = rospy.get_param("~odom_frame", "odom")
        self.robot_frame = rospy.get_param("~robot_frame", "base_footprint")
        self.smoothing = rospy.get_param("~smoothing", 0.5)
        if not 0.0 < self.smoothing <= 1.0:
            raise ValueError("~smoothing must be in (0, 1], got %r" % self.smoothing)
        self.last = None  # (stamp, x, y, yaw)
        self.twist = (0.0, 0.0, 0.0)
        self.pub = rospy.Publisher("odom", Odometry, queue_size=20)
        rospy.Subscriber("/tf", TFMessage, self.on_tf, queue_size=100)

    def on_tf(self, msg):
        for t in msg.transforms:
            if t.header.frame_id.lstrip("/") == self.odom_frame and t.child_frame_id.lstrip("/") == self.robot_frame:
                self.publish(t)

    def step_twist(self, stamp, x, y, yaw):
        """The robot-frame velocity from the last pose to this one (None for a repeated or older stamp)."""
        t0, x0, y0, yaw0 = self.last
        dt = (stamp - t0).to_sec()
        if dt <= 0.0:
            return None
        dx, dy = x - x0, y - y0
        c, s = math.cos(yaw0), math.sin(yaw0)
        dyaw = math.atan2(math.sin(yaw - yaw0), math.cos(yaw - yaw0))
        return ((c * dx + s * dy) / dt, (-s * dx + c * dy) / dt, dyaw / dt)

    def publish(self, t):
        p, q = t.transform.translation, t.transform.rotation
        yaw = yaw_of(q)
        stamp = t.header.stamp
        if self.last is not None:
            step = self.step_twist(stamp, p.x, p.y, yaw)
            if step is None:
                return
            a = self.smoothing
            self.twist = tuple(a * new + (1.0 - a) * old for new, old in zip(step, self.twist))
        self.last = (stamp, p.x, p.y, yaw)
        odom = Odometry()
        odom.header.stamp = stamp
        odom.header.frame_id = self.odom_frame
        odom.child_frame_id = self.robot_frame
        odom.pose.pose.position.x, odom.pose.pose.position.y, odom.pose.pose.position.z = p.x, p.y, p.z
        odom.pose.pose.orientation = q
        odom.twist.twist.linear.x, odom.twist.twist.linear.y, odom.twist.twist.angular.z = self.twist
        self.pub.publish(odom)


if __name__ == "__main__":
    rospy.init_node("odom_from_tf")
    try:
        OdomFromTf()
    except ValueError as e:
        rospy.logfatal("odom_from_tf: %s", e)
        raise SystemExit(1)
    rospy.spin()
