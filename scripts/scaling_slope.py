#!/usr/bin/env python3
"""Log-log slope of benchmark time against problem size.

Reads Google Benchmark JSON files and, for every benchmark family named "<Case>__<impl>/<N>", fits
log(time) = slope * log(N) + c by least squares over its sizes. A slope of 1 is linear scaling.
Usage: scaling_slope.py bench_out/bench_clustering.json [...]
"""
import json
import math
import sys
from collections import defaultdict


def main(paths):
    series = defaultdict(list)
    units = {}
    for path in paths:
        with open(path) as f:
            data = json.load(f)
        for b in data.get("benchmarks", []):
            if b.get("aggregate_name", "median") != "median":
                continue
            name = b.get("run_name", b["name"]).replace("_median", "")
            family, _, arg = name.partition("/")
            if not arg.isdigit():
                continue
            series[family].append((int(arg), b["real_time"]))
            units[family] = b.get("time_unit", "ns")
    for family, points in sorted(series.items()):
        points.sort()
        if len(points) < 2:
            continue
        xs = [math.log(n) for n, _ in points]
        ys = [math.log(t) for _, t in points]
        mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
        slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
        sizes = ", ".join(f"{n}:{t:.3g}" for n, t in points)
        print(f"{family:40s} slope {slope:5.2f}   ({sizes}, time in {units[family]})")


if __name__ == "__main__":
    main(sys.argv[1:])
