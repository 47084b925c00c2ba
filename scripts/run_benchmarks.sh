#!/usr/bin/env bash
# Runs every bench_* binary in $1, writes Google Benchmark JSON to $2, and prints the side-by-side ratios.
set -euo pipefail
bindir="$1"; out="$2"
mkdir -p "$out"
shopt -s nullglob
for b in "$bindir"/bench_*; do
  # Only the benchmark binaries: catkin also puts relays of scripts/*.py here.
  [[ -x "$b" && "$b" != *.py ]] || continue
  name=$(basename "$b")
  echo "== $name"
  "$b" --benchmark_repetitions="${BENCH_REPETITIONS:-5}" --benchmark_report_aggregates_only=true \
       --benchmark_out="$out/$name.json" --benchmark_out_format=json ${BENCH_ARGS:-}
done
/usr/bin/python3 "$(dirname "$0")/benchmark_report.py" "$out"/*.json | tee "$out/summary.txt"
/usr/bin/python3 "$(dirname "$0")/scaling_slope.py" "$out"/*.json | tee -a "$out/summary.txt"
# The running pipeline's latency per stage (median, p95), on one core; skipped with BENCH_LATENCY=0.
if [[ "${BENCH_LATENCY:-1}" != 0 ]]; then
  echo "== pipeline latency"
  /usr/bin/python3 "$(dirname "$0")/measure_latency.py" --out "$out/latency.json" | tee -a "$out/summary.txt"
  echo "== new blocker -> stop"
  /usr/bin/python3 "$(dirname "$0")/measure_stop_latency.py" --out "$out/stop_latency.json" | tee -a "$out/summary.txt"
fi
