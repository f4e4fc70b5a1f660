#!/usr/bin/env bash
# vantage-sim against a real vantage-server over loopback, and its error messages.
# Usage: vantage_sim_e2e.sh SERVER_BINARY SIM_BINARY
set -euo pipefail
server=$1
sim=$2
work=$(mktemp -d)
"$server" --listen 127.0.0.1:0 --threads 2 > "$work/port" 2> "$work/log" &
pid=$!
trap 'kill "$pid" 2>/dev/null || true; rm -rf "$work"' EXIT
for _ in $(seq 100); do grep -q "listening on" "$work/port" && break; sleep 0.1; done
address=$(sed -n 's/.*listening on //p' "$work/port")

fail() { echo "FAIL: $*"; exit 1; }

"$sim" --server "$address" --object cup --size 0.3 --max-views 3 --resolution 0.02 \
  --sensor 64x48 --params count=16 --out "$work/out" > "$work/sim.out"
grep -q "view  3/3" "$work/sim.out" || fail "no progress line for view 3"
grep -q "final coverage" "$work/sim.out" || fail "no final line"
for file in summary.json coverage.csv coverage.svg model.bt; do
  [ -s "$work/out/$file" ] || fail "missing $file"
done
grep -q '"final_coverage"' "$work/out/summary.json" || fail "summary.json has no final_coverage"
[ "$(wc -l < "$work/out/coverage.csv")" -eq 4 ] || fail "coverage.csv should have 3 views"
grep -q "rpc=PlanViews session=" "$work/log" || fail "the server logged no PlanViews"

# Errors: one line, non-zero exit.
expect_error() {
  local text=$1
  shift
  if "$sim" "$@" > "$work/err.out" 2> "$work/err"; then fail "$* succeeded"; fi
  [ "$(wc -l < "$work/err")" -eq 1 ] || fail "$*: not one line: $(cat "$work/err")"
  grep -q "$text" "$work/err" || fail "$*: expected '$text', got: $(cat "$work/err")"
}
expect_error "does not exist" --in-process --object "$work/missing.ply"
echo "not a mesh" > "$work/bad.xyzw"
expect_error "cannot read mesh" --in-process --object "$work/bad.xyzw"
expect_error "cannot reach vantage-server at 127.0.0.1:1" --server 127.0.0.1:1 --object cup
expect_error "exactly one of --server" --object cup
expect_error "takes 'colour'" --in-process --object cup --params colour=red
echo "vantage-sim end to end: 1 passed, 0 failed"
