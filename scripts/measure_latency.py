#!/usr/bin/env python3
"""Latency of the running pipeline, per stage, from message stamps and receive times.

Starts bench/latency.launch on a private master, the nodelet manager pinned to one core (--cores) and the
simulator, the sensor, to the others (--sensor-cores), sends a goal, and for --duration seconds records for
every message the receive time minus (a) the stamp of the depth frame it comes from and (b) the time that depth
frame arrived here, at the pipeline's input: (a) includes the simulated sensor's own delay (rendering the
frame), (b) is the pipeline's. obstacle_points, world_points and polygons carry the frame's stamp; the planner
stamps its plan at publication, so a plan counts from the newest polygons received before it. Prints median
and p95 per stage and writes them as JSON (--out)."""
import argparse
import json
import os
import statistics
import subprocess
import sys
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))  # private_ros beside this file
from private_ros import PrivateLaunch  # noqa: E402


def percentile(values, q):
    v = sorted(values)
    if not v:
        return float("nan")
    k = min(len(v) - 1, max(0, int(round(q / 100.0 * (len(v) - 1)))))
    return v[k]


def pin(manager_cores, sensor_cores):
    """Pins every thread of the nodelet manager and of the simulator (one of each runs on this machine)."""
    deadline = time.time() + 20
    wanted = {"manager": manager_cores, "scene_simulator": sensor_cores}
    while wanted and time.time() < deadline:
        for pid in os.listdir("/proc"):
            if not pid.isdigit():
                continue
            try:
                with open("/proc/%s/cmdline" % pid, "rb") as f:
                    argv = f.read().split(b"\0")
            except OSError:
                continue
            name = os.path.basename(argv[0].decode(errors="replace"))
            key = "manager" if name == "nodelet" and b"manager" in argv else name
            if key in wanted:
                subprocess.run(["taskset", "-a", "-p", "-c", wanted.pop(key), pid], stdout=subprocess.DEVNULL,
                               check=False)
        time.sleep(0.2)
    if wanted:
        sys.exit("could not pin " + ", ".join(wanted))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=20.0, help="seconds measured after the warm-up")
    ap.add_argument("--warmup", type=float, default=5.0)
    ap.add_argument("--cores", default="0", help="taskset CPU list for the nodelet manager; empty: no pinning")
    ap.add_argument("--sensor-cores", default="1-%d" % max(1, (os.cpu_count() or 2) - 1),
                    help="taskset CPU list for the simulator (with --cores)")
    ap.add_argument("--out", default="", help="JSON file for the figures")
    args = ap.parse_args()

    here = os.path.dirname(os.path.abspath(os.path.realpath(__file__)))
    launch_file = os.path.join(os.path.dirname(here), "bench", "latency.launch")
    with PrivateLaunch(launch_file, node_name="measure_latency"):
        import rospy
        from geometry_msgs.msg import PoseStamped
        from nav_msgs.msg import Path
        from sensor_msgs.msg import Image, PointCloud2

        from depth_polygon_nav.msg import ObstaclePolygonArray

        if args.cores:
            pin(args.cores, args.sensor_cores)

        lock = threading.Lock()
        stages = ("obstacle_points", "world_points", "polygons", "plan")
        samples = {"%s -> %s" % (origin, s): [] for origin in ("frame stamp", "frame arrival") for s in stages}
        state = {"recording": False, "polygon_stamp": None}
        arrivals = {}  # depth frame stamp -> receive time here

        def record(stage, stamp, now):
            if not state["recording"]:
                return
            samples["frame stamp -> " + stage].append(1000.0 * (now - stamp))
            if stamp in arrivals:
                samples["frame arrival -> " + stage].append(1000.0 * (now - arrivals[stamp]))

        def on_depth(msg):
            now = rospy.get_time()
            with lock:
                arrivals[msg.header.stamp.to_sec()] = now
                while len(arrivals) > 300:
                    del arrivals[min(arrivals)]

        def stamped(stage):
            def cb(msg):
                now = rospy.get_time()
                with lock:
                    if stage == "polygons":
                        state["polygon_stamp"] = msg.header.stamp.to_sec()
                    record(stage, msg.header.stamp.to_sec(), now)
            return cb

        def on_plan(msg):
            now = rospy.get_time()
            with lock:
                if state["polygon_stamp"] is not None and msg.poses:
                    record("plan", state["polygon_stamp"], now)

        subs = [rospy.Subscriber("/camera/depth/image_raw", Image, on_depth, queue_size=100, tcp_nodelay=True),
                rospy.Subscriber("/obstacle_points", PointCloud2, stamped("obstacle_points"), queue_size=100,
                                 tcp_nodelay=True),
                rospy.Subscriber("/world_points", PointCloud2, stamped("world_points"), queue_size=100,
                                 tcp_nodelay=True),
                rospy.Subscriber("/polygons", ObstaclePolygonArray, stamped("polygons"), queue_size=100,
                                 tcp_nodelay=True),
                rospy.Subscriber("/plan", Path, on_plan, queue_size=100, tcp_nodelay=True)]
        goal_pub = rospy.Publisher("/move_base_simple/goal", PoseStamped, queue_size=1, latch=True)
        time.sleep(args.warmup)
        goal = PoseStamped()
        goal.header.frame_id = "odom"
        goal.header.stamp = rospy.Time(0)
        goal.pose.position.x = 7.0
        goal.pose.orientation.w = 1.0
        goal_pub.publish(goal)
        time.sleep(1.0)
        with lock:
            state["recording"] = True
        time.sleep(args.duration)
        with lock:
            state["recording"] = False
        for s in subs:
            s.unregister()

        result = {}
        print("pipeline latency over %.0f s (%s), ms:" % (
            args.duration, "manager on core %s, simulator on %s" % (args.cores, args.sensor_cores) if args.cores
            else "all cores"))
        print("  %-36s %6s %8s %8s" % ("stage", "n", "median", "p95"))
        for name, v in samples.items():
            result[name] = {"n": len(v), "median_ms": statistics.median(v) if v else None,
                            "p95_ms": percentile(v, 95) if v else None}
            print("  %-36s %6d %8.1f %8.1f" % (name, len(v), statistics.median(v) if v else float("nan"),
                                               percentile(v, 95)))
        if args.out:
            with open(args.out, "w") as f:
                json.dump(result, f, indent=2)
        return 0 if all(samples["frame stamp -> " + k] for k in ("obstacle_points", "polygons")) else 1


if __name__ == "__main__":
    sys.exit(main())
