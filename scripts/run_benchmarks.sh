#!/usr/bin/env bash
# Runs every bench_* binary in $1, writes Google Benchmark JSON to $2, and prints the side-by-side ratios.
set -euo pipefail
bindir="$1"; out="$2"
mkdir -p "$out"
shopt -s nullglob
for b in "$bindir"/bench_*; do
  [[ -x "$b" && "$b" != *.py ]] || continue  # catkin puts relays of scripts/*.py (bench_report.py) here too
  name=$(basename "$b")
  echo "== $name"
  "$b" --benchmark_repetitions="${BENCH_REPETITIONS:-5}" --benchmark_report_aggregates_only=true \
       --benchmark_out="$out/$name.json" --benchmark_out_format=json ${BENCH_ARGS:-}
done
/usr/bin/python3 "$(dirname "$0")/bench_report.py" "$out"/*.json | tee "$out/summary.txt"
