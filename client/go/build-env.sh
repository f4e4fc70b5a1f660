# Source this file to build the Go client in GOPATH mode against Debian's Go packages
# (golang-google-grpc-dev, golang-google-protobuf-dev, golang-google-genproto-dev, ...), which live
# under /usr/share/gocode/src; no module proxy is used or needed:
#
#     . client/go/build-env.sh [WORK_DIR]
#     cd "$VANTAGE_GO_DIR" && go vet ./... && go build ./... && go test ./...
#
# WORK_DIR (default ${VANTAGE_GO_WORK:-${TMPDIR:-/tmp}/vantage-go-$(id -u)}) holds a GOPATH whose
# src/github.com/vantage-nbv/vantage/client/go is a symlink to this folder, and the build cache.
# VANTAGE_GO_DIR is that symlink: run go there, so that ./... names the client's packages by their
# import paths. With a module proxy, use module mode instead (see README.md): this file is not
# needed then.

_vantage_go_src=$(cd "$(dirname "${BASH_SOURCE:-$0}")" && pwd -P)  # bash or zsh
_vantage_go_work=${1:-${VANTAGE_GO_WORK:-${TMPDIR:-/tmp}/vantage-go-$(id -u)}}
mkdir -p "$_vantage_go_work/gopath/src/github.com/vantage-nbv/vantage/client" \
         "$_vantage_go_work/cache" || return 1
_vantage_go_work=$(cd "$_vantage_go_work" && pwd -P)
ln -sfn "$_vantage_go_src" "$_vantage_go_work/gopath/src/github.com/vantage-nbv/vantage/client/go"

export GO111MODULE=off                                  # GOPATH mode: no go.mod, no proxy
export GOPATH="$_vantage_go_work/gopath:/usr/share/gocode"  # ours first, then Debian's tree
export GOCACHE="$_vantage_go_work/cache"
export GOPROXY=off GOFLAGS= GOENV=off
export VANTAGE_GO_DIR="$_vantage_go_work/gopath/src/github.com/vantage-nbv/vantage/client/go"
unset _vantage_go_src _vantage_go_work
