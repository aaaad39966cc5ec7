#!/usr/bin/env bash
# Generates the Python stubs of every .proto under proto/ (the directory as a
# whole: no list to forget when a proto is added) into DIR.
#   deploy/container/make-stubs.sh DIR
set -euo pipefail
out=${1:?usage: $0 DIR}
cd "$(dirname "$0")/../../proto"
mkdir -p "$out"
mapfile -t protos < <(find . -name '*.proto' -printf '%P\n' | sort)
protoc -I . --python_out="$out" --grpc_out="$out" \
  --plugin=protoc-gen-grpc="$(command -v grpc_python_plugin)" "${protos[@]}"
