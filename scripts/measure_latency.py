#!/usr/bin/env python3
"""Latency of the running pipeline, per stage, from message stamps and receive times.

Starts bench/latency.launch on a private master (pinned to one core with taskset unless --cores), sends a
goal, and for --duration seconds records for every message: receive time - the stamp of the depth frame it
comes from. obstacle_points, world_points and polygons carry the frame's stamp; the planner stamps its plan
at publication, so a plan counts from the newest polygons received before it. Prints median and p95 per
stage and writes them as JSON (--out)."""
import argparse
import json
import os
import socket
import statistics
import subprocess
import sys
import threading
import time


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def percentile(values, q):
    v = sorted(values)
    if not v:
        return float("nan")
    k = min(len(v) - 1, max(0, int(round(q / 100.0 * (len(v) - 1)))))
    return v[k]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=20.0, help="seconds measured after the warm-up")
    ap.add_argument("--warmup", type=float, default=5.0)
    ap.add_argument("--cores", default="0", help="taskset CPU list for the pipeline; empty: no pinning")
    ap.add_argument("--out", default="", help="JSON file for the figures")
    args = ap.parse_args()

    env = dict(os.environ)
    env["ROS_MASTER_URI"] = "http://127.0.0.1:%d" % free_port()
    os.environ.update(env)
    here = os.path.dirname(os.path.abspath(os.path.realpath(__file__)))
    launch_file = os.path.join(os.path.dirname(here), "bench", "latency.launch")
    # roslaunch starts the private master itself; everything it starts inherits the pinning.
    cmd = ["roslaunch", "-p", env["ROS_MASTER_URI"].rsplit(":", 1)[1], launch_file]
    if args.cores:
        cmd = ["taskset", "-c", args.cores] + cmd
    launch = subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        import rospy
        from geometry_msgs.msg import PoseStamped
        from nav_msgs.msg import Path
        from sensor_msgs.msg import PointCloud2

        from depth_polygon_nav.msg import ObstaclePolygonArray

        deadline = time.time() + 20
        while True:
            try:
                import rosgraph
                if rosgraph.Master("/measure_latency").is_online():
                    break
            except Exception:
                pass
            if time.time() > deadline:
                sys.exit("no ROS master came up")
            time.sleep(0.2)
        rospy.init_node("measure_latency", disable_signals=True)

        lock = threading.Lock()
        samples = {"frame -> obstacle_points": [], "frame -> world_points": [], "frame -> polygons": [],
                   "frame -> plan": []}
        state = {"recording": False, "polygon_stamp": None}

        def stamped(name):
            def cb(msg):
                now = rospy.get_time()
                with lock:
                    if name == "frame -> polygons":
                        state["polygon_stamp"] = msg.header.stamp.to_sec()
                    if state["recording"]:
                        samples[name].append(1000.0 * (now - msg.header.stamp.to_sec()))
            return cb

        def on_plan(msg):
            now = rospy.get_time()
            with lock:
                if state["recording"] and state["polygon_stamp"] is not None and msg.poses:
                    samples["frame -> plan"].append(1000.0 * (now - state["polygon_stamp"]))

        subs = [rospy.Subscriber("/obstacle_points", PointCloud2, stamped("frame -> obstacle_points"),
                                 queue_size=100, tcp_nodelay=True),
                rospy.Subscriber("/world_points", PointCloud2, stamped("frame -> world_points"), queue_size=100,
                                 tcp_nodelay=True),
                rospy.Subscriber("/polygons", ObstaclePolygonArray, stamped("frame -> polygons"), queue_size=100,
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
        print("pipeline latency over %.0f s (%s), ms:" % (args.duration,
                                                          "core " + args.cores if args.cores else "all cores"))
        print("  %-26s %6s %8s %8s" % ("stage", "n", "median", "p95"))
        for name, v in samples.items():
            result[name] = {"n": len(v), "median_ms": statistics.median(v) if v else None,
                            "p95_ms": percentile(v, 95) if v else None}
            print("  %-26s %6d %8.1f %8.1f" % (name, len(v), statistics.median(v) if v else float("nan"),
                                               percentile(v, 95)))
        if args.out:
            with open(args.out, "w") as f:
                json.dump(result, f, indent=2)
        return 0 if all(samples[k] for k in ("frame -> obstacle_points", "frame -> polygons")) else 1
    finally:
        if launch.poll() is None:
            launch.send_signal(2)  # SIGINT: roslaunch stops its nodes and the master
            try:
                launch.wait(timeout=20)
            except subprocess.TimeoutExpired:
                launch.kill()


if __name__ == "__main__":
    sys.exit(main())
