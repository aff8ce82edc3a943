#!/usr/bin/env bash
# Browser benchmark (docs/benchmarks.md, "Browser"): drop-to-rendered-filled-
# mesh time in headless Chromium for generated 40k, 200k and 1M point clouds
# against the native CLI on the same files, and main-thread long tasks.
#   bench/run-web.sh [40k,200k,1m]
set -euo pipefail
cd "$(dirname "$0")/.."
[ -x build/native/cli/crustfill ] || bash scripts/build.sh native
bash scripts/build.sh web >/dev/null
node bench/web-bench.mjs "${1:-40k,200k,1m}"
