"""One run of scripts/bench_peer.py: the simulator on a private master, one system's launch file beside it, one goal
through the move_base action; what happened, as a dict.

The simulator's own reports decide: ~collision (true while the robot touches something) and ~ground_truth (the
true obstacles' footprints in map), measured against the true pose (tf map -> odom -> base_footprint)."""
import math
import os
import re
import signal
import subprocess
import threading
import time

from private_ros import PrivateLaunch

CLOCK_TICKS = os.sysconf("SC_CLK_TCK")


def compose(a, b):
    """Pose a * pose b, each (x, y, yaw)."""
    c, s = math.cos(a[2]), math.sin(a[2])
    return (a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], a[2] + b[2])


def transform_pose(t):
    q = t.transform.rotation
    yaw = math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))
    return (t.transform.translation.x, t.transform.translation.y, yaw)


def segment_distance(p, a, b):
    dx, dy = b[0] - a[0], b[1] - a[1]
    n = dx * dx + dy * dy
    u = 0.0 if n == 0 else max(0.0, min(1.0, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / n))
    return math.hypot(p[0] - a[0] - u * dx, p[1] - a[1] - u * dy)


def polygon_distance(p, vertices):
    """Distance from p to the polygon (0 inside it)."""
    inside, d = False, float("inf")
    for i, a in enumerate(vertices):
        b = vertices[i - 1]
        d = min(d, segment_distance(p, a, b))
        if (a[1] > p[1]) != (b[1] > p[1]) and p[0] < a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]):
            inside = not inside
    return 0.0 if inside else d


def process_table():
    """{pid: (ppid, name, cpu seconds)} of every process in /proc."""
    table = {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open("/proc/%s/stat" % entry) as f:
                stat = f.read()
            with open("/proc/%s/cmdline" % entry, "rb") as f:
                argv = [a.decode(errors="replace") for a in f.read().split(b"\0") if a]
        except OSError:
            continue
        fields = stat[stat.rindex(")") + 2:].split()
        names = [a[len("__name:="):] for a in argv if a.startswith("__name:=")]
        name = names[0] if names else os.path.basename(argv[0]) if argv else "?"
        table[int(entry)] = (int(fields[1]), name, (int(fields[11]) + int(fields[12])) / CLOCK_TICKS)
    return table


def descendants_cpu(root):
    """{pid: (name, cpu seconds)} of every process below root (the processes a roslaunch started)."""
    table = process_table()
    children = {}
    for pid, (ppid, _, _) in table.items():
        children.setdefault(ppid, []).append(pid)
    out, todo = {}, list(children.get(root, []))
    while todo:
        pid = todo.pop()
        out[pid] = table[pid][1:]
        todo.extend(children.get(pid, []))
    return out


class Recorder:
    """The true pose, path length, closest approach and contacts while a goal is active."""

    def __init__(self, robot_radius):
        import rospy
        from std_msgs.msg import Bool
        from tf2_msgs.msg import TFMessage

        from depth_polygon_nav.msg import ObstaclePolygonArray
        self.lock = threading.Lock()
        self.radius = robot_radius
        self.map_odom, self.pose, self.active = (0.0, 0.0, 0.0), None, False
        self.path_length, self.closest, self.contacts, self.touching = 0.0, float("inf"), 0, False
        rospy.Subscriber("/tf", TFMessage, self.on_tf, queue_size=200)
        rospy.Subscriber("/scene_simulator/ground_truth", ObstaclePolygonArray, self.on_truth, queue_size=5)
        rospy.Subscriber("/scene_simulator/collision", Bool, self.on_collision, queue_size=10)

    def start(self):
        with self.lock:
            self.active = True
            self.contacts = 1 if self.touching else 0

    def stop(self):
        with self.lock:
            self.active = False

    def on_tf(self, msg):
        with self.lock:
            for t in msg.transforms:
                if t.child_frame_id == "odom":
                    self.map_odom = transform_pose(t)
                elif t.child_frame_id == "base_footprint" and t.header.frame_id == "odom":
                    pose = compose(self.map_odom, transform_pose(t))
                    if self.active and self.pose is not None:
                        self.path_length += math.hypot(pose[0] - self.pose[0], pose[1] - self.pose[1])
                    self.pose = pose

    def on_truth(self, msg):
        with self.lock:
            if not self.active or self.pose is None:
                return
            p = self.pose[:2]
            for poly in msg.polygons:
                d = polygon_distance(p, [(q.x, q.y) for q in poly.polygon.points]) - self.radius
                self.closest = min(self.closest, d)

    def on_collision(self, msg):
        with self.lock:
            if msg.data and not self.touching and self.active:
                self.contacts += 1
            self.touching = msg.data


def wait_sim(seconds):
    import rospy
    end = rospy.get_time() + seconds
    while rospy.get_time() < end and not rospy.is_shutdown():
        rospy.sleep(0.05)


def start_system(system, log_prefix):
    package, launch_file, *launch_args = system["launch"]
    log = open(log_prefix + "_system.log", "w") if log_prefix else subprocess.DEVNULL
    # ROS_MASTER_URI is the private master's (PrivateLaunch set it in this process's environment).
    return subprocess.Popen(["roslaunch", package, launch_file] + launch_args, stdout=log, stderr=subprocess.STDOUT,
                            start_new_session=True)


def stop_system(proc):
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()


def cpu_per_sim_second(before, after, sim_seconds, main_node):
    """Share of one core: of every process alive at both samples, and of the system's main node."""
    shared = [pid for pid in after if pid in before and after[pid][0] == before[pid][0]]
    used = {pid: after[pid][1] - before[pid][1] for pid in shared}
    per_name = {}
    for pid in shared:
        per_name[after[pid][0]] = per_name.get(after[pid][0], 0.0) + used[pid] / sim_seconds
    return {"all": sum(used.values()) / sim_seconds, "main": per_name.get(main_node, 0.0), "processes": per_name}


def drive_goal(client, goal, time_limit, recorder):
    """Sends the goal and waits for its end, a contact or time_limit; (state name, status text, sim seconds)."""
    import rospy
    from actionlib_msgs.msg import GoalStatus
    names = {v: k for k, v in GoalStatus.__dict__.items() if k.isupper() and isinstance(v, int)}
    sent = rospy.get_time()
    recorder.start()
    client.send_goal(goal)
    state = GoalStatus.PENDING
    while rospy.get_time() - sent < time_limit and not rospy.is_shutdown():
        state = client.get_state()
        if state not in (GoalStatus.PENDING, GoalStatus.ACTIVE) or recorder.contacts:
            break
        rospy.sleep(0.02)
    elapsed = rospy.get_time() - sent
    recorder.stop()
    text = client.get_goal_status_text()
    if state in (GoalStatus.PENDING, GoalStatus.ACTIVE):
        client.cancel_goal()
        return ("CONTACT" if recorder.contacts else "TIMEOUT"), text, elapsed
    return names.get(state, str(state)), text, elapsed


def make_goal(x, y, yaw):
    import rospy
    from move_base_msgs.msg import MoveBaseGoal
    goal = MoveBaseGoal()
    goal.target_pose.header.frame_id = "map"
    goal.target_pose.header.stamp = rospy.Time(0)  # the latest map -> odom: move_base refuses one not yet known
    goal.target_pose.pose.position.x, goal.target_pose.pose.position.y = x, y
    goal.target_pose.pose.orientation.z, goal.target_pose.pose.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
    return goal


def wait_for_clock(seconds):
    import rospy
    deadline = time.time() + seconds
    while rospy.get_time() == 0 and time.time() < deadline:
        time.sleep(0.05)
    return rospy.get_time() > 0


def run_one(cfg, spec, log_prefix):
    import rospkg
    system, run = cfg["systems"][spec["system"]], spec["run"]
    scene = os.path.join(rospkg.RosPack().get_path("depth_polygon_nav"), "config", "scenes", run["scene"] + ".yaml")
    sim_args = ["scene:=" + scene, "ground_truth_rate:=%g" % cfg.get("ground_truth_rate", 20.0)]
    sim_log = log_prefix + "_simulator.log" if log_prefix else None
    with PrivateLaunch("depth_polygon_nav", "simulator.launch", sim_args, "bench_peer", log=sim_log):
        import rospy
        if rospy.rostime.is_wallclock():  # rospy started before roslaunch had set /use_sim_time
            return {"state": "WALL_CLOCK", "success": False}
        if not wait_for_clock(30):
            return {"state": "NO_CLOCK", "success": False}
        proc = start_system(system, log_prefix)
        try:
            result = drive_run(cfg, system, run, proc)
        finally:
            stop_system(proc)
    result["touched"] = touched(sim_log)
    return result


def touched(sim_log):
    """What the simulator said the robot touched, in order (its log's warnings)."""
    if not sim_log or not os.path.exists(sim_log):
        return []
    with open(sim_log, errors="replace") as f:
        return re.findall(r"the robot touches (\S+) at t=", f.read())


def drive_run(cfg, system, run, proc):
    import actionlib
    import rospy
    from move_base_msgs.msg import MoveBaseAction
    recorder = Recorder(float(cfg.get("robot_radius", 0.25)))
    client = actionlib.SimpleActionClient("/move_base", MoveBaseAction)
    if not client.wait_for_server(rospy.Duration(60.0)):
        return {"state": "NO_ACTION_SERVER", "success": False}
    wait_sim(float(cfg.get("settle_time", 3.0)) + run["phase"])
    cpu_before, sim_before = descendants_cpu(proc.pid), rospy.get_time()
    state, text, elapsed = drive_goal(client, make_goal(*run["goal"]), float(cfg["time_limit"]), recorder)
    cpu = cpu_per_sim_second(cpu_before, descendants_cpu(proc.pid), max(1e-3, rospy.get_time() - sim_before),
                             system["main_node"])
    wait_sim(0.5)  # still moving after it reported the end?
    with recorder.lock:
        pose, contacts = recorder.pose, recorder.contacts
        closest, length = recorder.closest, recorder.path_length
    gx, gy, gyaw = run["goal"]
    yaw_error = abs(math.atan2(math.sin(pose[2] - gyaw), math.cos(pose[2] - gyaw))) if pose else None
    return {"state": state, "text": text, "success": state == "SUCCEEDED" and contacts == 0, "contacts": contacts,
            "time": elapsed, "path_length": length, "closest": closest if closest != float("inf") else None,
            "final_pose": pose, "goal_distance_after": math.hypot(pose[0] - gx, pose[1] - gy) if pose else None,
            "yaw_error_after": yaw_error, "cpu": cpu}
