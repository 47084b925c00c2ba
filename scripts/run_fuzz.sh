#!/usr/bin/env bash
# make fuzz: builds the libFuzzer targets of test/fuzz/ with clang in BUILD (a plain CMake project, no catkin)
# and runs each for SECONDS, starting from its committed corpus test/fuzz/corpus/<target>/ (new inputs go to
# BUILD/corpus/<target>/, crashes to BUILD/artifacts/<target>/). Ends with "N targets, M runs, K crashes"
# and fails when K > 0.
# Usage: run_fuzz.sh ROOT BUILD JOBS SECONDS
set -euo pipefail
root="$1" build="$2" jobs="$3" seconds="$4"
cmake -S "$root/test/fuzz" -B "$build" -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo > /dev/null
cmake --build "$build" -j"$jobs"
# Leaks are not reported per input: OpenCV, PCL and OMPL keep caches for the life of the process.
export ASAN_OPTIONS="detect_leaks=0"
export UBSAN_OPTIONS="print_stacktrace=1"
targets=0 runs=0 crashes=0
for bin in "$build"/fuzz_*; do
  [[ -x "$bin" && -f "$bin" ]] || continue
  name="$(basename "$bin")"
  name="${name#fuzz_}"
  seeds="$root/test/fuzz/corpus/$name"
  work="$build/corpus/$name"
  artifacts="$build/artifacts/$name"
  mkdir -p "$work" "$artifacts" "$seeds"
  log="$build/$name.log"
  "$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=4096 -print_final_stats=1 \
    -artifact_prefix="$artifacts/" "$work" "$seeds" > "$log" 2>&1 || true
  n=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  found=$(find "$artifacts" -type f | wc -l)
  echo "fuzz_$name: ${n:-0} runs, $found crashes"
  if [[ $found -gt 0 ]]; then
    grep -m1 -E 'ERROR: |runtime error|fuzz check failed|terminate called|uncaught' "$log" || true
    find "$artifacts" -type f | sed 's/^/  /'
  fi
  targets=$((targets + 1))
  runs=$((runs + ${n:-0}))
  crashes=$((crashes + found))
done
echo "$targets targets, $runs runs, $crashes crashes"
[[ $crashes -eq 0 ]]
