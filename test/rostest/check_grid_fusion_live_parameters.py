#!/usr/bin/env python3
"""GridFusion with live parameters: a fixed laser sees a wall 1 m ahead, so the virtual scan reports it at
1 m. A live virtual_scan_range_max of 0.5 m shortens the virtual scan (no return within it), 0 gives the
laser's range back; a live laser_p_hit of 0.3 is refused (the server keeps 0.7, the virtual scan keeps
coming); nodelets loaded with a bad value report ERROR naming it on /diagnostics and publish no virtual
scan, while the manager and the good nodelet keep running."""
import math
import os
import sys
import threading
import unittest

import dynamic_reconfigure.client
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticStatus
from nav_msgs.msg import OccupancyGrid
from sensor_msgs.msg import LaserScan

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from live_parameter_checks import DiagnosticsWatch, wait_for  # noqa: E402

WALL = 1.0
LASER_RANGE = 5.0


class GridFusionLiveParameters(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("check_grid_fusion_live_parameters")
        cls.lock = threading.Lock()
        cls.virtual = []
        cls.bad_virtual = []
        cls.diagnostics = DiagnosticsWatch()
        cls.virtual_sub = rospy.Subscriber("/virtual_scan", LaserScan, cls.on_virtual)
        cls.bad_subs = [rospy.Subscriber(t, LaserScan, cls.on_bad_virtual)
                        for t in ("/bad/virtual_scan", "/bad/virtual_scan_model")]
        cls.scan_pub = rospy.Publisher("/scan", LaserScan, queue_size=5)
        cls.timer = rospy.Timer(rospy.Duration(0.1), cls.send_scan)
        cls.client = dynamic_reconfigure.client.Client("/grid_fusion", timeout=30)

    @classmethod
    def send_scan(cls, _):
        scan = LaserScan()
        scan.header.frame_id = "laser"
        scan.header.stamp = rospy.Time.now()
        scan.angle_min, scan.angle_max, scan.angle_increment = -0.5, 0.5, 0.05
        scan.range_min, scan.range_max = 0.05, LASER_RANGE
        scan.scan_time = 0.1
        # A wall across the laser's view, WALL ahead along x.
        n = int(round((scan.angle_max - scan.angle_min) / scan.angle_increment)) + 1
        scan.ranges = [WALL / math.cos(scan.angle_min + i * scan.angle_increment) for i in range(n)]
        cls.scan_pub.publish(scan)

    @classmethod
    def on_virtual(cls, msg):
        with cls.lock:
            cls.virtual.append(msg)

    @classmethod
    def on_bad_virtual(cls, msg):
        with cls.lock:
            cls.bad_virtual.append(msg)

    def latest(self):
        with self.lock:
            return self.virtual[-1] if self.virtual else None

    def sees_wall(self, range_max):
        """The latest virtual scan has `range_max` and its middle beam on the wall."""
        s = self.latest()
        return (s is not None and abs(s.range_max - range_max) < 1e-6 and
                abs(s.ranges[len(s.ranges) // 2] - WALL) < 0.1)

    def test_1_live_virtual_range_changes_the_virtual_scan(self):
        self.assertTrue(wait_for(lambda: self.sees_wall(LASER_RANGE), 15.0),
                        "no virtual scan with the wall at %.1f m: %s" % (WALL, self.latest()))
        applied = self.client.update_configuration({"virtual_scan_range_max": 0.5})
        self.assertAlmostEqual(applied["virtual_scan_range_max"], 0.5)

        def short():
            s = self.latest()
            return s is not None and abs(s.range_max - 0.5) < 1e-6 and all(math.isinf(r) for r in s.ranges)
        self.assertTrue(wait_for(short, 5.0), "virtual scan not cut at 0.5 m: %s" % self.latest())
        self.client.update_configuration({"virtual_scan_range_max": 0.0})  # 0: the laser's range again
        self.assertTrue(wait_for(lambda: self.sees_wall(LASER_RANGE), 5.0))

    def test_2_invalid_change_is_refused_and_the_old_value_kept(self):
        before = self.client.get_configuration(timeout=5)
        self.assertAlmostEqual(before["laser_p_hit"], 0.7)
        reply = self.client.update_configuration({"laser_p_hit": 0.3})
        self.assertAlmostEqual(reply["laser_p_hit"], 0.7)
        self.assertTrue(wait_for(lambda: abs(self.client.get_configuration(timeout=5)["laser_p_hit"] - 0.7) < 1e-9,
                                 5.0))
        with self.lock:
            n = len(self.virtual)
        self.assertTrue(wait_for(lambda: len(self.virtual) >= n + 5, 5.0), "virtual scans stopped")
        self.assertTrue(self.sees_wall(LASER_RANGE))

    def check_load_error(self, name, parameter):
        status = self.diagnostics.wait_error(name)
        self.assertIsNotNone(status, "no ERROR for %s on /diagnostics: %s" % (name, self.diagnostics.status(name)))
        self.assertIn(parameter, status.message)

    def test_3_bad_value_at_load_is_an_error_naming_it(self):
        self.check_load_error("/bad/grid_fusion", "resolution")
        self.check_load_error("/bad/grid_fusion_model", "laser/p_hit")
        published = [t for t, _ in rospy.get_published_topics()]
        self.assertNotIn("/bad/virtual_scan", published)
        self.assertNotIn("/bad/virtual_scan_model", published)
        with self.lock:
            self.assertEqual(self.bad_virtual, [])
        rospy.wait_for_service("/manager/list", timeout=5.0)
        # The good nodelet reports its own values.
        self.assertTrue(wait_for(lambda: float(self.diagnostics.values("/grid_fusion").get(
            "virtual scan rate (Hz)", "0")) > 5.0, 10.0), self.diagnostics.values("/grid_fusion"))
        self.assertNotEqual(self.diagnostics.status("/grid_fusion").level, DiagnosticStatus.ERROR)

    def test_4_grids_published_once_subscribed(self):
        grids = []
        sub = rospy.Subscriber("/fused_grid", OccupancyGrid, grids.append)
        try:
            self.assertTrue(wait_for(lambda: len(grids) > 0, 10.0), "no fused_grid while subscribed")
            self.assertEqual(grids[0].header.frame_id, "odom")
        finally:
            sub.unregister()


if __name__ == "__main__":
    rostest.rosrun("depth_polygon_nav", "grid_fusion_live_parameters", GridFusionLiveParameters)
