// CGAL peer for the hole benchmark (bench/run-holes.sh): fills every border
// cycle of an OFF mesh with CGAL::Polygon_mesh_processing and writes the
// result. Only the filling is timed (best of N after one untimed warm-up
// fill, N = 50 unless given), not the file I/O nor building the Surface_mesh.
//   cgal_holes tri|cubic|fair IN.off OUT.off [N]
//     tri    triangulate_hole (Liepa, search restricted to the 3D Delaunay
//            triangulation of the hole's vertices, CGAL's default)
//     cubic  triangulate_hole with use_delaunay_triangulation(false)
//     fair   triangulate_refine_and_fair_hole (default parameters)
// Prints one line: "holes=<cycles> filled=<cycles with a patch> ms=<time>".
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/IO/polygon_mesh_io.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iterator>
#include <vector>

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
using Halfedge = SurfaceMesh::Halfedge_index;
using Face = SurfaceMesh::Face_index;
using Vertex = SurfaceMesh::Vertex_index;
namespace PMP = CGAL::Polygon_mesh_processing;

int main(int argc, char** argv) {
  if ((argc != 4 && argc != 5) || (std::strcmp(argv[1], "tri") && std::strcmp(argv[1], "cubic") &&
                                   std::strcmp(argv[1], "fair"))) {
    std::fprintf(stderr, "usage: cgal_holes tri|cubic|fair IN.off OUT.off [N]\n");
    return 2;
  }
  const int tries = argc == 5 ? std::max(1, std::atoi(argv[4])) : 50;
  SurfaceMesh mesh;
  // Soup repair and orientation first: a vertex where a hole touches itself
  // is duplicated so the Surface_mesh is manifold.
  if (!PMP::IO::read_polygon_mesh(argv[2], mesh)) {
    std::fprintf(stderr, "cgal_holes: cannot read %s as a polygon mesh\n", argv[2]);
    return 1;
  }
  // Best of `tries` fills after a warm-up (rep 0, not counted), each on a
  // fresh copy of the mesh (the copy is not timed): the machine is shared;
  // the same warm-up and count as crustfill's rows (holes_bench), so both
  // minima are taken over as many tries.
  const SurfaceMesh input = mesh;
  size_t numCycles = 0, filled = 0;
  double ms = 1e300;
  for (int rep = 0; rep <= tries; ++rep) {
    mesh = input;
    // Collect one halfedge per border cycle first: filling changes the mesh.
    std::vector<Halfedge> cycles;
    std::vector<bool> seen(mesh.number_of_halfedges(), false);
    for (Halfedge h : mesh.halfedges()) {
      if (!mesh.is_border(h) || seen[h.idx()]) continue;
      cycles.push_back(h);
      Halfedge g = h;
      do {
        seen[g.idx()] = true;
        g = mesh.next(g);
      } while (g != h);
    }
    numCycles = cycles.size();
    filled = 0;
    const auto start = std::chrono::steady_clock::now();
    for (Halfedge h : cycles) {
      std::vector<Face> faces;
      std::vector<Vertex> verts;
      if (!std::strcmp(argv[1], "tri")) {
        PMP::triangulate_hole(mesh, h, std::back_inserter(faces));
      } else if (!std::strcmp(argv[1], "cubic")) {
        PMP::triangulate_hole(mesh, h, std::back_inserter(faces),
                              CGAL::parameters::use_delaunay_triangulation(false));
      } else {
        PMP::triangulate_refine_and_fair_hole(mesh, h, std::back_inserter(faces),
                                              std::back_inserter(verts));
      }
      filled += !faces.empty();
    }
    const double t =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (rep > 0) ms = std::min(ms, t);
  }
  if (!CGAL::IO::write_polygon_mesh(argv[3], mesh, CGAL::parameters::stream_precision(17))) {
    std::fprintf(stderr, "cgal_holes: cannot write %s\n", argv[3]);
    return 1;
  }
  std::printf("holes=%zu filled=%zu ms=%.3f\n", numCycles, filled, ms);
  return 0;
}
