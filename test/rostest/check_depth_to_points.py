#!/usr/bin/env python3
"""Feeds DepthToPoints a camera looking level at a wall and checks the published cloud: every point on the
wall, the height band respected, the count as the geometry predicts. Bad frames (unknown encoding, size
mismatch, zero focal length, no transform) must produce no cloud while the nodelet keeps working."""
import math
import threading
import unittest

import numpy as np
import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import TransformStamped
from sensor_msgs import point_cloud2
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from sensor_msgs.msg import CameraInfo, Image, PointCloud2

from depth_polygon_nav.msg import ViewFootprintStamped

W, H = 160, 120
FX = (W / 2) / math.tan(math.radians(28.5))
FY = (H / 2) / math.tan(math.radians(21.5))
CX, CY = (W - 1) / 2, (H - 1) / 2
CAMERA_Z = 1.0
WALL = 2.0


def camera_info(stamp, fx=FX):
    info = CameraInfo()
    info.header.stamp = stamp
    info.header.frame_id = "camera_depth_optical_frame"
    info.width, info.height = W, H
    info.distortion_model = "plumb_bob"
    info.D = [0.0] * 5
    info.K = [fx, 0, CX, 0, FY, CY, 0, 0, 1]
    info.P = [fx, 0, CX, 0, 0, FY, CY, 0, 0, 0, 1, 0]
    return info


def depth_image(stamp, metres=WALL, encoding="16UC1", width=W):
    img = Image()
    img.header.stamp = stamp
    img.header.frame_id = "camera_depth_optical_frame"
    img.height, img.width = H, width
    img.encoding = encoding
    if encoding == "16UC1":
        img.step = 2 * width
        img.data = np.full((H, width), int(metres * 1000), dtype="<u2").tobytes()
    else:  # an encoding the nodelet does not take
        img.step = 3 * width
        img.data = bytes(3 * width * H)
    return img


class DepthToPointsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.lock = threading.Lock()
        cls.clouds = []
        cls.footprints = []
        cls.cloud_sub = rospy.Subscriber("obstacle_points", PointCloud2, cls.on_cloud)
        cls.footprint_sub = rospy.Subscriber("view_footprint", ViewFootprintStamped, cls.on_footprint)
        cls.statuses = {}
        cls.diag_sub = rospy.Subscriber("/diagnostics", DiagnosticArray, cls.on_diagnostics)
        cls.bad_clouds = []
        cls.bad_sub = rospy.Subscriber("bad/obstacle_points", PointCloud2, lambda m: cls.bad_clouds.append(m))
        cls.image_pub = rospy.Publisher("camera/depth/image_raw", Image, queue_size=10)
        cls.info_pub = rospy.Publisher("camera/depth/camera_info", CameraInfo, queue_size=10)
        # world -> optical: camera body at (0.5, 0, 1) looking along world x.
        static = tf2_ros.StaticTransformBroadcaster()
        t = TransformStamped()
        t.header.stamp = rospy.Time.now()
        t.header.frame_id = "odom"
        t.child_frame_id = "camera_depth_optical_frame"
        t.transform.translation.x, t.transform.translation.z = 0.5, CAMERA_Z
        # optical (x right, y down, z forward) -> world: rotation with quaternion (-0.5, 0.5, -0.5, 0.5)
        t.transform.rotation.x, t.transform.rotation.y = -0.5, 0.5
        t.transform.rotation.z, t.transform.rotation.w = -0.5, 0.5
        static.sendTransform(t)
        cls.static = static
        # The nodelet must be subscribed to both inputs and we to its output before frames are sent.
        deadline = rospy.Time.now() + rospy.Duration(30)
        while rospy.Time.now() < deadline and not rospy.is_shutdown() and (
                cls.image_pub.get_num_connections() == 0 or cls.info_pub.get_num_connections() == 0
                or cls.cloud_sub.get_num_connections() == 0 or cls.footprint_sub.get_num_connections() == 0):
            rospy.sleep(0.1)

    @classmethod
    def on_cloud(cls, msg):
        with cls.lock:
            cls.clouds.append(msg)

    @classmethod
    def on_diagnostics(cls, msg):
        with cls.lock:
            for s in msg.status:
                cls.statuses[s.name.split(":")[0].strip("/")] = s

    def status(self, name, timeout=10.0):
        deadline = rospy.Time.now() + rospy.Duration(timeout)
        while rospy.Time.now() < deadline:
            with self.lock:
                if name in self.statuses:
                    return self.statuses[name]
            rospy.sleep(0.1)
        return None

    @staticmethod
    def value(status, key):
        return next((kv.value for kv in status.values if kv.key == key), None)

    @classmethod
    def on_footprint(cls, msg):
        with cls.lock:
            cls.footprints.append(msg)

    def send(self, image, info):
        self.image_pub.publish(image)
        self.info_pub.publish(info)

    def wait_clouds(self, n, timeout=5.0):
        deadline = rospy.Time.now() + rospy.Duration(timeout)
        while rospy.Time.now() < deadline:
            with self.lock:
                if len(self.clouds) >= n:
                    return True
            rospy.sleep(0.05)
        return False

    def test_1_wall_points(self):
        # The first frame may still race the static transform reaching the nodelet: resend until one lands.
        sent = []
        for _ in range(20):
            stamp = rospy.Time.now()
            sent.append(stamp)
            self.send(depth_image(stamp), camera_info(stamp))
            if self.wait_clouds(1, timeout=1.0):
                break
        self.assertTrue(self.wait_clouds(1), "no obstacle_points published")
        with self.lock:
            cloud = self.clouds[-1]
        self.assertEqual(cloud.header.frame_id, "odom")
        self.assertIn(cloud.header.stamp, sent)
        stamp = cloud.header.stamp
        pts = np.array(list(point_cloud2.read_points(cloud, field_names=("x", "y"))))
        expected_rows = sum(1 for v in range(H) if 0.2 < CAMERA_Z - WALL * (v - CY) / FY < 1.2)
        self.assertGreater(len(pts), 0)
        self.assertLessEqual(abs(len(pts) - expected_rows * W), 2 * W)
        np.testing.assert_allclose(pts[:, 0], 0.5 + WALL, atol=1e-4)
        half = WALL * math.tan(math.radians(28.5))
        self.assertAlmostEqual(pts[:, 1].max(), half, delta=0.03)
        self.assertAlmostEqual(pts[:, 1].min(), -half, delta=0.03)
        deadline = rospy.Time.now() + rospy.Duration(5)
        while rospy.Time.now() < deadline:
            with self.lock:
                fps = [f for f in self.footprints if f.header.stamp == stamp]
            if fps:
                break
            rospy.sleep(0.05)
        self.assertTrue(fps, "no view_footprint with the frame's stamp")
        fp = fps[0]
        self.assertEqual(len(fp.bearings), len(fp.far))
        self.assertAlmostEqual(fp.apex.x, 0.5, places=5)
        self.assertTrue(all(b2 > b1 for b1, b2 in zip(fp.bearings, fp.bearings[1:])))

    def test_2_bad_frames_dropped_node_survives(self):
        with self.lock:
            before = len(self.clouds)
        stamp = rospy.Time.now()
        self.send(depth_image(stamp, encoding="rgb8"), camera_info(stamp))        # unknown encoding
        stamp = rospy.Time.now()
        self.send(depth_image(stamp, width=W - 10), camera_info(stamp))           # size mismatch
        stamp = rospy.Time.now()
        self.send(depth_image(stamp), camera_info(stamp, fx=0.0))                 # zero focal length
        rospy.sleep(1.0)
        with self.lock:
            self.assertEqual(len(self.clouds), before, "a bad frame produced a cloud")
        stamp = rospy.Time.now()
        self.send(depth_image(stamp, metres=1.5), camera_info(stamp))
        self.assertTrue(self.wait_clouds(before + 1), "nodelet stopped publishing after bad frames")
        with self.lock:
            pts = np.array(list(point_cloud2.read_points(self.clouds[-1], field_names=("x", "y"))))
        np.testing.assert_allclose(pts[:, 0], 2.0, atol=1e-4)

    def test_2b_diagnostics_count_bad_frames(self):
        # Three bad frames in test_2: counted as bad input, named in the report.
        deadline = rospy.Time.now() + rospy.Duration(5)
        while rospy.Time.now() < deadline:
            s = self.status("depth_to_points")
            if s is not None and int(self.value(s, "dropped for bad input") or 0) >= 3:
                break
            rospy.sleep(0.2)
        self.assertIsNotNone(s, "no /diagnostics status from depth_to_points")
        self.assertGreaterEqual(int(self.value(s, "dropped for bad input")), 3)
        self.assertGreater(int(self.value(s, "processed")), 0)
        self.assertIsNotNone(self.value(s, "last processing time (ms)"))

    def test_3_missing_transform_drops_frame(self):
        with self.lock:
            before = len(self.clouds)
        stamp = rospy.Time.now()
        img, info = depth_image(stamp), camera_info(stamp)
        img.header.frame_id = info.header.frame_id = "unknown_camera_frame"
        self.send(img, info)
        rospy.sleep(1.0)
        with self.lock:
            self.assertEqual(len(self.clouds), before)

    def test_3b_missing_transform_is_counted(self):
        deadline = rospy.Time.now() + rospy.Duration(5)
        while rospy.Time.now() < deadline:
            s = self.status("depth_to_points")
            if int(self.value(s, "dropped for tf") or 0) >= 1:
                break
            rospy.sleep(0.2)
        self.assertGreaterEqual(int(self.value(s, "dropped for tf")), 1)

    def test_5_bad_parameter_at_load_is_an_error(self):
        s = self.status("depth_to_points_bad")
        self.assertIsNotNone(s, "no /diagnostics status from depth_to_points_bad")
        self.assertEqual(s.level, DiagnosticStatus.ERROR)
        self.assertIn("h_min", s.message)
        self.assertEqual(self.bad_clouds, [], "a stage with a bad parameter published points")

    def test_4_all_invalid_image_gives_empty_cloud(self):
        with self.lock:
            before = len(self.clouds)
        stamp = rospy.Time.now()
        self.send(depth_image(stamp, metres=0.0), camera_info(stamp))
        self.assertTrue(self.wait_clouds(before + 1))
        with self.lock:
            self.assertEqual(self.clouds[-1].width * self.clouds[-1].height, 0)


if __name__ == "__main__":
    rospy.init_node("check_depth_to_points")
    rostest.rosrun("depth_polygon_nav", "depth_to_points_checks", DepthToPointsTest)
