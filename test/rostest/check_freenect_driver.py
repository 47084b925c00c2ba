#!/usr/bin/env python3
"""The FreenectDriver nodelet played a simulated fakenect recording (no registration data, so 11-bit
disparity converted by the driver): 16UC1 640x480 depth within the quantisation of the simulated frames,
camera_info in the image's frame, joint_states and imu from the accelerometer dumps, a reopen once the
recording ends; and a bad parameter at load is an ERROR on /diagnostics naming it."""
import os
import shutil
import signal
import subprocess
import tempfile
import threading
import time
import unittest

import numpy as np
import rosbag
import rospkg
import rospy
import rostest
from catkin.find_in_workspaces import find_in_workspaces
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from sensor_msgs.msg import CameraInfo, Image, Imu, JointState

GRAVITY = 9.80665
COUNTS_PER_G = 819.0


def wait_for(condition, timeout):
    end = time.time() + timeout
    while time.time() < end and not rospy.is_shutdown():
        if condition():
            return True
        time.sleep(0.05)
    return condition()


def depth_array(msg):
    return np.frombuffer(msg.data, dtype="<u2").reshape(msg.height, msg.width)


class FreenectDriver(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("check_freenect_driver")
        pkg = rospkg.RosPack().get_path("depth_polygon_nav")
        dpn = find_in_workspaces(["libexec"], "depth_polygon_nav", "dpn", first_matching_workspace_only=True)[0]
        cls.dir = tempfile.mkdtemp(prefix="dpn_fakenect_")
        cls.recording = os.path.join(cls.dir, "recording")
        bag = os.path.join(cls.dir, "still.bag")
        subprocess.check_call([dpn, "simulate", "--scene", pkg + "/config/scenes/thesis_room.yaml",
                               "--script", pkg + "/test/data/kinect_still.yaml", "--out", bag, "--seed", "2",
                               "--fakenect", cls.recording, "--quiet"])
        with rosbag.Bag(bag) as b:
            cls.simulated = [depth_array(m) for _, m, _ in b.read_messages(topics=["/camera/depth/image_raw"])]
        cls.lock = threading.Lock()
        cls.got = {"image": [], "info": [], "joints": [], "imu": [], "diag": []}
        topics = {"image": ("/camera/depth/image_raw", Image), "info": ("/camera/depth/camera_info", CameraInfo),
                  "joints": ("/camera/joint_states", JointState), "imu": ("/camera/imu", Imu),
                  "diag": ("/diagnostics", DiagnosticArray)}
        cls.subs = [rospy.Subscriber(t, c, cls.on_msg, callback_args=k, queue_size=200)
                    for k, (t, c) in topics.items()]

    @classmethod
    def tearDownClass(cls):
        for s in cls.subs:
            s.unregister()
        shutil.rmtree(cls.dir, ignore_errors=True)

    @classmethod
    def on_msg(cls, msg, key):
        with cls.lock:
            cls.got[key].append(msg)

    def launch(self, *args):
        proc = subprocess.Popen(["fakenect", self.recording, "roslaunch", "depth_polygon_nav", "kinect.launch"]
                                + list(args), start_new_session=True)
        self.addCleanup(self.stop, proc)
        return proc

    @staticmethod
    def stop(proc):
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGINT)
            try:
                proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait()

    def statuses(self, ns):
        """The driver's statuses under namespace ns (status names read "<ns>/driver: status")."""
        with self.lock:
            return [s for a in self.got["diag"] for s in a.status if s.hardware_id == "/%s/driver" % ns]

    def test_plays_the_recording(self):
        self.launch()
        self.assertTrue(wait_for(lambda: len(self.got["image"]) >= 10 and self.got["imu"] and self.got["joints"],
                                 60), "no depth, imu or joint_states from the driver: %s"
                        % {k: len(v) for k, v in self.got.items()})
        with self.lock:
            images, infos = list(self.got["image"]), list(self.got["info"])
            imu, joints = self.got["imu"][-1], self.got["joints"][-1]
        for img in images:
            self.assertEqual((img.encoding, img.width, img.height, img.step), ("16UC1", 640, 480, 1280))
            self.assertEqual(img.header.frame_id, "camera_depth_optical_frame")
        self.assertTrue(infos)
        self.assertEqual(infos[0].header.frame_id, images[0].header.frame_id)
        self.assertEqual((infos[0].width, infos[0].height), (640, 480))
        self.assertGreater(infos[0].K[0], 500.0)

        # Every received frame is one of the simulated ones, to within the disparity quantisation.
        for img in images[:10]:
            got = depth_array(img).astype(np.int32)
            best = min(self.simulated, key=lambda s: np.abs(s.astype(np.int32) - got).mean())
            want = best.astype(np.int32)
            self.assertGreater((want > 0).mean(), 0.3, "the simulated frame is mostly empty")
            self.assertGreaterEqual(((want > 0) == (got > 0)).mean(), 0.999, "returns differ")
            both = (want > 0) & (got > 0)
            diff = np.abs(want[both] - got[both])
            self.assertLessEqual(np.percentile(diff, 99.9), 2, "depth differs by more than the quantisation")
            self.assertLessEqual(diff.max(), 5)

        # The accelerometer dumps: a head tilted 10 deg down (the motor angle is positive up), gravity turned
        # from +y towards +z.
        tilt = np.radians(10.0)
        expect = np.array([0.0, round(COUNTS_PER_G * np.cos(tilt)), round(COUNTS_PER_G * np.sin(tilt))])
        expect *= GRAVITY / COUNTS_PER_G
        a = imu.linear_acceleration
        np.testing.assert_allclose([a.x, a.y, a.z], expect, atol=1e-6)
        self.assertEqual(imu.orientation_covariance[0], -1.0)
        self.assertEqual(imu.header.frame_id, "camera_link")
        self.assertEqual(joints.name, ["camera_tilt_joint"])
        self.assertAlmostEqual(joints.position[0], np.radians(-10.0), places=6)

        # The recording ends: the driver loses its "device", says so and keeps trying to reopen it.
        def reopening():
            for s in self.statuses("camera"):
                values = {kv.key: kv.value for kv in s.values}
                if values.get("connected") == "False" or "reopening" in values.get("device", ""):
                    return True
            return False
        self.assertTrue(wait_for(reopening, 30), "no reopen reported after the recording ended")

    def test_bad_parameter_at_load(self):
        proc = self.launch("ns:=bad_camera", "device_index:=-1")

        def error_named():
            return any(s.level == DiagnosticStatus.ERROR and "device_index" in s.message
                       for s in self.statuses("bad_camera"))
        self.assertTrue(wait_for(error_named, 60), "no ERROR naming device_index on /diagnostics")
        self.assertIsNone(proc.poll(), "the launch (and its manager) died")
        self.assertTrue(wait_for(lambda: len(self.statuses("bad_camera")) >= 2, 10), "diagnostics stopped")
        self.assertIsNone(proc.poll(), "the launch (and its manager) died")


if __name__ == "__main__":
    rostest.rosrun("depth_polygon_nav", "check_freenect_driver", FreenectDriver)
