"""What the live-parameter rostests share: waiting for a condition on a topic, and the /diagnostics status
of one nodelet."""
import threading
import time

import rospy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus


def wait_for(condition, timeout, period=0.02):
    """True once condition() holds, False after `timeout` seconds."""
    end = time.time() + timeout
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
