// CGAL Advancing Front Surface Reconstruction (Cohen-Steiner, Da), the peer
// that needs no normals, for bench/run-recon.sh. Built with g++ -O3 against
// Debian's libcgal-dev (header-only, GPL: used as a separate tool, never
// linked into crustfill).
//
//   cgal_afsr in.xyz|in.ply out.off    reconstruct with the default
//                                      parameters, write the mesh, print
//                                      n, cpu_ms, wall_ms (median of
//                                      CRUSTFILL_BENCH_REPEAT timed runs,
//                                      default 5, after one untimed
//                                      warm-up, as recon_bench times ours),
//                                      cpu_min_ms, wall_min_ms, runs,
//                                      bytes_per_point
#include <CGAL/Advancing_front_surface_reconstruction.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/read_points.h>
#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <vector>

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: cgal_afsr in.xyz|in.ply out.off\n");
    return 2;
  }
  std::vector<Point> points;
  if (!CGAL::IO::read_points(argv[1], std::back_inserter(points)) || points.empty()) {
    std::fprintf(stderr, "cgal_afsr: cannot read points from %s\n", argv[1]);
    return 1;
  }
  const char* rep = std::getenv("CRUSTFILL_BENCH_REPEAT");
  const int runs = std::max(1, rep ? std::atoi(rep) : 5);
  std::vector<std::array<std::size_t, 3>> facets;
  std::vector<double> cpu, wall;
  for (int run = 0; run <= runs; ++run) {  // run 0: warm-up, not timed
    facets.clear();
    std::clock_t c0 = std::clock();
    auto t0 = std::chrono::steady_clock::now();
    CGAL::advancing_front_surface_reconstruction(points.begin(), points.end(),
                                                 std::back_inserter(facets));
    const double wallMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const double cpuMs = 1000.0 * double(std::clock() - c0) / CLOCKS_PER_SEC;
    if (run > 0) cpu.push_back(cpuMs), wall.push_back(wallMs);
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t m = v.size() / 2;
    return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
  };
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  std::ofstream out(argv[2]);
  out.precision(17);
  out << "OFF\n" << points.size() << " " << facets.size() << " 0\n";
  for (const Point& p : points) out << p.x() << " " << p.y() << " " << p.z() << "\n";
  for (const auto& f : facets) out << "3 " << f[0] << " " << f[1] << " " << f[2] << "\n";
  std::printf(
      "n=%zu cpu_ms=%.2f wall_ms=%.2f cpu_min_ms=%.2f wall_min_ms=%.2f runs=%d "
      "bytes_per_point=%.0f\n",
      points.size(), median(cpu), median(wall), *std::min_element(cpu.begin(), cpu.end()),
      *std::min_element(wall.begin(), wall.end()), runs,
      double(u.ru_maxrss) * 1024.0 / double(points.size()));
  return out ? 0 : 1;
}
