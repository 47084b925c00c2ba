#!/usr/bin/env python3
"""Closed loop on the live scene_simulator: the pipeline models what the Kinect sees, the Planner plans, the
Avoidance nodelet drives. After a goal is sent the robot must arrive within ~time_limit seconds of simulated
time, the Avoidance state must end 'done', and the simulator must never report a collision."""
import math
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import PoseStamped
from std_msgs.msg import Bool, String
from tf2_msgs.msg import TFMessage


class Watcher:
    def __init__(self):
        self.lock = threading.Lock()
        self.pose = None
        self.collisions = []
        self.states = []
        self.path_length = 0.0
        rospy.Subscriber("/tf", TFMessage, self.on_tf, queue_size=100)
        rospy.Subscriber("/scene_simulator/collision", Bool, self.on_collision, queue_size=10)
        rospy.Subscriber("/avoidance/state", String, self.on_state, queue_size=10)

    def on_tf(self, msg):
        for t in msg.transforms:
            if t.child_frame_id == "base_footprint":
                p = (t.transform.translation.x, t.transform.translation.y)
                with self.lock:
                    if self.pose is not None:
                        self.path_length += math.hypot(p[0] - self.pose[0], p[1] - self.pose[1])
                    self.pose = p

    def on_collision(self, msg):
        if msg.data:
            with self.lock:
                self.collisions.append((rospy.get_time(), self.pose))

    def on_state(self, msg):
        with self.lock:
            self.states.append((rospy.get_time(), msg.data, self.pose))


def wait_sim(seconds):
    end = rospy.get_time() + seconds
    while rospy.get_time() < end and not rospy.is_shutdown():
        rospy.sleep(0.05)


class AvoidanceClosedLoop(unittest.TestCase):
    def test_reaches_the_goal_without_collision(self):
        rospy.init_node("check_avoidance_closed_loop")
        goal_xy = (rospy.get_param("~goal_x"), rospy.get_param("~goal_y"))
        time_limit = rospy.get_param("~time_limit", 60.0)
        tolerance = rospy.get_param("~tolerance", 0.25)
        watcher = Watcher()
        goal_pub = rospy.Publisher("/move_base_simple/goal", PoseStamped, queue_size=1, latch=True)
        t0 = time.time()
        while rospy.get_time() == 0 and time.time() - t0 < 30:  # until the simulator's /clock arrives
            time.sleep(0.05)
        self.assertGreater(rospy.get_time(), 0.0, "no /clock from the simulator")
        wait_sim(rospy.get_param("~settle_time", 2.0))  # a few frames into the world model
        self.assertIsNotNone(watcher.pose, "no world -> base_footprint on /tf")

        goal = PoseStamped()
        goal.header.frame_id = "map"  # rviz sends map; the planner works in odom
        goal.header.stamp = rospy.Time.now()
        goal.pose.position.x, goal.pose.position.y = goal_xy
        goal.pose.orientation.w = 1.0
        goal_pub.publish(goal)
        sent = rospy.get_time()

        arrived_at = None
        while rospy.get_time() - sent < time_limit and not rospy.is_shutdown():
            with watcher.lock:
                pose = watcher.pose
                state = watcher.states[-1][1] if watcher.states else None
            if pose is None:
                rospy.sleep(0.1)
                continue
            if math.hypot(pose[0] - goal_xy[0], pose[1] - goal_xy[1]) < tolerance and state == "done":
                arrived_at = rospy.get_time()
                break
            rospy.sleep(0.1)
        wait_sim(1.0)  # still there, still no collision

        with watcher.lock:
            pose, states, collisions = watcher.pose, list(watcher.states), list(watcher.collisions)
            driven = watcher.path_length
        names = [s for _, s, _ in states]
        rospy.loginfo("avoidance states: %s", " -> ".join(
            "%s@%.1fs%s" % (s, t - sent, "" if p is None else "(%.2f,%.2f)" % p) for t, s, p in states))
        rospy.loginfo("arrived after %s s of simulated time, %.2f m driven, %.1f s wall time",
                      None if arrived_at is None else "%.1f" % (arrived_at - sent), driven, time.time() - t0)
        self.assertEqual(collisions, [], "the robot touched an obstacle")
        self.assertIsNotNone(arrived_at, "not at the goal within %.0f s (at %s, states %s)" % (time_limit, pose, names))
        self.assertLess(math.hypot(pose[0] - goal_xy[0], pose[1] - goal_xy[1]), tolerance)
        self.assertIn("following", names)
        for name in rospy.get_param("~expect_states", []):
            self.assertIn(name, names)


if __name__ == "__main__":
    rostest.rosrun("depth_polygon_nav", "avoidance_closed_loop", AvoidanceClosedLoop)
