# Sourced by the build scripts: environment fixes Emscripten 3.1.6 needs on
# Debian (TOOLCHAIN.md), so nobody sets a variable by hand.
# Optimized emcc links need Debian's acorn module.
export NODE_PATH=/usr/share/nodejs${NODE_PATH:+:$NODE_PATH}
# The emscripten cache is read-only in Debian; keep ccache's files in the tree.
export CCACHE_DIR="${CCACHE_DIR:-$PWD/build/.ccache}"
CRUSTFILL_LAUNCHER=()
if command -v ccache >/dev/null 2>&1; then
  CRUSTFILL_LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
