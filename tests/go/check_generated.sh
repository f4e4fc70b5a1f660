#!/bin/sh
# client/go/vantagepb is what client/go/generate.sh makes from proto/vantage/v1/planner.proto now:
# regenerates it into a temporary folder and compares.
#
#     tests/go/check_generated.sh SOURCE_DIR   (PROTOC: the protoc to use)
set -eu
source_dir=$1
fresh=$(mktemp -d)
trap 'rm -rf "$fresh"' EXIT
"$source_dir/client/go/generate.sh" "$fresh"
if ! diff -ru "$source_dir/client/go/vantagepb" "$fresh/vantagepb"; then
  echo "client/go/vantagepb is stale: run client/go/generate.sh and check in the result" >&2
  exit 1
fi
echo "client/go/vantagepb is current"
