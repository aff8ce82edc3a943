#!/usr/bin/env bash
# Builds one part of crustfill; incremental, so a second run is quick.
#   scripts/build.sh native   build/native (library, CLI build/native/cli/crustfill, tests)
#   scripts/build.sh wasm     build/wasm (universal core.mjs, core-single.mjs) and
#                             build/wasm-mt (threaded core-mt.*), copied to web/src/wasm/
#   scripts/build.sh asan     build/asan: native tests under ASan + UBSan
#   scripts/build.sh web      wasm, then the static site dist/ and dist/crustfill.html
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/env.sh

jobs="$(nproc)"
case "${1:-native}" in
  native)
    cmake -S . -B build/native -G Ninja -DCMAKE_BUILD_TYPE=Release "${CRUSTFILL_LAUNCHER[@]}" >/dev/null
    cmake --build build/native -j "$jobs"
    ;;
  asan)
    cmake -S . -B build/asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCRUSTFILL_SANITIZE=ON \
      -DCRUSTFILL_DEBUG_ASSERTS=ON "${CRUSTFILL_LAUNCHER[@]}" >/dev/null
    cmake --build build/asan -j "$jobs"
    ;;
  wasm)
    emcmake cmake -S . -B build/wasm -G Ninja -DCMAKE_BUILD_TYPE=Release "${CRUSTFILL_LAUNCHER[@]}" \
      -DCMAKE_CROSSCOMPILING_EMULATOR="/usr/bin/node;--no-experimental-fetch" >/dev/null
    cmake --build build/wasm -j "$jobs"
    # The threaded variant: every object of the core again with -pthread.
    emcmake cmake -S . -B build/wasm-mt -G Ninja -DCMAKE_BUILD_TYPE=Release "${CRUSTFILL_LAUNCHER[@]}" \
      -DCRUSTFILL_WASM_THREADS=ON >/dev/null
    cmake --build build/wasm-mt -j "$jobs"
    ;;
  web)
    bash scripts/build.sh wasm
    ./node_modules/.bin/vite build --config web/vite.config.js
    CRUSTFILL_SINGLE_FILE=1 ./node_modules/.bin/vite build --config web/vite.config.js
    ;;
  *)
    echo "build.sh: unknown target '$1' (native|wasm|asan|web)" >&2
    exit 2
    ;;
esac
