#!/usr/bin/env python3
"""Injects every topic row of the README's "Bad input" table into the running pipeline (pipeline.launch,
fixed_frame odom) and checks after each: the nodelet manager still runs (its pid), its resident memory stays
under 1.5 GB, the stage's /diagnostics names the reason, and a good depth frame afterwards still gives
/obstacle_points within 3 s."""
import math
import os
import sys
import threading
import time
import unittest

import dynamic_reconfigure.client
import rospy
import rostest
import tf2_ros
from depth_polygon_nav.msg import ViewFootprintStamped
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped, TransformStamped
from sensor_msgs import point_cloud2
from sensor_msgs.msg import CameraInfo, Image, LaserScan, PointCloud2
from std_msgs.msg import Header

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from live_parameter_checks import node_pid, rss_kb, scaled, wait_for  # noqa: E402

MANAGER = "/dpn_manager"
CAMERA_FRAME = "bad_input_camera_optical"
LASER_FRAME = "bad_input_laser"
MAX_RSS_KB = 1.5 * 1024 * 1024


def transform(parent, child, x, y, z, q):
    t = TransformStamped()
    t.header.frame_id = parent
    t.child_frame_id = child
    t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = x, y, z
    t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z, t.transform.rotation.w = q
    return t


def camera_info(width, height, stamp, d=None, model="plumb_bob"):
    info = CameraInfo()
    info.header.stamp = stamp
    info.header.frame_id = CAMERA_FRAME
    info.width, info.height = width, height
    fx = (width / 2.0) / math.tan(math.radians(57.0) / 2)
    fy = (height / 2.0) / math.tan(math.radians(43.0) / 2)
    info.K = [fx, 0, (width - 1) / 2.0, 0, fy, (height - 1) / 2.0, 0, 0, 1]
    info.R = [1, 0, 0, 0, 1, 0, 0, 0, 1]
    info.P = [fx, 0, (width - 1) / 2.0, 0, 0, fy, (height - 1) / 2.0, 0, 0, 0, 1, 0]
    info.distortion_model = model
    info.D = d if d is not None else [0.0] * 5
    return info


def depth_image(width, height, stamp, mm):
    img = Image()
    img.header.stamp = stamp
    img.header.frame_id = CAMERA_FRAME
    img.width, img.height = width, height
    img.encoding = "16UC1"
    img.step = 2 * width
    img.data = bytes([mm & 0xFF, mm >> 8]) * (width * height)
    return img


class BadInput(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.lock = threading.Lock()
        cls.statuses = {}
        cls.clouds = []  # (receive time, stamp, point count) of the manager's /obstacle_points
        rospy.Subscriber("/diagnostics", DiagnosticArray, cls.on_diagnostics)
        rospy.Subscriber("/obstacle_points", PointCloud2, cls.on_points)
        cls.image_pub = rospy.Publisher("/camera/depth/image_raw", Image, queue_size=2)
        cls.info_pub = rospy.Publisher("/camera/depth/camera_info", CameraInfo, queue_size=2)
        cls.footprint_pub = rospy.Publisher("/view_footprint", ViewFootprintStamped, queue_size=2)
        cls.cloud_pub = rospy.Publisher("/obstacle_points", PointCloud2, queue_size=2)
        cls.scan_pub = rospy.Publisher("/scan", LaserScan, queue_size=2)
        cls.goal_pub = rospy.Publisher("/move_base_simple/goal", PoseStamped, queue_size=2)
        cls.stop = False
        cls.broadcaster = tf2_ros.TransformBroadcaster()
        cls.tf_thread = threading.Thread(target=cls.publish_tf, daemon=True)
        cls.tf_thread.start()

    @classmethod
    def tearDownClass(cls):
        cls.stop = True
        cls.tf_thread.join(timeout=2)

    @classmethod
    def publish_tf(cls):
        # The camera 0.5 m up, looking along odom x (optical z forward, x right, y down); the robot at the origin.
        while not cls.stop and not rospy.is_shutdown():
            now = rospy.Time.now()
            ts = [transform("odom", "base_footprint", 0, 0, 0, (0, 0, 0, 1)),
                  transform("odom", CAMERA_FRAME, 0, 0, 0.5, (-0.5, 0.5, -0.5, 0.5)),
                  transform("odom", LASER_FRAME, 0, 0, 0.2, (0, 0, 0, 1))]
            for t in ts:
                t.header.stamp = now
            cls.broadcaster.sendTransform(ts)
            time.sleep(0.02)

    @classmethod
    def on_diagnostics(cls, msg):
        with cls.lock:
            for s in msg.status:
                cls.statuses[s.name.split(":")[0].strip("/")] = s

    @classmethod
    def on_points(cls, msg):
        if msg._connection_header.get("callerid") != MANAGER:
            return  # the clouds this test injects itself
        with cls.lock:
            cls.clouds.append((time.time(), msg.header.stamp, msg.width * msg.height))

    def value(self, stage, key):
        with self.lock:
            s = self.statuses.get(stage)
        return None if s is None else next((kv.value for kv in s.values if kv.key == key), None)

    def send_frame(self, width=640, height=480, mm=2000, info=None, image=None):
        # info / image: functions of the stamp (the camera subscriber pairs them by exact stamp).
        stamp = rospy.Time.now()
        self.info_pub.publish(info(stamp) if info else camera_info(width, height, stamp))
        self.image_pub.publish(image(stamp) if image else depth_image(width, height, stamp, mm))
        return stamp

    def good_frame_yields_points(self, what):
        # Frames are sent until one comes back: a first one may meet a subscriber that is still connecting.
        sent = []

        def returned():
            with self.lock:
                return any(c[1] in sent and c[2] > 0 for c in self.clouds)

        deadline = time.time() + scaled(3.0)
        while time.time() < deadline and not returned():
            sent.append(self.send_frame())
            wait_for(returned, 0.3)
        self.assertTrue(returned(), f"after {what}: no /obstacle_points from a good frame within 3 s")

    def assert_alive_and_bounded(self, what):
        rss = rss_kb(self.pid)
        self.assertIsNotNone(rss, f"after {what}: manager {self.pid} died")
        self.assertLess(rss, MAX_RSS_KB, f"after {what}: manager RSS {rss / 1024:.0f} MB")

    def assert_dropped(self, stage, reason, inject, what):
        """inject() until the stage's /diagnostics count a new bad-input drop naming `reason`."""
        before = int(self.value(stage, "dropped for bad input") or 0)
        deadline = time.time() + scaled(8.0)
        while time.time() < deadline:
            inject()
            if wait_for(lambda: int(self.value(stage, "dropped for bad input") or 0) > before and
                        reason in (self.value(stage, "last drop") or ""), 1.5):
                break
        self.assertGreater(int(self.value(stage, "dropped for bad input") or 0), before, f"{what}: no drop counted")
        self.assertIn(reason, self.value(stage, "last drop") or "", f"{what}: {stage} diagnostics")
        self.assert_alive_and_bounded(what)

    def assert_drop(self, stage, reason, inject, what):
        self.assert_dropped(stage, reason, inject, what)
        self.good_frame_yields_points(what)

    def footprint(self, bearings, near, far):
        stamp = rospy.Time.now()
        fp = ViewFootprintStamped()
        fp.header.stamp = stamp
        fp.header.frame_id = "odom"
        fp.bearings, fp.near, fp.far = bearings, near, far
        cloud = point_cloud2.create_cloud_xyz32(fp.header, [])
        self.cloud_pub.publish(cloud)  # the world model takes a footprint with its frame's points
        self.footprint_pub.publish(fp)

    def scan(self):
        s = LaserScan()
        s.header.stamp = rospy.Time.now()
        s.header.frame_id = LASER_FRAME
        s.angle_min, s.angle_max, s.angle_increment = -math.pi / 2, math.pi / 2, math.pi / 359
        s.range_min, s.range_max = 0.1, 10.0
        s.ranges = [2.0] * 10000
        self.scan_pub.publish(s)

    def goal(self, x, y):
        g = PoseStamped()
        g.header.stamp = rospy.Time.now()
        g.header.frame_id = "odom"
        g.pose.position.x, g.pose.position.y = x, y
        g.pose.orientation.w = 1.0
        self.goal_pub.publish(g)

    def test_every_row(self):
        self.assertTrue(wait_for(lambda: self.image_pub.get_num_connections() > 0, 30), "DepthToPoints not subscribed")
        self.pid = node_pid(MANAGER)
        self.good_frame_yields_points("start")
        self.assert_alive_and_bounded("start")

        # camera_info 100000 x 100000 with a 640 x 480 image.
        self.assert_drop("depth_to_points", "camera info says 100000x100000",
                         lambda: self.send_frame(info=lambda t: camera_info(100000, 100000, t)),
                         "camera_info 100000x100000")
        # camera_info 640 x 4194304 with a 1 KB image.
        self.assert_drop("depth_to_points", "camera info says 640x4194304",
                         lambda: self.send_frame(info=lambda t: camera_info(640, 4194304, t),
                                                 image=lambda t: depth_image(32, 16, t, 2000)),
                         "camera_info 640x4194304, 1 KB image")
        # One 4000 x 3000 frame that matches its camera info: beyond max_image_pixels.
        self.assert_drop("depth_to_points", "max_image_pixels", lambda: self.send_frame(4000, 3000),
                         "a 4000x3000 frame")
        # max_image_pixels is live: below 640 x 480 a good frame is dropped naming it, a refused value (0) keeps the
        # limit, and the default lets the frame through again.
        client = dynamic_reconfigure.client.Client("/depth_to_points", timeout=10)
        small = 640 * 480 - 1
        self.assertEqual(client.update_configuration({"max_image_pixels": small})["max_image_pixels"], small)
        self.assert_dropped("depth_to_points", "max_image_pixels", self.send_frame, "max_image_pixels below 640x480")
        self.assertEqual(client.update_configuration({"max_image_pixels": 0})["max_image_pixels"], small)
        self.assert_dropped("depth_to_points", "max_image_pixels", self.send_frame, "max_image_pixels 0 refused")
        self.assertEqual(client.update_configuration({"max_image_pixels": 4194304})["max_image_pixels"], 4194304)
        self.good_frame_yields_points("max_image_pixels back to 4194304")
        # Distortion coefficients of 1e6.
        self.assert_drop("depth_to_points", "D[0]",
                         lambda: self.send_frame(info=lambda t: camera_info(640, 480, t, d=[1e6, 0, 0, 0, 0])),
                         "distortion 1e6")
        # A footprint with far = 1e30, one with bearings of +-3000 rad.
        self.assert_drop("world_model", "view footprint far", lambda: self.footprint([-0.5, 0.5], [0.5, 0.5],
                                                                                     [1e30, 1e30]), "far 1e30")
        self.assert_drop("world_model", "outside [-pi, pi]", lambda: self.footprint([-3000, 3000], [0.5, 0.5],
                                                                                    [2.0, 2.0]), "bearings 3000")
        # A 10,000-range scan whose angles are those of 360 beams.
        self.assert_drop("grid_fusion", "do not match", self.scan, "mismatched scan")

        # path_blockers of more than 500 points, and in another frame than the polygons.
        blockers_pub = rospy.Publisher("/path_blockers", PointCloud2, queue_size=1)
        self.assertTrue(wait_for(lambda: blockers_pub.get_num_connections() > 0, 10), "Planner not subscribed")

        def blockers(n, frame):
            header = Header(stamp=rospy.Time.now(), frame_id=frame)
            blockers_pub.publish(point_cloud2.create_cloud_xyz32(header, [(0.01 * i, 1.0, 0.0) for i in range(n)]))
        self.assert_drop("planner", "more than 500 points", lambda: blockers(501, "odom"), "path_blockers of 501")
        self.assert_drop("planner", "path_blockers in 'map'", lambda: blockers(10, "map"), "path_blockers in map")

        # Absurd goals: refused as invalid_input, nothing sampled from them; a good goal between them plans.
        for x, y in [(1e300, 1e300), (1e6, 0)]:
            self.goal(-1.0, 0.0)
            self.assertTrue(wait_for(lambda: self.value("planner", "last plan status") == "ok", 8),
                            f"goal (-1, 0): planner says {self.value('planner', 'last plan status')}")
            self.goal(x, y)
            self.assertTrue(wait_for(lambda: self.value("planner", "last plan status") == "invalid_input", 8),
                            f"goal ({x}, {y}): planner says {self.value('planner', 'last plan status')}")
            self.assert_alive_and_bounded(f"goal ({x}, {y})")
            self.good_frame_yields_points(f"goal ({x}, {y})")

        # min_range 0 and depth 0 pixels: no return is no point, not an obstacle at the camera.
        self.assertAlmostEqual(client.update_configuration({"min_range": 0.0})["min_range"], 0.0)
        try:
            sent = []

            def answered():
                with self.lock:
                    return [c[2] for c in self.clouds if c[1] in sent]

            deadline = time.time() + scaled(3.0)
            while time.time() < deadline and not answered():
                sent.append(self.send_frame(mm=0))
                wait_for(answered, 0.3)
            self.assertTrue(answered(), "no /obstacle_points for an all-zero frame")
            self.assertEqual(max(answered()), 0, "depth 0 pixels became obstacle points")
        finally:
            client.update_configuration({"min_range": 0.5})
        self.assert_alive_and_bounded("depth 0 with min_range 0")
        self.good_frame_yields_points("depth 0 with min_range 0")


if __name__ == "__main__":
    rospy.init_node("check_bad_input")
    rostest.rosrun("depth_polygon_nav", "bad_input_checks", BadInput)
