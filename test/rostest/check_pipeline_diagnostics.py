#!/usr/bin/env python3
"""Replays a simulated sweep through pipeline.launch avoidance:=true and checks what an integrator watches:
a /diagnostics status from every nodelet (none in ERROR), the aggregated view, the dynamic_reconfigure
servers `dynparam list` shows, and a live parameter change that takes effect (or is refused)."""
import math
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import dynamic_reconfigure.client
import rospkg
import rospy
import rostest
from catkin.find_in_workspaces import find_in_workspaces
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from sensor_msgs.msg import PointCloud2

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from live_parameter_checks import wait_for  # noqa: E402

NODELETS = ["head_tf", "depth_to_points", "world_model", "polygonizer", "planner", "avoidance", "grid_fusion"]
TUNABLE = ["depth_to_points", "polygonizer", "planner", "avoidance"]
DYNPARAM = "/usr/lib/dynamic_reconfigure/dynparam"
CPU_MEASURED = NODELETS  # around their callbacks


class PipelineDiagnostics(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        pkg = rospkg.RosPack().get_path("depth_polygon_nav")
        dpn = find_in_workspaces(["libexec"], "depth_polygon_nav", "dpn", first_matching_workspace_only=True)[0]
        cls.dir = tempfile.mkdtemp(prefix="dpn_diagnostics_")
        cls.bag = os.path.join(cls.dir, "thesis_sweep.bag")
        subprocess.check_call([dpn, "simulate", "--scene", pkg + "/config/scenes/thesis_room.yaml",
                               "--script", pkg + "/config/scripts/thesis_sweep.yaml", "--out", cls.bag,
                               "--seed", "3", "--quiet"])
        cls.lock = threading.Lock()
        cls.statuses = {}  # nodelet name -> latest DiagnosticStatus
        cls.aggregated = []
        cls.frames = []    # (receive time, point count) of obstacle_points
        rospy.Subscriber("/diagnostics", DiagnosticArray, cls.on_diagnostics)
        rospy.Subscriber("/diagnostics_agg", DiagnosticArray, lambda m: cls.aggregated.append(m))
        rospy.Subscriber("/obstacle_points", PointCloud2, cls.on_points)

    @classmethod
    def on_diagnostics(cls, msg):
        with cls.lock:
            for s in msg.status:
                cls.statuses[s.name.split(":")[0].strip("/")] = s

    @classmethod
    def on_points(cls, msg):
        with cls.lock:
            cls.frames.append((time.time(), msg.width * msg.height))

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, ignore_errors=True)

    def dynparam_list(self):
        return subprocess.run([DYNPARAM, "list"], capture_output=True, text=True, timeout=30).stdout.split()

    def value(self, status, key):
        return next((kv.value for kv in status.values if kv.key == key), None)

    def number(self, status, key):
        text = self.value(status, key)
        self.assertIsNotNone(text, f"{status.name}: no '{key}' in {[kv.key for kv in status.values]}")
        x = float(text)
        self.assertTrue(math.isfinite(x) and x >= 0.0, f"{status.name}: {key} = {text}")
        return x

    def check_cpu(self, statuses):
        # Every nodelet reports its CPU load and total; a measured one that processed input, its last frame's CPU.
        for n in NODELETS:
            self.assertLessEqual(self.number(statuses[n], "CPU load (% of one core)"), 100.0 * (os.cpu_count() or 1))
            self.number(statuses[n], "CPU time (s)")
        for n in CPU_MEASURED:
            if int(self.value(statuses[n], "processed")) > 0:
                self.assertLess(self.number(statuses[n], "last CPU time (ms)"), 10000.0, n)
        d2p = statuses["depth_to_points"]
        self.assertGreater(self.number(d2p, "CPU time (s)"), 0.0)
        self.assertGreater(self.number(d2p, "last CPU time (ms)"), 0.0)

    def test_pipeline(self):
        # dynparam lists a server for every tunable nodelet.
        self.assertTrue(wait_for(lambda: all("/" + n in self.dynparam_list() for n in TUNABLE), 30),
                        f"dynparam list: {self.dynparam_list()}")

        # Simulated time: the nodelets' timers (and their reports) run once the bag's clock does.
        player = subprocess.Popen(["rosbag", "play", "--clock", "-q", self.bag])
        try:
            self.assertTrue(wait_for(lambda: all(n in self.statuses for n in NODELETS), 30),
                            f"statuses seen: {sorted(self.statuses)}")
            for n in NODELETS:
                self.assertLess(self.statuses[n].level, DiagnosticStatus.ERROR, f"{n}: {self.statuses[n].message}")
            self.assertTrue(wait_for(lambda: len(self.frames) >= 2, 60), "no obstacle points from the replay")
            with self.lock:
                before = max(c for _, c in self.frames)
            self.assertGreater(before, 1000)

            client = dynamic_reconfigure.client.Client("/depth_to_points", timeout=10)
            # An inconsistent band (h_min above h_max) is refused: the old values stay.
            reply = client.update_configuration({"h_min": 2.0})
            self.assertAlmostEqual(reply["h_min"], 0.05)
            # A band just above the floor keeps only the lowest obstacle points.
            changed_at = time.time()
            reply = client.update_configuration({"h_max": 0.08})
            self.assertAlmostEqual(reply["h_max"], 0.08)
            self.assertTrue(wait_for(lambda: any(t > changed_at + 0.5 for t, _ in self.frames), 30),
                            "no frame after the change")
            time.sleep(1.0)
            with self.lock:
                after = [c for t, c in self.frames if t > changed_at + 0.5]
            self.assertLess(max(after), 0.5 * before, f"h_max 0.08 m left {max(after)} of {before} points")
            client.update_configuration({"h_max": 1.5})
            player.wait(timeout=120)
        finally:
            if player.poll() is None:
                player.kill()

        # After the replay: the depth front end processed frames and says so; nothing is in ERROR.
        time.sleep(2.0)
        with self.lock:
            statuses = dict(self.statuses)
        d2p = statuses["depth_to_points"]
        self.assertGreater(int(self.value(d2p, "processed")), 5)
        self.assertIsNotNone(self.value(d2p, "last processing time (ms)"))
        for n in NODELETS:
            self.assertLess(statuses[n].level, DiagnosticStatus.ERROR, f"{n}: {statuses[n].message}")
        self.check_cpu(statuses)
        # The aggregator groups them by stage.
        names = {s.name for m in self.aggregated[-3:] for s in m.status}
        self.assertIn("/Depth polygon nav", names)
        self.assertIn("/Depth polygon nav/Perception", names)


if __name__ == "__main__":
    rospy.init_node("check_pipeline_diagnostics")
    rostest.rosrun("depth_polygon_nav", "pipeline_diagnostics_checks", PipelineDiagnostics)
