#!/usr/bin/env bash
# make demo: the main job on the bundled data, results in $1 (default demo_out/).
#   1. one bundled 640x480 Kinect frame -> obstacle points (dpn project)
#   2. the thesis's room, simulated: the 180-degree start-up sweep (6 frames) -> world model (AWR and FRA)
#      -> polygons (convex and concave hulls, scored against the true footprints) -> a path to the door
#   3. the same bag replayed through the nodelets on simulated time, rviz running under Xvfb (screenshot)
#   4. driving: the live simulator through the move_base action to a goal behind the chairs (top-down picture of
#      the polygons, the planned lines and arcs with their safeguard circles, and the trajectory driven), then
#      the running pipeline's latency per stage
#   5. the dynamic scene: through the action past the person who paces across the robot's way
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
out="$(mkdir -p "${1:-demo_out}" && cd "${1:-demo_out}" && pwd)"
dpn="$here/scripts/dpn"
frame="$here/test/data/kinect_frame"
py=/usr/bin/python3
plot="$py $here/scripts/plot_topdown.py"
field() { $py -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2], {}, {'d': d}))" "$@"; }

echo "== 1. depth front end: one 640x480 Kinect frame -> 2D obstacle points (dpn project)"
"$dpn" project --depth "$frame/depth.png" --camera-info "$frame/camera_info.yaml" \
  --camera-pose "$(cat "$frame/camera_pose.txt")" --out "$out/points.json"
$plot --points "$out/points.json" --out "$out/points.png" --title "thesis_room frame: obstacle points in the world"
echo "   $(field "$out/points.json" 'd["counts"]["in_band"]') obstacle points of $(field "$out/points.json" 'd["counts"]["valid"]') valid depths; picture: $out/points.png"

echo "== 2. thesis room: 180-degree sweep in 6 frames -> world model -> polygons -> path"
"$dpn" simulate --scene "$here/config/scenes/thesis_room.yaml" --script "$here/config/scripts/thesis_sweep.yaml" \
  --seed 1 --out "$out/thesis_sweep.bag" --ground-truth "$out/thesis_room_truth.json" --quiet
"$dpn" project-bag --bag "$out/thesis_sweep.bag" --out "$out/sweep_points.bag" --first 6
for mode in AWR FRA; do
  for res in 0 0.01; do
    "$dpn" world-model --frames "$out/sweep_points.bag" --first 6 --mode $mode --resolution $res \
      --max-points 2000000 --out "$out/world_${mode}_${res}.json" > "$out/world_${mode}_${res}.stats.json"
  done
done
$py - "$out" <<'PY'
import json, sys
out = sys.argv[1]
n = {(m, r): json.load(open(f"{out}/world_{m}_{r}.stats.json"))["points"] for m in ("AWR", "FRA") for r in ("0", "0.01")}
print(f"   points after the sweep: every point  n_AWR = {n['AWR','0']:,}  n_FRA = {n['FRA','0']:,}  "
      f"(AWR/FRA {n['AWR','0'] / n['FRA','0']:.2f});  thesis: 52,911 / 23,940 (2.21)")
print(f"                           1 cm grid    n_AWR = {n['AWR','0.01']:,}  n_FRA = {n['FRA','0.01']:,}")
PY
for hull in ConvexHull ConcaveHull; do
  "$dpn" polygonize --points "$out/world_FRA_0.01.json" --clustering DbscanClustering --hull $hull --max-extent 1.5 \
    --out "$out/polygons_$hull.json" > /dev/null
  "$dpn" score --polygons "$out/polygons_$hull.json" --truth "$out/thesis_room_truth.json" --out "$out/score_$hull.json" > /dev/null
  echo "   $hull: $(field "$out/polygons_$hull.json" 'len(d["polygons"])') polygons, IoU with the true footprints $(field "$out/score_$hull.json" 'round(d["iou"], 3)')"
done
status=0
"$dpn" plan --polygons "$out/polygons_ConcaveHull.json" --start 0,0 --goal 5.2,0 --radius 0.25 --safety 0.4 \
  --out "$out/path.json" > /dev/null || status=$?
echo "   path to the door: $(field "$out/path.json" 'd["status"]'), $(field "$out/path.json" 'round(d.get("length", 0), 2)') m, clearance $(field "$out/path.json" 'round(d.get("min_clearance", 0), 3)') m, $(field "$out/path.json" 'len(d.get("segments", []))') lines and arcs (exit $status)"
$plot --points "$out/world_FRA_0.01.json" --polygons "$out/polygons_ConcaveHull.json" --path "$out/path.json" \
  --out "$out/plan.png" --title "thesis room after the sweep: world points, concave polygons, path to the door"
echo "   picture: $out/plan.png"

echo "== 3. replay through the nodelets (one manager), rviz under Xvfb"
"$here/scripts/rviz_snapshot.sh" "$out/thesis_sweep.bag" "$out/rviz.png" && echo "   rviz screenshot: $out/rviz.png"

echo "== 4. driving the live simulator through the move_base action to a goal behind the chairs"
drive_status=0
$py "$here/scripts/demo_drive.py" --out "$out" --goal 3.5,0.9,1.5708 || drive_status=$?
$plot --polygons "$out/drive_polygons.json" --path "$out/drive_first_plan.json" --safeguards \
  --trajectory "$out/drive.json" --out "$out/drive.png" \
  --title "thesis room, live: polygons, the first plan (its safeguard circles dotted), trajectory driven to the goal (arrow)"
echo "   $(field "$out/drive.json" '"%s (%s) after %.1f s, %.2f m driven, ended at (%.2f, %.2f, %.2f rad), %d collisions, %d plans" % (d["result"], d["text"], d["seconds"], d.get("driven_m", 0), *d.get("end", [0, 0, 0]), d["collisions"], d["plans"])')"
echo "   picture: $out/drive.png"
echo "   the running pipeline's latency (live simulator, Kinect at 30 Hz, manager on one core):"
$py "$here/scripts/measure_latency.py" --duration 10 --out "$out/latency.json" | sed 's/^/   /'
echo "== 5. the dynamic scene: past the person pacing across the robot's way (x = 2.5 m)"
$py "$here/scripts/demo_drive.py" --out "$out" --name drive_dynamic --scene "$here/config/scenes/dynamic.yaml" \
  --goal 4.5,0.5,0 --time-limit 60 || drive_status=$?
$plot --polygons "$out/drive_dynamic_polygons.json" --first-path "$out/drive_dynamic_first_plan.json" \
  --path "$out/drive_dynamic_last_plan.json" --trajectory "$out/drive_dynamic.json" --out "$out/drive_dynamic.png" \
  --title "dynamic scene, live: polygons at the end, the first plan (dashed), trajectory driven past the walker"
echo "   $(field "$out/drive_dynamic.json" '"%s (%s) after %.1f s, %.2f m driven, %d collisions" % (d["result"], d["text"], d["seconds"], d.get("driven_m", 0), d["collisions"])')"
echo "   picture: $out/drive_dynamic.png"
exit $drive_status
