#!/usr/bin/env bash
# A second, smaller build: vantage-sim without the server (the client needs only core, sim and the
# wire library) and without the AVX-512 walk (as on an ARM board: the scalar walk alone). Then a
# short reconstruction in process, which must say it ran the scalar walk.
set -euo pipefail
source_dir=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake -S "$source_dir" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DVANTAGE_BUILD_SERVER=OFF -DVANTAGE_BUILD_TESTS=OFF -DVANTAGE_BUILD_BENCH=OFF \
  -DVANTAGE_AVX512_WALK=OFF -DVANTAGE_WERROR=ON > "$work/configure.log" ||
  { cat "$work/configure.log"; exit 1; }
cmake --build "$work/build" -j "${JOBS:-2}" --target vantage-sim > "$work/build.log" ||
  { tail -50 "$work/build.log"; exit 1; }
if [ -e "$work/build/server" ]; then
  echo "the server was built although VANTAGE_BUILD_SERVER=OFF"
  exit 1
fi
output=$("$work/build/client/sim/vantage-sim" --in-process --object torus --size 0.3 \
  --resolution 0.02 --sensor 48x36 --max-views 3 --samples 2000 --out "$work/out")
echo "$output"
grep -q "ray walk scalar" <<< "$output" || { echo "vantage-sim did not run the scalar walk"; exit 1; }
grep -q "final coverage" <<< "$output"
