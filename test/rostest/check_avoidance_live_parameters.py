#!/usr/bin/env python3
"""Avoidance with live parameters: a straight path ahead of a robot that tf holds still, so cmd_vel settles
at ~max_linear. A live max_linear lowers it; a live max_linear_accel of 0 is refused (the server keeps the
old value, cmd_vel keeps coming); a nodelet loaded with a bad value reports ERROR naming it on /diagnostics
and publishes no cmd_vel, while the manager and the good nodelet keep running."""
import os
import sys
import threading
import unittest

import dynamic_reconfigure.client
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import Point, Twist

from depth_polygon_nav.msg import LineArcPath, LineArcPiece

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from live_parameter_checks import DiagnosticsWatch, wait_for  # noqa: E402


class AvoidanceLiveParameters(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("check_avoidance_live_parameters")
        cls.lock = threading.Lock()
        cls.commands = []
        cls.bad_commands = []
        cls.cmd_sub = rospy.Subscriber("/cmd_vel", Twist, cls.on_cmd)
        cls.bad_sub = rospy.Subscriber("/bad/cmd_vel", Twist, cls.on_bad_cmd)
        cls.diagnostics = DiagnosticsWatch()
        cls.path_pub = rospy.Publisher("/plan_segments", LineArcPath, queue_size=1, latch=True)
        path = LineArcPath()
        path.header.frame_id = "odom"
        path.header.stamp = rospy.Time.now()
        path.pieces.append(LineArcPiece(type=LineArcPiece.LINE, from_=Point(0, 0, 0), to=Point(10, 0, 0)))
        path.length = 10.0
        cls.path_pub.publish(path)
        cls.client = dynamic_reconfigure.client.Client("/avoidance", timeout=30)

    @classmethod
    def on_cmd(cls, msg):
        with cls.lock:
            cls.commands.append(msg.linear.x)

    @classmethod
    def on_bad_cmd(cls, msg):
        with cls.lock:
            cls.bad_commands.append(msg.linear.x)

    def settles_at(self, speed, timeout=10.0, n=10):
        """True once the last n commands are all `speed`."""
        def settled():
            with self.lock:
                last = self.commands[-n:]
            return len(last) == n and all(abs(v - speed) < 1e-6 for v in last)
        return wait_for(settled, timeout)

    def test_1_live_max_linear_lowers_the_speed(self):
        self.assertTrue(self.settles_at(0.4), "cmd_vel never settled at max_linear 0.4: %s" % self.commands[-5:])
        applied = self.client.update_configuration({"max_linear": 0.2})
        self.assertAlmostEqual(applied["max_linear"], 0.2)
        self.assertTrue(self.settles_at(0.2), "cmd_vel did not follow max_linear 0.2: %s" % self.commands[-5:])

    def test_2_invalid_change_is_refused_and_the_old_value_kept(self):
        before = self.client.get_configuration(timeout=5)
        self.assertGreater(before["max_linear_accel"], 0.0)
        reply = self.client.update_configuration({"max_linear_accel": 0.0, "max_linear": 0.3})
        self.assertEqual(reply["max_linear_accel"], before["max_linear_accel"])
        self.assertEqual(reply["max_linear"], before["max_linear"])  # the whole change is refused
        self.assertTrue(wait_for(lambda: self.client.get_configuration(timeout=5)["max_linear_accel"] ==
                                 before["max_linear_accel"], 5.0))
        with self.lock:
            n = len(self.commands)
        # The stage keeps driving at the old speed.
        self.assertTrue(wait_for(lambda: len(self.commands) >= n + 10, 5.0), "cmd_vel stopped")
        self.assertTrue(self.settles_at(before["max_linear"]))

    def check_load_error(self, name, parameter):
        status = self.diagnostics.wait_error(name)
        self.assertIsNotNone(status, "no ERROR for %s on /diagnostics: %s" % (name, self.diagnostics.status(name)))
        self.assertIn(parameter, status.message)
        self.assertIn(parameter, self.diagnostics.values(name).get("parameter error", ""))

    def test_3_bad_value_at_load_is_an_error_naming_it(self):
        self.check_load_error("/bad/avoidance", "max_linear")
        self.check_load_error("/bad/avoidance_clamped", "clear_time")
        # Nothing advertised by the refused nodelets; the manager and the good nodelet keep running.
        published = [t for t, _ in rospy.get_published_topics()]
        self.assertNotIn("/bad/cmd_vel", published)
        self.assertNotIn("/bad/cmd_vel_clamped", published)
        with self.lock:
            self.assertEqual(self.bad_commands, [])
        rospy.wait_for_service("/manager/list", timeout=5.0)
        with self.lock:
            n = len(self.commands)
        self.assertTrue(wait_for(lambda: len(self.commands) >= n + 5, 5.0), "the good nodelet stopped")
        self.assertEqual(self.diagnostics.status("/avoidance").level != DiagnosticStatus.ERROR, True)
        self.assertEqual(self.diagnostics.values("/avoidance").get("avoidance state"), "following")


if __name__ == "__main__":
    rostest.rosrun("depth_polygon_nav", "avoidance_live_parameters", AvoidanceLiveParameters)
