#!/usr/bin/env bash
# Surface reconstruction benchmark: ours (native, g++ -O3 against
# libcrustfill.a) against CGAL's Advancing Front Surface Reconstruction
# (Debian libcgal-dev, g++ -O3) on the same files, in the same run. Prints one
# Markdown table. Called by scripts/bench.sh; runnable alone after
# `scripts/build.sh native`.
#   CRUSTFILL_DATA=path          real scans (default ../shared/data; skipped when absent)
#   CRUSTFILL_BENCH_BIG=1000000  size of the large generated set (0 skips it)
#   CRUSTFILL_THREADS=N          ReconstructOptions::threads for ours (default 0: the CPUs it may
#                                run on, so one: the timed tools are pinned to one CPU, as in
#                                bench/lib-interleave.sh; the large set runs unpinned, on all)
#   CRUSTFILL_BENCH_REPEAT=N     rounds per file (default 7; 0: one run per tool, no
#                                warm-up; the large set is run once, without warm-up)
#   CRUSTFILL_BENCH_MIN_MS=100   least CPU ms of a sample and of the warm-up
#   CRUSTFILL_BENCH_CPU=N        the one CPU both timed tools are pinned to (default the last
#                                allowed; none: no pinning)
#   CRUSTFILL_BENCH_KEEP_HEAP=0  run both tools with glibc's default heap trimming
#                                (default 1: both keep their heap between runs, below)
# Procedure, the same for both tools (bench/bench_repeat.h, bench/lib-interleave.sh):
# both programs run at the same time, each in its own process with the points read into
# memory, and each first does its untimed warm-up (at least two runs and MIN_MS of CPU). A
# sample is k consecutive runs, k = ceil(MIN_MS / the tool's last warm-up run), and gives
# the time per run. Each round takes one sample of ours, then one of AFSR (odd rounds) or
# AFSR then ours (even rounds), one tool at a time, so a slow phase of the shared machine
# falls on both.
# Times: CPU and wall seconds per run of the whole reconstruction (ours: Delaunay
# included; AFSR: its own Delaunay included), from the points in memory to the triangles
# in memory, the median over the rounds. CPU is clock() (the process, all threads: ours
# runs CRUSTFILL_THREADS threads, AFSR one); the machine is shared, so wall time is
# noisier. Column "ours/AFSR CPU": the median of the per-round ratios of the CPU times,
# with their range over the rounds (min-max); "runs": rounds x runs per sample. Memory:
# peak resident bytes of the whole process per input point right after the first run
# (getrusage maxrss, input included; the later runs can raise the maximum by heap
# fragmentation, ours by up to 11% on the 20k torus, which one run never sees).
# Both meshes (the last run's) are inspected by crustfill's inspectSurface, so the columns
# mean the same for both; dist is the largest centroid distance to the true surface over
# the bounding-box diagonal, for generated sets.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/env.sh
out=bench/out
mkdir -p "$out"
data="${CRUSTFILL_DATA:-../shared/data}"
big="${CRUSTFILL_BENCH_BIG:-1000000}"

source bench/lib-interleave.sh

lib=build/native/core/libcrustfill.a
[ -f "$lib" ] || bash scripts/build.sh native >/dev/null
g++ -O3 -std=c++17 -ffp-contract=off -Icore/include -Itests bench/recon_bench.cpp "$lib" \
  -o "$out/recon_bench"
if [ ! -x "$out/cgal_afsr" ] || [ bench/cgal_afsr.cpp -nt "$out/cgal_afsr" ]; then
  if ! dpkg-query -W -f='${Status}' libcgal-dev 2>/dev/null | grep -q "install ok installed"; then
    bash scripts/setup.sh --cgal >&2
  fi
  g++ -O3 -DNDEBUG -std=c++17 bench/cgal_afsr.cpp -o "$out/cgal_afsr" -lgmp -lmpfr
fi

# Warm runs in one process: AFSR's many small blocks stay in glibc's heap
# between runs, while crustfill's large arrays are given back to the kernel
# at the end of each run (heap trimming above the dynamic trim threshold,
# munmap of mmapped chunks) and fault in again in the next one: ~500 faults
# of 10-20 us per run on blobby.xyz, 15-25% of its CPU time on this VM
# (docs/benchmarks.md, "Session 6"). Both tools therefore run with trimming
# and mmap raised out of the way, so each is timed with its memory warm;
# AFSR's faults and time are the same with and without (measured).
if [ "${CRUSTFILL_BENCH_KEEP_HEAP:-1}" != 0 ]; then
  export GLIBC_TUNABLES="${GLIBC_TUNABLES:+$GLIBC_TUNABLES:}glibc.malloc.trim_threshold=268435456:glibc.malloc.mmap_threshold=67108864"
fi

field() { sed -n "s/.*\\b$1=\\([^ ]*\\).*/\\1/p" <<<"$2"; }

echo "| input | points | tool | cpu s | wall s | loops | components | manifold | closed | genus | used | dist/diag | bytes/point | runs | ours/AFSR CPU (median of rounds, min-max) |"
echo "|---|---:|---|---:|---:|---:|---:|---|---|---:|---:|---:|---:|---|---|"
row() {  # name file truth [ours-only]
  local name="$1" file="$2" truth="$3" ours afsr stats ratio="-"
  local repeat="${CRUSTFILL_BENCH_REPEAT:-7}"
  [ "${4:-}" = "ours-only" ] && repeat=0  # the large set: one run, no warm-up
  if [ "$repeat" = 0 ]; then
    ours="$(CRUSTFILL_BENCH_REPEAT=0 "$out/recon_bench" run "$file" $truth 2>&1 || true)"
    afsr=""
    [ "${4:-}" = "ours-only" ] ||
      afsr="$(CRUSTFILL_BENCH_REPEAT=0 "$out/cgal_afsr" run "$file" "$out/afsr.off" 2>&1 || true)"
    ratio="$(ratio_cell "$(field cpu_ms "$ours")" "$(field cpu_ms "$afsr")")"
  else
    tool_start ours "$out/recon_bench" serve "$file" $truth || true
    tool_start afsr "$out/cgal_afsr" serve "$file" "$out/afsr.off" || true
    tools_rounds "$repeat" ours afsr
    tool_end ours
    tool_end afsr
    ours="${TOOL_LAST[ours]}"
    [ -n "$ours" ] || ours="error=$(tr '\n' ' ' <"$BENCH_TMP/ours.err")"
    afsr="${TOOL_LAST[afsr]}"
    ratio="$(ratio_cell "${TOOL_CPU[ours]}" "${TOOL_CPU[afsr]}")"
  fi
  if [ -n "$(field error "$ours")" ] || [ -z "$(field n "$ours")" ] || [ -z "$(field cpu_ms "$ours")" ]; then
    echo "| $name | | crustfill | error: ${ours//|/ } | | | | | | | | | | | |"
  else
    printf "| %s | %s | crustfill | %.4f | %.4f | %s | %s | %s | %s | %s | %s | %s | %s | %s x %s | |\n" "$name" \
      "$(field n "$ours")" "$(bc -l <<<"$(field cpu_ms "$ours") / 1000")" \
      "$(bc -l <<<"$(field wall_ms "$ours") / 1000")" "$(field loops "$ours")" \
      "$(field components "$ours")" "$(field manifold "$ours")" "$(field closed "$ours")" \
      "$(field genus "$ours")" "$(field used "$ours")" "$(field dist "$ours")" \
      "$(field bytes_per_point "$ours")" "$(field runs "$ours")" "$(field reps "$ours")"
  fi
  [ "${4:-}" = "ours-only" ] && return 0
  if [ -z "$(field cpu_ms "$afsr")" ]; then
    echo "| $name | | CGAL AFSR | error | | | | | | | | | | | |"
    return 0
  fi
  stats="$("$out/recon_bench" inspect "$out/afsr.off" $truth 2>&1 || true)"
  printf "| %s | %s | CGAL AFSR | %.4f | %.4f | %s | %s | %s | %s | %s | %s | %s | %s | %s x %s | %s |\n" "$name" \
    "$(field n "$afsr")" "$(bc -l <<<"$(field cpu_ms "$afsr") / 1000")" \
    "$(bc -l <<<"$(field wall_ms "$afsr") / 1000")" "$(field loops "$stats")" \
    "$(field components "$stats")" "$(field manifold "$stats")" "$(field closed "$stats")" \
    "$(field genus "$stats")" "$(field used "$stats")" "$(field dist "$stats")" \
    "$(field bytes_per_point "$afsr")" "$(field runs "$afsr")" "$(field reps "$afsr")" "$ratio"
}

for set in "sphere 20000" "torus 20000" "noisy-sphere 20000"; do
  read -r kind n <<<"$set"
  f="$out/gen-$kind-$n.xyz"
  [ -f "$f" ] || "$out/recon_bench" generate "$kind" "$n" "$f"
  row "$kind (generated)" "$f" "$kind"
done
if [ -d "$data/points" ]; then
  for f in kitten.xyz sphere_20k.xyz blobby.xyz half.xyz radar.xyz hippo2.ply v-elephant.xyz \
    v-fandisk.xyz; do
    [ -f "$data/points/$f" ] && row "$f" "$data/points/$f" ""
  done
fi
if [ "$big" -gt 0 ]; then
  f="$out/gen-torus-$big.xyz"
  [ -f "$f" ] || "$out/recon_bench" generate torus "$big" "$f"
  row "torus (generated)" "$f" torus ours-only
fi
