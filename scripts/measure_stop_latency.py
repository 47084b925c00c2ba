#!/usr/bin/env python3
"""Latency from a new blocker in a depth frame to the stop command, in the running pipeline.

Starts bench/latency.launch with the Avoidance nodelet on a private master (an empty hall, the manager
pinned to --cores), drives to a goal 10 m ahead and back and, each time the robot drives at >= 60 % of its top speed, sends
one depth frame of its own: the simulator's latest frame with a wall painted 1 m ahead of the robot across its
way (its depths computed from the camera's tf), stamped at the newest time tf places the camera at (--stamp-now:
the current time). The frames after it show the way
clear again, so the robot resumes after ~clear_time and the next trial follows (without grid fusion: the
wall's lower part lies in the camera's blind zone below its view, where the fused grid keeps what it saw). Per trial, from the moment the
painted frame arrives (at this script's own subscriber, beside the pipeline's input): the first cmd_vel that slows down (the stop decision) and the first zero cmd_vel
(the robot braked within max_linear_accel). Prints median and p95 of both and writes them as JSON (--out)."""
import argparse
import copy
import json
import os
import statistics
import sys
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))  # private_ros, measure_latency beside this file
from measure_latency import percentile, pin  # noqa: E402
from private_ros import PrivateLaunch  # noqa: E402

BLOCK_AHEAD = 1.0          # m in front of base_footprint
BLOCK_HEIGHT = (0.2, 1.0)  # m above the floor: inside every sensible height band
BLOCK_HALF_WIDTH = 0.4     # m either side of the robot's heading


def rotation(x, y, z, w):
    import numpy as np
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def paint_blocker(image, info, camera_in_base):
    """A copy of the 16UC1 depth image with a vertical wall BLOCK_AHEAD in front of the robot (base frame given
    by camera_in_base: rotation R, translation t of the optical frame), in front of whatever the image shows."""
    import numpy as np
    rot, t = camera_in_base
    depth = np.frombuffer(image.data, dtype=np.uint16).reshape(image.height, image.width).copy()
    fx, cx, fy, cy = info.K[0], info.K[2], info.K[4], info.K[5]
    u, v = np.meshgrid(np.arange(image.width, dtype=np.float64), np.arange(image.height, dtype=np.float64))
    rays = np.stack([(u - cx) / fx, (v - cy) / fy, np.ones_like(u)], axis=-1) @ rot.T  # per pixel, in base
    with np.errstate(divide="ignore", invalid="ignore"):
        z = (BLOCK_AHEAD - t[0]) / rays[..., 0]  # optical depth where the ray meets the wall's plane
    hit = t + rays * z[..., None]
    mm = np.where(np.isfinite(z), z * 1000.0, 0.0)
    inside = (z > 0.5) & (np.abs(hit[..., 1]) <= BLOCK_HALF_WIDTH) & (hit[..., 2] >= BLOCK_HEIGHT[0]) & \
             (hit[..., 2] <= BLOCK_HEIGHT[1]) & ((depth == 0) | (depth > mm))
    depth[inside] = mm[inside].astype(np.uint16)
    out = type(image)()
    out.header, out.height, out.width = image.header, image.height, image.width
    out.encoding, out.is_bigendian, out.step = image.encoding, image.is_bigendian, image.step
    out.data = depth.tobytes()
    return out, int(inside.sum())


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=8)
    ap.add_argument("--timeout", type=float, default=120.0, help="s for all trials")
    ap.add_argument("--cores", default="0", help="taskset CPU list for the nodelet manager; empty: no pinning")
    ap.add_argument("--sensor-cores", default="1-%d" % max(1, (os.cpu_count() or 2) - 1))
    ap.add_argument("--out", default="", help="JSON file for the figures")
    ap.add_argument("--stamp-now", action="store_true",
                    help="stamp the painted frame with the current time instead of the newest time tf can place "
                         "the camera at (then the wait for tf to catch up with it counts too)")
    args = ap.parse_args()

    here = os.path.dirname(os.path.abspath(os.path.realpath(__file__)))
    root = os.path.dirname(here)
    launch_args = ["scene:=" + os.path.join(root, "config", "scenes", os.environ.get("DPN_STOP_SCENE", "empty_hall.yaml")), "avoidance:=true",
                   "store_moving:=false",
                   "fusion:=false"]
    with PrivateLaunch(os.path.join(root, "bench", "latency.launch"), args=launch_args,
                       node_name="measure_stop_latency"):
        import numpy as np
        import rospy
        import tf2_ros
        from geometry_msgs.msg import PoseStamped, Twist
        from sensor_msgs.msg import CameraInfo, Image
        from std_msgs.msg import String

        if args.cores:
            pin(args.cores, args.sensor_cores)
        tf_buffer = tf2_ros.Buffer(rospy.Duration(10.0))
        tf2_ros.TransformListener(tf_buffer)
        lock = threading.Lock()
        latest = {"image": None, "info": {}, "painted": None, "arrived": None}
        commands = []  # (receive time, linear, angular)

        def on_image(msg):
            now = time.monotonic()
            with lock:
                if msg.header.stamp == latest["painted"]:
                    latest["arrived"] = now  # our own frame, as the pipeline's input receives it
                elif msg.encoding == "16UC1":
                    latest["image"] = msg

        def on_info(msg):
            with lock:
                latest["info"][msg.header.stamp] = msg
                while len(latest["info"]) > 10:
                    del latest["info"][min(latest["info"])]

        def on_cmd(msg):
            with lock:
                commands.append((time.monotonic(), msg.linear.x, msg.angular.z))

        rospy.Subscriber("/camera/depth/image_raw", Image, on_image, queue_size=2, tcp_nodelay=True)
        rospy.Subscriber("/camera/depth/camera_info", CameraInfo, on_info, queue_size=10, tcp_nodelay=True)
        rospy.Subscriber("/cmd_vel", Twist, on_cmd, queue_size=100, tcp_nodelay=True)
        goal_pub = rospy.Publisher("/move_base_simple/goal", PoseStamped, queue_size=1, latch=True)
        ends = [10.0, 0.0]

        def send_goal():
            goal = PoseStamped()
            goal.header.frame_id = "odom"
            goal.pose.position.x = ends[0]
            goal.pose.orientation.w = 1.0
            goal_pub.publish(goal)

        def on_state(msg):
            if msg.data == "done":  # there and back again, for as many trials as asked
                ends.reverse()
                send_goal()

        rospy.Subscriber("/avoidance/state", String, on_state, queue_size=10)
        image_pub = rospy.Publisher("/camera/depth/image_raw", Image, queue_size=1, tcp_nodelay=True)
        info_pub = rospy.Publisher("/camera/depth/camera_info", CameraInfo, queue_size=1, tcp_nodelay=True)
        time.sleep(5.0)  # the pipeline comes up and its subscribers connect to ours
        send_goal()
        max_linear = rospy.get_param("/avoidance/max_linear", 0.4)
        fixed_frame = rospy.get_param("/avoidance/fixed_frame", "odom")

        decisions, stops, transport, missed, deadline = [], [], [], [], time.monotonic() + args.timeout
        while len(decisions) < args.trials and time.monotonic() < deadline:
            with lock:
                cruising = commands and abs(commands[-1][1]) >= 0.6 * max_linear
                image = latest["image"]
                info = latest["info"].get(image.header.stamp) if image else None
            if not cruising or info is None:
                time.sleep(0.01)
                continue
            try:
                tr = tf_buffer.lookup_transform("base_footprint", image.header.frame_id, image.header.stamp,
                                                rospy.Duration(0.05)).transform
            except tf2_ros.TransformException:
                continue
            q, p = tr.rotation, tr.translation
            camera_in_base = (rotation(q.x, q.y, q.z, q.w), np.array([p.x, p.y, p.z]))
            painted, pixels = paint_blocker(image, info, camera_in_base)
            if pixels < 100:
                sys.exit("measure_stop_latency: the wall 1 m ahead is not in the camera's view")
            # A frame of its own, newer than any of the sensor's the pipeline has (older ones are stale to it),
            # stamped as a sensor's frame is: at a time tf can already place the camera at (a Kinect frame arrives
            # tens of ms after its capture, tf covers that). The simulator sends no tf while it renders a
            # frame, so a frame stamped "now" would wait up to a rendering for tf (--stamp-now measures that).
            if args.stamp_now:
                stamp = rospy.Time.now()
            else:
                try:
                    placed = tf_buffer.lookup_transform(fixed_frame, image.header.frame_id, rospy.Time(0)).header.stamp
                except tf2_ros.TransformException:
                    continue
                stamp = max(placed, image.header.stamp + rospy.Duration(0, 1000))
            painted.header.stamp = stamp
            painted_info = copy.deepcopy(info)
            painted_info.header.stamp = stamp
            with lock:
                v_before = commands[-1][1]
                latest["painted"], latest["arrived"] = stamp, None
            info_pub.publish(painted_info)
            image_pub.publish(painted)
            published = time.monotonic()
            decision = stop = None
            while time.monotonic() - published < 3.0 and stop is None:
                time.sleep(0.005)
                with lock:
                    sent = latest["arrived"]
                    after = [c for c in commands if sent is not None and c[0] >= sent]
                for when, linear, angular in after:
                    if decision is None and linear < v_before - 1e-3:
                        decision = when - sent
                    if stop is None and linear == 0.0 and angular == 0.0:
                        stop = when - sent
            if decision is None or stop is None:
                # Not stopped for this one frame: said, and the next trial follows (a standing blocker would be
                # in the next frames too).
                missed.append("trial %d: %s, %d commands after it from %.2f m/s" % (
                    len(decisions) + len(missed) + 1, "seen here" if sent else "not seen here", len(after), v_before))
                continue
            transport.append(1000.0 * (sent - published))
            decisions.append(1000.0 * decision)
            stops.append(1000.0 * stop)
            time.sleep(0.5)  # driving on resumes after clear_time; the next trial waits for full speed
        if not decisions:
            sys.exit("measure_stop_latency: no trial in %.0f s" % args.timeout)
        result = {}
        print("new blocker in a depth frame -> cmd_vel over %d trials (%s; frame stamped %s), ms:" % (
            len(decisions), "manager on core %s" % args.cores if args.cores else "all cores",
            "now" if args.stamp_now else "at the newest tf"))
        print("  %-36s %6s %8s %8s" % ("command", "n", "median", "p95"))
        for name, v in (("first slower command (stop decision)", decisions),
                        ("zero command (braked)", stops), ("(publish -> arrival here)", transport)):
            result[name] = {"n": len(v), "median_ms": statistics.median(v), "p95_ms": percentile(v, 95)}
            print("  %-36s %6d %8.1f %8.1f" % (name, len(v), statistics.median(v), percentile(v, 95)))
        print("  frames not stopped for: %d%s" % (len(missed), "".join("\n    " + m for m in missed)))
        result["missed"] = missed
        if args.out:
            with open(args.out, "w") as f:
                json.dump(result, f, indent=2)
        return 0 if len(decisions) == args.trials else 1


if __name__ == "__main__":
    sys.exit(main())
