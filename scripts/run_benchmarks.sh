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
# Where the live loop's time goes: bench_live_loop's stages on the real frames under callgrind (instruction counts
# repeat on a loaded machine), each stage's share and the top functions; skipped with BENCH_PROFILE=0.
if [[ "${BENCH_PROFILE:-1}" != 0 && -x "$bindir/bench_live_loop" ]] && command -v valgrind > /dev/null; then
  echo "== live loop profile (callgrind, bench_out/profile_live_loop.txt)"
  valgrind --tool=callgrind --callgrind-out-file="$out/callgrind.live_loop" \
    --toggle-collect='depth_polygon_nav::DepthProjector::project(*' --toggle-collect='depth_polygon_nav::WorldModel::update(*' \
    --toggle-collect='depth_polygon_nav::PolygonizerMemo::run(*' \
    "$bindir/bench_live_loop" --benchmark_filter='^LiveLoopReal__ours$' --benchmark_min_time=0.001 > /dev/null 2>&1
  /usr/bin/python3 "$(dirname "$0")/profile_report.py" "$out/callgrind.live_loop" > "$out/profile_live_loop.txt"
  head -40 "$out/profile_live_loop.txt" | tee -a "$out/summary.txt"
fi
# The running pipeline's latency per stage (median, p95), on one core; skipped with BENCH_LATENCY=0.
if [[ "${BENCH_LATENCY:-1}" != 0 ]]; then
  echo "== pipeline latency"
  /usr/bin/python3 "$(dirname "$0")/measure_latency.py" --out "$out/latency.json" | tee -a "$out/summary.txt"
  echo "== new blocker -> stop"
  /usr/bin/python3 "$(dirname "$0")/measure_stop_latency.py" --out "$out/stop_latency.json" | tee -a "$out/summary.txt"
fi
