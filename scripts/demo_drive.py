#!/usr/bin/env python3
"""Drives the live simulator through the move_base action and writes what happened.

Starts launch/sim_drive.launch (scene simulator, pipeline, avoidance) on a private master, sends one goal in
map with a heading, and until the goal ends records the robot's pose in map, the polygons, every distinct plan
and the simulator's collision flag. Writes into --out: NAME.json (result, time, trajectory, collisions),
NAME_polygons.json and NAME_first_plan.json / NAME_last_plan.json in the dpn tool's formats, for
plot_topdown.py (NAME: --name, default drive).
Exits 1 when the goal does not end SUCCEEDED or the robot touched something."""
import argparse
import json
import math
import os
import sys
import threading

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))  # private_ros beside this file
from private_ros import PrivateLaunch  # noqa: E402


def pieces_to_json(msg):
    out = []
    for p in msg.pieces:
        if p.type == p.LINE:
            out.append({"type": "line", "from": [getattr(p, "from_").x, getattr(p, "from_").y],
                        "to": [p.to.x, p.to.y]})
        else:
            out.append({"type": "arc", "center": [p.center.x, p.center.y], "radius": p.radius,
                        "from": [getattr(p, "from_").x, getattr(p, "from_").y], "to": [p.to.x, p.to.y],
                        "ccw": p.ccw})
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, help="directory for drive.json, polygons.json, path*.json")
    ap.add_argument("--scene", default="", help="scene YAML (default: the launch file's, thesis_room)")
    ap.add_argument("--goal", default="3.5,0.9,1.5708", help="x,y,yaw in map")
    ap.add_argument("--time-limit", type=float, default=90.0, help="s of simulated time for the goal")
    ap.add_argument("--name", default="drive", help="prefix of the files written")
    args = ap.parse_args()
    try:
        gx, gy, gyaw = (float(v) for v in args.goal.split(","))
    except ValueError:
        sys.exit("demo_drive: --goal must be x,y,yaw, got '%s'" % args.goal)
    os.makedirs(args.out, exist_ok=True)
    launch_args = ["scene:=" + args.scene] if args.scene else []
    with PrivateLaunch("depth_polygon_nav", "sim_drive.launch", launch_args, "demo_drive"):
        import actionlib
        import rospy
        import tf2_ros
        from actionlib_msgs.msg import GoalStatus
        from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
        from std_msgs.msg import Bool

        from depth_polygon_nav.msg import LineArcPath, ObstaclePolygonArray

        lock = threading.Lock()
        rec = {"plans": [], "polygons": None, "collisions": 0, "touching": False}

        def on_plan(msg):
            with lock:
                pieces = pieces_to_json(msg)
                if pieces and (not rec["plans"] or rec["plans"][-1] != pieces):
                    rec["plans"].append(pieces)

        def on_polygons(msg):
            with lock:
                rec["polygons"] = {"frame": msg.header.frame_id, "polygons": [
                    {"vertices": [[q.x, q.y] for q in p.polygon.points]} for p in msg.polygons]}

        def on_collision(msg):
            with lock:
                if msg.data and not rec["touching"]:
                    rec["collisions"] += 1
                rec["touching"] = msg.data

        rospy.Subscriber("/plan_segments", LineArcPath, on_plan, queue_size=10)
        rospy.Subscriber("/polygons", ObstaclePolygonArray, on_polygons, queue_size=1)
        rospy.Subscriber("/scene_simulator/collision", Bool, on_collision, queue_size=10)
        buffer = tf2_ros.Buffer()
        tf2_ros.TransformListener(buffer)
        client = actionlib.SimpleActionClient("/move_base", MoveBaseAction)
        if not client.wait_for_server(rospy.Duration(60.0)):
            sys.exit("demo_drive: no move_base action server came up")
        rospy.sleep(2.0)  # the head's first frames reach the world model
        goal = MoveBaseGoal()
        goal.target_pose.header.frame_id = "map"
        goal.target_pose.header.stamp = rospy.Time.now()
        goal.target_pose.pose.position.x, goal.target_pose.pose.position.y = gx, gy
        orientation = goal.target_pose.pose.orientation
        orientation.z, orientation.w = math.sin(gyaw / 2), math.cos(gyaw / 2)
        trajectory = []
        sent = rospy.get_time()
        client.send_goal(goal)
        while not rospy.is_shutdown() and rospy.get_time() - sent < args.time_limit:
            try:
                t = buffer.lookup_transform("map", "base_footprint", rospy.Time(0))
                p, q = t.transform.translation, t.transform.rotation
                yaw = math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))
                if not trajectory or math.hypot(p.x - trajectory[-1][0], p.y - trajectory[-1][1]) > 0.01 or \
                        abs(math.remainder(yaw - trajectory[-1][2], 2 * math.pi)) > 0.02:
                    trajectory.append([p.x, p.y, yaw])
            except (tf2_ros.LookupException, tf2_ros.ExtrapolationException, tf2_ros.ConnectivityException):
                pass
            if client.wait_for_result(rospy.Duration(0.1)):
                break
        state = client.get_state()
        if state not in (GoalStatus.SUCCEEDED, GoalStatus.ABORTED, GoalStatus.PREEMPTED):
            client.cancel_goal()
        rospy.sleep(1.0)  # cmd_vel falls silent, the last pose arrives
        with lock:
            names = {GoalStatus.SUCCEEDED: "SUCCEEDED", GoalStatus.ABORTED: "ABORTED",
                     GoalStatus.PREEMPTED: "PREEMPTED"}
            drive = {"goal": [gx, gy, gyaw], "result": names.get(state, "not finished"),
                     "text": client.get_goal_status_text(), "seconds": rospy.get_time() - sent,
                     "trajectory": trajectory, "collisions": rec["collisions"], "plans": len(rec["plans"])}
            if trajectory:
                end = trajectory[-1]
                drive["end"] = end
                drive["driven_m"] = sum(math.hypot(b[0] - a[0], b[1] - a[1])
                                        for a, b in zip(trajectory, trajectory[1:]))
            with open(os.path.join(args.out, args.name + ".json"), "w") as f:
                json.dump(drive, f, indent=1)
            with open(os.path.join(args.out, args.name + "_polygons.json"), "w") as f:
                json.dump(rec["polygons"] or {"polygons": []}, f)
            for name, plan in (("_first_plan.json", rec["plans"][:1]), ("_last_plan.json", rec["plans"][-1:])):
                with open(os.path.join(args.out, args.name + name), "w") as f:
                    json.dump({"segments": plan[0] if plan else []}, f)
    ok = drive["result"] == "SUCCEEDED" and drive["collisions"] == 0
    print("demo_drive: goal (%.2f, %.2f, %.2f rad) %s after %.1f s, %d collisions, %d plans" % (
        gx, gy, gyaw, drive["result"], drive["seconds"], drive["collisions"], drive["plans"]))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
