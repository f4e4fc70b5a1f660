#!/usr/bin/env bash
# RViz under Xvfb: the loop over ROS with rviz:=true, a screenshot once the last view is in, and a
# check that it shows the markers (blue occupied voxels, the view frusta) rather than a blank
# window. Usage: rviz_screenshot.sh BUILD_DIR OUT.png
set -euo pipefail
build=$(cd "$1" && pwd)
out=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
free_port() { /usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
master=$(free_port)
export ROS_MASTER_URI=http://127.0.0.1:$master ROS_HOSTNAME=127.0.0.1
export ROS_HOME=$work ROS_LOG_DIR=$work/log ROS_PACKAGE_PATH=$build/ros:/usr/share
export OUT=$out WORK=$work MASTER=$master PORT=$(free_port)
# shellcheck disable=SC2016
xvfb-run -a -s "-screen 0 1280x720x24" bash -c '
  roslaunch -p "$MASTER" vantage_ros loop.launch rviz:=true views:=6 linger:=10 port:="$PORT" \
    > "$WORK/launch.log" 2>&1 &
  launch=$!
  for _ in $(seq 600); do
    grep -q "^view  6/6" "$WORK/launch.log" && break
    kill -0 "$launch" 2>/dev/null || break
    sleep 0.2
  done
  grep -q "^view  6/6" "$WORK/launch.log" || { cat "$WORK/launch.log"; exit 1; }
  sleep 5  # RViz draws the latched markers
  import -window root "$OUT"
  wait "$launch" || true
'
# Blue-dominant pixels are the occupied voxels (the background is grey): there must be many.
/usr/bin/python3 - "$out" <<'PY'
import subprocess, sys
raw = subprocess.run(["convert", sys.argv[1], "-depth", "8", "rgb:-"], check=True,
                     capture_output=True).stdout
pixels = len(raw) // 3
blue = sum(1 for i in range(0, len(raw), 3)
           if raw[i + 2] > raw[i] + 60 and raw[i + 2] > raw[i + 1] + 30)
colours = len({raw[i:i + 3] for i in range(0, len(raw), 3)})
print("rviz screenshot %s: %d pixels, %d colours, %d blue (occupied voxels)"
      % (sys.argv[1], pixels, colours, blue))
sys.exit(0 if blue > 500 and colours > 50 else 1)
PY
