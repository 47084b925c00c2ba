#!/usr/bin/env python3
"""compressedDepth through image_transport into DepthToPoints: each frame is sent raw to one instance and, encoded
by compressed_depth_encoder (not by the package), as compressedDepth to another; the two clouds must be the
same bytes. 16UC1 under both format strings and with an RVL payload, quantised 32FC1 (its raw twin is the
dequantised image), a corrupt message dropped without stopping the stage, an unknown transport refused."""
import math
import os
import sys
import threading
import unittest

import numpy as np
import rospy
import rostest
import tf2_ros
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import TransformStamped
from sensor_msgs.msg import CameraInfo, CompressedImage, Image, PointCloud2

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import compressed_depth_encoder as cde  # noqa: E402

W, H = 160, 120
FX = (W / 2) / math.tan(math.radians(28.5))
FY = (H / 2) / math.tan(math.radians(21.5))
CX, CY = (W - 1) / 2, (H - 1) / 2
FRAME = "camera_depth_optical_frame"


def camera_info(stamp):
    info = CameraInfo()
    info.header.stamp, info.header.frame_id = stamp, FRAME
    info.width, info.height = W, H
    info.distortion_model = "plumb_bob"
    info.D = [0.0] * 5
    info.K = [FX, 0, CX, 0, FY, CY, 0, 0, 1]
    info.P = [FX, 0, CX, 0, 0, FY, CY, 0, 0, 0, 1, 0]
    return info


def scene_millimetres(seed):
    """Steps of depth between 0.8 and 3.2 m, per-pixel noise and holes (0): every pixel matters."""
    rng = np.random.default_rng(seed)
    mm = np.repeat(np.linspace(800, 3200, W // 8).astype(np.int64), 8)[None, :].repeat(H, axis=0)
    mm = mm + rng.integers(-30, 30, size=(H, W))
    mm[rng.random((H, W)) < 0.1] = 0
    return mm.astype(np.uint16)


def raw_image(stamp, values, encoding):
    img = Image()
    img.header.stamp, img.header.frame_id = stamp, FRAME
    img.height, img.width, img.encoding = H, W, encoding
    img.step = W * values.dtype.itemsize
    img.data = values.astype(values.dtype.newbyteorder("<")).tobytes()
    return img


def compressed_image(stamp, data, fmt):
    msg = CompressedImage()
    msg.header.stamp, msg.header.frame_id = stamp, FRAME
    msg.format, msg.data = fmt, data
    return msg


class CompressedDepthTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.lock = threading.Lock()
        cls.clouds = {"raw": {}, "compressed": {}}
        cls.statuses = {}
        cls.subs = [rospy.Subscriber(k + "/obstacle_points", PointCloud2, cls.on_cloud, k) for k in cls.clouds]
        cls.diag_sub = rospy.Subscriber("/diagnostics", DiagnosticArray, cls.on_diagnostics)
        cls.raw_pub = rospy.Publisher("camera/depth/image_raw", Image, queue_size=10)
        cls.cd_pub = rospy.Publisher("camera/depth/image_raw/compressedDepth", CompressedImage, queue_size=10)
        cls.info_pub = rospy.Publisher("camera/depth/camera_info", CameraInfo, queue_size=10)
        static = tf2_ros.StaticTransformBroadcaster()
        t = TransformStamped()
        t.header.stamp = rospy.Time.now()
        t.header.frame_id, t.child_frame_id = "odom", FRAME
        t.transform.translation.z = 1.0
        t.transform.rotation.x, t.transform.rotation.y = -0.5, 0.5
        t.transform.rotation.z, t.transform.rotation.w = -0.5, 0.5
        static.sendTransform(t)
        cls.static = static
        deadline = rospy.Time.now() + rospy.Duration(30)
        while rospy.Time.now() < deadline and not rospy.is_shutdown() and (
                cls.raw_pub.get_num_connections() < 1 or cls.cd_pub.get_num_connections() < 1
                or cls.info_pub.get_num_connections() < 2 or any(s.get_num_connections() < 1 for s in cls.subs)):
            rospy.sleep(0.1)
        cls.seed = 0

    @classmethod
    def on_cloud(cls, msg, key):
        with cls.lock:
            cls.clouds[key][msg.header.stamp] = msg

    @classmethod
    def on_diagnostics(cls, msg):
        with cls.lock:
            for s in msg.status:
                cls.statuses[s.name.split(":")[0].strip("/")] = s

    def wait_for(self, predicate, timeout):
        deadline = rospy.Time.now() + rospy.Duration(timeout)
        while rospy.Time.now() < deadline and not rospy.is_shutdown():
            with self.lock:
                if predicate():
                    return True
            rospy.sleep(0.05)
        return False

    def send_pair(self, raw, fmt, data):
        """Sends the frame both ways until both clouds of one stamp arrive (the first may race tf); returns them."""
        for _ in range(20):
            stamp = rospy.Time.now()
            self.info_pub.publish(camera_info(stamp))
            self.raw_pub.publish(raw_image(stamp, *raw))
            self.cd_pub.publish(compressed_image(stamp, data, fmt))
            if self.wait_for(lambda: all(stamp in c for c in self.clouds.values()), 2.0):
                with self.lock:
                    return self.clouds["raw"][stamp], self.clouds["compressed"][stamp]
        self.fail("no pair of clouds for a frame sent raw and as compressedDepth")

    def assertSameCloud(self, raw, compressed):
        self.assertGreater(raw.width * raw.height, 1000, "the scene should give many points")
        self.assertEqual((compressed.width, compressed.height), (raw.width, raw.height))
        self.assertEqual(compressed.fields, raw.fields)
        self.assertTrue(compressed.data == raw.data, "compressedDepth cloud differs from the raw frame's cloud")

    def test_1_16uc1_png(self):
        mm = scene_millimetres(1)
        self.assertSameCloud(*self.send_pair((mm, "16UC1"), "16UC1; compressedDepth png", cde.message_bytes(mm)))

    def test_2_16uc1_legacy_format_string(self):
        mm = scene_millimetres(2)
        self.assertSameCloud(*self.send_pair((mm, "16UC1"), "16UC1; compressedDepth", cde.message_bytes(mm)))

    def test_3_16uc1_rvl(self):
        mm = scene_millimetres(3)
        data = cde.message_bytes(mm, method="rvl")
        self.assertSameCloud(*self.send_pair((mm, "16UC1"), "16UC1; compressedDepth rvl", data))

    def test_4_32fc1_quantised(self):
        metres = scene_millimetres(4).astype(np.float32) / 1000.0
        metres[metres == 0] = np.nan
        q, a, b = cde.quantise(metres)
        expected = cde.dequantise(q, a, b)
        for method in ("png", "rvl"):
            fmt = "32FC1; compressedDepth " + method
            raw, compressed = self.send_pair((expected, "32FC1"), fmt, cde.message_bytes(q, a, b, method))
            self.assertSameCloud(raw, compressed)

    def test_5_corrupt_message_dropped_stage_keeps_working(self):
        mm = scene_millimetres(5)
        good = cde.message_bytes(mm)
        stamp = rospy.Time.now()
        self.info_pub.publish(camera_info(stamp))
        self.cd_pub.publish(compressed_image(stamp, good[:60], "16UC1; compressedDepth png"))
        bad_size = bytearray(good)
        bad_size[12 + 16:12 + 24] = b"\x00\x01\x00\x00\x00\x01\x00\x00"  # 65536 x 65536
        self.cd_pub.publish(compressed_image(stamp, bytes(bad_size), "16UC1; compressedDepth png"))
        self.cd_pub.publish(compressed_image(stamp, good, "16UC1; compressedDepth jpeg"))
        self.assertFalse(self.wait_for(lambda: stamp in self.clouds["compressed"], 1.0),
                         "a corrupt compressedDepth message produced a cloud")
        self.assertSameCloud(*self.send_pair((mm, "16UC1"), "16UC1; compressedDepth png", good))

    def test_6_unknown_transport_is_a_parameter_error(self):
        self.assertTrue(self.wait_for(lambda: "unknown_transport" in self.statuses, 10.0),
                        "no /diagnostics status from unknown_transport")
        with self.lock:
            s = self.statuses["unknown_transport"]
        self.assertEqual(s.level, DiagnosticStatus.ERROR)
        self.assertIn("image_transport", s.message)
        self.assertIn("no_such_transport", s.message)


if __name__ == "__main__":
    rospy.init_node("check_compressed_depth")
    rostest.rosrun("depth_polygon_nav", "compressed_depth_checks", CompressedDepthTest)
