#!/usr/bin/env bash
# Replays a bag through the pipeline (launch/replay.launch) on simulated time with rviz under Xvfb, sends
# a goal once the sweep is done, and saves a screenshot of the rviz window.
#   scripts/rviz_snapshot.sh BAG OUT.png [GOAL_X,GOAL_Y] [SECONDS]
set -euo pipefail
bag="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
png="$2"
goal="${3:-5.2,0.0}"
seconds="${4:-14}"
port=$((20000 + RANDOM % 10000))
export ROS_MASTER_URI="http://localhost:$port"
export ROS_HOME="${ROS_HOME:-$(mktemp -d)}"
export LIBGL_ALWAYS_SOFTWARE=1
gx="${goal%,*}" gy="${goal#*,}"
rospack find depth_polygon_nav > /dev/null 2>&1 ||
  { echo "rviz_snapshot: depth_polygon_nav is not on ROS_PACKAGE_PATH (source .build/ws/devel/setup.bash)" >&2; exit 2; }
xvfb-run -a -s "-screen 0 1280x800x24" bash -c "
  roslaunch -p $port depth_polygon_nav replay.launch bag:='$bag' > '$ROS_HOME/replay.log' 2>&1 &
  launch=\$!
  sleep 9
  rostopic pub -1 /move_base_simple/goal geometry_msgs/PoseStamped \
    '{header: {frame_id: map}, pose: {position: {x: $gx, y: $gy}, orientation: {w: 1.0}}}' > /dev/null 2>&1 || true
  sleep \$(( $seconds - 9 ))
  xwd -root -silent | convert xwd:- png:'$png'
  kill -INT \$launch; wait \$launch || true
"
[[ -s "$png" ]] || { echo "rviz_snapshot: no screenshot written (see $ROS_HOME/replay.log)" >&2; exit 1; }
