#!/usr/bin/env python3
"""Latency from a new blocker in a depth frame to the stop command, in the running pipeline.

Starts bench/latency.launch with the Avoidance nodelet on a private master (an empty hall, the manager
pinned to --cores), drives to a goal 10 m ahead and back and, each time the robot drives at >= 60 % of its top
speed, sends one depth frame of its own: the simulator's latest frame with a wall painted 1 m ahead of the robot
across its way (its depths computed from the camera's tf). The simulator's frames reach the pipeline through this
script (bench/latency.launch depth_relay:=true): the painted one takes the place of the sensor's next frame in the
stream, under that frame's stamp. The frames after it show the way clear again, so the robot resumes after
~clear_time and the next trial follows (without grid fusion: the wall's lower part lies in the camera's blind zone
below its view, where the fused grid keeps what it saw). Per trial, from the moment the painted frame arrives (at
this script's own subscriber, beside the pipeline's input): the first cmd_vel that slows down (the stop decision)
and the first zero cmd_vel (the robot braked within max_linear_accel). Prints median and p95 of both and writes
them as JSON (--out)."""
import argparse
import json
import os
import statistics
import struct
import sys
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))  # private_ros, measure_latency beside this file
from measure_latency import percentile, pin  # noqa: E402
from private_ros import PrivateLaunch  # noqa: E402

BLOCK_AHEAD = 1.0          # m in front of base_footprint
BLOCK_HEIGHT = (0.2, 1.0)  # m above the floor: inside every sensible height band
BLOCK_HALF_WIDTH = 0.4     # m either side of the robot's heading
CHECK_REACH = 0.25         # m from the path within which the wall counts as on it (robot_radius, the least check)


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


def wall_on_plan(tf_buffer, fixed_frame, stamp, plan, lock):
    """Whether the planned path comes within the blocking check's reach of the wall that is painted BLOCK_AHEAD in
    front of the robot (as it stands at `stamp`)."""
    import numpy as np
    import rospy
    import tf2_ros
    try:
        tr = tf_buffer.lookup_transform(fixed_frame, "base_footprint", stamp, rospy.Duration(0.05)).transform
    except tf2_ros.TransformException:
        return False
    with lock:
        xy = plan["xy"]
    if xy is None or not len(xy):
        return False
    q = tr.rotation
    yaw = np.arctan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))
    robot = np.array([tr.translation.x, tr.translation.y])
    ahead, side = np.array([np.cos(yaw), np.sin(yaw)]), np.array([-np.sin(yaw), np.cos(yaw)])
    a, b = robot + BLOCK_AHEAD * ahead - BLOCK_HALF_WIDTH * side, robot + BLOCK_AHEAD * ahead + BLOCK_HALF_WIDTH * side
    near = xy[np.linalg.norm(xy - robot, axis=1) <= BLOCK_AHEAD + 0.5]
    if not len(near):
        return False
    t = np.clip((near - a) @ (b - a) / ((b - a) @ (b - a)), 0.0, 1.0)
    return bool(np.min(np.linalg.norm(near - (a + t[:, None] * (b - a)), axis=1)) < CHECK_REACH)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=8)
    ap.add_argument("--timeout", type=float, default=120.0, help="s for all trials")
    ap.add_argument("--cores", default="0", help="taskset CPU list for the nodelet manager; empty: no pinning")
    ap.add_argument("--sensor-cores", default="1-%d" % max(1, (os.cpu_count() or 2) - 1))
    ap.add_argument("--out", default="", help="JSON file for the figures")
    args = ap.parse_args()

    here = os.path.dirname(os.path.abspath(os.path.realpath(__file__)))
    root = os.path.dirname(here)
    scene = os.environ.get("DPN_STOP_SCENE", "empty_hall.yaml")
    launch_args = ["scene:=" + os.path.join(root, "config", "scenes", scene), "avoidance:=true",
                   "store_moving:=false",
                   "fusion:=false", "depth_relay:=true"]
    with PrivateLaunch(os.path.join(root, "bench", "latency.launch"), args=launch_args,
                       node_name="measure_stop_latency"):
        import numpy as np
        import rospy
        import tf2_ros
        from geometry_msgs.msg import PoseStamped, Twist
        from nav_msgs.msg import Path
        from sensor_msgs.msg import CameraInfo, Image
        from std_msgs.msg import String

        if args.cores:
            pin(args.cores, args.sensor_cores)
        tf_buffer = tf2_ros.Buffer(rospy.Duration(10.0))
        tf2_ros.TransformListener(tf_buffer)
        lock = threading.Lock()
        # The sensor's frames come on /sensor/camera/depth/* and are passed on to the pipeline's input, except
        # the one a trial paints, which takes its place in the stream (same stamp, same order).
        latest = {"image": None, "info": {}, "hold": False, "held": None, "queued": [], "painted": None,
                  "arrived": None, "points": None}
        commands = []  # (receive time, linear, angular)
        image_pub = rospy.Publisher("/camera/depth/image_raw", Image, queue_size=2, tcp_nodelay=True)
        info_pub = rospy.Publisher("/camera/depth/camera_info", CameraInfo, queue_size=2, tcp_nodelay=True)

        def on_sensor_image(msg):
            with lock:
                latest["image"] = msg
                if latest["hold"]:  # the first is painted, the ones after it wait for it
                    if latest["held"] is None:
                        latest["held"] = msg
                    else:
                        latest["queued"].append((image_pub, msg))
                    return
            image_pub.publish(msg)

        def on_sensor_info(msg):
            with lock:
                latest["info"][msg.header.stamp] = msg
                while len(latest["info"]) > 10:
                    del latest["info"][min(latest["info"])]
                if latest["hold"]:
                    if latest["held"] is None or latest["held"].header.stamp != msg.header.stamp:
                        latest["queued"].append((info_pub, msg))
                    return
            info_pub.publish(msg)

        def release():
            """Ends holding the sensor's frames back: passes on those that came meanwhile, in order."""
            while True:
                with lock:
                    if not latest["queued"]:
                        latest["hold"], latest["held"] = False, None
                        return
                    pub, msg = latest["queued"].pop(0)
                pub.publish(msg)

        def on_image(msg):
            now = time.monotonic()
            with lock:
                if msg.header.stamp == latest["painted"]:
                    latest["arrived"] = now  # our own frame, as the pipeline's input receives it

        def on_cmd(msg):
            with lock:
                commands.append((time.monotonic(), msg.linear.x, msg.angular.z))

        def on_points(msg):  # the header only: seq, then the stamp's secs and nsecs (little endian)
            now = time.monotonic()
            secs, nsecs = struct.unpack_from("<II", msg._buff, 4)
            with lock:
                if latest["painted"] is not None and rospy.Time(secs, nsecs) == latest["painted"]:
                    latest["points"] = now

        rospy.Subscriber("/obstacle_points", rospy.AnyMsg, on_points, queue_size=10, tcp_nodelay=True)
        rospy.Subscriber("/camera/depth/image_raw", Image, on_image, queue_size=2, tcp_nodelay=True)
        rospy.Subscriber("/sensor/camera/depth/image_raw", Image, on_sensor_image, queue_size=2, tcp_nodelay=True)
        rospy.Subscriber("/sensor/camera/depth/camera_info", CameraInfo, on_sensor_info, queue_size=10,
                         tcp_nodelay=True)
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
        plan = {"xy": None}

        def on_plan(msg):
            with lock:
                plan["xy"] = np.array([[p.pose.position.x, p.pose.position.y] for p in msg.poses]).reshape(-1, 2)

        rospy.Subscriber("/plan", Path, on_plan, queue_size=1)
        time.sleep(5.0)  # the pipeline comes up and its subscribers connect to ours
        send_goal()
        max_linear = rospy.get_param("/avoidance/max_linear", 0.4)
        fixed_frame = rospy.get_param("/avoidance/fixed_frame", "odom")

        decisions, stops, transport, projected, missed = [], [], [], [], []
        deadline = time.monotonic() + args.timeout
        while len(decisions) < args.trials and time.monotonic() < deadline:
            with lock:
                cruising = commands and abs(commands[-1][1]) >= 0.6 * max_linear
            if not cruising:
                time.sleep(0.005)
                continue
            # The sensor's next frame is held back and painted.
            with lock:
                latest["hold"], latest["held"] = True, None
            held_until = time.monotonic() + 1.0
            image = None
            while image is None and time.monotonic() < held_until:
                time.sleep(0.001)
                with lock:
                    image = latest["held"]
            info = None
            while image is not None and info is None and time.monotonic() < held_until:
                with lock:
                    info = latest["info"].get(image.header.stamp)
                time.sleep(0.001)
            painted = None
            if info is not None:
                try:
                    tr = tf_buffer.lookup_transform("base_footprint", image.header.frame_id, image.header.stamp,
                                                    rospy.Duration(0.05)).transform
                    q, p = tr.rotation, tr.translation
                    camera_in_base = (rotation(q.x, q.y, q.z, q.w), np.array([p.x, p.y, p.z]))
                    # On a bend (a detour round an earlier trial's wall) the wall ahead is beside the path.
                    if wall_on_plan(tf_buffer, fixed_frame, image.header.stamp, plan, lock):
                        painted, pixels = paint_blocker(image, info, camera_in_base)
                        if pixels < 100:
                            sys.exit("measure_stop_latency: the wall 1 m ahead is not in the camera's view")
                except tf2_ros.TransformException:
                    pass
            if painted is None:  # pass the held frame on after all
                if image is not None:
                    image_pub.publish(image)
                    if info is not None:
                        info_pub.publish(info)
                release()
                continue
            # The painted frame keeps the sensor's stamp: the pipeline has the camera's tf for it, and the
            # sensor's next frame is newer.
            with lock:
                v_before = commands[-1][1]
                latest["painted"], latest["arrived"], latest["points"] = image.header.stamp, None, None
            info_pub.publish(info)
            image_pub.publish(painted)
            release()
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
                try:
                    at = tf_buffer.lookup_transform(fixed_frame, "base_footprint", rospy.Time(0)).transform.translation
                    where = " at x = %.2f m (goal x = %.1f)" % (at.x, ends[0])
                except tf2_ros.TransformException:
                    where = ""
                missed.append("trial %d: %s, %d commands after it from %.2f m/s%s" % (
                    len(decisions) + len(missed) + 1, "seen here" if sent else "not seen here", len(after), v_before,
                    where))
                continue
            transport.append(1000.0 * (sent - published))
            with lock:
                if latest["points"] is not None:
                    projected.append(1000.0 * (latest["points"] - sent))
            decisions.append(1000.0 * decision)
            stops.append(1000.0 * stop)
            time.sleep(0.5)  # driving on resumes after clear_time; the next trial waits for full speed
        if not decisions:
            sys.exit("measure_stop_latency: no trial in %.0f s" % args.timeout)
        result = {}
        print("new blocker in a depth frame -> cmd_vel over %d trials (%s), ms:" % (
            len(decisions), "manager on core %s" % args.cores if args.cores else "all cores"))
        print("  %-36s %6s %8s %8s" % ("command", "n", "median", "p95"))
        for name, v in (("first slower command (stop decision)", decisions),
                        ("zero command (braked)", stops), ("(publish -> arrival here)", transport),
                        ("(its obstacle_points, here)", projected)):
            if not v:
                continue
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
