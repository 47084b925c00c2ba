#!/usr/bin/env python3
"""ROS time jumping back through the whole pipeline (pipeline.launch with avoidance: all seven nodelets in one
manager, simulated time). A `dpn simulate`d bag stamped from 60 s is played once, then a copy stamped from 10 s
with `rosbag play --clock --loop`: the first jump back (54 s) is longer than the nodelets' tf caches, the
loops' are 4 s. After every jump /obstacle_points and /polygons of the new time come within 1 s (wall) of it,
tf2 does not flood TF_OLD_DATA, every nodelet resets once per jump, and the manager is the
same process at the end.

The checker starts pipeline.launch itself (roslaunch on the test's master) to read the manager's output:
tf2 writes TF_OLD_DATA to stderr, not to /rosout."""
import ctypes
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import rospkg
import rospy
import rostest
from catkin.find_in_workspaces import find_in_workspaces
from depth_polygon_nav.msg import ObstaclePolygonArray
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import PointCloud2

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from live_parameter_checks import node_pid, scaled, subscriptions, wait_for  # noqa: E402

MANAGER = "/dpn_manager"
NODELETS = ["/head_tf", "/depth_to_points", "/world_model", "/polygonizer", "/grid_fusion", "/planner",
            "/avoidance"]
INPUTS = {"/camera/depth/image_raw", "/joint_states", "/scan", "/obstacle_points", "/world_points", "/polygons",
          "/plan_segments", "/tf"}
LOOPS = 3           # jumps by --loop, after the one from the late bag to the early one
RESUME_LIMIT = 1.0  # s (wall) from a jump to the first output of the new time
MAX_OLD_DATA = 5    # TF_OLD_DATA lines in the whole run: a flood is thousands


def die_with_parent():
    ctypes.CDLL("libc.so.6").prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG: no pipeline outlives the test


class TimeJump(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        pkg = rospkg.RosPack().get_path("depth_polygon_nav")
        dpn = find_in_workspaces(["libexec"], "depth_polygon_nav", "dpn", first_matching_workspace_only=True)[0]
        cls.dir = tempfile.mkdtemp(prefix="dpn_time_jump_")
        script = os.path.join(pkg, "test", "data", "time_jump_loop.yaml")
        late_script = os.path.join(cls.dir, "late.yaml")
        with open(script) as f:
            text = f.read()
        with open(late_script, "w") as f:
            f.write(re.sub(r"^start_time: .*$", "start_time: 60.0", text, flags=re.M))
        cls.bags = {}
        for name, s in [("early", script), ("late", late_script)]:
            cls.bags[name] = os.path.join(cls.dir, name + ".bag")
            subprocess.check_call([dpn, "simulate", "--scene", pkg + "/config/scenes/thesis_room.yaml", "--script", s,
                                   "--out", cls.bags[name], "--seed", "3", "--quiet"])

        cls.lock = threading.Lock()
        cls.output = []
        cls.old_data = 0
        cls.resets = []  # the nodelets' log lines of each reset
        cls.jumps = []  # (wall time, clock before, clock after)
        cls.points = []  # (wall time, stamp) of the manager's /obstacle_points
        cls.polygons = []
        cls.last_clock = None
        cls.launch = subprocess.Popen(["roslaunch", "depth_polygon_nav", "pipeline.launch", "avoidance:=true"],
                                      stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                      start_new_session=True, preexec_fn=die_with_parent)
        threading.Thread(target=cls.read_output, daemon=True).start()
        rospy.Subscriber("/clock", Clock, cls.on_clock)
        rospy.Subscriber("/obstacle_points", PointCloud2, lambda m: cls.record(cls.points, m))
        rospy.Subscriber("/polygons", ObstaclePolygonArray, lambda m: cls.record(cls.polygons, m))

    @classmethod
    def tearDownClass(cls):
        if cls.launch.poll() is None:
            cls.launch.send_signal(signal.SIGINT)
            try:
                cls.launch.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(cls.launch.pid, signal.SIGKILL)
        shutil.rmtree(cls.dir, ignore_errors=True)

    @classmethod
    def read_output(cls):
        for line in cls.launch.stdout:
            with cls.lock:
                cls.output.append(line.rstrip())
                del cls.output[:-200]
                if "TF_OLD_DATA" in line:
                    cls.old_data += 1
                if "time jumped back" in line:
                    cls.resets.append(line.rstrip())

    @classmethod
    def on_clock(cls, msg):
        t = msg.clock.to_sec()
        with cls.lock:
            if cls.last_clock is not None and t < cls.last_clock - 0.5:
                cls.jumps.append((time.time(), cls.last_clock, t))
            cls.last_clock = t

    @classmethod
    def record(cls, into, msg):
        if msg._connection_header.get("callerid") != MANAGER:
            return
        with cls.lock:
            into.append((time.time(), msg.header.stamp.to_sec()))

    def play(self, bag, loop=False):
        args = ["rosbag", "play", "--clock", "-q"] + (["--loop"] if loop else []) + [bag]
        return subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

    def resume_time(self, outputs, jump, until):
        """Wall seconds from the jump to the first output stamped in the new time; None if none before `until`."""
        wall, before, after = jump
        with self.lock:
            new = [w for w, stamp in outputs if w >= wall and w < until and after - 0.5 <= stamp < before - 1.0]
        return min(new) - wall if new else None

    def test_outputs_resume_after_every_jump_back(self):
        # Simulated time stands at 0 until the first bag plays: no nodelet reports yet, so wait for the manager's
        # subscriptions instead.
        self.assertTrue(wait_for(lambda: INPUTS <= subscriptions(MANAGER), 60),
                        f"the manager does not subscribe to {INPUTS - subscriptions(MANAGER)}")
        pid = node_pid(MANAGER)
        time.sleep(1.0)  # the connections to the bag's topics follow the registrations

        late = self.play(self.bags["late"])
        self.assertEqual(late.wait(timeout=scaled(30)), 0)
        self.assertTrue(wait_for(lambda: self.points, 5), "no /obstacle_points from the first bag")
        early = self.play(self.bags["early"], loop=True)
        try:
            wait_for(lambda: len(self.jumps) >= 1 + LOOPS, 10 + 5 * LOOPS)
            # Stop as soon as both outputs are back after the last jump asked for: a slower pipeline (the
            # sanitizers) would otherwise see the bag loop once more.
            with self.lock:
                last = self.jumps[-1] if self.jumps else None
            if last is not None:
                wait_for(lambda: all(self.resume_time(o, last, float("inf")) is not None
                                     for o in (self.points, self.polygons)), 2.0)
            time.sleep(0.2)
        finally:
            early.send_signal(signal.SIGINT)
            early.wait(timeout=10)
        end = time.time()

        with self.lock:
            jumps = list(self.jumps)
            old_data = self.old_data
            tail = "\n".join(self.output[-30:])
        self.assertEqual(len(jumps), 1 + LOOPS, f"jumps of /clock seen: {jumps}")
        limit = scaled(RESUME_LIMIT)
        for k, jump in enumerate(jumps):
            until = jumps[k + 1][0] if k + 1 < len(jumps) else end
            for name, outputs in [("/obstacle_points", self.points), ("/polygons", self.polygons)]:
                t = self.resume_time(outputs, jump, until)
                print(f"jump {k} ({jump[1]:.2f} -> {jump[2]:.2f} s): {name} after "
                      f"{'none' if t is None else '%.3f s' % t}")
                self.assertIsNotNone(t, f"jump {k} {jump[1]:.2f} -> {jump[2]:.2f}: no {name} of the new time\n{tail}")
                self.assertLess(t, limit, f"jump {k}: {name} came {t:.3f} s after the jump")
        self.assertLessEqual(old_data, MAX_OLD_DATA, f"{old_data} TF_OLD_DATA lines\n{tail}")
        self.assertEqual(node_pid(MANAGER), pid, "the nodelet manager was restarted")
        self.assertIsNone(self.launch.poll(), "roslaunch ended")
        # Each nodelet logs each reset once. (Its /diagnostics count them too, but the seven reports of one jump go
        # out at once through the manager's one /diagnostics publisher, whose queue holds one message.)
        with self.lock:
            resets = list(self.resets)
        print("\n".join(resets))
        for name in NODELETS:
            n = sum(1 for line in resets if f"{name}: time jumped back" in line)
            self.assertEqual(n, len(jumps), f"{name} reset {n} times for {len(jumps)} jumps")


if __name__ == "__main__":
    rospy.init_node("check_time_jump")
    rostest.rosrun("depth_polygon_nav", "time_jump_checks", TimeJump)
