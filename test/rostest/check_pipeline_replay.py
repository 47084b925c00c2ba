#!/usr/bin/env python3
"""Plays a simulated thesis_room sweep through the whole pipeline and checks what it ends with: a world
model, polygons around the furniture, and a path to the door that keeps the robot's radius from every true
obstacle footprint the sweep could see (checked here, independently of the planner, on the published
nav_msgs/Path)."""
import json
import math
import os
import shutil
import subprocess
import tempfile
import threading
import time
import unittest

import rospkg
import rospy
import rostest
from catkin.find_in_workspaces import find_in_workspaces
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Path
from sensor_msgs.msg import PointCloud2

from depth_polygon_nav.msg import LineArcPath, ObstaclePolygonArray

GOAL = (5.2, 0.0)
ROBOT_RADIUS = 0.25  # config/planner.yaml
SEEN_RANGE = 4.0     # the sweep keeps depths to 3.5 m; true obstacles beyond are not in the model


def segment_distance(p, a, b):
    dx, dy = b[0] - a[0], b[1] - a[1]
    l2 = dx * dx + dy * dy
    u = 0.0 if l2 == 0 else max(0.0, min(1.0, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2))
    return math.hypot(a[0] + u * dx - p[0], a[1] + u * dy - p[1])


def inside(p, v):
    x, y = p
    c = False
    for i in range(len(v)):
        (ax, ay), (bx, by) = v[i], v[i - 1]
        if (ay > y) != (by > y) and x < (bx - ax) * (y - ay) / (by - ay) + ax:
            c = not c
    return c


def clearance(p, polygon):
    if len(polygon) >= 3 and inside(p, polygon):
        return 0.0
    return min(segment_distance(p, polygon[i], polygon[i - 1]) for i in range(len(polygon)))


class PipelineReplay(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        pkg = rospkg.RosPack().get_path("depth_polygon_nav")
        dpn = find_in_workspaces(["libexec"], "depth_polygon_nav", "dpn", first_matching_workspace_only=True)[0]
        cls.dir = tempfile.mkdtemp(prefix="dpn_pipeline_")
        bag = os.path.join(cls.dir, "thesis_sweep.bag")
        truth = os.path.join(cls.dir, "truth.json")
        subprocess.check_call([dpn, "simulate", "--scene", pkg + "/config/scenes/thesis_room.yaml",
                               "--script", pkg + "/config/scripts/thesis_sweep.yaml", "--out", bag,
                               "--seed", "2", "--ground-truth", truth, "--quiet"])
        cls.truth = [p["vertices"] for p in json.load(open(truth))["polygons"]]
        cls.lock = threading.Lock()
        cls.world = None
        cls.polygons = None
        cls.paths = []
        cls.segments = []
        rospy.Subscriber("/world_points", PointCloud2, lambda m: setattr(cls, "world", m))
        rospy.Subscriber("/polygons", ObstaclePolygonArray, lambda m: setattr(cls, "polygons", m))
        rospy.Subscriber("/plan", Path, lambda m: cls.paths.append(m))
        rospy.Subscriber("/plan_segments", LineArcPath, lambda m: cls.segments.append(m))
        goal_pub = rospy.Publisher("/move_base_simple/goal", PoseStamped, queue_size=1, latch=True)
        time.sleep(2.0)  # the nodelets and these subscriptions connect before playback starts
        player = subprocess.Popen(["rosbag", "play", "--clock", "-q", bag])
        # The sweep's six frames end at t = 16 s of bag time (the bag starts at 10 s): then ask for the door.
        deadline = time.time() + 60
        while time.time() < deadline and (rospy.get_time() < 17.0 or cls.polygons is None):
            time.sleep(0.1)
        goal = PoseStamped()
        goal.header.frame_id = "map"  # rviz sends map; the planner works in odom
        goal.pose.position.x, goal.pose.position.y = GOAL
        goal.pose.orientation.w = 1.0
        goal_pub.publish(goal)
        player.wait(timeout=120)
        time.sleep(2.0)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, ignore_errors=True)

    def test_world_and_polygons(self):
        self.assertIsNotNone(self.world, "no world_points")
        self.assertGreater(self.world.width * self.world.height, 10000)
        self.assertIsNotNone(self.polygons, "no polygons")
        self.assertGreaterEqual(len(self.polygons.polygons), 5)
        # The two chairs (centres from config/scenes/thesis_room.yaml) are each covered by a polygon.
        for chair in [(1.6, 0.62), (2.9, -0.62)]:
            covered = any(len(p.polygon.points) >= 3 and inside(chair, [(q.x, q.y) for q in p.polygon.points])
                          for p in self.polygons.polygons)
            self.assertTrue(covered, f"no polygon over the chair at {chair}")

    def test_path_to_the_door_is_safe(self):
        paths = [p for p in self.paths if p.poses]
        self.assertTrue(paths, "no non-empty plan published")
        path = paths[-1]
        self.assertEqual(path.header.frame_id, "odom")
        end = path.poses[-1].pose.position
        self.assertLess(math.hypot(end.x - GOAL[0], end.y - GOAL[1]), 0.02)
        start = path.poses[0].pose.position
        seen = [v for v in self.truth
                if min(math.hypot(x - start.x, y - start.y) for x, y in v) < SEEN_RANGE]
        self.assertGreater(len(seen), 3)
        worst = min(clearance((q.pose.position.x, q.pose.position.y), v) for q in path.poses for v in seen)
        # Poses are sampled every 5 cm along lines and arcs; the world model's points lie within a few
        # centimetres of the true surfaces.
        self.assertGreater(worst, ROBOT_RADIUS - 0.05, f"path comes {worst:.3f} m from a true obstacle")
        self.assertTrue(self.segments and self.segments[-1].pieces, "no line/arc path published")


if __name__ == "__main__":
    rospy.init_node("check_pipeline_replay")
    rostest.rosrun("depth_polygon_nav", "pipeline_replay_checks", PipelineReplay)
