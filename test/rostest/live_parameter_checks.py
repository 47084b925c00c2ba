"""What the rostest checkers share: waiting for a condition on a topic, the /diagnostics status of one
nodelet, the nodelet manager's pid and memory, and the scale of their timeouts."""
import os
import threading
import time
import xmlrpc.client

import rosgraph
import rospy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus

# Wall-time limits of the checkers are multiplied by DPN_TIME_SCALE (make test-sanitize sets it: the
# sanitizers slow everything down), so each limit keeps the value it has for an ordinary build.
TIME_SCALE = float(os.environ.get("DPN_TIME_SCALE", "1"))


def scaled(seconds):
    return seconds * TIME_SCALE


def wait_for(condition, timeout, period=0.02):
    """True once condition() holds, False after `timeout` seconds (scaled)."""
    end = time.time() + scaled(timeout)
    while time.time() < end and not rospy.is_shutdown():
        if condition():
            return True
        time.sleep(period)
    return condition()


class DiagnosticsWatch:
    """The latest /diagnostics status per hardware id (the nodelet's name, e.g. "/bad/avoidance")."""

    def __init__(self):
        self.lock = threading.Lock()
        self.latest = {}
        self.sub = rospy.Subscriber("/diagnostics", DiagnosticArray, self.on_array)

    def on_array(self, msg):
        with self.lock:
            for status in msg.status:
                self.latest[status.hardware_id] = status

    def status(self, name):
        with self.lock:
            return self.latest.get(name)

    def values(self, name):
        s = self.status(name)
        return {kv.key: kv.value for kv in s.values} if s else {}

    def wait_error(self, name, timeout=15.0):
        """The nodelet's status once it is ERROR (a parameter it cannot run with), None after `timeout`."""
        def error():
            s = self.status(name)
            return s is not None and s.level == DiagnosticStatus.ERROR
        return self.status(name) if wait_for(error, timeout) else None


def node_pid(node):
    """The process id of a running ROS node (e.g. the nodelet manager "/dpn_manager"), through its XML-RPC API."""
    caller = rospy.get_name()
    code, _, pid = xmlrpc.client.ServerProxy(rosgraph.Master(caller).lookupNode(node)).getPid(caller)
    if code != 1:
        raise RuntimeError(f"{node} did not give its pid")
    return int(pid)


def subscriptions(node):
    """The topics `node` subscribes to, as the master knows them."""
    _, subscribers, _ = rosgraph.Master(rospy.get_name()).getSystemState()
    return {topic for topic, nodes in subscribers if node in nodes}


def rss_kb(pid):
    """Resident memory of a process in kB; None once it is gone."""
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
    except OSError:
        pass
    return None
