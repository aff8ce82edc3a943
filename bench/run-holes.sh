#!/usr/bin/env bash
# Hole-filling benchmark: crustfill's strategies against CGAL's
# triangulate_hole and triangulate_refine_and_fair_hole on the same inputs, in
# the same run, then the 10,000-holes speed target. Prints Markdown tables for
# docs/benchmarks.md ("Hole filling"). Uses ${CRUSTFILL_DATA:-../shared/data}
# when present (elephant, fandisk), generated meshes always. Then speed alone
# against triangulate_hole in alternation (holes_bench compare).
# Needs build/native (scripts/build.sh native) and libcgal-dev
# (scripts/setup.sh --cgal); the bench binaries are built here with g++ -O3.
set -euo pipefail
cd "$(dirname "$0")/.."
data="${CRUSTFILL_DATA:-../shared/data}"
out=build/bench
work="$out/holes"
mkdir -p "$work"
lib=build/native/core/libcrustfill.a
[ -f "$lib" ] || bash scripts/build.sh native >/dev/null

if [ ! -x "$out/holes_bench" ] || [ bench/holes_bench.cpp -nt "$out/holes_bench" ] ||
   [ "$lib" -nt "$out/holes_bench" ]; then
  g++ -O3 -DNDEBUG -std=c++17 -ffp-contract=off -Icore/include -Icore/src \
    bench/holes_bench.cpp "$lib" -o "$out/holes_bench"
fi
have_cgal=0
if [ -f /usr/include/CGAL/Polygon_mesh_processing/triangulate_hole.h ]; then
  have_cgal=1
  if [ ! -x "$out/cgal_holes" ] || [ bench/cgal_holes.cpp -nt "$out/cgal_holes" ]; then
    g++ -O3 -DNDEBUG -std=c++17 -DCGAL_EIGEN3_ENABLED -I/usr/include/eigen3 \
      bench/cgal_holes.cpp -o "$out/cgal_holes" -lgmp -lmpfr
  fi
fi

rm -f "$work"/*.off "$work"/*.txt
"$out/holes_bench" prepare "$work" "$data"
if [ "$have_cgal" = 1 ]; then
  for input in "$work"/*.off; do
    case "$input" in *.truth.off|*.cgal-*) continue ;; esac
    base="${input%.off}"
    for mode in tri cubic fair; do
      "$out/cgal_holes" "$mode" "$input" "$base.cgal-$mode.off" >"$base.cgal-$mode.txt" ||
        echo "cgal_holes $mode failed on $input" >&2
    done
  done
else
  echo "(libcgal-dev missing: CGAL rows skipped; run scripts/setup.sh --cgal)"
fi
echo "### Holes against ground truth (maxHoleEdges 250, minWeightMaxEdges 200)"
echo
"$out/holes_bench" evaluate "$work"
echo
if [ "$have_cgal" = 1 ]; then
  # Speed alone, ours and CGAL's triangulate_hole alternating case by case in
  # three rounds (so a drift of the machine hits both), both best of 50 after
  # a warm-up.
  echo "### Against CGAL triangulate_hole, alternating (3 rounds, best of 50 after a warm-up, each side)"
  echo
  "$out/holes_bench" compare "$work" "$out/cgal_holes" 3 50
  echo
fi
echo "### 10,000 holes of at most 50 edges (fillHoles, native)"
echo
"$out/holes_bench" speed
