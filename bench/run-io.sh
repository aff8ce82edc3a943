#!/usr/bin/env bash
# Reading and writing speed (docs/benchmarks.md, "Reading files"). Builds
# bench/io_bench.cpp against the native Release library and prints a
# Markdown table. Reads ${CRUSTFILL_DATA:-../shared/data} too when present.
set -euo pipefail
cd "$(dirname "$0")/.."
[ -f build/native/core/libcrustfill.a ] || bash scripts/build.sh native >/dev/null
out=build/native/bench
mkdir -p "$out"
g++ -std=c++17 -O2 -DNDEBUG -Icore/include bench/io_bench.cpp build/native/core/libcrustfill.a \
  -o "$out/io_bench"
data="${CRUSTFILL_DATA:-../shared/data}"
if [ -d "$data" ]; then
  "$out/io_bench" "$data"
else
  "$out/io_bench"
fi
