#!/usr/bin/env bash
# Delaunay benchmark: ours (native g++ -O3 and em++ -O3 under Node) against
# CGAL's Delaunay_triangulation_3 (Epick, range insertion) on the same files.
# Prints one Markdown table. Called by scripts/bench.sh; runnable alone after
# `scripts/build.sh native`.
#   CRUSTFILL_BENCH_SIZES="100000 1000000 2000000"  point counts (default)
#   CRUSTFILL_BENCH_TORUS="200000 1000000"         jittered-grid torus sizes (grid cells; the
#                                                   browser bench's cloud, about 95% of them kept)
#   CRUSTFILL_BENCH_WASM=0                          skip the wasm runs
#   CRUSTFILL_DATA=path                             real scans (default ../shared/data)
#   CRUSTFILL_BENCH_REPEAT=5                        timed runs per input of at most 200,000
#                                                   points, after one untimed warm-up (0: one
#                                                   run, no warm-up)
#   CRUSTFILL_BENCH_REPEAT_LARGE=1                  the same for larger inputs
# Times: CPU milliseconds of the triangulation only (clock(); the machine is
# shared, so wall time is noisier), the median of the timed runs inside one
# process for ours and CGAL alike (column "runs"); wasm: wall / CPU seconds
# under Node (CPU: process.cpuUsage, all of Node's threads), timed the same
# way. wasm/native: the ratio of the wall times, then of the CPU times.
# Memory: peak resident bytes of the whole process per input point (native,
# getrusage maxrss, input included), wasm heap size per point.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/env.sh
out=bench/out
mkdir -p "$out"
sizes="${CRUSTFILL_BENCH_SIZES:-100000 1000000 2000000}"
data="${CRUSTFILL_DATA:-../shared/data}"
# The caller's repeat counts, read once: the loop below exports the one it
# chose for each input to the drivers.
repSmall="${CRUSTFILL_BENCH_REPEAT:-5}"
repLarge="${CRUSTFILL_BENCH_REPEAT_LARGE:-1}"

lib=build/native/core/libcrustfill.a
[ -f "$lib" ] || bash scripts/build.sh native >/dev/null
g++ -O3 -std=c++17 -ffp-contract=off -Icore/include bench/delaunay_bench.cpp "$lib" \
  -o "$out/delaunay_bench"

if [ ! -x "$out/cgal_delaunay" ] || [ bench/cgal_delaunay.cpp -nt "$out/cgal_delaunay" ]; then
  if ! dpkg-query -W -f='${Status}' libcgal-dev 2>/dev/null | grep -q "install ok installed"; then
    bash scripts/setup.sh --cgal >&2
  fi
  g++ -O3 -DNDEBUG -std=c++17 bench/cgal_delaunay.cpp -o "$out/cgal_delaunay" -lgmp -lmpfr
fi

wasm=0
if [ "${CRUSTFILL_BENCH_WASM:-1}" = 1 ] && command -v em++ >/dev/null 2>&1; then
  # The same driver and the Delaunay sources, compiled by Emscripten for Node
  # (TOOLCHAIN.md: -std=c++17, NODE_PATH from env.sh, no global fetch).
  # The repo's package.json says "type": "module"; this output is CommonJS.
  echo '{"type":"commonjs"}' >"$out/package.json"
  # The flags of the shipped module (wasm/CMakeLists.txt): SIMD, exceptions,
  # -flto, wasm-opt keeping LLVM's inlining.
  em++ -O3 -std=c++17 -ffp-contract=off -msimd128 -fwasm-exceptions -flto -Icore/include -Icore/src \
    core/src/predicates.cpp core/src/spatial_sort.cpp core/src/delaunay3d.cpp \
    bench/delaunay_bench.cpp -o "$out/delaunay_bench_wasm.js" \
    -sENVIRONMENT=node -sNODERAWFS=1 -sALLOW_MEMORY_GROWTH=1 -sMAXIMUM_MEMORY=4GB \
    -sBINARYEN_EXTRA_PASSES=--one-caller-inline-max-function-size=0
  wasm=1
fi

inputs=()
for n in $sizes; do
  for kind in cube sphere; do
    f="$out/$kind-$n.bin"
    [ -f "$f" ] || "$out/delaunay_bench" generate "$kind" "$n" "$f"
    inputs+=("$f")
  done
done
# The browser bench's torus (bench/web-bench-data.mjs): about 18 finite
# tetrahedra per point (rings of points on the tube's circles), so large
# cavities and long walks.
for n in ${CRUSTFILL_BENCH_TORUS-200000 1000000}; do
  f="$out/torus-$n.bin"
  [ -f "$f" ] || "$out/delaunay_bench" generate torus "$n" "$f"
  inputs+=("$f")
done
if [ -d "$data" ]; then
  for f in "$data"/points/*.xyz; do
    [ -e "$f" ] || continue
    b="$out/scan-$(basename "${f%.*}").bin"
    [ -f "$b" ] || "$out/delaunay_bench" convert "$f" "$b" || continue
    inputs+=("$b")
  done
fi

field() { sed -n "s/.* $1=\([^ ]*\).*/\1/p; s/^$1=\([^ ]*\).*/\1/p" <<<"$2" | head -1; }

echo "| input | points | runs | ours native (CPU ms) | Mpts/s | bytes/pt | ours wasm (wall / CPU s) | wasm/native (wall / CPU) | CGAL (CPU ms) | CGAL bytes/pt | ours/CGAL throughput | finite tets ours / CGAL | orient static/dynamic/exact | insphere static/dynamic/double-word/exact (SoS) |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for f in "${inputs[@]}"; do
  name="$(basename "${f%.bin}")"
  # The point count from the file's header (uint64 little endian).
  npts="$(od -An -tu8 -N8 "$f" | tr -d ' ')"
  rep="$repSmall"
  [ "$npts" -le 200000 ] || rep="$repLarge"
  export CRUSTFILL_BENCH_REPEAT="$rep"
  ours="$("$out/delaunay_bench" run "$f")"
  cgal="$("$out/cgal_delaunay" "$f")"
  runs="$(field runs "$ours")"
  [ "$runs" = "$(field runs "$cgal")" ] || runs="$runs / $(field runs "$cgal")"
  n="$(field n "$ours")"
  oc="$(field cpums "$ours")"
  cc="$(field cpums "$cgal")"
  of="$(field finite "$ours")"
  cf="$(field finite "$cgal")"
  obp="$(awk -v p="$(field peak "$ours")" -v n="$n" 'BEGIN{printf "%.0f", p/n}')"
  cbp="$(awk -v p="$(field peak "$cgal")" -v n="$n" 'BEGIN{printf "%.0f", p/n}')"
  wcol="-"
  wrat="-"
  if [ "$wasm" = 1 ]; then
    if w="$(node --no-experimental-fetch "$out/delaunay_bench_wasm.js" run "$f" 2>&1)"; then
      wms="$(field ms "$w")"
      wcpu="$(field cpums "$w")"
      wbp="$(awk -v p="$(field peak "$w")" -v n="$n" 'BEGIN{printf "%.0f", p/n}')"
      wcol="$(awk -v m="$wms" -v c="$wcpu" -v b="$wbp" 'BEGIN{printf "%.2f / %.2f (heap %s B/pt)", m/1000, c/1000, b}')"
      wrat="$(awk -v w="$wms" -v o="$(field ms "$ours")" -v wc="$wcpu" -v oc="$(field cpums "$ours")" \
        'BEGIN{printf "%.2fx / %.2fx", o/w, oc/wc}')"
    else
      wcol="failed ($(grep -o 'Aborted([^)]*)\|RuntimeError[^.]*' <<<"$w" | head -1))"
    fi
  fi
  IFS=/ read -r oCalls oS oD oE <<<"$(field orient "$ours")"
  IFS=/ read -r iCalls iS iD iW iE <<<"$(field insphere "$ours")"
  sos="$(field sos "$ours")"
  pct() { awk -v a="$1" -v b="$2" 'BEGIN{ if (b > 0) printf "%.1f%%", 100*a/b; else printf "-" }'; }
  agree="$of / $cf"
  [ "$of" = "$cf" ] || agree="$agree (differ)"
  printf "| %s | %s | %s | %.1f | %.2f | %s | %s | %s | %.1f | %s | %.2fx | %s | %s / %s / %s | %s / %s / %s / %s (%s) |\n" \
    "$name" "$n" "$runs" "$oc" \
    "$(awk -v m="$oc" -v n="$n" 'BEGIN{print n/m/1000}')" "$obp" "$wcol" "$wrat" \
    "$cc" "$cbp" \
    "$(awk -v a="$cc" -v b="$oc" 'BEGIN{print a/b}')" "$agree" \
    "$(pct "$oS" "$oCalls")" "$(pct "$oD" "$oCalls")" "$(pct "$oE" "$oCalls")" \
    "$(pct "$iS" "$iCalls")" "$(pct "$iD" "$iCalls")" "$(pct "$iW" "$iCalls")" "$(pct "$iE" "$iCalls")" "$sos"
done
