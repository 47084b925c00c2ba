#!/usr/bin/env python3
"""Generates the laser_blind approach bag with `dpn simulate` (and its ground truth), plays it through
HeadTf + DepthToPoints + GridFusion, and checks the virtual scan: one per real scan with its stamp, frame and
beams; the obstacles only the Kinect sees (table top, low box) at the ground-truth range where the real scan
reports nothing or something farther; everything the laser sees kept; and the grids agreeing with it."""
import json
import math
import os
import shutil
import subprocess
import tempfile
import threading
import time
import unittest

import rospkg
import rospy
import rostest
import tf2_ros
from catkin.find_in_workspaces import find_in_workspaces
from nav_msgs.msg import OccupancyGrid
from sensor_msgs.msg import LaserScan

# Objects the laser plane (0.3 m) misses: their footprints reach into the band but not through 0.3 m.
LASER_BLIND = {"table", "low_box", "wall_shelf", "wall_cabinet", "bench"}


def ray_to_polygon(ox, oy, bearing, vertices):
    """Distance along the ray to the polygon's boundary, or inf."""
    dx, dy = math.cos(bearing), math.sin(bearing)
    best = math.inf
    n = len(vertices)
    for i in range(n):
        ax, ay = vertices[i]
        bx, by = vertices[(i + 1) % n]
        ex, ey = bx - ax, by - ay
        den = dx * ey - dy * ex
        if abs(den) < 1e-12:
            continue
        t = ((ax - ox) * ey - (ay - oy) * ex) / den
        u = ((ax - ox) * dy - (ay - oy) * dx) / den
        if t > 0 and 0 <= u <= 1:
            best = min(best, t)
    return best


def first_hit(ox, oy, bearing, polygons):
    """(range, name) of the nearest ground-truth footprint along the ray."""
    best = (math.inf, None)
    for p in polygons:
        t = ray_to_polygon(ox, oy, bearing, p["vertices"])
        if t < best[0]:
            best = (t, p["name"])
    return best


def cell_state(grid, x, y):
    i = int(math.floor((x - grid.info.origin.position.x) / grid.info.resolution))
    j = int(math.floor((y - grid.info.origin.position.y) / grid.info.resolution))
    return grid.data[j * grid.info.width + i]


class GridFusionBag(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("check_grid_fusion_bag")
        pkg = rospkg.RosPack().get_path("depth_polygon_nav")
        dpn = find_in_workspaces(["libexec"], "depth_polygon_nav", "dpn", first_matching_workspace_only=True)[0]
        cls.dir = tempfile.mkdtemp(prefix="dpn_fusion_bag_")
        cls.bag = os.path.join(cls.dir, "laser_blind.bag")
        truth_file = os.path.join(cls.dir, "laser_blind_truth.json")
        subprocess.check_call([dpn, "simulate", "--scene", pkg + "/config/scenes/laser_blind.yaml",
                               "--script", pkg + "/config/scripts/laser_blind_approach.yaml", "--out", cls.bag,
                               "--seed", "5", "--ground-truth", truth_file, "--quiet"])
        with open(truth_file) as f:
            cls.truth = json.load(f)["polygons"]
        cls.lock = threading.Lock()
        cls.scans, cls.virtual, cls.grids = {}, {}, {}
        cls.tf_buffer = tf2_ros.Buffer(cache_time=rospy.Duration(60))
        cls.tf_listener = tf2_ros.TransformListener(cls.tf_buffer)
        cls.subs = [rospy.Subscriber("/scan", LaserScan, cls.on_scan, callback_args=cls.scans, queue_size=200),
                    rospy.Subscriber("/virtual_scan", LaserScan, cls.on_scan, callback_args=cls.virtual,
                                     queue_size=200)]
        for name in ("fused_grid", "kinect_grid", "laser_grid"):
            cls.subs.append(rospy.Subscriber("/" + name, OccupancyGrid, cls.on_grid, callback_args=name,
                                             queue_size=5))
        cls.scan_pub = rospy.Publisher("/scan", LaserScan, queue_size=5)
        cls.injected = {}
        time.sleep(1.5)  # let the subscriptions connect before playback starts
        player = subprocess.Popen(["rosbag", "play", "--clock", "-q", cls.bag])
        time.sleep(4.0)
        cls.inject_bad_scans()
        player.wait()
        time.sleep(1.5)

    @classmethod
    def inject_bad_scans(cls):
        """During playback: a scan in a frame tf does not know (dropped) and one of NaNs in the laser frame
        (every reading skipped; the virtual scan still comes from the grid)."""
        with cls.lock:
            template = cls.scans[max(cls.scans)]
        for name, frame, value in (("unknown_frame", "no_such_frame", 2.0), ("all_nan", "laser", float("nan"))):
            msg = LaserScan()
            msg.header.frame_id = frame
            msg.header.stamp = rospy.Time.now() + rospy.Duration(0.013)  # between the bag's own scan stamps
            msg.angle_min, msg.angle_max = template.angle_min, template.angle_max
            msg.angle_increment = template.angle_increment
            msg.range_min, msg.range_max = template.range_min, template.range_max
            msg.ranges = [value] * len(template.ranges)
            cls.injected[name] = msg.header.stamp.to_nsec()
            cls.scan_pub.publish(msg)
            time.sleep(0.3)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, ignore_errors=True)

    @classmethod
    def on_scan(cls, msg, store):
        with cls.lock:
            store[msg.header.stamp.to_nsec()] = msg

    @classmethod
    def on_grid(cls, msg, name):
        with cls.lock:
            cls.grids[name] = msg

    def laser_pose(self, stamp):
        t = self.tf_buffer.lookup_transform("odom", "laser", stamp, rospy.Duration(1.0))
        q = t.transform.rotation
        yaw = math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))
        return t.transform.translation.x, t.transform.translation.y, yaw

    def last_pair(self):
        stamp = max(s for s in self.virtual if s in self.scans)
        return self.scans[stamp], self.virtual[stamp]

    def test_1_one_virtual_scan_per_scan(self):
        self.assertGreater(len(self.scans), 80)  # 10 s at 10 Hz
        self.assertGreaterEqual(len(self.virtual), 0.9 * len(self.scans))
        # The scan without a transform was dropped; the NaN scan was answered; later scans still were.
        self.assertNotIn(self.injected["unknown_frame"], self.virtual)
        self.assertIn(self.injected["all_nan"], self.virtual)
        self.assertGreater(len([s for s in self.virtual if s > self.injected["all_nan"]]), 20)
        for stamp, v in self.virtual.items():
            self.assertIn(stamp, self.scans)  # stamped like the scan it was computed for
            real = self.scans[stamp]
            self.assertEqual(v.header.frame_id, real.header.frame_id)
            self.assertEqual(len(v.ranges), len(real.ranges))
            self.assertAlmostEqual(v.angle_min, real.angle_min, places=6)
            self.assertAlmostEqual(v.angle_increment, real.angle_increment, places=6)

    def test_2_table_ahead_where_the_laser_sees_the_end_wall(self):
        real, virt = self.last_pair()
        x, y, yaw = self.laser_pose(real.header.stamp)
        i = int(round(-real.angle_min / real.angle_increment))  # the beam straight ahead
        gt, name = first_hit(x, y, yaw + real.angle_min + i * real.angle_increment, self.truth)
        print("straight ahead from x=%.3f: ground truth %.3f m (%s), real scan %.3f m, virtual scan %.3f m"
              % (x, gt, name, real.ranges[i], virt.ranges[i]))
        self.assertEqual(name, "table")
        self.assertAlmostEqual(gt, 2.0 - x, delta=1e-6)
        self.assertGreater(real.ranges[i], 4.0)  # under the table top to the end wall at x = 6
        self.assertAlmostEqual(virt.ranges[i], gt, delta=0.08)

    def test_3_kinect_only_obstacles_at_ground_truth_range(self):
        real, virt = self.last_pair()
        x, y, yaw = self.laser_pose(real.header.stamp)
        blind, matched, objects = 0, 0, set()
        for i in range(len(real.ranges)):
            gt, name = first_hit(x, y, yaw + real.angle_min + i * real.angle_increment, self.truth)
            if name not in LASER_BLIND or gt > 2.5:
                continue  # farther than the Kinect's reliable range from where it looked
            if real.ranges[i] < gt + 0.2:
                continue  # the laser sees a leg of it
            blind += 1
            if abs(virt.ranges[i] - gt) < 0.1:
                matched += 1
                objects.add(name)
        print("beams on laser-blind obstacles within 2.5 m: %d, virtual scan within 0.10 m of the ground truth: %d"
              " (%s)" % (blind, matched, ", ".join(sorted(objects))))
        self.assertGreater(blind, 40)
        self.assertGreater(matched, 0.85 * blind)
        self.assertEqual(objects, {"table", "low_box"})

    def test_4_laser_obstacles_kept(self):
        # Where the laser has a return, the virtual scan reports it or something nearer, never much farther.
        checked, farther = 0, 0
        for stamp, virt in self.virtual.items():
            real = self.scans[stamp]
            if stamp in self.injected.values():
                continue
            for r, v in zip(real.ranges, virt.ranges):
                if math.isfinite(r) and r < 4.5:  # inside the 10 m window around the robot
                    checked += 1
                    farther += v > r + 0.08
        print("real returns within 4.5 m: %d, virtual farther by > 0.08 m: %d" % (checked, farther))
        self.assertGreater(checked, 1000)
        self.assertLess(farther, 0.01 * checked)

    def test_5_grids(self):
        for name in ("fused_grid", "kinect_grid", "laser_grid"):
            self.assertIn(name, self.grids)
            g = self.grids[name]
            self.assertEqual(g.header.frame_id, "odom")
            self.assertAlmostEqual(g.info.resolution, 0.05, places=6)
            self.assertEqual((g.info.width, g.info.height), (200, 200))
        fused, kinect, laser = self.grids["fused_grid"], self.grids["kinect_grid"], self.grids["laser_grid"]
        # The table top's front edge: Kinect occupied, the laser passes under it, the fused grid has it.
        table = [(2.02, y) for y in (-0.05, 0.1, 0.25, 0.4)]  # between the legs
        self.assertGreaterEqual(sum(cell_state(kinect, *p) == 100 for p in table), 3)
        self.assertEqual(sum(cell_state(laser, *p) == 100 for p in table), 0)
        self.assertGreaterEqual(sum(cell_state(fused, *p) == 100 for p in table), 3)
        # A wall only the laser sees this far: fused occupied (Kinect free or unknown does not clear it).
        wall = [(1.5, y) for y in (1.87, 1.92, 1.97, 2.02)]
        self.assertGreaterEqual(sum(cell_state(laser, *p) == 100 for p in wall), 1)
        self.assertTrue(all(cell_state(fused, *p) == 100 for p in wall if cell_state(laser, *p) == 100))
        # Free floor before the table in both.
        self.assertEqual(cell_state(fused, 1.5, 0.2), 0)


if __name__ == "__main__":
    rostest.rosrun("depth_polygon_nav", "grid_fusion_bag", GridFusionBag)
