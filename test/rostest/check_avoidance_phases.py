#!/usr/bin/env python3
"""The dynamic scene over several phases of the crossing person's walk: legs between ~goals (in map, through the
move_base action), each sent ~phase_step seconds of simulated time later in the walk than the one before. A leg
succeeds when its goal ends SUCCEEDED and the simulator reported no collision during it. Prints the success rate;
fails on any collision, and when the rate is below ~min_success (0.75 in make test, 0.95 in make drive-soak)."""
import math
import threading
import time
import unittest

import actionlib
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
from std_msgs.msg import Bool, String


class Watcher:
    def __init__(self):
        self.lock = threading.Lock()
        self.collisions = []
        self.states = []
        rospy.Subscriber("/scene_simulator/collision", Bool, self.on_collision, queue_size=10)
        rospy.Subscriber("/avoidance/state", String, self.on_state, queue_size=10)

    def on_collision(self, msg):
        if msg.data:
            with self.lock:
                self.collisions.append(rospy.get_time())

    def on_state(self, msg):
        with self.lock:
            self.states.append((rospy.get_time(), msg.data))


def wait_sim(seconds):
    end = rospy.get_time() + seconds
    while rospy.get_time() < end and not rospy.is_shutdown():
        rospy.sleep(0.05)


class AvoidancePhases(unittest.TestCase):
    def test_every_phase_reaches_its_goal(self):
        rospy.init_node("check_avoidance_phases")
        goals = rospy.get_param("~goals")  # [[x, y, yaw], ...], driven in turn
        phases = rospy.get_param("~phases", 3)
        phase_step = rospy.get_param("~phase_step", 1.3)  # s; the walk's period is about 8.9 s
        time_limit = rospy.get_param("~time_limit", 40.0)
        min_success = rospy.get_param("~min_success", 1.0)
        watcher = Watcher()
        t0 = time.time()
        while rospy.get_time() == 0 and time.time() - t0 < 30:
            time.sleep(0.05)
        client = actionlib.SimpleActionClient("/move_base", MoveBaseAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(30.0)), "no move_base action server")
        wait_sim(rospy.get_param("~settle_time", 2.0))

        results = []
        hit = False
        for k in range(phases):
            x, y, yaw = goals[k % len(goals)]
            wait_sim((k * phase_step) % 8.9)  # the person's walk moves on: the next phase
            with watcher.lock:
                collisions_before, states_before = len(watcher.collisions), len(watcher.states)
            goal = MoveBaseGoal()
            goal.target_pose.header.frame_id = "map"
            goal.target_pose.header.stamp = rospy.Time.now()
            goal.target_pose.pose.position.x, goal.target_pose.pose.position.y = x, y
            goal.target_pose.pose.orientation.z = math.sin(yaw / 2)
            goal.target_pose.pose.orientation.w = math.cos(yaw / 2)
            sent = rospy.get_time()
            client.send_goal(goal)
            finished = client.wait_for_result(rospy.Duration(time_limit))
            if not finished:
                client.cancel_goal()
                client.wait_for_result(rospy.Duration(5.0))
            state, text = client.get_state(), client.get_goal_status_text()
            with watcher.lock:
                hit = len(watcher.collisions) > collisions_before
                states = [s for _, s in watcher.states[states_before:]]
            ok = finished and state == GoalStatus.SUCCEEDED and not hit
            results.append(ok)
            rospy.loginfo("phase %d: goal (%.1f, %.1f) %s after %.1f s, state %d (%s)%s; avoidance %s", k, x, y,
                          "reached" if ok else "FAILED", rospy.get_time() - sent, state, text,
                          ", COLLISION" if hit else "", " -> ".join(states))
            if hit:  # the simulator holds a colliding robot: later legs would say nothing new
                break
        rate = sum(results) / float(phases)
        summary = "avoidance phases: %d/%d goals reached without collision (%.0f%%)" % (
            sum(results), phases, 100 * rate)
        rospy.loginfo(summary)
        print(summary, flush=True)
        self.assertFalse(hit, "%s; leg %d touched the walker" % (summary, len(results) - 1))
        self.assertGreaterEqual(rate, min_success, summary)


if __name__ == "__main__":
    rostest.rosrun("depth_polygon_nav", "avoidance_phases", AvoidancePhases)
