// Refinement and fairing of a closed hole patch.
//
// Source: P. Liepa, "Filling holes in meshes", SGP 2003, sections 4 and 5.
// Refinement: every hole vertex gets a scale sigma, the mean length of its
// mesh edges; a patch face with centroid c is split at c when, for each of its
// vertices v, sqrt(2) |c - v| exceeds both sigma(c) (the mean of its vertices')
// and sigma(v); after each round of splits the interior patch edges are
// relaxed by swaps until every one is locally Delaunay (opposite angles sum to
// at most pi). Fairing: the new vertices move so that the discrete
// bi-Laplacian L(L x) vanishes at each of them, with the hole vertices and
// their mesh ring fixed, so the patch meets the mesh with matching tangent
// planes (M. Botsch, L. Kobbelt, "An intuitive framework for real-time
// freeform modeling", 2004; Eigen SparseLU). L uses uniform or cotangent
// weights: cotangent ones unclamped and divided by the barycentric vertex
// area, uniform ones divided by the valence (the umbrella operator).
//
//   split abe at its centroid c        relax ab (angles at c and d > pi)
//          a                           a            a
//         /|\    abc, bec, eac        /|\          / \    abc, bad
//        / c \   replace abe         c | d   ->   c---d   become dbc, dca
//       b-----e                        \|/          \ /    (flip to cd)
//                                      b            b
//
// Nothing here may make the mesh worse: the refined, then the refined and
// faired patch is checked face by face (no collinear face, no intersection
// with the mesh or the rest of the patch); a failing version is dropped for
// the previous one, down to the unrefined patch.
//
// Not supported: fairing without refinement moves nothing (the plain patch
// has no interior vertex); holes that visit a vertex twice are refined but the
// fairing treats them like any other.
// Eigen without its SIMD kernels: SSE2 natively and none in wasm summed the
// solver's products in other orders, so the faired vertices differed in
// their last bits between the two builds (tests/js/native-parity.test.js,
// "fair"). The systems are one patch's interior vertices: small.
#define EIGEN_DONT_VECTORIZE
#include <Eigen/Sparse>
#include <Eigen/SparseLU>
#include <array>
#include <cmath>
#include <algorithm>
#include <unordered_map>
#include <unordered_set>

#include "hole_fill.h"

namespace crustfill {
namespace {

constexpr double kPi = 3.14159265358979323846;
using Face = std::array<uint32_t, 3>;

uint64_t directedKey(uint32_t a, uint32_t b) {
  return uint64_t(a) << 32 | b;
}
uint64_t undirectedKey(uint32_t a, uint32_t b) {
  return a < b ? directedKey(a, b) : directedKey(b, a);
}

class PatchRefiner {
 public:
  PatchRefiner(PatchMesh& mesh, std::vector<Face>& faces,
               std::unordered_map<uint32_t, double>& sigma)
      : m_(mesh), faces_(faces), sigma_(sigma) {}

  void run(size_t maxNewVertices) {
    for (int round = 0; round < 64; ++round) {
      bool split = false;
      const size_t numFaces = faces_.size();
      for (size_t f = 0; f < numFaces && added_ < maxNewVertices; ++f) split |= splitIfLarge(f);
      relaxAll();
      if (!split) break;
    }
  }

 private:
  bool splitIfLarge(size_t f) {
    const Face t = faces_[f];
    double c[3];
    for (int k = 0; k < 3; ++k)
      c[k] = (m_.point(t[0])[k] + m_.point(t[1])[k] + m_.point(t[2])[k]) / 3.0;
    const double sc = (sigma_[t[0]] + sigma_[t[1]] + sigma_[t[2]]) / 3.0;
    for (int i = 0; i < 3; ++i) {
      const double d = std::sqrt(2.0) * distance(c, m_.point(t[i]));
      if (d <= sc || d <= sigma_[t[i]]) return false;
    }
    const uint32_t p = m_.addVertex(c);
    sigma_[p] = sc;
    ++added_;
    faces_[f] = {t[0], t[1], p};
    faces_.push_back({t[1], t[2], p});
    faces_.push_back({t[2], t[0], p});
    return true;
  }

  // Swap interior edges that are not locally Delaunay, until none is left
  // (bounded: each pass is O(F), and the count of passes is capped).
  void relaxAll() {
    for (int pass = 0; pass < 32; ++pass) {
      std::unordered_map<uint64_t, uint32_t> faceOfHalfedge;
      for (uint32_t f = 0; f < faces_.size(); ++f)
        for (int i = 0; i < 3; ++i)
          faceOfHalfedge[directedKey(faces_[f][i], faces_[f][(i + 1) % 3])] = f;
      std::unordered_set<uint64_t> edges;
      for (const Face& t : faces_)
        for (int i = 0; i < 3; ++i) edges.insert(undirectedKey(t[i], t[(i + 1) % 3]));
      std::vector<uint8_t> touched(faces_.size(), 0);
      bool swapped = false;
      for (uint32_t f = 0; f < faces_.size(); ++f) {
        for (int i = 0; i < 3 && !touched[f]; ++i) {
          const uint32_t a = faces_[f][i], b = faces_[f][(i + 1) % 3], c = faces_[f][(i + 2) % 3];
          auto it = faceOfHalfedge.find(directedKey(b, a));
          if (it == faceOfHalfedge.end() || touched[it->second]) continue;
          const uint32_t g = it->second;
          uint32_t d = faces_[g][0] + faces_[g][1] + faces_[g][2] - a - b;
          if (d == c) continue;
          const double sum = angleAt(m_.point(a), m_.point(c), m_.point(b)) +
                             angleAt(m_.point(a), m_.point(d), m_.point(b));
          if (sum <= kPi + 1e-9) continue;
          if (edges.count(undirectedKey(c, d)) || m_.edgeExists(c, d)) continue;
          if (isCollinear(m_.point(d), m_.point(b), m_.point(c)) ||
              isCollinear(m_.point(d), m_.point(c), m_.point(a)))
            continue;
          // Keep the orientation: both new faces must agree with the old pair.
          double n1[3], n2[3], na[3], nb[3];
          m_.triangleNormal(a, b, c, n1);
          m_.triangleNormal(b, a, d, n2);
          m_.triangleNormal(d, b, c, na);
          m_.triangleNormal(d, c, a, nb);
          const double s[3] = {n1[0] + n2[0], n1[1] + n2[1], n1[2] + n2[2]};
          if (na[0] * s[0] + na[1] * s[1] + na[2] * s[2] <= 0 ||
              nb[0] * s[0] + nb[1] * s[1] + nb[2] * s[2] <= 0)
            continue;
          faces_[f] = {d, b, c};
          faces_[g] = {d, c, a};
          touched[f] = touched[g] = 1;
          edges.insert(undirectedKey(c, d));
          swapped = true;
        }
      }
      if (!swapped) break;
    }
  }

  PatchMesh& m_;
  std::vector<Face>& faces_;
  std::unordered_map<uint32_t, double>& sigma_;
  size_t added_ = 0;
};

// Moves the vertices >= firstNew (the unknowns U) so that the bi-Laplacian
// vanishes at each of them: (L L x)_u = 0 for u in U, where (L x)_i =
// sum_j w_ij (x_j - x_i) / sum_j w_ij over the full one-ring of i. The rows
// of L used are those of U and of the hole vertices H (the neighbours of U);
// the rings of H reach into the mesh, whose vertices stay fixed, so the
// patch meets the mesh with a continuous tangent plane (Botsch and Kobbelt's
// fairing with continuity 1, as CGAL's fair()). Returns false (moving
// nothing) when the system cannot be solved.
bool fairPatch(PatchMesh& m, const std::vector<Face>& patch, const HolePolygon& polygon,
               uint32_t firstNew, FairWeights weights) {
  if (m.numVertices() <= firstNew) return true;
  // Local mesh: the patch and the input faces around the hole vertices.
  std::vector<Face> local(patch);
  const EdgeIndex& he = m.input();
  std::unordered_set<uint32_t> ring;
  for (uint32_t v : polygon.verts) {
    if (v >= he.numVertices) continue;
    const auto [first, last] = m.outgoing(v);
    for (const uint32_t* o = first; o != last; ++o) {
      const uint32_t f = faceOf(*o);
      if (ring.insert(f).second)
        local.push_back({he.tri[3 * f], he.tri[3 * f + 1], he.tri[3 * f + 2]});
    }
  }
  // Columns: U, then H, then the mesh ring; rows of L: U and H.
  std::unordered_map<uint32_t, int> col;
  std::vector<uint32_t> vertOfCol;
  auto colOf = [&](uint32_t v) {
    auto [it, added] = col.emplace(v, int(vertOfCol.size()));
    if (added) vertOfCol.push_back(v);
    return it->second;
  };
  for (uint32_t v = firstNew; v < m.numVertices(); ++v) colOf(v);
  const int numUnknowns = int(vertOfCol.size());
  for (uint32_t v : polygon.verts) colOf(v);
  const int numRows = int(vertOfCol.size());
  // Cotangent (or uniform) weights per directed edge, summed over its faces.
  std::unordered_map<uint64_t, double> w;
  for (const Face& t : local)
    for (int i = 0; i < 3; ++i) {
      const uint32_t a = t[i], b = t[(i + 1) % 3], c = t[(i + 2) % 3];
      double wt = 1.0;
      if (weights == FairWeights::Cotangent) {
        // cot of the angle at c = (u . v) / |u x v|, with |u x v| at least
        // 1e-12 |u| |v| (sin >= 1e-12): arithmetic and sqrt only, which
        // IEEE rounds alike everywhere, where cos and sin of atan2's angle
        // took libm's last bits (glibc natively, musl in wasm).
        const double* pa = m.point(a);
        const double* pb = m.point(b);
        const double* pc = m.point(c);
        const double u[3] = {pa[0] - pc[0], pa[1] - pc[1], pa[2] - pc[2]};
        const double v[3] = {pb[0] - pc[0], pb[1] - pc[1], pb[2] - pc[2]};
        const double x[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                             u[0] * v[1] - u[1] * v[0]};
        const double dot = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
        const double sinTimes = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
        const double lengths = std::sqrt((u[0] * u[0] + u[1] * u[1] + u[2] * u[2]) *
                                         (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]));
        wt = 0.5 * dot / std::max(sinTimes, 1e-12 * lengths);
      }
      w[directedKey(a, b)] += wt;
      w[directedKey(b, a)] += wt;
    }
  // Barycentric area of each vertex (a third of its faces' areas).
  std::unordered_map<uint32_t, double> area;
  for (const Face& t : local) {
    double n[3];
    const double twice = crossAt(m.point(t[0]), m.point(t[1]), m.point(t[2]), n);
    for (int i = 0; i < 3; ++i) area[t[i]] += twice / 6;
  }
  // Rows of L for U and H: (L x)_i = sum_j w_ij (x_j - x_i) / area_i. The
  // cotangent weights are not clamped: normalising by the area instead of by
  // the weight sum, and keeping their signs, is what follows the curvature
  // (holes_bench, minweight + refine + fair: sphere-holes 6.6e-6 -> 3.6e-6,
  // torus-holes 8.6e-6 -> 4.9e-6 of the diagonal).
  // In key order, not the hash table's: the ring's column numbers and each
  // row's order (hence the solver's sums) would follow the library's buckets,
  // and the wasm build (libc++) faired to other coordinates than the native
  // one (libstdc++; tests/js/native-parity.test.js, "fair").
  std::vector<std::pair<uint64_t, double>> byKey(w.begin(), w.end());
  std::sort(byKey.begin(), byKey.end());
  std::vector<std::vector<std::pair<int, double>>> rowsOfL(static_cast<size_t>(numRows));
  for (const auto& [key, wt] : byKey) {
    const uint32_t a = uint32_t(key >> 32), b = uint32_t(key & 0xFFFFFFFFu);
    auto it = col.find(a);
    if (it == col.end() || it->second >= numRows) continue;
    const double v = weights == FairWeights::Uniform ? 1.0 : wt;
    rowsOfL[size_t(it->second)].push_back({colOf(b), v});
  }
  const int numCols = int(vertOfCol.size());
  std::vector<Eigen::Triplet<double>> trip;
  for (int r = 0; r < numRows; ++r) {
    double total = 0;
    for (const auto& [c, wt] : rowsOfL[size_t(r)]) total += wt;
    if (!(total > 0)) return false;
    // Uniform weights keep the umbrella operator (divided by the valence).
    const double a = weights == FairWeights::Uniform ? total : area[vertOfCol[size_t(r)]];
    if (!(a > 0)) return false;
    trip.emplace_back(r, r, -total / a);
    for (const auto& [c, wt] : rowsOfL[size_t(r)]) trip.emplace_back(r, c, wt / a);
  }
  Eigen::SparseMatrix<double> L(numRows, numCols);
  L.setFromTriplets(trip.begin(), trip.end());
  // The neighbours of U are in U and H, so rows U of L L need only columns
  // U and H of L's rows U.
  const Eigen::SparseMatrix<double> LU = L.topRows(numUnknowns).leftCols(numRows);
  const Eigen::SparseMatrix<double> L2 = LU * L;
  const Eigen::SparseMatrix<double> A = L2.leftCols(numUnknowns);
  Eigen::MatrixXd known(numCols - numUnknowns, 3);
  for (int c = numUnknowns; c < numCols; ++c)
    for (int k = 0; k < 3; ++k) known(c - numUnknowns, k) = m.point(vertOfCol[size_t(c)])[k];
  const Eigen::MatrixXd rhs = -(L2.rightCols(numCols - numUnknowns) * known);
  Eigen::SparseLU<Eigen::SparseMatrix<double>> solver;
  solver.compute(A);
  if (solver.info() != Eigen::Success) return false;
  const Eigen::MatrixXd x = solver.solve(rhs);
  if (solver.info() != Eigen::Success || !x.allFinite()) return false;
  for (int u = 0; u < numUnknowns; ++u) {
    const double p[3] = {x(u, 0), x(u, 1), x(u, 2)};
    m.setVertex(vertOfCol[size_t(u)], p);
  }
  return true;
}

// Adds the faces if each is non-degenerate and free; otherwise adds nothing.
bool tryAdd(PatchMesh& m, const std::vector<Face>& faces) {
  const size_t first = m.numFaces();
  for (const Face& t : faces) {
    if (isCollinear(m.point(t[0]), m.point(t[1]), m.point(t[2])) ||
        !m.faceIsFree(t[0], t[1], t[2])) {
      m.truncate(first, m.numVertices());
      return false;
    }
    m.addFace(t[0], t[1], t[2]);
  }
  return true;
}

}  // namespace

size_t refineAndFair(PatchMesh& mesh, const HolePolygon& polygon, size_t firstFace,
                     const RefineFairParams& params) {
  if (!params.refine && !params.fair) return 0;
  std::vector<Face> original;
  for (size_t f = firstFace; f < mesh.numFaces(); ++f)
    original.push_back({mesh.face(f)[0], mesh.face(f)[1], mesh.face(f)[2]});
  const uint32_t firstNew = uint32_t(mesh.numVertices());
  // Scale of each hole vertex: mean length of its input edges.
  std::unordered_map<uint32_t, double> sigma;
  const EdgeIndex& he = mesh.input();
  double loopMean = 0;
  for (size_t i = 0; i < polygon.verts.size(); ++i)
    loopMean += distance(mesh.point(polygon.verts[i]),
                         mesh.point(polygon.verts[(i + 1) % polygon.verts.size()]));
  loopMean /= double(polygon.verts.size());
  for (uint32_t v : polygon.verts) {
    double sum = 0;
    int count = 0;
    if (v < he.numVertices) {
      const auto [first, last] = mesh.outgoing(v);
      for (const uint32_t* o = first; o != last; ++o) {
        const uint32_t e = *o;
        sum += distance(mesh.point(v), mesh.point(he.target(e)));
        sum += distance(mesh.point(v), mesh.point(he.origin(prevHalfedge(e))));
        count += 2;
      }
    }
    sigma[v] = count ? sum / count : loopMean;
  }
  mesh.truncate(firstFace, firstNew);
  std::vector<Face> faces = original;
  if (params.refine) {
    PatchRefiner refiner(mesh, faces, sigma);
    refiner.run(64 * polygon.verts.size() + 256);
  }
  if (params.fair && mesh.numVertices() > firstNew) {
    std::vector<double> refined(mesh.numVertices() * 3 - size_t(firstNew) * 3);
    for (size_t i = 0; i < refined.size(); ++i) refined[i] = mesh.point(firstNew)[i];
    if (fairPatch(mesh, faces, polygon, firstNew, params.weights) && tryAdd(mesh, faces))
      return mesh.numVertices() - firstNew;
    for (uint32_t v = firstNew; v < mesh.numVertices(); ++v)
      mesh.setVertex(v, &refined[3 * size_t(v - firstNew)]);
  }
  if (mesh.numVertices() > firstNew && tryAdd(mesh, faces)) return mesh.numVertices() - firstNew;
  mesh.truncate(firstFace, firstNew);
  for (const Face& t : original) mesh.addFace(t[0], t[1], t[2]);
  return 0;
}

}  // namespace crustfill
