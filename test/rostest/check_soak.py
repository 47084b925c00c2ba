#!/usr/bin/env python3
"""Soak: a `dpn simulate`d bag (test/data/soak_loop.yaml, 30 Hz depth) looped through pipeline.launch for
~duration seconds (wall) at the highest rate the pipeline keeps up with. The warm-up primes the pipeline with
one play, plays the bag once at each rate of RATES until one drops frames (an /obstacle_points per depth frame
is keeping up), keeps the last good one and loops at it (`rosbag play --loop -r R`) to the end. Prints, on lines
starting with "soak:", the rate search, frames in (camera_info published) / out (the manager's /obstacle_points)
/ dropped, the latency from a frame to its obstacle points and to the polygons of its stamp (p50, p95), and the
nodelet manager's resident memory after the warm-up, along the run and at the end. Fails when the manager dies,
its memory grows by 5 % or more, or the outputs stop."""
import bisect
import os
import shutil
import signal
import statistics
import struct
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

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from live_parameter_checks import node_pid, rss_kb, scaled, subscriptions, wait_for  # noqa: E402

MANAGER = "/dpn_manager"
INPUTS = {"/camera/depth/image_raw", "/tf", "/obstacle_points", "/world_points"}
RATES = [1, 1.5, 2, 3, 4, 6, 8]
MAX_SEARCH_DROPS = 1  # frames one play of the bag may lose and still count as kept up (at its time jump)
MAX_GROWTH = 0.05
RSS_WINDOW = (10.0, 0.2, 120.0)  # s at least, share of the measurement, s at most


def stamp_of(raw):
    """The header stamp of a serialized message that starts with std_msgs/Header (seq, secs, nsecs)."""
    _, secs, nsecs = struct.unpack_from("<III", raw)
    return secs + 1e-9 * nsecs


def percentile(values, q):
    v = sorted(values)
    return v[min(len(v) - 1, int(round(q / 100.0 * (len(v) - 1))))] if v else float("nan")


class Soak(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.duration = float(rospy.get_param("~duration", 120.0))
        pkg = rospkg.RosPack().get_path("depth_polygon_nav")
        dpn = find_in_workspaces(["libexec"], "depth_polygon_nav", "dpn", first_matching_workspace_only=True)[0]
        cls.dir = tempfile.mkdtemp(prefix="dpn_soak_")
        cls.bag = os.path.join(cls.dir, "soak.bag")
        subprocess.check_call([dpn, "simulate", "--scene", pkg + "/config/scenes/thesis_room.yaml", "--script",
                               pkg + "/test/data/soak_loop.yaml", "--out", cls.bag, "--seed", "4",
                               "--compression", "none", "--quiet"])
        cls.lock = threading.Lock()
        # Receive times per topic, as (wall time, stamp); only headers are read (rospy.AnyMsg).
        cls.frames, cls.points, cls.polygons = [], [], []
        rospy.Subscriber("/camera/depth/camera_info", rospy.AnyMsg, lambda m: cls.record(cls.frames, m, None))
        rospy.Subscriber("/obstacle_points", rospy.AnyMsg, lambda m: cls.record(cls.points, m, MANAGER))
        rospy.Subscriber("/polygons", rospy.AnyMsg, lambda m: cls.record(cls.polygons, m, MANAGER))
        cls.player = None

    @classmethod
    def tearDownClass(cls):
        cls.stop_player()
        shutil.rmtree(cls.dir, ignore_errors=True)

    @classmethod
    def record(cls, into, msg, publisher):
        now = time.time()
        if publisher and msg._connection_header.get("callerid") != publisher:
            return
        with cls.lock:
            into.append((now, stamp_of(msg._buff)))

    @classmethod
    def stop_player(cls):
        if cls.player and cls.player.poll() is None:
            cls.player.send_signal(signal.SIGINT)
            try:
                cls.player.wait(timeout=10)
            except subprocess.TimeoutExpired:
                cls.player.kill()
        cls.player = None

    @classmethod
    def play(cls, rate, loop):
        cls.player = subprocess.Popen(["rosbag", "play", "--clock", "-q", "-r", str(rate)] +
                                      (["--loop"] if loop else []) + [cls.bag],
                                      stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

    def matched(self, since, until):
        """Per frame received in [since, until): the latency (s) to its obstacle points, and to the polygons of its
        stamp (None when none came); a loop repeats stamps, so each output goes to the latest frame before it."""
        with self.lock:
            frames = [f for f in self.frames if since <= f[0] < until]
            outputs = {"points": list(self.points), "polygons": list(self.polygons)}
        by_stamp = {}
        for wall, stamp in frames:
            by_stamp.setdefault(round(stamp, 6), []).append(wall)
        latency = {"points": {}, "polygons": {}}
        for kind, received in outputs.items():
            for wall, stamp in received:
                sent = by_stamp.get(round(stamp, 6), [])
                k = bisect.bisect_right(sent, wall)
                if k > 0 and wall - sent[k - 1] < 2.0:
                    latency[kind].setdefault((stamp, sent[k - 1]), wall - sent[k - 1])
        return len(frames), latency

    def search_rate(self, budget):
        """Plays the bag once per rate while it keeps up; the last rate that did. A first play primes the pipeline
        (its first frames wait for the head's first transforms) and is not judged."""
        chosen, lines = RATES[0], []
        start = time.time()
        self.play(RATES[0], loop=False)
        self.player.wait(timeout=scaled(60))
        for rate in RATES:
            if time.time() - start > budget:
                break
            t0 = time.time()
            self.play(rate, loop=False)
            self.player.wait(timeout=scaled(60))
            time.sleep(scaled(1.0))  # the last frames' outputs
            n, latency = self.matched(t0, time.time())
            dropped = n - len(latency["points"])
            lines.append(f"{rate:g}x {dropped}/{n} dropped")
            if n == 0 or dropped > MAX_SEARCH_DROPS:
                break
            chosen = rate
        return chosen, lines

    def test_soak(self):
        # Simulated time stands at 0 until the bag plays (no nodelet reports yet): wait for the subscriptions.
        self.assertTrue(wait_for(lambda: INPUTS <= subscriptions(MANAGER), 60), "the pipeline did not subscribe")
        time.sleep(1.0)  # the connections follow the registrations
        pid = node_pid(MANAGER)
        begin = time.time()
        # The warm-up: the rate search, then at least 20 s of the loop at the chosen rate (queues and buffers reach
        # what that rate keeps in flight) before the first memory reading.
        warmup = max(40.0, min(0.25 * self.duration, 120.0))
        rate, search = self.search_rate(warmup - 20.0)
        print(f"soak: rate search: {', '.join(search)} -> {rate:g}x", flush=True)

        self.play(rate, loop=True)
        try:
            time.sleep(max(20.0, begin + warmup - time.time()))
            # One reading a second: a single one swings by a few MB with the frames in flight, so the memory
            # after the warm-up and at the end are medians over a window (RSS_WINDOW) of readings.
            measure_from = time.time()
            end = max(begin + self.duration, measure_from + 3 * RSS_WINDOW[0])
            window = min(max(RSS_WINDOW[0], RSS_WINDOW[1] * (end - measure_from)), RSS_WINDOW[2])
            samples = []
            while time.time() < end:
                rss = rss_kb(pid)
                self.assertIsNotNone(rss, f"the manager died {time.time() - begin:.0f} s into the soak")
                samples.append((time.time(), rss))
                time.sleep(min(1.0, max(0.0, end - time.time())))
            with self.lock:
                last_points = self.points[-1][0] if self.points else 0.0
        finally:
            self.stop_player()
        time.sleep(1.0)
        n, latency = self.matched(measure_from, end)
        out = len(latency["points"])
        points_ms = [1e3 * v for v in latency["points"].values()]
        polygons_ms = [1e3 * v for v in latency["polygons"].values()]
        print(f"soak: {end - measure_from:.0f} s measured at {rate:g}x ({30 * rate:g} Hz depth): frames in {n}, "
              f"out {out}, dropped {n - out} ({100.0 * (n - out) / max(n, 1):.2f} %)", flush=True)
        print(f"soak: latency frame -> obstacle_points p50 {percentile(points_ms, 50):.1f} ms, "
              f"p95 {percentile(points_ms, 95):.1f} ms; frame -> polygons p50 {percentile(polygons_ms, 50):.1f} ms, "
              f"p95 {percentile(polygons_ms, 95):.1f} ms ({len(polygons_ms)} polygon sets)", flush=True)

        def median_rss(middle):
            """MB, the median of the readings within window / 2 of `middle`, kept inside the measurement."""
            middle = min(max(middle, measure_from + window / 2), end - window / 2)
            return statistics.median(kb for t, kb in samples if abs(t - middle) <= window / 2) / 1024

        at = [median_rss(measure_from + f * (end - measure_from)) for f in (0.0, 0.25, 0.5, 0.75, 1.0)]
        rss_start, rss_end = at[0], at[-1]
        growth = (rss_end - rss_start) / rss_start
        trend = " / ".join(f"{mb:.1f}" for mb in at[1:-1])
        print(f"soak: manager RSS (median of {window:.0f} s) {rss_start:.1f} MB after the warm-up, {trend} MB at "
              f"25 / 50 / 75 %, {rss_end:.1f} MB at the end ({100.0 * growth:+.2f} %)", flush=True)
        self.assertEqual(node_pid(MANAGER), pid, "the nodelet manager was restarted")
        self.assertGreater(out, 0, "no /obstacle_points while soaking")
        self.assertGreater(last_points, end - scaled(2.0), "/obstacle_points stopped before the end")
        self.assertLess(growth, MAX_GROWTH, f"manager RSS grew by {100.0 * growth:.1f} %")


if __name__ == "__main__":
    rospy.init_node("check_soak")
    rostest.rosrun("depth_polygon_nav", "soak_checks", Soak)
