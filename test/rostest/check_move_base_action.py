#!/usr/bin/env python3
"""The move_base action on the live scene_simulator (thesis_room): a goal in `map` behind the chairs with a yaw
ends SUCCEEDED at that pose without a collision, and cmd_vel is silent afterwards; a goal cancelled while
driving ends PREEMPTED with the robot stopped within ~stop_time seconds (simulated)."""
import math
import threading
import time
import unittest

import actionlib
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import Twist
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
from std_msgs.msg import Bool
from tf2_msgs.msg import TFMessage


class Watcher:
    """The robot's odom pose from /tf, the simulator's collisions and every cmd_vel (sim time)."""

    def __init__(self):
        self.lock = threading.Lock()
        self.pose = None
        self.pose_time = None
        self.collisions = []
        self.commands = []
        rospy.Subscriber("/tf", TFMessage, self.on_tf, queue_size=100)
        rospy.Subscriber("/scene_simulator/collision", Bool, self.on_collision, queue_size=10)
        rospy.Subscriber("/cmd_vel", Twist, self.on_cmd, queue_size=100)

    def on_tf(self, msg):
        for t in msg.transforms:
            if t.child_frame_id == "base_footprint":
                q = t.transform.rotation
                yaw = math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))
                with self.lock:
                    self.pose = (t.transform.translation.x, t.transform.translation.y, yaw)
                    self.pose_time = rospy.get_time()

    def on_collision(self, msg):
        if msg.data:
            with self.lock:
                self.collisions.append((rospy.get_time(), self.pose))

    def on_cmd(self, msg):
        with self.lock:
            self.commands.append((rospy.get_time(), msg.linear.x, msg.angular.z))


def wait_sim(seconds):
    end = rospy.get_time() + seconds
    while rospy.get_time() < end and not rospy.is_shutdown():
        rospy.sleep(0.05)


def wait_for(condition, sim_seconds):
    end = rospy.get_time() + sim_seconds
    while rospy.get_time() < end and not rospy.is_shutdown():
        if condition():
            return True
        rospy.sleep(0.05)
    return condition()


def goal_in_map(x, y, yaw):
    goal = MoveBaseGoal()
    goal.target_pose.header.frame_id = "map"
    goal.target_pose.header.stamp = rospy.Time.now()
    goal.target_pose.pose.position.x, goal.target_pose.pose.position.y = x, y
    goal.target_pose.pose.orientation.z, goal.target_pose.pose.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
    return goal


def angle_between(a, b):
    return abs(math.atan2(math.sin(a - b), math.cos(a - b)))


class MoveBaseActionChecks(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("check_move_base_action")
        cls.watcher = Watcher()
        t0 = time.time()
        while rospy.get_time() == 0 and time.time() - t0 < 30:  # until the simulator's /clock arrives
            time.sleep(0.05)
        cls.client = actionlib.SimpleActionClient("/move_base", MoveBaseAction)
        cls.server_up = cls.client.wait_for_server(rospy.Duration(30.0))
        wait_sim(rospy.get_param("~settle_time", 2.0))  # a few frames into the world model

    def test_1_goal_with_yaw_succeeds_and_cmd_vel_falls_silent(self):
        self.assertTrue(self.server_up, "no move_base action server")
        x, y, yaw = rospy.get_param("~goal_x"), rospy.get_param("~goal_y"), rospy.get_param("~goal_yaw")
        feedback = []
        self.client.send_goal(goal_in_map(x, y, yaw), feedback_cb=lambda f: feedback.append(f))
        finished = self.client.wait_for_result(rospy.Duration(rospy.get_param("~time_limit", 60.0)))
        state, text = self.client.get_state(), self.client.get_goal_status_text()
        with self.watcher.lock:
            pose, collisions = self.watcher.pose, list(self.watcher.collisions)
        rospy.loginfo("goal ended in state %d (%s) at %s", state, text, pose)
        self.assertTrue(finished, "no result within the time limit (at %s)" % (pose,))
        self.assertEqual(state, GoalStatus.SUCCEEDED, "goal ended %d: %s" % (state, text))
        self.assertEqual(collisions, [], "the robot touched an obstacle")
        self.assertGreater(len(feedback), 5, "no feedback while driving")
        self.assertEqual(feedback[-1].base_position.header.frame_id, "odom")
        xy_tol = rospy.get_param("/avoidance/xy_goal_tolerance") + 0.05  # map = odom without drift
        yaw_tol = rospy.get_param("/avoidance/yaw_goal_tolerance") + 0.05
        self.assertLess(math.hypot(pose[0] - x, pose[1] - y), xy_tol, "not at the goal: %s" % (pose,))
        self.assertLess(angle_between(pose[2], yaw), yaw_tol, "not turned to the goal's yaw: %s" % (pose,))

        # Stopped: one zero Twist, then silence (teleop could take over).
        wait_sim(1.0)
        with self.watcher.lock:
            commands = list(self.watcher.commands)
        self.assertTrue(commands, "no cmd_vel at all")
        self.assertEqual(commands[-1][1:], (0.0, 0.0), "the last command is not a stop")
        silent_from = rospy.get_time()
        wait_sim(2.0)
        with self.watcher.lock:
            later = [c for c in self.watcher.commands if c[0] >= silent_from]
            still = self.watcher.pose
        self.assertEqual(later, [], "cmd_vel not silent after the goal")
        self.assertLess(math.hypot(still[0] - pose[0], still[1] - pose[1]), 0.02)

    def test_2_cancel_while_driving_preempts_and_stops(self):
        self.assertTrue(self.server_up, "no move_base action server")
        self.client.send_goal(goal_in_map(rospy.get_param("~cancel_x"), rospy.get_param("~cancel_y"), 0.0))

        def driving():
            with self.watcher.lock:
                return bool(self.watcher.commands) and self.watcher.commands[-1][1] > 0.15
        self.assertTrue(wait_for(driving, 30.0), "the robot never drove towards the second goal")
        cancelled = rospy.get_time()
        self.client.cancel_goal()
        self.assertTrue(self.client.wait_for_result(rospy.Duration(5.0)), "no result after the cancel")
        self.assertEqual(self.client.get_state(), GoalStatus.PREEMPTED)

        stop_time = rospy.get_param("~stop_time", 1.5)

        def stopped():
            with self.watcher.lock:
                return bool(self.watcher.commands) and self.watcher.commands[-1][1:] == (0.0, 0.0)
        self.assertTrue(wait_for(stopped, stop_time), "no stop command within %.1f s" % stop_time)
        with self.watcher.lock:
            stop_at = self.watcher.commands[-1][0]
            pose = self.watcher.pose
        self.assertLessEqual(stop_at - cancelled, stop_time)
        wait_sim(1.0)
        with self.watcher.lock:
            later = [c for c in self.watcher.commands if c[0] > stop_at]
            still, collisions = self.watcher.pose, list(self.watcher.collisions)
        self.assertEqual(later, [], "cmd_vel not silent after the cancel")
        self.assertLess(math.hypot(still[0] - pose[0], still[1] - pose[1]), 0.02, "still moving after the stop")
        self.assertEqual(collisions, [])


if __name__ == "__main__":
    rostest.rosrun("depth_polygon_nav", "move_base_action", MoveBaseActionChecks)
