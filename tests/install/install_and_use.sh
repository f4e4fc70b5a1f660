#!/usr/bin/env bash
# Installs the build's core library into a temporary prefix, then configures, builds and runs a
# small project outside the tree against it with find_package(vantage).
set -euo pipefail
build_dir=$1
source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/prefix" > "$work/install.log"
test -f "$work/prefix/lib/cmake/vantage/vantageConfig.cmake"
test -f "$work/prefix/include/vantage/planner.h"
# The installed headers are the public ones: no OctoMap, no SIMD internals.
if grep -rl "octomap/\|immintrin" "$work/prefix/include/vantage"; then
  echo "an installed header includes OctoMap or intrinsics"
  exit 1
fi
cmake -S "$source_dir/tests/install/outside_project" -B "$work/outside" -G Ninja \
  -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure.log" || { cat "$work/configure.log"; exit 1; }
cmake --build "$work/outside" > "$work/build.log" || { cat "$work/build.log"; exit 1; }
"$work/outside/outside"
