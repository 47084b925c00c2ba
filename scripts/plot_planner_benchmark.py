#!/usr/bin/env python3
"""Plot a `dpn benchmark-planners` report: length, time, clearance and success per planner per scenario.

usage: plot_planner_benchmark.py REPORT.json OUT.png
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(report_path, png_path):
    rows = json.load(open(report_path))["results"]
    scenarios = list(dict.fromkeys(r["scenario"] for r in rows))
    planners = list(dict.fromkeys(r["planner"] for r in rows))
    by = {(r["scenario"], r["planner"]): r for r in rows}
    fig, axes = plt.subplots(2, 2, figsize=(13, 8))
    width = 0.8 / max(1, len(planners))
    xs = range(len(scenarios))
    panels = [("length", "path length [m]", False), ("time_ms", "planning time [ms]", True),
              ("clearance", "min clearance [m]", False)]
    for ax, (key, label, log) in zip(axes.flat, panels):
        for k, p in enumerate(planners):
            vals = [by.get((s, p), {}).get(key) for s in scenarios]
            vals = [v if v is not None else 0.0 for v in vals]
            ax.bar([x + k * width for x in xs], vals, width, label=p)
        ax.set_ylabel(label)
        if log:
            ax.set_yscale("log")
        ax.set_xticks([x + 0.4 - width / 2 for x in xs])
        ax.set_xticklabels(scenarios, rotation=45, ha="right", fontsize=7)
    ax = axes.flat[3]
    rates = [100.0 * sum(by[(s, p)]["success"] for s in scenarios if (s, p) in by) / len(scenarios) for p in planners]
    ax.bar(planners, rates, color=[f"C{k}" for k in range(len(planners))])
    ax.set_ylabel("success [%]")
    ax.set_ylim(0, 105)
    ax.tick_params(axis="x", rotation=30)
    axes.flat[0].legend(fontsize=8)
    fig.suptitle("planner comparison")
    fig.tight_layout()
    fig.savefig(png_path, dpi=100)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
