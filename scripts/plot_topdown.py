#!/usr/bin/env python3
"""Top-down picture of what dpn wrote: obstacle points, the view footprint, polygons and a path.

usage: plot_topdown.py --out FILE.png [--points points.json] [--polygons polygons.json]
                       [--path path.json] [--first-path path.json] [--safeguards]
                       [--trajectory drive.json] [--title TEXT]
--safeguards draws the whole circle of every arc of the path (the safeguard circles around polygon vertices
the planner's arcs follow); --trajectory the poses demo_drive.py recorded, and its goal.
"""
import argparse
import json
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load(path, what):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        sys.exit(f"plot_topdown: cannot read {what} file '{path}': {e}")


def arc_points(piece, step=0.02):
    cx, cy = piece["center"]
    r = piece["radius"]
    a0 = math.atan2(piece["from"][1] - cy, piece["from"][0] - cx)
    a1 = math.atan2(piece["to"][1] - cy, piece["to"][0] - cx)
    sweep = (a1 - a0) % (2 * math.pi) if piece.get("ccw", True) else -((a0 - a1) % (2 * math.pi))
    n = max(2, int(abs(sweep) * r / step) + 1)
    angles = (a0 + sweep * i / (n - 1) for i in range(n))
    return [(cx + r * math.cos(a), cy + r * math.sin(a)) for a in angles]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", required=True)
    ap.add_argument("--points")
    ap.add_argument("--polygons")
    ap.add_argument("--path")
    ap.add_argument("--first-path", help="an earlier plan, drawn dashed")
    ap.add_argument("--safeguards", action="store_true")
    ap.add_argument("--trajectory")
    ap.add_argument("--title", default="")
    a = ap.parse_args()

    fig, ax = plt.subplots(figsize=(8, 8), dpi=100)
    if a.points:
        data = load(a.points, "points")
        pts = data.get("points", [])
        if pts:
            xs, ys = zip(*pts)
            ax.scatter(xs, ys, s=0.3, c="tab:blue", label=f"obstacle points ({len(pts)})", rasterized=True)
        fp = data.get("footprint", [])
        if len(fp) > 2:
            fx, fy = zip(*(fp + fp[:1]))
            ax.plot(fx, fy, color="tab:green", lw=0.8, label="view footprint")
    if a.polygons:
        polys = load(a.polygons, "polygons").get("polygons", [])
        for i, p in enumerate(polys):
            v = p["vertices"]
            if not v:
                continue
            px, py = zip(*(v + v[:1]))
            ax.fill(px, py, alpha=0.25, color="tab:red", label="polygons" if i == 0 else None)
            ax.plot(px, py, color="tab:red", lw=1)
    for file, style, label in ((a.first_path, dict(color="gray", lw=1.0, ls="--"), "first plan"),
                               (a.path, dict(color="black", lw=1.5), "path" if not a.first_path else "last plan")):
        if not file:
            continue
        for i, piece in enumerate(load(file, "path").get("segments", [])):
            if piece["type"] == "line":
                xs, ys = zip(piece["from"], piece["to"])
            else:
                xs, ys = zip(*arc_points(piece))
                if a.safeguards:
                    ax.add_patch(plt.Circle(piece["center"], piece["radius"], fill=False, color=style["color"],
                                            lw=0.6, ls=":"))
            ax.plot(xs, ys, label=label if i == 0 else None, **style)
    if a.trajectory:
        drive = load(a.trajectory, "trajectory")
        traj = drive.get("trajectory", [])
        if traj:
            ax.plot([p[0] for p in traj], [p[1] for p in traj], color="tab:orange", lw=2, alpha=0.8,
                    label="driven (%s)" % drive.get("result", "?"))
        if "goal" in drive:
            gx, gy, gyaw = drive["goal"]
            ax.annotate("", xy=(gx + 0.3 * math.cos(gyaw), gy + 0.3 * math.sin(gyaw)), xytext=(gx, gy),
                        arrowprops=dict(arrowstyle="->", color="tab:green", lw=2))
            ax.plot([gx], [gy], "o", color="tab:green", ms=4)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m] (world)")
    ax.set_ylabel("y [m] (world)")
    ax.grid(True, lw=0.3)
    if a.title:
        ax.set_title(a.title)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="upper right", fontsize=8, markerscale=10)
    fig.tight_layout()
    fig.savefig(a.out)


if __name__ == "__main__":
    main()
