// CGAL peer for the Delaunay benchmark: Delaunay_triangulation_3 with the
// Epick kernel and range insertion (which spatially sorts), on the same .bin
// files as bench/delaunay_bench.cpp. Prints the same key=value fields.
//   cgal_delaunay in.bin
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <vector>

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
  std::clock_t c0 = std::clock();
  auto t0 = std::chrono::steady_clock::now();
  Dt dt(pts.begin(), pts.end());
  double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  double cpuMs = 1000.0 * double(std::clock() - c0) / CLOCKS_PER_SEC;
  getrusage(RUSAGE_SELF, &u);
  std::printf("n=%llu ms=%.1f cpums=%.1f finite=%zu infinite=%zu peak=%ld before=%ld valid=%d\n",
              (unsigned long long)n, ms, cpuMs, size_t(dt.number_of_finite_cells()),
              size_t(dt.number_of_cells() - dt.number_of_finite_cells()), u.ru_maxrss * 1024L,
              before, argc > 2 ? int(dt.is_valid()) : -1);
  return 0;
}
