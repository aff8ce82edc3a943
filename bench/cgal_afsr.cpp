// CGAL Advancing Front Surface Reconstruction (Cohen-Steiner, Da), the peer
// that needs no normals, for bench/run-recon.sh. Built with g++ -O3 against
// Debian's libcgal-dev (header-only, GPL: used as a separate tool, never
// linked into crustfill).
//
//   cgal_afsr [run|serve] in.xyz|in.ply out.off
//
// Reconstructs with the default parameters, timed by the procedure that
// times ours in bench/recon_bench.cpp (bench_repeat.h: an untimed warm-up,
// then samples of k runs, from the points in memory to the facets in memory;
// `serve`: the samples on command, alternating with ours), writes the last
// run's mesh and prints n, cpu_ms, wall_ms (per run, the median of the
// samples), cpu_min_ms, wall_min_ms, runs, reps, warmup and bytes_per_point
// (getrusage maxrss of the whole process right after the first run).
#include <CGAL/Advancing_front_surface_reconstruction.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/read_points.h>
#include <sys/resource.h>

#include <array>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <vector>

#include "bench_repeat.h"

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;

int main(int argc, char** argv) {
  const bool serve = argc >= 2 && std::strcmp(argv[1], "serve") == 0;
  if (serve || (argc >= 2 && std::strcmp(argv[1], "run") == 0)) --argc, ++argv;
  if (argc < 3) {
    std::fprintf(stderr, "usage: cgal_afsr [run|serve] in.xyz|in.ply out.off\n");
    return 2;
  }
  std::vector<Point> points;
  if (!CGAL::IO::read_points(argv[1], std::back_inserter(points)) || points.empty()) {
    std::fprintf(stderr, "cgal_afsr: cannot read points from %s\n", argv[1]);
    return 1;
  }
  std::vector<std::array<std::size_t, 3>> facets;
  long peak = -1;
  const BenchSamples samples = benchMeasure(
      [&]() {
        // A fresh output vector each run, as ours gets a fresh result: the
        // previous run's is freed here, before the clock starts.
        std::vector<std::array<std::size_t, 3>>().swap(facets);
        const BenchTime t0 = benchStart();
        CGAL::advancing_front_surface_reconstruction(points.begin(), points.end(),
                                                     std::back_inserter(facets));
        const BenchTime t = benchSince(t0);
        if (peak < 0) {
          rusage u{};
          getrusage(RUSAGE_SELF, &u);
          peak = u.ru_maxrss * 1024L;
        }
        return t;
      },
      serve);
  std::ofstream out(argv[2]);
  out.precision(17);
  out << "OFF\n" << points.size() << " " << facets.size() << " 0\n";
  for (const Point& p : points) out << p.x() << " " << p.y() << " " << p.z() << "\n";
  for (const auto& f : facets) out << "3 " << f[0] << " " << f[1] << " " << f[2] << "\n";
  std::printf("n=%zu ", points.size());
  benchPrintTimes(samples, "cpu_ms", "wall_ms", "cpu_min_ms", "wall_min_ms");
  std::printf(" bytes_per_point=%.0f\n", double(peak) / double(points.size()));
  return out ? 0 : 1;
}
