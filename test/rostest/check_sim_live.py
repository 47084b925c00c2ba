#!/usr/bin/env python3
"""Drives the live scene_simulator: topic rates in simulated time, cmd_vel moving the robot (holonomic
sideways included), the head following ptu/cmd, the crossing person moving in the ground truth."""
import os
import sys
import threading
import time
import unittest

import numpy as np
import rospy
import rostest
from geometry_msgs.msg import Twist
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Bool
from sensor_msgs.msg import CameraInfo, Image, JointState, LaserScan
from tf2_msgs.msg import TFMessage

from depth_polygon_nav.msg import ObstaclePolygonArray

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from live_parameter_checks import TIME_SCALE  # noqa: E402


class Recorder:
    def __init__(self):
        self.lock = threading.Lock()
        self.stamps = {}
        self.last = {}
        self.static = []
        subs = [("/tf", TFMessage), ("/joint_states", JointState), ("/scan", LaserScan),
                ("/camera/depth/image_raw", Image), ("/camera/depth/camera_info", CameraInfo),
                ("/scene_simulator/ground_truth", ObstaclePolygonArray), ("/clock", Clock)]
        self.subs = [rospy.Subscriber(t, c, self.cb, callback_args=t, queue_size=200) for t, c in subs]
        self.subs.append(rospy.Subscriber("/tf_static", TFMessage, self.static_cb, queue_size=10))

    def cb(self, msg, topic):
        if topic == "/tf" and msg.transforms[-1].child_frame_id != "base_footprint":
            return
        stamp = msg.clock if topic == "/clock" else (
            msg.transforms[0].header.stamp if topic == "/tf" else msg.header.stamp)
        with self.lock:
            self.stamps.setdefault(topic, []).append(stamp.to_sec())
            self.last[topic] = msg

    def static_cb(self, msg):
        with self.lock:
            self.static.extend(msg.transforms)

    def rate(self, topic, since):
        with self.lock:
            s = [t for t in self.stamps.get(topic, []) if t >= since]
        if len(s) < 3:
            return 0.0
        return (len(s) - 1) / (s[-1] - s[0])

    def get(self, topic):
        with self.lock:
            return self.last.get(topic)


def wait_sim(seconds):
    end = rospy.get_time() + seconds
    while rospy.get_time() < end and not rospy.is_shutdown():
        rospy.sleep(0.05)


class SimLive(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("check_sim_live")
        cls.rec = Recorder()
        cls.cmd = rospy.Publisher("/cmd_vel", Twist, queue_size=1)
        cls.ptu = rospy.Publisher("/ptu/cmd", JointState, queue_size=1, latch=True)
        t0 = time.time()
        while rospy.get_time() == 0 and time.time() - t0 < 30:  # until the simulator's /clock arrives
            time.sleep(0.05)
        wait_sim(1.0)

    def pose(self):
        tf = self.rec.get("/tf").transforms[-1]
        self.assertEqual(tf.header.frame_id, "odom")
        self.assertEqual(tf.child_frame_id, "base_footprint")
        return tf.transform.translation.x, tf.transform.translation.y

    def test_1_rates_in_sim_time(self):
        since = rospy.get_time()
        wait_sim(3.0)
        for topic, hz in [("/tf", 20), ("/joint_states", 30), ("/scan", 10), ("/camera/depth/image_raw", 5),
                          ("/clock", 100)]:
            # Under the sanitizers (DPN_TIME_SCALE > 1) the simulator itself runs slower than real time.
            rate = self.rec.rate(topic, since)
            self.assertLessEqual(rate, 1.1 * hz, topic)
            self.assertGreaterEqual(rate, 0.9 * hz / TIME_SCALE, topic)
        img = self.rec.get("/camera/depth/image_raw")
        self.assertEqual(img.encoding, "16UC1")
        self.assertEqual(img.header.frame_id, "camera_depth_optical_frame")
        depth = np.frombuffer(img.data, dtype=np.uint16)
        self.assertGreater(np.count_nonzero(depth), depth.size // 2)
        self.assertEqual(self.rec.get("/scan").header.frame_id, "laser")
        laser = [t for t in self.rec.static if t.child_frame_id == "laser"]
        self.assertEqual(len(laser), 1)
        self.assertEqual(laser[0].header.frame_id, "base_link")

    def test_2_cmd_vel_moves_the_robot(self):
        x0, y0 = self.pose()
        twist = Twist()
        twist.linear.x = 0.4
        twist.linear.y = 0.2
        start = rospy.get_time()
        while rospy.get_time() - start < 2.0:
            self.cmd.publish(twist)
            rospy.sleep(0.1)
        self.cmd.publish(Twist())
        wait_sim(0.7)  # stopped by the zero command (and by the command timeout otherwise)
        x1, y1 = self.pose()
        self.assertAlmostEqual(x1 - x0, 0.8, delta=0.15)
        self.assertAlmostEqual(y1 - y0, 0.4, delta=0.1)
        wait_sim(1.0)
        x2, y2 = self.pose()
        self.assertAlmostEqual(x2, x1, delta=0.02)

    def test_3_head_follows_ptu_cmd(self):
        js = JointState()
        js.name = ["ptu_pan", "ptu_tilt"]
        js.position = [0.6, 0.3]
        self.ptu.publish(js)
        wait_sim(2.0)
        state = self.rec.get("/joint_states")
        self.assertEqual(list(state.name), ["ptu_pan", "ptu_tilt"])
        self.assertAlmostEqual(state.position[0], 0.6, delta=1e-6)
        self.assertAlmostEqual(state.position[1], 0.3, delta=1e-6)

    def test_4_person_moves(self):
        def person_centre():
            msg = self.rec.get("/scene_simulator/ground_truth")
            self.assertIsNotNone(msg)
            # The crossing person is object 4 of dynamic.yaml; its footprint is a 24-gon.
            poly = [p for p in msg.polygons if p.id == 4][0]
            pts = np.array([[q.x, q.y] for q in poly.polygon.points])
            return pts.mean(axis=0)
        a = person_centre()
        wait_sim(1.5)
        b = person_centre()
        self.assertGreater(np.linalg.norm(a - b), 0.5)
        self.assertAlmostEqual(a[0], 2.5, delta=0.01)  # walks along x = 2.5

    def test_5_bumper_stops_the_robot_at_the_wall(self):
        collisions = []
        sub = rospy.Subscriber("/scene_simulator/collision", Bool, lambda m: collisions.append(m.data))
        wait_sim(0.5)
        self.assertEqual(collisions[-1], False)
        twist = Twist()
        twist.linear.y = -0.75  # sideways into the right wall at y = -2.45 (holonomic)
        start = rospy.get_time()
        while rospy.get_time() - start < 5.0:
            self.cmd.publish(twist)
            rospy.sleep(0.1)
        self.cmd.publish(Twist())
        _, y = self.pose()
        self.assertAlmostEqual(y, -2.45 + 0.25, delta=0.02)  # stopped with the disc touching the wall
        self.assertIn(True, collisions)
        sub.unregister()


if __name__ == "__main__":
    rostest.rosrun("depth_polygon_nav", "sim_live_checks", SimLive)
