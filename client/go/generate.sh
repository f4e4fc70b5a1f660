#!/bin/sh
# Regenerates vantagepb/ (planner.pb.go, planner_grpc.pb.go) from proto/vantage/v1/planner.proto
# with Debian's protoc, protoc-gen-go (1.28.1) and protoc-gen-go-grpc. The generated code is checked
# in (so that `go get` works); the ctest go_generated_code_is_current checks it is current.
#
#     client/go/generate.sh [OUT_DIR]
#
# OUT_DIR (default: this folder) receives vantagepb/. PROTOC overrides the protoc found on PATH.
set -eu
here=$(cd "$(dirname "$0")" && pwd -P)
root=$(cd "$here/../.." && pwd -P)
out=${1:-$here}
module=github.com/vantage-nbv/vantage/client/go
mkdir -p "$out/vantagepb"
rm -f "$out/vantagepb/planner.pb.go" "$out/vantagepb/planner_grpc.pb.go"
"${PROTOC:-protoc}" --proto_path="$root/proto" \
  --go_out="$out" --go_opt=module=$module \
  --go-grpc_out="$out" --go-grpc_opt=module=$module \
  "$root/proto/vantage/v1/planner.proto"
