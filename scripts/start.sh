#!/usr/bin/env bash
# `npm start`: builds what is missing and serves the app on localhost.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh wasm
host="${HOST:-127.0.0.1}"
port="${PORT:-5173}"
echo "crustfill: serving on http://$host:$port/"
exec ./node_modules/.bin/vite --config web/vite.config.js --host "$host" --port "$port"
