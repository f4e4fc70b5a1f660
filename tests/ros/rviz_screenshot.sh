#!/usr/bin/env bash
# RViz under Xvfb: the loop over ROS with rviz:=true, screenshots once the last view is in until
# one shows the occupied-voxel markers in their blue (check_screenshot.py), every 2 s while the
# robot lingers (200 s); then the launch is stopped.
# Usage: rviz_screenshot.sh BUILD_DIR OUT.png
set -euo pipefail
build=$(cd "$1" && pwd)
out=$2
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
free_port() { /usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
master=$(free_port)
export ROS_MASTER_URI=http://127.0.0.1:$master ROS_HOSTNAME=127.0.0.1
export ROS_HOME=$work ROS_LOG_DIR=$work/log ROS_PACKAGE_PATH=$build/ros:/usr/share
export OUT=$out WORK=$work MASTER=$master PORT=$(free_port) CHECK=$here/check_screenshot.py
# shellcheck disable=SC2016
xvfb-run -a -s "-screen 0 1280x720x24" bash -c '
  roslaunch -p "$MASTER" vantage_ros loop.launch rviz:=true views:=6 linger:=200 port:="$PORT" \
    > "$WORK/launch.log" 2>&1 &
  launch=$!
  stop() { kill -INT "$launch" 2>/dev/null; wait "$launch" 2>/dev/null || true; }
  # Until the last view is in or the launch ends (its own timeouts end it); ctest bounds the rest.
  # A fixed wait here failed on a loaded machine.
  until grep -q "^view  6/6" "$WORK/launch.log"; do
    kill -0 "$launch" 2>/dev/null || break
    sleep 0.2
  done
  grep -q "^view  6/6" "$WORK/launch.log" || { cat "$WORK/launch.log"; stop; exit 1; }
  # RViz draws the latched markers once it is up; on a loaded machine that takes a while: try
  # until they show or the launch ends (the robot lingers 200 s).
  while kill -0 "$launch" 2>/dev/null; do
    sleep 2
    import -window root "$OUT"
    if /usr/bin/python3 "$CHECK" "$OUT"; then stop; exit 0; fi
  done
  stop
  exit 1
'
