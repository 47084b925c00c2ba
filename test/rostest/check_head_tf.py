#!/usr/bin/env python3
"""Publishes pan/tilt joint states and a localization pose, then compares the tf chain world -> optical
frame that HeadTf broadcasts with the thesis's R_net and T_net (eq. 5.6, 5.7, 5.9)."""
import math
import unittest

import numpy as np
import rospy
import rostest
import tf2_ros
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import TransformStamped
from sensor_msgs.msg import JointState


def rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def rx(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def euler(alpha, beta, gamma):
    """The thesis's z-x-z Euler rotation (fig. 5.4); columns are the rotated frame's axes."""
    return rz(alpha) @ rx(beta) @ rz(gamma)


def quat_to_matrix(q):
    x, y, z, w = q.x, q.y, q.z, q.w
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


class HeadTfTest(unittest.TestCase):
    def setUp(self):
        self.buffer = tf2_ros.Buffer()
        self.listener = tf2_ros.TransformListener(self.buffer)
        self.joints = rospy.Publisher("joint_states", JointState, queue_size=5)
        self.tf_pub = tf2_ros.TransformBroadcaster()

    def publish(self, x, y, theta, pan, tilt, stamp):
        js = JointState()
        js.header.stamp = stamp
        js.name = ["ptu_pan", "ptu_tilt"]
        js.position = [pan, tilt]
        self.joints.publish(js)
        t = TransformStamped()
        t.header.stamp = stamp
        t.header.frame_id = "odom"
        t.child_frame_id = "base_footprint"
        t.transform.translation.x, t.transform.translation.y = x, y
        t.transform.rotation.z, t.transform.rotation.w = math.sin(theta / 2), math.cos(theta / 2)
        self.tf_pub.sendTransform(t)

    def check_pose(self, x, y, theta, pan, tilt):
        stamp = rospy.Time.now()
        deadline = rospy.Time.now() + rospy.Duration(10)
        got = None
        while not rospy.is_shutdown() and rospy.Time.now() < deadline:
            self.publish(x, y, theta, pan, tilt, stamp)
            try:
                got = self.buffer.lookup_transform("camera_depth_optical_frame", "odom", stamp, rospy.Duration(0.2))
                break
            except tf2_ros.TransformException:
                continue
        self.assertIsNotNone(got, "no transform world -> camera_depth_optical_frame")
        R_tf = quat_to_matrix(got.transform.rotation)
        T_tf = np.array([got.transform.translation.x, got.transform.translation.y, got.transform.translation.z])

        eps = math.radians(2.2)
        theta_pan, theta_tilt = -pan, -(tilt + math.radians(8.0))  # thesis PTU signs, real = reported + 8 deg
        R_wr = euler(0.0, 0.0, theta).T
        R_rp = euler(math.pi / 2 - theta_pan, -theta_tilt, -math.pi / 2).T
        R_pc = euler(math.pi / 2, math.pi / 2, math.pi - eps).T
        T_wr = np.array([x, y, 0.24])
        T_rp = np.array([0.156, 0.0, 1.1])
        T_pc = np.array([0.0, 0.011, 0.117])
        R_net = R_pc @ R_rp @ R_wr
        T_net = -R_pc @ R_rp @ R_wr @ T_wr - R_pc @ R_rp @ T_rp - R_pc @ T_pc
        np.testing.assert_allclose(R_tf, R_net, atol=1e-6)
        np.testing.assert_allclose(T_tf, T_net, atol=1e-6)

    def test_rest_pose(self):
        self.check_pose(0.0, 0.0, 0.0, 0.0, 0.0)

    def test_thesis_tilt(self):
        self.check_pose(1.0, -2.0, 0.5, 0.0, math.radians(45))

    def test_panned_and_turned(self):
        self.check_pose(-3.0, 2.5, -2.0, 0.8, math.radians(20))

    def test_bad_parameter_is_an_error_and_nothing_is_broadcast(self):
        """head_tf_bad has a two-number ~ptu_offset and its own frame names (bad_*)."""
        statuses = []
        sub = rospy.Subscriber("/diagnostics", DiagnosticArray,
                               lambda m: statuses.extend(s for s in m.status if "head_tf_bad" in s.name))
        deadline = rospy.Time.now() + rospy.Duration(20)
        while not statuses and not rospy.is_shutdown() and rospy.Time.now() < deadline:
            rospy.sleep(0.05)
        sub.unregister()
        self.assertTrue(statuses, "no diagnostics from head_tf_bad")
        self.assertEqual(statuses[-1].level, DiagnosticStatus.ERROR)
        self.assertIn("ptu_offset", statuses[-1].message)
        # The good nodelet's chain is there while the bad one's frames never appear; joint states for the bad
        # one's joints change nothing.
        for _ in range(20):
            for names in (["bad_pan", "bad_tilt"], ["ptu_pan", "ptu_tilt"]):
                js = JointState()
                js.header.stamp = rospy.Time.now()
                js.name = names
                js.position = [0.1, 0.2]
                self.joints.publish(js)
            rospy.sleep(0.05)
        self.assertTrue(self.buffer.can_transform("camera_depth_optical_frame", "base_footprint", rospy.Time(0),
                                                  rospy.Duration(5)))
        for child in ("bad_base_link", "bad_depth", "bad_optical", "bad_pan_link", "bad_tilt_link", "bad_ptu_link"):
            self.assertFalse(self.buffer.can_transform(child, "bad_footprint", rospy.Time(0)),
                             child + " was broadcast")
            self.assertNotIn(child, self.buffer.all_frames_as_string())


if __name__ == "__main__":
    rospy.init_node("check_head_tf")
    rostest.rosrun("depth_polygon_nav", "head_tf_chain", HeadTfTest)
