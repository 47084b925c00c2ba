#!/usr/bin/env bash
# make demo: the main job on the bundled data, results in $1 (default demo_out/).
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
out="$(mkdir -p "${1:-demo_out}" && cd "${1:-demo_out}" && pwd)"
dpn="$here/scripts/dpn"
frame="$here/test/data/kinect_frame"
plot="/usr/bin/python3 $here/scripts/plot_topdown.py"

echo "== 1. depth front end: one 640x480 Kinect frame -> 2D obstacle points (dpn project)"
"$dpn" project --depth "$frame/depth.png" --camera-info "$frame/camera_info.yaml" \
  --camera-pose "$(cat "$frame/camera_pose.txt")" --out "$out/points.json"
$plot --points "$out/points.json" --out "$out/points.png" --title "thesis_room frame: obstacle points in the world"
/usr/bin/python3 - "$out/points.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
c = j["counts"]
print(f"   {c['pixels']} pixels, {c['valid']} valid depths, {c['in_band']} obstacle points in the height band "
      f"({j['time_ms']:.2f} ms)")
PY
echo "   top-down picture: $out/points.png"
