#!/bin/bash
# The Go client (client/go) in GOPATH mode against Debian's Go packages: gofmt, go vet, go build
# (the example command too) and go test, whose server tests run VANTAGE_SERVER.
#
#     tests/go/run_go_tests.sh SOURCE_DIR WORK_DIR
#
# WORK_DIR holds the GOPATH and the build cache (the ctest's: under the CMake binary dir).
# GO names the go command (default: go on PATH).
set -euo pipefail
source_dir=$1
work_dir=$2
go=${GO:-go}

. "$source_dir/client/go/build-env.sh" "$work_dir"
cd "$VANTAGE_GO_DIR"
"$go" version

unformatted=$("${GOFMT:-gofmt}" -l .)
if [ -n "$unformatted" ]; then
  echo "not gofmt-formatted (run gofmt -w):" >&2
  echo "$unformatted" >&2
  exit 1
fi
"$go" vet ./...
"$go" build ./...
"$go" build -o "$work_dir/bin/" ./cmd/...
"$go" test -count=1 -v ./...
