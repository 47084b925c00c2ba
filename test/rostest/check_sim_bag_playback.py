#!/usr/bin/env python3
"""Generates the thesis_room sweep bag with `dpn simulate`, reads it back with the rosbag API, plays it with
`rosbag play --clock` and checks what arrives: every topic, its rate in bag time, frames and encodings, the
depth images themselves, the head tf chain at depth stamps, and DepthToPoints' obstacle points lying on the
simulator's ground-truth footprints. The bag's odometry drifts (dpn simulate --odom-drift): the points come
out in odom, and only with the bag's map -> odom do they lie on the footprints (which are in map).

Every depth frame is accounted for: delivered as a cloud, or dropped by DepthToPoints with the reason its
/diagnostics give for that stamp, or lost on the way; none may be lost to a queue. The callbacks only store
what arrives (a callback that works holds up its topic's socket, and the publisher's queue then drops clouds);
everything is read after playback, once DepthToPoints has reported every frame."""
import json
import os
import shutil
import subprocess
import tempfile
import threading
import time
import unittest

import math

import numpy as np
import rosbag
import rospkg
import rospy
import rostest
import tf2_ros
from catkin.find_in_workspaces import find_in_workspaces
from diagnostic_msgs.msg import DiagnosticArray
from rosgraph_msgs.msg import Clock
from sensor_msgs import point_cloud2
from sensor_msgs.msg import CameraInfo, Image, JointState, LaserScan, PointCloud2
from tf2_msgs.msg import TFMessage

SETTLE_TIMEOUT = 30.0  # s (wall) after playback for DepthToPoints to report every frame and its clouds to arrive
TOPICS = {"/tf": TFMessage, "/joint_states": JointState, "/scan": LaserScan,
          "/camera/depth/image_raw": Image, "/camera/depth/camera_info": CameraInfo}


def inside_or_near(p, polys, tol):
    x, y = p
    for v in polys:
        n = len(v)
        inside = False
        best = 1e9
        for i in range(n):
            ax, ay = v[i]
            bx, by = v[i - 1]
            if (ay > y) != (by > y) and x < (bx - ax) * (y - ay) / (by - ay) + ax:
                inside = not inside
            dx, dy = bx - ax, by - ay
            u = max(0.0, min(1.0, ((x - ax) * dx + (y - ay) * dy) / (dx * dx + dy * dy)))
            best = min(best, np.hypot(ax + u * dx - x, ay + u * dy - y))
        if inside or best < tol:
            return True
    return False


class SimBagPlayback(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("check_sim_bag_playback")
        pkg = rospkg.RosPack().get_path("depth_polygon_nav")
        dpn = find_in_workspaces(["libexec"], "depth_polygon_nav", "dpn", first_matching_workspace_only=True)[0]
        cls.dir = tempfile.mkdtemp(prefix="dpn_sim_bag_")
        cls.bag = os.path.join(cls.dir, "thesis_sweep.bag")
        cls.truth_file = os.path.join(cls.dir, "thesis_room_truth.json")
        subprocess.check_call([dpn, "simulate", "--scene", pkg + "/config/scenes/thesis_room.yaml",
                               "--script", pkg + "/config/scripts/thesis_sweep.yaml", "--out", cls.bag,
                               "--seed", "3", "--ground-truth", cls.truth_file, "--odom-drift", "0.05,0.08", "--quiet"])
        cls.lock = threading.Lock()
        cls.got = {t: [] for t in TOPICS}
        cls.clock = []
        cls.static = []
        cls.cloud_msgs = []
        cls.depth_status = None  # the last /diagnostics values of DepthToPoints
        cls.tf_buffer = tf2_ros.Buffer(cache_time=rospy.Duration(60))
        cls.tf_listener = tf2_ros.TransformListener(cls.tf_buffer)
        cls.subs = [rospy.Subscriber(t, c, cls.on_msg, callback_args=t, queue_size=1000) for t, c in TOPICS.items()]
        cls.subs.append(rospy.Subscriber("/clock", Clock, lambda m: cls.clock.append(m.clock.to_sec()),
                                         queue_size=1000))
        cls.subs.append(rospy.Subscriber("/tf_static", TFMessage, lambda m: cls.static.extend(m.transforms)))
        cls.subs.append(rospy.Subscriber("/obstacle_points", PointCloud2, cls.on_cloud, queue_size=100))
        cls.subs.append(rospy.Subscriber("/diagnostics", DiagnosticArray, cls.on_diagnostics, queue_size=10))
        cls.clock_pub = rospy.Publisher("/clock", Clock, queue_size=10)
        time.sleep(1.0)  # let the subscriptions connect before playback starts
        # -d: after advertising each topic, time for every subscriber to connect (0.2 s by default: on a busy
        # machine the first joint states were missed).
        subprocess.check_call(["rosbag", "play", "--clock", "-q", "-r", "2", "-d", "1", cls.bag])
        cls.settle()
        cls.camera_heights = [z for z in map(cls.camera_height, cls.got["/camera/depth/image_raw"]) if z is not None]
        cls.clouds = [c for c in map(cls.place, cls.cloud_msgs) if c is not None]
        cls.report = cls.account()
        print("\n".join(cls.report))

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, ignore_errors=True)

    @classmethod
    def on_msg(cls, msg, topic):
        if topic == "/tf" and msg.transforms[-1].child_frame_id != "base_footprint":
            return  # the head chain from HeadTf shares /tf; only the localization pose is the bag's
        stamp = msg.transforms[0].header.stamp if topic == "/tf" else msg.header.stamp
        with cls.lock:
            cls.got[topic].append((stamp.to_sec(), msg))

    @classmethod
    def on_cloud(cls, msg):
        with cls.lock:
            cls.cloud_msgs.append(msg)

    @classmethod
    def on_diagnostics(cls, msg):
        for s in msg.status:
            if s.name.split(":")[0].strip("/") == "depth_to_points":
                with cls.lock:
                    cls.depth_status = {kv.key: kv.value for kv in s.values}

    @classmethod
    def settle(cls):
        """After playback: runs the clock on (the nodelets' timers and diagnostics run on ROS time, which stopped
        with the bag) until DepthToPoints has reported every depth frame and each cloud it published arrived."""
        now = max(cls.clock)
        deadline = time.time() + SETTLE_TIMEOUT
        while time.time() < deadline:
            now += 0.01
            cls.clock_pub.publish(Clock(clock=rospy.Time.from_sec(now)))
            time.sleep(0.01)
            with cls.lock:
                s, frames, clouds = cls.depth_status, len(cls.got["/camera/depth/image_raw"]), len(cls.cloud_msgs)
            if s is None or int(s["received"]) < frames or int(s["frames waiting for tf"]) > 0:
                continue
            done = int(s["processed"]) + int(s["dropped for tf"]) + int(s["dropped for bad input"])
            if done >= int(s["received"]) and clouds >= int(s["processed"]):
                break

    @classmethod
    def camera_height(cls, stamped):
        msg = stamped[1]
        try:
            return cls.tf_buffer.lookup_transform("map", msg.header.frame_id, msg.header.stamp).transform.translation.z
        except tf2_ros.TransformException:
            return None

    @classmethod
    def place(cls, msg):
        """(header, points in odom, the same points in map), or None without map -> odom at the stamp."""
        try:
            t = cls.tf_buffer.lookup_transform("map", msg.header.frame_id, msg.header.stamp)
        except tf2_ros.TransformException:
            return None
        pts = [(p[0], p[1]) for p in point_cloud2.read_points(msg, field_names=("x", "y"), skip_nans=True)]
        q = t.transform.rotation
        yaw = math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))
        c, s, tx, ty = math.cos(yaw), math.sin(yaw), t.transform.translation.x, t.transform.translation.y
        return msg.header, pts, [(tx + c * x - s * y, ty + s * x + c * y) for x, y in pts]

    @classmethod
    def account(cls):
        """One line per depth frame that did not come back as a cloud, saying where it went."""
        s = cls.depth_status or {}
        dropped = {}
        for entry in filter(None, s.get("dropped stamps", "").split("; ")):
            stamp, _, why = entry.partition(" ")
            dropped[stamp] = why
        delivered = {"%.3f" % m.header.stamp.to_sec() for m in cls.cloud_msgs}
        placed = {"%.3f" % h.stamp.to_sec() for h, _, _ in cls.clouds}
        depth = ["%.3f" % st for st, _ in cls.got["/camera/depth/image_raw"]]
        lines = ["depth frames %d; DepthToPoints received %s, projected %s, dropped for tf %s (of them for a full "
                 "queue %s); clouds delivered %d, placed in map %d"
                 % (len(depth), s.get("received"), s.get("processed"), s.get("dropped for tf"),
                    s.get("dropped for a full queue"), len(delivered), len(placed))]
        for stamp in depth:
            if stamp in placed:
                continue
            why = ("delivered, but map -> odom unknown at its stamp" if stamp in delivered else
                   "dropped by DepthToPoints " + dropped[stamp] if stamp in dropped else
                   "lost on the way (no cloud, no drop reported)")
            lines.append("  frame %s: %s" % (stamp, why))
        return lines

    def test_1_bag_reads_back(self):
        counts = {}
        with rosbag.Bag(self.bag) as b:
            for topic, msg, t in b.read_messages():
                counts[topic] = counts.get(topic, 0) + 1
        self.assertEqual(counts["/camera/depth/image_raw"], 6 + 5 * 11)  # sweep snapshots + 11 s at 5 Hz
        self.assertEqual(counts["/tf_static"], 1)
        for topic in TOPICS:
            self.assertGreater(counts[topic], 0, topic)
        self.assertLess(os.path.getsize(self.bag), 40e6)

    def test_2_every_topic_arrives_at_its_rate(self):
        with rosbag.Bag(self.bag) as b:
            expected = {t: b.get_message_count(t) for t in TOPICS}
        for topic, hz in [("/tf", 20), ("/joint_states", 30), ("/scan", 10)]:
            stamps = [s for s, _ in self.got[topic]]
            self.assertGreaterEqual(len(stamps), 0.98 * expected[topic], topic)
            rate = (len(stamps) - 1) / (stamps[-1] - stamps[0])
            self.assertAlmostEqual(rate, hz, delta=0.05 * hz, msg=topic)
        depth = [s for s, _ in self.got["/camera/depth/image_raw"]]
        self.assertGreaterEqual(len(depth), 0.95 * expected["/camera/depth/image_raw"])
        driving = [s for s in depth if s > 10.0 + 6.5]
        self.assertAlmostEqual((len(driving) - 1) / (driving[-1] - driving[0]), 5.0, delta=0.3)
        self.assertGreater(len(self.clock), 10)
        self.assertGreaterEqual(max(self.clock), depth[-1])
        laser = [t for t in self.static if t.child_frame_id == "laser"]
        self.assertEqual(len(laser), 1)
        self.assertEqual(laser[0].header.frame_id, "base_link")
        # The sensor stamps lie between localization poses.
        poses = [s for s, _ in self.got["/tf"]]
        self.assertLess(min(poses), min(depth))
        self.assertGreater(max(poses), max(depth))

    def test_3_depth_images(self):
        _, first = self.got["/camera/depth/image_raw"][0]
        self.assertEqual(first.encoding, "16UC1")
        self.assertEqual(first.header.frame_id, "camera_depth_optical_frame")
        d = np.frombuffer(first.data, dtype="<u2").reshape(first.height, first.width)
        valid = d[d > 0]
        self.assertGreater(valid.size, d.size * 0.9)
        self.assertGreaterEqual(valid.min(), 500)
        self.assertLessEqual(valid.max(), 6000)
        # Frame 1 looks at the left wall (pan 90, 33 deg down from 1.44 m): the optical axis meets the floor
        # 2.2 m out, just before the wall face at 2.3 m, so the centre reads about 2.2 / cos(33 deg) = 2.65 m.
        centre = float(np.median(d[230:250, 310:330])) / 1000.0
        self.assertAlmostEqual(centre, 2.65, delta=0.1)
        info = self.got["/camera/depth/camera_info"][0][1]
        self.assertEqual((info.width, info.height), (640, 480))

    def test_4_head_tf_at_depth_stamps(self):
        self.assertGreaterEqual(len(self.camera_heights), 0.9 * len(self.got["/camera/depth/image_raw"]))
        for z in self.camera_heights:
            self.assertAlmostEqual(z, 1.44, delta=0.06)

    def test_5_points_lie_on_ground_truth(self):
        with open(self.truth_file) as f:
            truth = json.load(f)
        polys = [p["vertices"] for p in truth["polygons"]]
        self.assertGreater(len(self.clouds), 0.8 * len(self.got["/camera/depth/image_raw"]))
        self.assertTrue(all(h.frame_id == "odom" for h, _, _ in self.clouds))
        # thesis_room does not move: the ground truth at t = 0 holds for the sweep and the drive after it.

        def share_near(points, tol):
            sample = points[:: max(1, len(points) // 3000)]
            return sum(inside_or_near(p, polys, tol) for p in sample) / len(sample)
        sweep = [p for h, _, m in self.clouds if h.stamp.to_sec() < 10.0 + 6.0 for p in m]
        self.assertGreater(len(sweep), 5000)
        near, on = share_near(sweep, 0.1), share_near(sweep, 0.03)
        print("obstacle points of the sweep: %d; within 0.10 m of a footprint %.4f, within 0.03 m %.4f"
              % (len(sweep), near, on))
        self.assertGreater(near, 0.95)
        # While driving the odometry drifts: in odom the points miss the footprints, in map they do not.
        late = [(c, m) for h, c, m in self.clouds if h.stamp.to_sec() > 10.0 + 14.0]
        self.assertGreater(len(late), 3)
        in_odom = [p for c, _ in late for p in c]
        in_map = [p for _, m in late for p in m]
        odom_near, map_near = share_near(in_odom, 0.1), share_near(in_map, 0.1)
        print("last frames of the drive: within 0.10 m in odom %.4f, in map %.4f" % (odom_near, map_near))
        self.assertGreater(map_near, 0.95)
        self.assertLess(odom_near, map_near - 0.1)

    def test_6_no_frame_lost_to_a_queue(self):
        s = self.depth_status
        self.assertIsNotNone(s, "no /diagnostics status from depth_to_points")
        report = "\n".join(self.report)
        # Each queue on the way is deep enough for a pipeline that keeps up on average: the subscriber's and
        # the image/camera_info sync's (every frame arrives), the tf wait queue's, the publisher's.
        self.assertEqual(int(s["received"]), len(self.got["/camera/depth/image_raw"]), report)
        self.assertEqual(int(s["dropped for a full queue"]), 0, report)
        self.assertGreaterEqual(len(self.cloud_msgs), int(s["processed"]), report)
        self.assertEqual(int(s["frames waiting for tf"]), 0, report)


if __name__ == "__main__":
    rostest.rosrun("depth_polygon_nav", "sim_bag_playback", SimBagPlayback)
