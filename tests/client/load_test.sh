#!/usr/bin/env bash
# vantage-load against a real vantage-server on loopback: 16 clients on their own sessions and 2
# sharing one, for 30 s; no call may fail, and the server's memory must come back to within 10 %
# of what it was at the start once every session is deleted.
# Usage: load_test.sh SERVER_BINARY LOAD_BINARY
set -euo pipefail
server=$1
load=$2
work=$(mktemp -d)
"$server" --listen 127.0.0.1:0 --threads 2 --log-level warning > "$work/port" 2> "$work/log" &
pid=$!
trap 'kill "$pid" 2>/dev/null || true; rm -rf "$work"' EXIT
for _ in $(seq 100); do grep -q "listening on" "$work/port" && break; sleep 0.1; done
address=$(sed -n 's/.*listening on //p' "$work/port")
"$load" --server "$address" --clients 16 --shared 2 --seconds 30 --server-pid "$pid" \
  --require-no-errors --max-memory-growth 0.10
