#!/usr/bin/env python3
"""Runs launch/pipeline.launch with each head_tf x description combination (roslaunch as a subprocess against
the rostest master, one at a time), feeds it joint states and an odom -> base_footprint pose, and checks the
frame tree on /tf and /tf_static: one parent and one publisher per child frame, and the camera chain."""
import collections
import math
import os
import signal
import subprocess
import tempfile
import time
import unittest

import rosgraph
import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import TransformStamped
from sensor_msgs.msg import JointState
from tf2_msgs.msg import TFMessage

FOOTPRINT, OPTICAL = "base_footprint", "camera_depth_optical_frame"
HEAD_FRAMES = ("base_link", "ptu_base", "ptu_pan_link", "ptu_tilt_link", "ptu_link", "camera_link",
               "camera_depth_frame", OPTICAL)


class FrameTree:
    """Parents and publishers of each child frame seen on /tf and /tf_static."""

    def __init__(self):
        self.parents = collections.defaultdict(set)
        self.publishers = collections.defaultdict(set)
        self.subs = [rospy.Subscriber(topic, TFMessage, self.on_tf, queue_size=100) for topic in ("/tf", "/tf_static")]

    def on_tf(self, msg):
        caller = msg._connection_header.get("callerid", "?")
        for t in msg.transforms:
            self.parents[t.child_frame_id].add(t.header.frame_id)
            self.publishers[t.child_frame_id].add(caller)

    def close(self):
        for s in self.subs:
            s.unregister()


class Launch:
    """pipeline.launch as a subprocess, light (no planner, fusion, aggregator); killed on exit."""

    def __init__(self, head_tf, description):
        self.log = tempfile.TemporaryFile()
        args = ["roslaunch", "--disable-title", "depth_polygon_nav", "pipeline.launch",
                "head_tf:=" + head_tf, "description:=" + description,
                "planner:=false", "fusion:=false", "diagnostics:=false"]
        self.proc = subprocess.Popen(args, stdout=self.log, stderr=subprocess.STDOUT, start_new_session=True)

    def output(self):
        self.log.seek(0)
        return self.log.read().decode(errors="replace")[-3000:]

    def stop(self):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
            try:
                self.proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(self.proc.pid, signal.SIGKILL)
                self.proc.wait()


def nodes_up(names):
    try:
        state = rosgraph.Master("/check_head_frames").getSystemState()
    except Exception:  # master busy: try again
        return False
    known = {n for _, nodes in state[0] + state[1] + state[2] for n in nodes}
    return all(n in known for n in names)


class HeadFramesTest(unittest.TestCase):
    def setUp(self):
        self.joints = rospy.Publisher("/joint_states", JointState, queue_size=5)
        self.odom = tf2_ros.TransformBroadcaster()

    def feed(self):
        stamp = rospy.Time.now()
        js = JointState()
        js.header.stamp = stamp
        js.name, js.position = ["ptu_pan", "ptu_tilt"], [0.3, math.radians(45)]
        self.joints.publish(js)
        t = TransformStamped()
        t.header.stamp, t.header.frame_id, t.child_frame_id = stamp, "odom", FOOTPRINT
        t.transform.translation.x, t.transform.rotation.w = 1.0, 1.0
        self.odom.sendTransform(t)

    def wait_for(self, condition, timeout):
        deadline = time.monotonic() + timeout
        while not rospy.is_shutdown() and time.monotonic() < deadline:
            self.feed()
            if condition():
                return True
            rospy.sleep(0.05)
        return condition()

    def run_combination(self, head_tf, description):
        """The frame tree of one combination; returns (tree, resolves, head publisher names)."""
        launch = Launch(head_tf, description)
        tree = FrameTree()
        buffer = tf2_ros.Buffer()
        listener = tf2_ros.TransformListener(buffer)
        try:
            expected = ["/dpn_manager", "/depth_to_points"]
            if head_tf == "true" and description == "false":
                expected.append("/head_tf")
            if description == "true":
                expected.append("/robot_state_publisher")
            self.assertTrue(self.wait_for(lambda: nodes_up(expected), 30),
                            "pipeline head_tf:=%s description:=%s did not start:\n%s"
                            % (head_tf, description, launch.output()))
            resolves = self.wait_for(lambda: buffer.can_transform(FOOTPRINT, OPTICAL, rospy.Time(0)), 8)
            self.wait_for(lambda: False, 1.5)  # a few more joint states and tf messages
            return tree, resolves, launch.output()
        finally:
            listener.unregister()
            tree.close()
            launch.stop()

    def check_single_parents(self, tree, what):
        for child, parents in tree.parents.items():
            self.assertEqual(len(parents), 1, "%s: %s has parents %s" % (what, child, sorted(parents)))
            self.assertEqual(len(tree.publishers[child]), 1,
                             "%s: %s is published by %s" % (what, child, sorted(tree.publishers[child])))

    def check_complete(self, head_tf, description, publisher):
        what = "head_tf:=%s description:=%s" % (head_tf, description)
        tree, resolves, log = self.run_combination(head_tf, description)
        self.check_single_parents(tree, what)
        self.assertTrue(resolves, "%s: %s -> %s does not resolve; frames %s\n%s" % (
            what, FOOTPRINT, OPTICAL, dict(tree.parents), log))
        for frame in HEAD_FRAMES:
            self.assertEqual(tree.publishers[frame], {publisher}, "%s: %s" % (what, frame))
        self.assertEqual(tree.parents["camera_depth_frame"], {"camera_link"}, what)
        self.assertEqual(tree.parents[OPTICAL], {"camera_depth_frame"}, what)

    def test_head_tf_only(self):
        self.check_complete("true", "false", "/dpn_manager")  # HeadTf is a nodelet in the manager

    def test_description_only(self):
        self.check_complete("false", "true", "/robot_state_publisher")

    def test_both_asked_for_the_description_wins(self):
        self.check_complete("true", "true", "/robot_state_publisher")

    def test_neither_is_incomplete(self):
        """head_tf:=false description:=false: the robot's own driver or URDF has to publish the head. Without one
        the camera frame is missing, and so is every head frame, rather than being half there."""
        what = "head_tf:=false description:=false (incomplete: nothing publishes the head)"
        tree, resolves, _ = self.run_combination("false", "false")
        self.check_single_parents(tree, what)
        self.assertFalse(resolves, what)
        for frame in HEAD_FRAMES:
            self.assertNotIn(frame, tree.parents, what)
        self.assertEqual(tree.parents[FOOTPRINT], {"odom"}, what)  # the test's own pose did arrive


if __name__ == "__main__":
    rospy.init_node("check_head_frames")
    rostest.rosrun("depth_polygon_nav", "head_frames_single_parent", HeadFramesTest)
