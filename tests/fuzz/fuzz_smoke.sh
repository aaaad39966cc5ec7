#!/usr/bin/env bash
# Builds the libFuzzer target with clang (a separate tree) and fuzzes it:
#   fuzz_smoke.sh SOURCE_DIR BUILD_DIR SECONDS
# The long run is the same with more seconds, e.g. 3600. Prints libFuzzer's
# statistics (executions, coverage); exits non-zero on any finding.
set -euo pipefail
src="$1"; build="$2"; seconds="${3:-60}"
cmake -S "$src" -B "$build" -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSHUTTLE_FUZZ=ON -DSHUTTLE_BUILD_BENCHMARKS=OFF \
  -DSHUTTLE_SANITIZE=address,undefined >/dev/null
cmake --build "$build" -j2 --target request_fuzzer
corpus="$build/fuzz-corpus"
mkdir -p "$corpus"
cp -n "$src"/tests/fuzz/corpus/* "$corpus"/ 2>/dev/null || true
"$build/tests/fuzz/request_fuzzer" "$corpus" -max_total_time="$seconds" -timeout=10 \
  -artifact_prefix="$build/" \
  -rss_limit_mb=2048 -max_len=4096 -print_final_stats=1
