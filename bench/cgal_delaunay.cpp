// CGAL peer for the Delaunay benchmark: Delaunay_triangulation_3 with the
// Epick kernel and range insertion (which spatially sorts), on the same .bin
// files as bench/delaunay_bench.cpp. Prints the same key=value fields, timed
// the same way: the construction alone, one untimed warm-up, then the median
// of CRUSTFILL_BENCH_REPEAT timed runs (default 5; 0: one run, no warm-up).
//   cgal_delaunay in.bin [validate]
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <vector>

#include "bench_repeat.h"

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Dt = CGAL::Delaunay_triangulation_3<Kernel>;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: cgal_delaunay in.bin\n");
    return 2;
  }
  FILE* f = std::fopen(argv[1], "rb");
  if (!f) return 1;
  uint64_t n = 0;
  if (std::fread(&n, 8, 1, f) != 1) return 1;
  std::vector<double> xyz(3 * n);
  if (std::fread(xyz.data(), 8, xyz.size(), f) != xyz.size()) return 1;
  std::fclose(f);
  std::vector<Kernel::Point_3> pts;
  pts.reserve(n);
  for (uint64_t i = 0; i < n; ++i) pts.emplace_back(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
  std::vector<double>().swap(xyz);
  rusage u;
  getrusage(RUSAGE_SELF, &u);
  long before = u.ru_maxrss * 1024L;
  const int repeat = benchRepeat(), runs = repeat > 0 ? repeat : 1;
  std::vector<double> cpu, wall;
  size_t finite = 0, infinite = 0;
  int valid = -1;
  long peak = -1;  // maxrss after the first construction, dt alive (as delaunay_bench)
  for (int run = repeat > 0 ? 0 : 1; run <= runs; ++run) {  // run 0: warm-up, not timed
    std::clock_t c0 = std::clock();
    auto t0 = std::chrono::steady_clock::now();
    Dt dt(pts.begin(), pts.end());
    double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    double cpuMs = 1000.0 * double(std::clock() - c0) / CLOCKS_PER_SEC;
    if (run > 0) cpu.push_back(cpuMs), wall.push_back(ms);
    if (peak < 0) getrusage(RUSAGE_SELF, &u), peak = u.ru_maxrss * 1024L;
    finite = size_t(dt.number_of_finite_cells());
    infinite = size_t(dt.number_of_cells()) - finite;
    if (argc > 2 && run == runs) valid = int(dt.is_valid());
    // dt's destructor runs here, outside the timed part, as the output
    // TetMesh's does in delaunay_bench (ours frees its builder's scratch
    // inside delaunay3d, so inside its timing).
  }
  std::printf(
      "n=%llu ms=%.2f cpums=%.2f min_ms=%.2f min_cpums=%.2f runs=%d finite=%zu infinite=%zu "
      "peak=%ld before=%ld valid=%d\n",
      (unsigned long long)n, median(wall), median(cpu), *std::min_element(wall.begin(), wall.end()),
      *std::min_element(cpu.begin(), cpu.end()), runs, finite, infinite, peak, before,
      valid);
  return 0;
}
