#!/usr/bin/env bash
# `npm test`: installs what is missing, builds native and wasm, runs every
# test: C++ under CTest, the wasm module and worker protocol under Node's test
# runner, and the page end to end in headless Chromium (playwright-core).
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/setup.sh --browser
bash scripts/build.sh native
echo "== C++ tests (ctest)"
ctest --test-dir build/native --output-on-failure -j "$(nproc)"

bash scripts/build.sh wasm
echo "== wasm module tests (node --test)"
node --test --test-reporter=spec tests/js/

if ls tests/e2e/*.test.js >/dev/null 2>&1; then
  echo "== browser tests (node --test, playwright-core + chromium)"
  bash scripts/build.sh web >/dev/null  # dist/ and dist/crustfill.html, served/opened by the tests
  node --test --test-concurrency=1 --test-reporter=spec tests/e2e/
fi
