#!/bin/bash
# The big-object case: Stanford's dragon scaled to 5 m, in a 5 m workspace at 4 cm (125^3 voxels),
# seen from 6 m by a 320x240 sensor with 12 m of range, four views in process. The plan must reach
# most of the surface (83.6 % when this test was written; 75 % is the line), and the summary must
# name the object's size.
set -euo pipefail
sim=$1
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$sim" --in-process --object dragon --size 5 --resolution 0.04 --radius 6 --max-depth 12 \
  --max-views 4 --sensor 320x240 --out "$out" | tee "$out/log"
coverage=$(sed -n 's/^final coverage \([0-9.]*\) % after 4 views.*/\1/p' "$out/log")
[ -n "$coverage" ] || { echo "big_object: no final coverage after 4 views"; exit 1; }
awk -v c="$coverage" 'BEGIN { exit !(c >= 75) }' ||
  { echo "big_object: final coverage $coverage % is below 75 %"; exit 1; }
grep -q '"size": 5.0,' "$out/summary.json" ||
  { cat "$out/summary.json"; echo "big_object: the summary does not name a 5 m object"; exit 1; }
echo "big_object: $coverage % of a 5 m dragon after 4 views"
