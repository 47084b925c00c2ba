#!/usr/bin/env bash
# make test-sanitize: the whole package (every gtest and rostest) built with AddressSanitizer and
# UndefinedBehaviorSanitizer in a workspace of its own, then run. Ends with the test summary line and
# "sanitizer: N reports" (every report is also written to <ws>/sanitizer/).
# Usage: test_sanitize.sh ROOT WS JOBS LOCK CATKIN_ARGS...
set -euo pipefail
root="$1" ws="$2" jobs="$3" lock="$4"
shift 4
args=("$@" -DDPN_SANITIZE=ON)
cd "$ws"
catkin_make -j"$jobs" "${args[@]}"
catkin_make -j"$jobs" "${args[@]}" tests
reports="$ws/sanitizer"
rm -rf "$ws/build/test_results/depth_polygon_nav" "$reports"
mkdir -p "$reports"
# Leak checking stays off: roscpp and class_loader keep their singletons until exit. Every process of the run
# (rostest's nodelet managers are Debian's binaries loading our sanitized libraries) gets the runtime first.
export ASAN_OPTIONS="detect_leaks=0:abort_on_error=1:log_path=$reports/asan"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:log_path=$reports/ubsan"
status=0
LD_PRELOAD="$(g++ -print-file-name=libasan.so)" flock "$lock" catkin_make -j1 "${args[@]}" run_tests \
  > "$ws/run_tests.log" 2>&1 || { tail -50 "$ws/run_tests.log"; status=1; }
/usr/bin/python3 "$root/scripts/test_summary.py" "$ws/build/test_results/depth_polygon_nav" || status=1
shopt -s nullglob
found=("$reports"/*)
for f in "${found[@]}"; do
  echo "--- $f"
  head -40 "$f"
done
echo "sanitizer: ${#found[@]} reports"
[[ ${#found[@]} -eq 0 ]] || status=1
exit $status
