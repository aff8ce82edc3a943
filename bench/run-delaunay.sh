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
#   CRUSTFILL_BENCH_REPEAT=7                        rounds per input of at most 200,000 points
#                                                   (0: one run per tool, no warm-up, no rounds)
#   CRUSTFILL_BENCH_REPEAT_LARGE=3                  the same for larger inputs (1 until session 9)
#   CRUSTFILL_BENCH_MIN_MS=100                      least CPU ms of a sample and of the warm-up
#   CRUSTFILL_BENCH_CPU=N                           the one CPU every timed tool is pinned to (default
#                                                   the last allowed; none: no pinning)
#   CRUSTFILL_BENCH_KEEP_HEAP=1                     every tool keeps its heap between runs
#                                                   (default 0: glibc's defaults for all, below)
# Procedure, the same for every tool (bench/bench_repeat.h, bench/lib-interleave.sh): the
# three programs (ours native, CGAL, ours wasm) run at the same time, each in its own
# process with the input in memory, and each first does its untimed warm-up (at least two
# runs and CRUSTFILL_BENCH_MIN_MS of CPU). A sample of a tool is k consecutive runs with k
# = ceil(MIN_MS / its last warm-up run), so every sample lasts ~MIN_MS or one run,
# whichever is longer, and gives the time per run. Then the rounds: each round takes one
# sample of each tool, one tool at a time (the others wait), in the order ours, CGAL, wasm
# in odd rounds and wasm, CGAL, ours in even ones, so a slow phase of the shared machine
# falls on all of them. All three are pinned to the same CPU (bench/lib-interleave.sh,
# CRUSTFILL_BENCH_CPU).
# Times: CPU milliseconds per run of the triangulation alone (clock(), the process; the
# machine is shared, so wall time is noisier), the median over the rounds; wasm: wall / CPU
# seconds under Node (CPU: process.cpuUsage, all of Node's threads). Ratios: the median of
# the per-round ratios (CGAL / ours CPU time = ours/CGAL throughput; native / wasm wall,
# then CPU, time) with their range over the rounds in parentheses (min-max). Column "runs":
# rounds x runs per sample, ours / CGAL / wasm.
# Memory: peak resident bytes per input point after the first run (native, getrusage
# maxrss), as "process / triangulation": the whole process (input, runtime and output
# included), then the triangulation's own (the peak minus the maximum before it, when
# the input was read: what delaunay3d or CGAL's constructor adds); wasm heap size per point. Heap: with glibc's
# defaults, freed large blocks go back to the kernel (trimming, munmap), so every run of
# either native tool faults its memory in again, as one run in a fresh process does: ~1000
# faults per run for ours (which populates its arrays with one madvise each, core/src/
# prefault.h) and ~1800 for CGAL on radar.xyz, 5.8k and 11.6k on the 100k cube, 10-20 us
# each on this VM. That is the same for both tools, so it stays the default;
# CRUSTFILL_BENCH_KEEP_HEAP=1 raises the trim and mmap thresholds for every tool (as
# bench/run-recon.sh does by default, where AFSR's small blocks stayed warm and ours did
# not) and times all of them with their memory warm: CGAL gains more (docs/benchmarks.md,
# session 9). The wasm heap is never given back either way.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/env.sh
out=bench/out
mkdir -p "$out"
sizes="${CRUSTFILL_BENCH_SIZES:-100000 1000000 2000000}"
data="${CRUSTFILL_DATA:-../shared/data}"
# The caller's repeat counts (rounds), read once: measure() below gets the
# one chosen for each input.
repSmall="${CRUSTFILL_BENCH_REPEAT:-7}"
repLarge="${CRUSTFILL_BENCH_REPEAT_LARGE:-3}"

source bench/lib-interleave.sh
if [ "${CRUSTFILL_BENCH_KEEP_HEAP:-0}" != 0 ]; then
  export GLIBC_TUNABLES="${GLIBC_TUNABLES:+$GLIBC_TUNABLES:}glibc.malloc.trim_threshold=268435456:glibc.malloc.mmap_threshold=67108864"
fi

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

# The scans first: in session 10's quiet run A (docs/benchmarks.md) the scans
# came right after the 2M and 951k inputs and both tools ran 30-60% slower on
# them than two minutes later, CGAL and ours unevenly (half 1.86x there, 2.22x
# in the scans-only runs B and C); small inputs before the large ones keep the
# large runs' aftermath off the millisecond timings.
inputs=()
if [ -d "$data" ]; then
  for f in "$data"/points/*.xyz; do
    [ -e "$f" ] || continue
    b="$out/scan-$(basename "${f%.*}").bin"
    [ -f "$b" ] || "$out/delaunay_bench" convert "$f" "$b" || continue
    inputs+=("$b")
  done
fi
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

field() { sed -n "s/.* $1=\([^ ]*\).*/\1/p; s/^$1=\([^ ]*\).*/\1/p" <<<"$2" | head -1; }

# One input: the tools in rounds (lib-interleave.sh); with repeat 0 one run of
# each, one after the other, no warm-up. Sets ours, cgal, w (summary lines,
# empty when the tool failed) and the TOOL_CPU / TOOL_WALL lists.
measure() {  # file rounds
  local f="$1" rounds="$2" names=(ours cgal)
  if [ "$rounds" = 0 ]; then
    export CRUSTFILL_BENCH_REPEAT=0
    ours="$("$out/delaunay_bench" run "$f")"
    cgal="$("$out/cgal_delaunay" run "$f")"
    w=""
    [ "$wasm" = 1 ] && { w="$(node --no-experimental-fetch "$out/delaunay_bench_wasm.js" run "$f" 2>&1)" || w="failed $w"; }
    TOOL_CPU[ours]="$(field cpums "$ours")" TOOL_CPU[cgal]="$(field cpums "$cgal")"
    TOOL_WALL[ours]="$(field ms "$ours")" TOOL_WALL[wasm]="$(field ms "$w")" TOOL_CPU[wasm]="$(field cpums "$w")"
    return 0
  fi
  tool_start ours "$out/delaunay_bench" serve "$f" || true
  tool_start cgal "$out/cgal_delaunay" serve "$f" || true
  if [ "$wasm" = 1 ]; then
    tool_start wasm node --no-experimental-fetch "$out/delaunay_bench_wasm.js" serve "$f" || true
    names+=(wasm)
  fi
  tools_rounds "$rounds" "${names[@]}"
  for t in "${names[@]}"; do tool_end "$t"; done
  ours="${TOOL_LAST[ours]}"
  cgal="${TOOL_LAST[cgal]}"
  w=""
  if [ "$wasm" = 1 ]; then
    w="${TOOL_LAST[wasm]}"
    [ -n "$w" ] || w="failed $(cat "$BENCH_TMP/wasm.err")"
  fi
  [ -n "$ours" ] || { echo "delaunay_bench failed on $f: $(cat "$BENCH_TMP/ours.err")" >&2; return 1; }
  [ -n "$cgal" ] || { echo "cgal_delaunay failed on $f: $(cat "$BENCH_TMP/cgal.err")" >&2; return 1; }
}

echo "| input | points | runs (rounds x runs: ours / CGAL / wasm) | ours native (CPU ms) | Mpts/s | bytes/pt (process / triangulation) | ours wasm (wall / CPU s) | wasm/native (wall / CPU; median of rounds, min-max) | CGAL (CPU ms) | CGAL bytes/pt (process / triangulation) | ours/CGAL throughput (median of rounds, min-max) | finite tets ours / CGAL | orient static/dynamic/exact | insphere static/dynamic/double-word/exact (SoS) |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for f in "${inputs[@]}"; do
  name="$(basename "${f%.bin}")"
  # The point count from the file's header (uint64 little endian).
  npts="$(od -An -tu8 -N8 "$f" | tr -d ' ')"
  rep="$repSmall"
  [ "$npts" -le 200000 ] || rep="$repLarge"
  measure "$f" "$rep" || continue
  runs="$(field runs "$ours") x $(field reps "$ours") / $(field runs "$cgal") x $(field reps "$cgal")"
  [ "$wasm" = 1 ] && runs="$runs / $(field runs "$w") x $(field reps "$w")"
  n="$(field n "$ours")"
  oc="$(field cpums "$ours")"
  cc="$(field cpums "$cgal")"
  of="$(field finite "$ours")"
  cf="$(field finite "$cgal")"
  perPoint() { awk -v p="$(field peak "$1")" -v b="$(field before "$1")" -v n="$n" \
    'BEGIN{printf "%.0f / %.0f", p/n, (p-b)/n}'; }
  obp="$(perPoint "$ours")"
  cbp="$(perPoint "$cgal")"
  wcol="-"
  wrat="-"
  if [ "$wasm" = 1 ]; then
    if [ -n "$(field cpums "$w")" ]; then
      wms="$(field ms "$w")"
      wcpu="$(field cpums "$w")"
      wbp="$(awk -v p="$(field peak "$w")" -v n="$n" 'BEGIN{printf "%.0f", p/n}')"
      wcol="$(awk -v m="$wms" -v c="$wcpu" -v b="$wbp" 'BEGIN{printf "%.2f / %.2f (heap %s B/pt)", m/1000, c/1000, b}')"
      wrat="$(ratio_cell "${TOOL_WALL[ours]}" "${TOOL_WALL[wasm]}") / $(ratio_cell "${TOOL_CPU[ours]}" "${TOOL_CPU[wasm]}")"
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
  printf "| %s | %s | %s | %.1f | %.2f | %s | %s | %s | %.1f | %s | %s | %s | %s / %s / %s | %s / %s / %s / %s (%s) |\n" \
    "$name" "$n" "$runs" "$oc" \
    "$(awk -v m="$oc" -v n="$n" 'BEGIN{print n/m/1000}')" "$obp" "$wcol" "$wrat" \
    "$cc" "$cbp" \
    "$(ratio_cell "${TOOL_CPU[cgal]}" "${TOOL_CPU[ours]}")" "$agree" \
    "$(pct "$oS" "$oCalls")" "$(pct "$oD" "$oCalls")" "$(pct "$oE" "$oCalls")" \
    "$(pct "$iS" "$iCalls")" "$(pct "$iD" "$iCalls")" "$(pct "$iW" "$iCalls")" "$(pct "$iE" "$iCalls")" "$sos"
done
