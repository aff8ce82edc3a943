// CGAL peer for the hole benchmark (bench/run-holes.sh): fills every border
// cycle of an OFF mesh with CGAL::Polygon_mesh_processing and writes the
// result. ms: only the filling is timed (best of N after one untimed warm-up
// fill, N = 50 unless given), not the file I/O, building the Surface_mesh nor
// finding its border cycles. whole_ms: the same task from the same start as
// crustfill's fillHoles (indexed points and triangles in memory, those of the
// repaired mesh): building the Surface_mesh, finding the cycles and filling
// them, best of N after a warm-up.
//   cgal_holes tri|cubic|fair IN.off OUT.off [N]
//     tri    triangulate_hole (Liepa, search restricted to the 3D Delaunay
//            triangulation of the hole's vertices, CGAL's default)
//     cubic  triangulate_hole with use_delaunay_triangulation(false)
//     fair   triangulate_refine_and_fair_hole (default parameters)
// Prints one line:
//   "holes=<cycles> filled=<cycles with a patch> ms=<time> whole_ms=<time>".
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/IO/polygon_mesh_io.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>

#include <algorithm>
#include <array>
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
  // The repaired mesh as indexed arrays, the start of the whole_ms task.
  std::vector<Kernel::Point_3> points;
  std::vector<std::array<uint32_t, 3>> triangles;
  {
    std::vector<uint32_t> index(input.number_of_vertices() + input.number_of_removed_vertices());
    for (Vertex v : input.vertices()) {
      index[v.idx()] = uint32_t(points.size());
      points.push_back(input.point(v));
    }
    for (Face f : input.faces()) {
      std::array<uint32_t, 3> t{};
      int k = 0;
      for (Vertex v : CGAL::vertices_around_face(input.halfedge(f), input))
        if (k < 3) t[k++] = index[v.idx()];
      triangles.push_back(t);
    }
  }
  size_t numCycles = 0, filled = 0;
  // Fills every border cycle of `m`; returns the time of the filling alone.
  auto fillAll = [&](SurfaceMesh& m) {
    // Collect one halfedge per border cycle first: filling changes the mesh.
    std::vector<Halfedge> cycles;
    std::vector<bool> seen(m.number_of_halfedges(), false);
    for (Halfedge h : m.halfedges()) {
      if (!m.is_border(h) || seen[h.idx()]) continue;
      cycles.push_back(h);
      Halfedge g = h;
      do {
        seen[g.idx()] = true;
        g = m.next(g);
      } while (g != h);
    }
    numCycles = cycles.size();
    filled = 0;
    const auto start = std::chrono::steady_clock::now();
    for (Halfedge h : cycles) {
      std::vector<Face> faces;
      std::vector<Vertex> verts;
      if (!std::strcmp(argv[1], "tri")) {
        PMP::triangulate_hole(m, h, std::back_inserter(faces));
      } else if (!std::strcmp(argv[1], "cubic")) {
        PMP::triangulate_hole(m, h, std::back_inserter(faces),
                              CGAL::parameters::use_delaunay_triangulation(false));
      } else {
        PMP::triangulate_refine_and_fair_hole(m, h, std::back_inserter(faces),
                                              std::back_inserter(verts));
      }
      filled += !faces.empty();
    }
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
        .count();
  };
  double ms = 1e300, wholeMs = 1e300;
  for (int rep = 0; rep <= tries; ++rep) {
    SurfaceMesh m;
    const auto start = std::chrono::steady_clock::now();
    m.reserve(points.size(), 3 * triangles.size() / 2, triangles.size());
    for (const Kernel::Point_3& p : points) m.add_vertex(p);
    for (const std::array<uint32_t, 3>& t : triangles)
      m.add_face(Vertex(t[0]), Vertex(t[1]), Vertex(t[2]));
    fillAll(m);
    const double t =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (rep > 0) wholeMs = std::min(wholeMs, t);
  }
  for (int rep = 0; rep <= tries; ++rep) {
    mesh = input;
    const double t = fillAll(mesh);
    if (rep > 0) ms = std::min(ms, t);
  }
  if (!CGAL::IO::write_polygon_mesh(argv[3], mesh, CGAL::parameters::stream_precision(17))) {
    std::fprintf(stderr, "cgal_holes: cannot write %s\n", argv[3]);
    return 1;
  }
  std::printf("holes=%zu filled=%zu ms=%.3f whole_ms=%.3f\n", numCycles, filled, ms, wholeMs);
  return 0;
}
