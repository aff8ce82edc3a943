// Minimum-weight triangulation of a hole polygon.
//
// Source: P. Liepa, "Filling holes in meshes", SGP 2003, section 3 (after
// G. Barequet, M. Sharir, "Filling gaps in the boundary of a polyhedron",
// 1995): the weight of a triangulation is the pair (largest angle between
// the normals of adjacent faces, including the faces around the hole; total
// area), compared lexicographically, and the optimum over all triangulations
// of the polygon v0 .. v(n-1) comes from the O(n^3) dynamic programme
//
//   W(i, k) = min over i < m < k of  W(i, m) (+) W(m, k) (+) w(i, m, k)
//
// where (+) takes the maximum of the angles and the sum of the areas, and
// w(i, m, k) measures the face (v_k, v_m, v_i) against the top faces of the
// two sub-polygons (or the mesh faces across polygon edges).
//
//         v_m                  polygon edges run v_i -> v(i+1) with the
//        /    \                filled side on their left; the face of a
//     v_i ---- v_k             triangle i < m < k is (v_k, v_m, v_i)
//
// The result must pass the checks of ear cutting: no face with repeated or
// collinear vertices, no new edge that exists already, every normal angle at
// most the limit, no intersection with the mesh or the patch. Otherwise
// nothing is added and the caller falls back to ear cutting.
//
// Not supported: polygons that visit a vertex twice (a loop touching itself):
// two diagonals could then be one edge, so they are left to ear cutting.
#include <algorithm>
#include <cmath>
#include <limits>

#include "hole_fill.h"

namespace crustfill {
namespace {

struct Weight {
  double angle = 0, area = 0;
  bool operator<(const Weight& o) const {
    return angle != o.angle ? angle < o.angle : area < o.area;
  }
};

}  // namespace

bool minWeightFill(PatchMesh& mesh, const HolePolygon& polygon, double angleLimit) {
  const std::vector<uint32_t>& v = polygon.verts;
  const size_t n = v.size();
  if (n < 3) return false;
  {
    std::vector<uint32_t> sorted(v);
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) return false;
  }
  constexpr double kInf = std::numeric_limits<double>::infinity();
  auto at = [n](size_t i, size_t k) { return i * n + k; };
  // Diagonals that may be created: not an existing edge.
  std::vector<uint8_t> diagonalOk(n * n, 0);
  for (size_t i = 0; i < n; ++i)
    for (size_t k = i + 2; k < n; ++k)
      if (!(i == 0 && k == n - 1)) diagonalOk[at(i, k)] = !mesh.edgeExists(v[i], v[k]);
  std::vector<Weight> best(n * n);
  std::vector<uint32_t> split(n * n, 0);
  // Normal of the face on the filled side of chord (i, k) within the
  // sub-polygon i..k: a mesh face for polygon edges, else the top face.
  auto chordNormal = [&](size_t i, size_t k, double* out) {
    if (k == i + 1) {
      mesh.faceNormal(polygon.across[i], out);
    } else {
      mesh.triangleNormal(v[k], v[split[at(i, k)]], v[i], out);
    }
  };
  double nOuter[3];
  mesh.faceNormal(polygon.across[n - 1], nOuter);
  for (size_t len = 2; len < n; ++len) {
    for (size_t i = 0; i + len < n; ++i) {
      const size_t k = i + len;
      Weight w;
      w.angle = kInf;
      const bool top = i == 0 && k == n - 1;
      if (!top && !diagonalOk[at(i, k)]) {
        best[at(i, k)] = w;
        continue;
      }
      for (size_t m = i + 1; m < k; ++m) {
        const Weight& left = best[at(i, m)];
        const Weight& right = best[at(m, k)];
        if (left.angle == kInf || right.angle == kInf) continue;
        const double *a = mesh.point(v[k]), *b = mesh.point(v[m]), *c = mesh.point(v[i]);
        if (isCollinear(a, b, c)) continue;
        double nf[3], nl[3], nr[3];
        mesh.triangleNormal(v[k], v[m], v[i], nf);
        chordNormal(i, m, nl);
        chordNormal(m, k, nr);
        Weight cand;
        cand.angle =
            std::max({left.angle, right.angle, angleBetween(nf, nl), angleBetween(nf, nr)});
        if (top) cand.angle = std::max(cand.angle, angleBetween(nf, nOuter));
        double cr[3];
        cand.area = left.area + right.area + 0.5 * crossAt(a, b, c, cr);
        if (cand < w) {
          w = cand;
          split[at(i, k)] = uint32_t(m);
        }
      }
      best[at(i, k)] = w;
    }
  }
  const Weight total = best[at(0, n - 1)];
  if (!(total.angle <= angleLimit)) return false;
  // Emit the faces (iteratively) and check each against the mesh and the
  // faces emitted before it.
  const size_t firstFace = mesh.numFaces();
  std::vector<std::pair<uint32_t, uint32_t>> stack{{0u, uint32_t(n - 1)}};
  while (!stack.empty()) {
    const auto [i, k] = stack.back();
    stack.pop_back();
    if (k < i + 2) continue;
    const uint32_t m = split[at(i, k)];
    if (!mesh.faceIsFree(v[k], v[m], v[i])) {
      mesh.truncate(firstFace, mesh.numVertices());
      return false;
    }
    mesh.addFace(v[k], v[m], v[i]);
    stack.push_back({i, m});
    stack.push_back({m, k});
  }
  return true;
}

}  // namespace crustfill
