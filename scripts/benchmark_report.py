#!/usr/bin/env python3
"""Side-by-side report of Google Benchmark JSON files.

Convention: a benchmark is named "<Case>__<impl>[/args]". The impl "ours" is this package; every other
impl of the same case and args is an anchor. For each pair the report prints both medians and the ratio
anchor / ours (> 1 means ours is faster). Times are CPU time per iteration: single-threaded
benchmarks then measure their own work even while other processes share the cores.
"""
import json
import sys
from collections import defaultdict


def medians(paths):
    out = {}
    for p in paths:
        data = json.load(open(p))
        for b in data.get("benchmarks", []):
            if b.get("aggregate_name", "median") != "median":
                continue
            name = b.get("run_name", b["name"]).replace("_median", "")
            out[name] = (b["cpu_time"], b.get("time_unit", "ns"))
    return out


def main(paths):
    scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}
    cases = defaultdict(dict)
    for name, (t, unit) in medians(paths).items():
        head, _, args = name.partition("/")
        case, sep, impl = head.partition("__")
        if not sep:
            continue
        cases[(case, args)][impl] = t * scale[unit]
    for (case, args), impls in sorted(cases.items()):
        label = case + (f"/{args}" if args else "")
        ours = impls.get("ours")
        for impl, ms in sorted(impls.items()):
            line = f"{label:40s} {impl:28s} {ms:10.4f} ms"
            if ours and impl != "ours":
                line += f"   ratio {impl}/ours = {ms / ours:6.2f}x"
            print(line)


if __name__ == "__main__":
    main(sys.argv[1:])
