#!/usr/bin/env python3
"""Side by side with move_base: every system of --scenes drives the same scenes to the same goals in the same
simulator (launch/simulator.launch), one goal per simulator start, through the move_base action.

Each run has its own private ROS master and holds the rostest lock (one driving run on the machine at a time);
it runs in a child process of this script (rospy starts once per process). Per run: the goal's end state, time
to goal, path length and closest approach to the true obstacles (the simulator's ~ground_truth and ~collision,
with the true pose from tf map -> odom -> base_footprint), and the CPU time (utime + stime from /proc) of every
process the system's roslaunch started, per simulated second of the goal. Writes OUT/peer.json and OUT/peer.md.
Exits 1 when move_base cannot be found (then nothing runs)."""
import argparse
import fcntl
import json
import os
import platform
import subprocess
import sys
import time

MOVE_BASE_MISSING = ("move_base not found: build ros-planning/navigation noetic-devel 9ad6441 into a catkin "
                     "workspace and set PEER_WS=...")
LOCK = "/tmp/depth_polygon_nav-rostest.lock"


def run_list(cfg):
    """The runs of the scene file, in order: (scene, goal, phase, repeat index)."""
    runs = []
    for entry in cfg["runs"]:
        goal = [float(v) for v in entry["goal"]]
        if len(goal) == 2:
            goal.append(0.0)
        if len(goal) != 3:
            raise ValueError("goal of scene %s must be [x, y] or [x, y, yaw], got %r" % (entry["scene"], entry["goal"]))
        for phase in entry.get("phases", [0.0]):
            for k in range(int(entry.get("repeat", 1))):
                runs.append({"scene": entry["scene"], "goal": goal, "phase": float(phase), "repeat": k})
    return runs


def move_base_found():
    try:
        import rospkg
        rospkg.RosPack().get_path("move_base")
        return True
    except Exception:
        return False


def run_child(args, system, run, log_dir):
    """One run in a child process under the rostest lock; its JSON result (or a failure record). A child whose
    rospy came up on wall time (before the simulator's launch had set /use_sim_time) is run again."""
    for _ in range(3):
        result = run_child_once(args, system, run, log_dir)
        if result["state"] != "WALL_CLOCK":
            break
    return result


def run_child_once(args, system, run, log_dir):
    spec = json.dumps({"system": system, "run": run})
    name = "%s_%s_p%.1f_r%d" % (system, run["scene"], run["phase"], run["repeat"])
    with open(LOCK, "a") as lock, open(os.path.join(log_dir, name + ".log"), "w") as log:
        fcntl.flock(lock, fcntl.LOCK_EX)
        load_before = os.getloadavg()
        child = subprocess.run([sys.executable, os.path.realpath(__file__), "--scenes", args.scenes, "--one", spec,
                                "--log", os.path.join(log_dir, name)], stdout=subprocess.PIPE, stderr=log,
                               text=True, timeout=600)
        fcntl.flock(lock, fcntl.LOCK_UN)
    lines = [ln for ln in child.stdout.splitlines() if ln.startswith("{")]
    result = json.loads(lines[-1]) if lines else {"state": "CRASHED", "success": False, "error": child.returncode}
    result.update({"system": system, "run": run, "load_before": load_before, "load_after": os.getloadavg()})
    return result


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenes", required=True, help="the scene/goal list (config/peer/bench_scenes.yaml)")
    ap.add_argument("--out", default="bench_out", help="directory for peer.json, peer.md and the runs' logs")
    ap.add_argument("--systems", default="", help="comma-separated subset of the file's systems")
    ap.add_argument("--only", default="", help="comma-separated subset of the scenes")
    ap.add_argument("--one", default="", help=argparse.SUPPRESS)  # a child: one run, JSON on stdout
    ap.add_argument("--log", default="", help=argparse.SUPPRESS)
    args = ap.parse_args()
    import yaml
    with open(args.scenes) as f:
        cfg = yaml.safe_load(f)
    if args.one:
        from bench_peer_run import run_one
        print(json.dumps(run_one(cfg, json.loads(args.one), args.log)), flush=True)
        return
    if not move_base_found():
        sys.exit(MOVE_BASE_MISSING)
    systems = [s for s in cfg["systems"] if not args.systems or s in args.systems.split(",")]
    runs = [r for r in run_list(cfg) if not args.only or r["scene"] in args.only.split(",")]
    log_dir = os.path.join(args.out, "peer_logs")
    os.makedirs(log_dir, exist_ok=True)
    results = []
    started = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    for run in runs:
        for system in systems:
            r = run_child(args, system, run, log_dir)
            results.append(r)
            print("bench-peer: %-9s %-11s phase %4.1f: %s" % (system, run["scene"], run["phase"], summary_line(r)),
                  flush=True)
    meta = {"started": started, "finished": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
            "host": platform.node(), "cpus": os.cpu_count(), "command": " ".join(sys.argv)}
    with open(os.path.join(args.out, "peer.json"), "w") as f:
        json.dump({"meta": meta, "config": cfg, "results": results}, f, indent=1)
    from bench_peer_report import write_report
    write_report(os.path.join(args.out, "peer.md"), cfg, meta, results)
    print("bench-peer: wrote %s and %s" % (os.path.join(args.out, "peer.md"), os.path.join(args.out, "peer.json")))


def summary_line(r):
    if not r.get("success"):
        return "FAILED (%s)" % r.get("state")
    return "ok in %.1f s, %.2f m, closest %.2f m, cpu %.0f %%" % (
        r["time"], r["path_length"], r["closest"], 100 * r["cpu"]["all"])


if __name__ == "__main__":
    sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))
    main()
