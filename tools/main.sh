#!/usr/bin/env bash
# The main job: sets the workspace up when needed, then runs what the bench has end to end.
# For now: two node processes exchange a motion-capture frame over DDS and print it.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/tools/setup.sh"
source "$root/tools/env.sh"
export ROS_AUTOMATIC_DISCOVERY_RANGE="${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}"
probe="$(ros2_prefix=$(python -c 'from ament_index_python.packages import get_package_prefix as p; print(p("bifr_bench"))'); echo "$ros2_prefix/lib/bifr_bench/msg_probe")"
frame='{"header": {"frame_id": "tracker"}, "markers": [
  {"id": 1, "position": {"x": 0.010, "y": 0.020, "z": 0.300}, "visible": true},
  {"id": 2, "position": {"x": 0.010, "y": 0.020, "z": 0.050}, "visible": true}]}'
"$probe" receive bifr_msgs/msg/MarkerFrame /mocap/markers &
receiver=$!
trap 'kill $receiver 2>/dev/null || true' EXIT
"$probe" publish bifr_msgs/msg/MarkerFrame /mocap/markers "$frame"
wait $receiver
