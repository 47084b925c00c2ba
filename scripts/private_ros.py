"""A roslaunch on a private ROS master (a free port), for scripts that run the pipeline beside anything else.

    with PrivateLaunch("depth_polygon_nav", "sim_drive.launch", ["scene:=..."], "my_node", wrap=["taskset", ...]):
        ...  # rospy is initialised as my_node on that master; the launch ends (SIGINT) on leaving

The launch's output goes to the file `log` when one is given (else nowhere).
"""
import os
import socket
import subprocess
import sys
import time


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class PrivateLaunch:
    def __init__(self, package_or_file, launch_file=None, args=(), node_name="script", wrap=(), log=None):
        self.target = [package_or_file] + ([launch_file] if launch_file else []) + list(args)
        self.node_name = node_name
        self.wrap = list(wrap)
        self.log = log
        self.process = None

    def __enter__(self):
        port = free_port()
        os.environ["ROS_MASTER_URI"] = "http://127.0.0.1:%d" % port
        # roslaunch starts the private master itself.
        out = open(self.log, "w") if self.log else subprocess.DEVNULL
        self.process = subprocess.Popen(self.wrap + ["roslaunch", "-p", str(port)] + self.target,
                                        stdout=out, stderr=subprocess.STDOUT)
        import rosgraph
        deadline = time.time() + 30
        while True:
            try:
                if rosgraph.Master("/" + self.node_name).is_online():
                    break
            except Exception:
                pass
            if self.process.poll() is not None or time.time() > deadline:
                self.stop()
                sys.exit("%s: the ROS master did not come up" % self.node_name)
            time.sleep(0.2)
        import rospy
        rospy.init_node(self.node_name, disable_signals=True)
        return self

    def stop(self):
        if self.process and self.process.poll() is None:
            self.process.send_signal(2)  # SIGINT: roslaunch stops its nodes and the master
            try:
                self.process.wait(timeout=20)
            except subprocess.TimeoutExpired:
                self.process.kill()

    def __exit__(self, *exc):
        self.stop()
        return False
