// Minimum-weight triangulation of a hole polygon.
//
// Source: P. Liepa, "Filling holes in meshes", SGP 2003, section 3 (after
// G. Barequet, M. Sharir, "Filling gaps in the boundary of a polyhedron",
// 1995): the weight of a triangulation is the pair (largest angle between
// the normals of adjacent faces, including the faces around the hole; total
// area), compared lexicographically, here with the total bend between the
// two (see Weight); the optimum over all triangulations of the polygon
// v0 .. v(n-1) comes from the O(n^3) dynamic programme
//
//   W(i, k) = min over i < m < k of  W(i, m) (+) W(m, k) (+) w(i, m, k)
//
// where (+) takes the maximum of the angles and the sums of bends and areas, and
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

// The weight of a (partial) triangulation, compared lexicographically:
// - cosWorst: the cosine of the largest angle between adjacent normals
//   (larger is better). The angle between unit normals is monotone in their
//   dot product, so the optimum is Liepa's without an atan2 per triangle.
// - bend: the sum over adjacent pairs of |n1 - n2| = 2 sin(angle / 2).
//   Beyond Liepa: many triangulations share the worst angle when the hole
//   crosses a sharp edge (the crease fixes it); the smallest total bend keeps
//   the crease and stays flat elsewhere, where the area alone would cut the
//   corner (holes_bench: minweight on fandisk-cut 8.8e-5 -> 6.3e-5 of the
//   diagonal, cube-edges 4.4e-4 -> 2.0e-4; smooth cases equal or better).
//   The half-angle sine grows less than linearly, so one crease costs less
//   than two half-creases.
// - area: the total area (Liepa's tie-break).
struct Weight {
  double cosWorst = 1, bend = 0, area = 0;
  bool betterThan(const Weight& o) const {
    if (cosWorst != o.cosWorst) return cosWorst > o.cosWorst;
    if (bend != o.bend) return bend < o.bend;
    return area < o.area;
  }
};

// |a - b| for unit normals; 0 when one is zero (no constraint).
double chord(const double* a, const double* b) {
  if ((a[0] == 0 && a[1] == 0 && a[2] == 0) || (b[0] == 0 && b[1] == 0 && b[2] == 0)) return 0;
  const double x = a[0] - b[0], y = a[1] - b[1], z = a[2] - b[2];
  return std::sqrt(x * x + y * y + z * z);
}

constexpr double kNone = -std::numeric_limits<double>::infinity();

// Dot product of unit normals; a zero normal (degenerate face) constrains
// nothing, as in angleBetween (angle 0).
double cosBetween(const double* a, const double* b) {
  if ((a[0] == 0 && a[1] == 0 && a[2] == 0) || (b[0] == 0 && b[1] == 0 && b[2] == 0)) return 1;
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// Flat tables of the programme, reused from hole to hole (n*n entries).
struct Tables {
  std::vector<Weight> best;
  std::vector<uint32_t> split;
  std::vector<double> topNormal;  // #n*n*3: normal of the face on top of chord (i, k)
  std::vector<uint8_t> diagonalOk;
  std::vector<uint64_t> sorted;  // (vertex, index in the polygon)
};

}  // namespace

bool minWeightFill(PatchMesh& mesh, const HolePolygon& polygon, double angleLimit) {
  const std::vector<uint32_t>& v = polygon.verts;
  const size_t n = v.size();
  if (n < 3) return false;
  thread_local Tables tables;
  Tables& T = tables;
  T.sorted.clear();
  for (size_t i = 0; i < n; ++i) T.sorted.push_back(uint64_t(v[i]) << 32 | i);
  std::sort(T.sorted.begin(), T.sorted.end());
  for (size_t i = 1; i < n; ++i)
    if (T.sorted[i] >> 32 == T.sorted[i - 1] >> 32) return false;
  auto at = [n](size_t i, size_t k) { return i * n + k; };
  // Diagonals that may be created: not an existing edge (input or patch).
  T.diagonalOk.assign(n * n, 1);
  for (size_t i = 0; i < n; ++i)
    for (size_t k = i + 2; k < n; ++k)
      if (mesh.edgeExists(v[i], v[k])) T.diagonalOk[at(i, k)] = 0;
  T.best.assign(n * n, Weight{});
  T.split.assign(n * n, 0);
  T.topNormal.resize(3 * n * n);
  // Chords (i, i+1) are polygon edges: the face on their filled side is the
  // mesh face across.
  for (size_t i = 0; i + 1 < n; ++i) mesh.faceNormal(polygon.across[i], &T.topNormal[3 * at(i, i + 1)]);
  double nOuter[3];
  mesh.faceNormal(polygon.across[n - 1], nOuter);
  for (size_t len = 2; len < n; ++len) {
    for (size_t i = 0; i + len < n; ++i) {
      const size_t k = i + len;
      Weight w;
      w.cosWorst = kNone;
      const bool top = i == 0 && k == n - 1;
      if (top || T.diagonalOk[at(i, k)]) {
        const double *a = mesh.point(v[k]), *c = mesh.point(v[i]);
        for (size_t m = i + 1; m < k; ++m) {
          const Weight& left = T.best[at(i, m)];
          const Weight& right = T.best[at(m, k)];
          if (left.cosWorst == kNone || right.cosWorst == kNone) continue;
          // The candidate's worst angle is at least the sub-polygons': when
          // that is already worse than the best so far, it cannot win (the
          // comparison is lexicographic), so its normal is not needed.
          if (w.cosWorst != kNone && std::min(left.cosWorst, right.cosWorst) < w.cosWorst) continue;
          const double* b = mesh.point(v[m]);
          double nf[3];
          const double l = crossAt(a, b, c, nf);
          for (int j = 0; j < 3; ++j) nf[j] = l > 0 ? nf[j] / l : 0.0;
          Weight cand;
          const double* nl = &T.topNormal[3 * at(i, m)];
          const double* nr = &T.topNormal[3 * at(m, k)];
          cand.cosWorst =
              std::min({left.cosWorst, right.cosWorst, cosBetween(nf, nl), cosBetween(nf, nr)});
          cand.bend = left.bend + right.bend + chord(nf, nl) + chord(nf, nr);
          if (top) {
            cand.cosWorst = std::min(cand.cosWorst, cosBetween(nf, nOuter));
            cand.bend += chord(nf, nOuter);
          }
          cand.area = left.area + right.area + 0.5 * l;
          // Collinear triangles are excluded; the exact test only runs for
          // a candidate that would be taken (skipping one never changes w).
          if ((w.cosWorst == kNone || cand.betterThan(w)) && !isCollinear(a, b, c)) {
            w = cand;
            T.split[at(i, k)] = uint32_t(m);
            for (int j = 0; j < 3; ++j) T.topNormal[3 * at(i, k) + j] = nf[j];
          }
        }
      }
      T.best[at(i, k)] = w;
    }
  }
  const Weight total = T.best[at(0, n - 1)];
  if (total.cosWorst == kNone || !(total.cosWorst >= std::cos(angleLimit))) return false;
  // Emit the faces (iteratively) and check each against the mesh and the
  // faces emitted before it.
  const size_t firstFace = mesh.numFaces();
  std::vector<std::pair<uint32_t, uint32_t>> stack{{0u, uint32_t(n - 1)}};
  while (!stack.empty()) {
    const auto [i, k] = stack.back();
    stack.pop_back();
    if (k < i + 2) continue;
    const uint32_t m = T.split[at(i, k)];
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
