#!/usr/bin/env bash
# `npm run bench`: builds native and wasm (and the CGAL peers, installing
# libcgal-dev when missing), then runs every bench/run-*.sh in order. Each one
# prints a Markdown table; paste them into docs/benchmarks.md with the machine
# and date printed here. Data from ../shared/data is used when present.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --cgal
bash scripts/build.sh native
bash scripts/build.sh wasm
echo "# crustfill bench, $(date -u +%Y-%m-%d), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
for script in bench/run-*.sh; do
  [ -e "$script" ] || continue
  echo
  echo "## $script"
  bash "$script"
done
