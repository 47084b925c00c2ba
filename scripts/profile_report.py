#!/usr/bin/env python3
"""Where the live loop's instructions go, from a callgrind profile of bench_live_loop.

Reads the callgrind output file, prints each stage's share (the inclusive cost of its entry function) and the
top functions by their own cost, with their share of the loop. Instruction counts, not times: they repeat on a
loaded machine, where timings do not.
Usage: profile_report.py callgrind.out [top_n]
"""
import re
import subprocess
import sys

STAGES = [
    ("depth", "DepthProjector::project("),
    ("world model", "WorldModel::update("),
    ("polygonize", "PolygonizerMemo::run("),
]
LINE = re.compile(r"^\s*([\d,]+)\s+\(\s*[\d.]+%\)\s+(.*)$")


def annotate(path, inclusive):
    out = subprocess.run(["callgrind_annotate", f"--inclusive={'yes' if inclusive else 'no'}", "--threshold=100",
                          path], check=True, capture_output=True, text=True).stdout
    rows = []
    for line in out.splitlines():
        m = LINE.match(line)
        if m and "PROGRAM TOTALS" not in line:
            rows.append((int(m.group(1).replace(",", "")), m.group(2)))
    return rows


def short(name):
    """file:function [object] -> function without its argument list."""
    name = re.sub(r"\s+\[[^\]]*\]$", "", name)
    name = name.split(":", 1)[1] if re.match(r"^[^:]*\.(c|cc|cpp|h|hpp|S)?:|^\?\?\?:|^\./", name) else name
    name = name.replace("(anonymous namespace)::", "")
    depth, out = 0, []
    for ch in name:  # drop the parameter list and template arguments
        if ch in "(<":
            depth += 1
        elif ch in ")>":
            depth -= 1
        elif depth == 0:
            out.append(ch)
    return "".join(out).replace("depth_polygon_nav::", "")


def main(path, top_n=25):
    inclusive = annotate(path, True)
    stages = {}
    for label, key in STAGES:
        stages[label] = max((ir for ir, name in inclusive if key in name), default=0)
    total = sum(stages.values()) or 1
    print("stage           instructions   share")
    for label, ir in stages.items():
        print(f"{label:14s} {ir:14,d}  {100.0 * ir / total:5.1f} %")
    print(f"\ntop {top_n} functions by own instructions (share of the three stages)")
    merged = {}
    for ir, name in annotate(path, False):
        key = short(name)
        merged[key] = merged.get(key, 0) + ir
    for name, ir in sorted(merged.items(), key=lambda kv: -kv[1])[:top_n]:
        print(f"{100.0 * ir / total:5.1f} %  {ir:14,d}  {name[:110]}")


if __name__ == "__main__":
    main(sys.argv[1], int(sys.argv[2]) if len(sys.argv) > 2 else 25)
