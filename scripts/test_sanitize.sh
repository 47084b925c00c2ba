#!/usr/bin/env bash
# make test-sanitize: the whole package (every gtest and rostest) built with AddressSanitizer and
# UndefinedBehaviorSanitizer in a workspace of its own, then run. Ends with the test summary line and
# "sanitizer: N reports" (every report is also written to <ws>/sanitizer/: AddressSanitizer's through its
# log_path; UndefinedBehaviorSanitizer's, which this toolchain prints to stderr only, are taken from the test
# output and the nodes' ROS logs).
# Usage: test_sanitize.sh ROOT WS JOBS LOCK CATKIN_ARGS...
# DPN_TIME_SCALE (default 3) stretches the wall-time limits of the rostest checkers and rostest's time-limits:
# the sanitizers make every process two to three times slower.
set -euo pipefail
root="$1" ws="$2" jobs="$3" lock="$4"
shift 4
args=("$@" -DDPN_SANITIZE=ON)
export DPN_TIME_SCALE="${DPN_TIME_SCALE:-3}"
cd "$ws"
catkin_make -j"$jobs" "${args[@]}"
catkin_make -j"$jobs" "${args[@]}" tests
reports="$ws/sanitizer"
ros_logs="${ROS_HOME:-$ws/ros_home}/log"
rm -rf "$ws/build/test_results/depth_polygon_nav" "$reports" "$ros_logs"
mkdir -p "$reports"
# Leak checking stays off: roscpp and class_loader keep their singletons until exit. Every process of the run
# (rostest's nodelet managers are Debian's binaries loading our sanitized libraries) gets the runtime first.
# The suppressions file names the one report that is not ours (Debian's nodelet at a manager's exit).
export ASAN_OPTIONS="detect_leaks=0:abort_on_error=1:log_path=$reports/asan:suppressions=$root/scripts/asan_suppressions.txt"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
status=0
# -k: a test target that fails (a gtest that aborts on a report) does not stop the others.
LD_PRELOAD="$(g++ -print-file-name=libasan.so)" flock "$lock" catkin_make -j1 "${args[@]}" run_tests -k \
  > "$ws/run_tests.log" 2>&1 || { tail -50 "$ws/run_tests.log"; status=1; }
/usr/bin/python3 "$root/scripts/test_summary.py" "$ws/build/test_results/depth_polygon_nav" || status=1
# Each UBSan report: its "runtime error:" line and the stack after it, one file per report.
find "$ws/run_tests.log" "$ros_logs" -type f -exec cat {} + 2>/dev/null | awk -v dir="$reports" '
  /runtime error:/ { n++; file = sprintf("%s/ubsan.%03d", dir, n); left = 16 }
  left > 0 { print > file; if (--left == 0) close(file) }' || true
shopt -s nullglob
found=("$reports"/*)
for f in "${found[@]}"; do
  echo "--- $f"
  head -40 "$f"
done
echo "sanitizer: ${#found[@]} reports"
[[ ${#found[@]} -eq 0 ]] || status=1
exit $status
