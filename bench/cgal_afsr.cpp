// CGAL Advancing Front Surface Reconstruction (Cohen-Steiner, Da), the peer
// that needs no normals, for bench/run-recon.sh. Built with g++ -O3 against
// Debian's libcgal-dev (header-only, GPL: used as a separate tool, never
// linked into crustfill).
//
//   cgal_afsr in.xyz|in.ply out.off    reconstruct with the default
//                                      parameters, write the mesh, print
//                                      n, cpu_ms, wall_ms, bytes_per_point
#include <CGAL/Advancing_front_surface_reconstruction.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/read_points.h>
#include <sys/resource.h>

#include <array>
#include <chrono>
#include <cstdio>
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
  std::vector<std::array<std::size_t, 3>> facets;
  std::clock_t c0 = std::clock();
  auto t0 = std::chrono::steady_clock::now();
  CGAL::advancing_front_surface_reconstruction(points.begin(), points.end(),
                                               std::back_inserter(facets));
  const double wallMs =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const double cpuMs = 1000.0 * double(std::clock() - c0) / CLOCKS_PER_SEC;
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  std::ofstream out(argv[2]);
  out.precision(17);
  out << "OFF\n" << points.size() << " " << facets.size() << " 0\n";
  for (const Point& p : points) out << p.x() << " " << p.y() << " " << p.z() << "\n";
  for (const auto& f : facets) out << "3 " << f[0] << " " << f[1] << " " << f[2] << "\n";
  std::printf("n=%zu cpu_ms=%.1f wall_ms=%.1f bytes_per_point=%.0f\n", points.size(), cpuMs, wallMs,
              double(u.ru_maxrss) * 1024.0 / double(points.size()));
  return out ? 0 : 1;
}
