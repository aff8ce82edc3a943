// CGAL peer for the Delaunay benchmark: Delaunay_triangulation_3 with the
// Epick kernel and range insertion (which spatially sorts), on the same .bin
// files as bench/delaunay_bench.cpp. Prints the same key=value fields, timed
// by the same procedure (bench_repeat.h): the construction alone, an untimed
// warm-up, then samples of k runs; `serve` takes the samples on command from
// bench/run-delaunay.sh, alternating with ours.
//   cgal_delaunay [run|serve] in.bin [validate]
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <sys/resource.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <vector>

#include "bench_repeat.h"

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Dt = CGAL::Delaunay_triangulation_3<Kernel>;

int main(int argc, char** argv) {
  const bool serve = argc >= 2 && std::strcmp(argv[1], "serve") == 0;
  if (serve || (argc >= 2 && std::strcmp(argv[1], "run") == 0)) --argc, ++argv;
  if (argc < 2) {
    std::fprintf(stderr, "usage: cgal_delaunay [run|serve] in.bin [validate]\n");
    return 2;
  }
  FILE* f = std::fopen(argv[1], "rb");
  if (!f) return 1;
  uint64_t n = 0;
  if (std::fread(&n, 8, 1, f) != 1) return 1;
  std::vector<double> xyz(3 * n);
  if (std::fread(xyz.data(), 8, xyz.size(), f) != xyz.size()) return 1;
  std::fclose(f);
  // CGAL's input type, built outside the timing (ours reads the doubles as
  // they are).
  std::vector<Kernel::Point_3> pts;
  pts.reserve(n);
  for (uint64_t i = 0; i < n; ++i) pts.emplace_back(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
  std::vector<double>().swap(xyz);
  rusage u;
  getrusage(RUSAGE_SELF, &u);
  long before = u.ru_maxrss * 1024L;
  size_t finite = 0, infinite = 0;
  int valid = -1;
  const bool validate = argc > 2;
  long peak = -1;  // maxrss after the first construction, dt alive (as delaunay_bench)
  const BenchSamples samples = benchMeasure(
      [&]() {
        const BenchTime t0 = benchStart();
        Dt dt(pts.begin(), pts.end());
        const BenchTime t = benchSince(t0);
        if (peak < 0) getrusage(RUSAGE_SELF, &u), peak = u.ru_maxrss * 1024L;
        finite = size_t(dt.number_of_finite_cells());
        infinite = size_t(dt.number_of_cells()) - finite;
        if (validate && valid < 0) valid = int(dt.is_valid());
        return t;
        // dt's destructor runs here, outside the timed part, as the previous
        // output TetMesh is freed outside it in delaunay_bench (ours frees
        // its builder's scratch inside delaunay3d, so inside its timing).
      },
      serve);
  std::printf("n=%llu ", (unsigned long long)n);
  benchPrintTimes(samples, "cpums", "ms", "min_cpums", "min_ms");
  std::printf(" finite=%zu infinite=%zu peak=%ld before=%ld valid=%d\n", finite, infinite, peak,
              before, valid);
  return 0;
}
