"""The markdown report of scripts/bench_peer.py: one row per scene and system (successes, medians and ranges of
the successful runs), then every run, then the machine's load average while they ran."""
import math
import statistics


def span(values, scale=1.0, digits=1):
    """'median (min to max)' of the values, '-' when there are none."""
    values = [v * scale for v in values if v is not None and math.isfinite(v)]
    if not values:
        return "-"
    fmt = "%%.%df" % digits
    med = fmt % statistics.median(values)
    if len(values) == 1:
        return med
    return "%s (%s to %s)" % (med, fmt % min(values), fmt % max(values))


def scene_label(run):
    x, y, yaw = run["goal"]
    goal = "(%g, %g)" % (x, y) if yaw == 0 else "(%g, %g, %.2f)" % (x, y, yaw)
    return "%s %s" % (run["scene"], goal)


def summary_rows(cfg, results):
    rows, order = [], []
    for r in results:
        key = (scene_label(r["run"]), r["system"])
        if key not in order:
            order.append(key)
    for key in order:
        group = [r for r in results if (scene_label(r["run"]), r["system"]) == key]
        ok = [r for r in group if r.get("success")]
        label = cfg["systems"][key[1]].get("label", key[1])
        rows.append("| %s | %s | %d/%d | %s | %s | %s | %s | %s | %s |" % (
            key[0], label, len(ok), len(group), failures(group), span([r["time"] for r in ok]),
            span([r["path_length"] for r in ok], digits=2), span([r.get("closest") for r in group], digits=2),
            span([r["cpu"]["main"] for r in group if "cpu" in r], 100, 0),
            span([r["cpu"]["all"] for r in group if "cpu" in r], 100, 0)))
    return rows


def failures(group):
    """'2 ABORTED, 1 CONTACT (crossing_person)': how the runs that did not succeed ended."""
    counts = {}
    for r in group:
        if r.get("success"):
            continue
        what = r["state"] if r["state"] != "SUCCEEDED" else "CONTACT"
        names = sorted(set(r.get("touched", [])))
        key = what + (" (%s)" % ", ".join(names) if names else "")
        counts[key] = counts.get(key, 0) + 1
    return ", ".join("%d %s" % (n, k) for k, n in sorted(counts.items())) or "-"


def run_rows(cfg, results):
    rows = []
    for r in results:
        run = r["run"]
        cpu = r.get("cpu", {})
        touched = ", ".join(r.get("touched", [])) or r.get("contacts", "-")
        rows.append("| %s | %.1f | %d | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            run["scene"], run["phase"], run["repeat"], cfg["systems"][r["system"]].get("label", r["system"]),
            r["state"], touched, fmt(r.get("time"), "%.1f"), fmt(r.get("path_length"), "%.2f"),
            fmt(r.get("closest"), "%.2f"), fmt(cpu.get("all"), "%.0f", 100), (r.get("text") or "").replace("|", "/")))
    return rows


def fmt(value, pattern, scale=1.0):
    return "-" if value is None else pattern % (value * scale)


def write_report(path, cfg, meta, results):
    loads = [r["load_before"][0] for r in results] + [r["load_after"][0] for r in results]
    lines = [
        "# Side by side with move_base",
        "",
        "`%s`, %s to %s, %s (%d CPUs); load average (1 min) during the runs %.1f-%.1f." % (
            meta["command"], meta["started"], meta["finished"], meta["host"], meta["cpus"], min(loads), max(loads)),
        "Success: SUCCEEDED within %g s of simulated time without touching anything. Times, path lengths: the "
        "successful runs; closest approach: the gap between the %.2f m robot disc and the true obstacles (every "
        "run); CPU: utime + stime per simulated second of the goal, %% of one core, of the main node and of every "
        "process the system's launch file started: median (min to max)." % (
            cfg["time_limit"], cfg.get("robot_radius", 0.25)),
        "",
        "| scene, goal | system | success | failures | time to goal (s) | path (m) | closest approach (m) "
        "| CPU main (%) | CPU all (%) |",
        "|---|---|---|---|---|---|---|---|---|",
    ] + summary_rows(cfg, results) + [
        "",
        "## Every run",
        "",
        "| scene | phase (s) | repeat | system | end | touched | time (s) | path (m) | closest (m) "
        "| CPU all (%) | status text |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ] + run_rows(cfg, results)
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
