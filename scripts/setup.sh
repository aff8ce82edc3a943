#!/usr/bin/env bash
# Installs what this project needs on a fresh Debian 12 machine, and only what
# is missing, so it is quick when everything is there. Called by `npm start`
# (without the browser) and `npm test` (with --browser).
#   scripts/setup.sh [--browser] [--cgal]
set -euo pipefail
cd "$(dirname "$0")/.."

want_browser=0
want_cgal=0
for arg in "$@"; do
  case "$arg" in
    --browser) want_browser=1 ;;
    --cgal) want_cgal=1 ;;
    *) echo "setup.sh: unknown option $arg" >&2; exit 2 ;;
  esac
done

have_cmd() { command -v "$1" >/dev/null 2>&1; }
have_pkg() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }

need=()
have_cmd cmake || need+=(cmake)
have_cmd ninja || need+=(ninja-build)
have_cmd g++ || need+=(g++)
have_cmd emcc || need+=(emscripten)
have_pkg libeigen3-dev || need+=(libeigen3-dev)
have_pkg libgtest-dev || need+=(libgtest-dev)
have_cmd ccache || need+=(ccache)
if [ "$want_browser" = 1 ]; then
  have_cmd chromium || need+=(chromium)
fi
if [ "$want_cgal" = 1 ]; then
  have_pkg libcgal-dev || need+=(libcgal-dev)
  have_cmd /usr/bin/time || need+=(time)
  have_cmd bc || need+=(bc)
fi

if [ "${#need[@]}" -gt 0 ]; then
  echo "setup: installing ${need[*]}"
  SUDO=""
  if [ "$(id -u)" != 0 ]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q -o DPkg::Lock::Timeout=300
  $SUDO apt-get install -y -q -o DPkg::Lock::Timeout=300 "${need[@]}"
fi

# npm packages: (re)install when node_modules is missing or older than the lock.
if [ ! -f node_modules/.package-lock.json ] || [ package-lock.json -nt node_modules/.package-lock.json ]; then
  echo "setup: npm ci"
  npm ci --no-audit --no-fund
fi
