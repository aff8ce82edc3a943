// Voronoi poles of the samples.
//
// Sources: N. Amenta, M. Bern, M. Kamvysselis, "A new Voronoi-based surface
// reconstruction algorithm", SIGGRAPH 1998 (poles); N. Amenta, S. Choi,
// T. K. Dey, N. Leekha, "A simple algorithm for homeomorphic surface
// reconstruction", SoCG 2000 (the pole vector as the normal estimate);
// T. K. Dey, J. Giesen, N. Leekha, R. Wenger, "Detecting boundaries for
// surface reconstruction using co-cones", 2001 (the height |p- - p|).
//
// The Voronoi cell of a sample p has as vertices the circumcentres of the
// Delaunay tetrahedra incident to p. The positive pole p+ is the farthest of
// them; a sample on the convex hull has an unbounded cell and its pole is at
// infinity, in the direction of the mean outward normal of its hull facets.
// The negative pole p- is the farthest Voronoi vertex v on the other side,
// (v - p).(p+ - p) < 0.
//
// Not supported: weighting the hull normals by facet angle (a plain mean of
// unit normals is used); poles of merged duplicates (they get a zero vector).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__SSE2__) && !defined(__EMSCRIPTEN__)
#include <emmintrin.h>
#endif

#include "parallel.h"
#include "reconstruct_stages.h"

namespace crustfill {

namespace {

uint64_t doubleBits(double x) {
  uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}
double bitsToDouble(uint64_t b) {
  double x;
  std::memcpy(&x, &b, sizeof x);
  return x;
}

#if defined(__SSE2__) && !defined(__EMSCRIPTEN__)
// Two vertices v0, v1 of a tet in the lanes of __m128d (lane 0 v0's): c - p
// and its squared length, the scalar expressions in their order in each
// lane, so the same bits. The four vertices of a tet are distinct, so its
// two pairs' updates of per-vertex maxima do not overlap, and tet by tet
// they come in the scalar loop's order.
struct VertexPair {
  __m128d d[3], d2;
};
inline VertexPair vertexPair(const double* xyz, const double* c, uint32_t v0, uint32_t v1) {
  const double* p0 = xyz + 3 * size_t(v0);
  const double* p1 = xyz + 3 * size_t(v1);
  VertexPair r;
  for (int k = 0; k < 3; ++k) r.d[k] = _mm_sub_pd(_mm_set1_pd(c[k]), _mm_set_pd(p1[k], p0[k]));
  r.d2 = _mm_add_pd(_mm_add_pd(_mm_mul_pd(r.d[0], r.d[0]), _mm_mul_pd(r.d[1], r.d[1])),
                    _mm_mul_pd(r.d[2], r.d[2]));
  return r;
}
// f(t, v0, v1, pair) for the pairs (0, 1) and (2, 3) of tets [begin, end),
// in order.
template <class F>
void forVertexPairs(const double* xyz, const TetMesh& tets, const std::vector<double>& centers,
                    size_t begin, size_t end, F&& f) {
  for (size_t t = begin; t < end; ++t) {
    const uint32_t* tv = &tets.tetVerts[4 * t];
    for (int i = 0; i < 4; i += 2)
      f(t, tv[i], tv[i + 1], vertexPair(xyz, &centers[3 * t], tv[i], tv[i + 1]));
  }
}
#endif

// Farthest finite Voronoi vertex of each point over tets [begin, end): the
// first one in tet order on ties (strict >).
void farthestVertices(const double* xyz, const TetMesh& tets, const std::vector<double>& centers,
                      size_t begin, size_t end, double* best, uint32_t* bestTet) {
#if defined(__SSE2__) && !defined(__EMSCRIPTEN__)
  // The loop below two vertices at a time (blobby.xyz: 2.85 M instructions
  // in scalar form).
  forVertexPairs(xyz, tets, centers, begin, end,
                 [&](size_t t, uint32_t v0, uint32_t v1, const VertexPair& vp) {
                   const __m128d old = _mm_set_pd(best[v1], best[v0]);
                   const __m128d m = _mm_cmpgt_pd(vp.d2, old);
                   const __m128d now = _mm_or_pd(_mm_and_pd(m, vp.d2), _mm_andnot_pd(m, old));
                   _mm_storel_pd(best + v0, now);
                   _mm_storeh_pd(best + v1, now);
                   const int bits = _mm_movemask_pd(m);
                   const uint32_t m0 = 0u - uint32_t(bits & 1), m1 = 0u - uint32_t(bits >> 1);
                   bestTet[v0] = (uint32_t(t) & m0) | (bestTet[v0] & ~m0);
                   bestTet[v1] = (uint32_t(t) & m1) | (bestTet[v1] & ~m1);
                 });
#else
  for (size_t t = begin; t < end; ++t) {
    const uint32_t* tv = &tets.tetVerts[4 * t];
    const double* c = &centers[3 * t];
    for (int i = 0; i < 4; ++i) {
      const uint32_t v = tv[i];
      const double* pp = xyz + 3 * size_t(v);
      const double d[3] = {c[0] - pp[0], c[1] - pp[1], c[2] - pp[2]};
      const double d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
      // Stores of the old or the new values by masks, not a branch on the
      // comparison (data: 15k mispredictions on blobby.xyz; g++ 12 made
      // selects written as ?: a branch again); the same values.
      const uint64_t m = 0 - uint64_t(d2 > best[v]);
      best[v] = bitsToDouble((doubleBits(d2) & m) | (doubleBits(best[v]) & ~m));
      bestTet[v] = (uint32_t(t) & uint32_t(m)) | (bestTet[v] & ~uint32_t(m));
    }
  }
#endif
}

// At most this many chunks for pass 1: each chunk after the first holds
// 12 bytes per point of its own.
constexpr size_t kMaxPoleChunks = 4;

}  // namespace

void computeVoronoiPoles(const double* xyz, const TetMesh& tets, size_t numFinite,
                         const std::vector<double>& centers, unsigned threads, Poles& out) {
  // Pass 1, scattered from the tetrahedra to their vertices: the farthest
  // finite Voronoi vertex (the first one in tet order on ties) and the sum of
  // the outward normals of the hull facets, in tet order.
  const size_t numPoints = tets.numPoints, numTets = tets.numTets();
  out.direction.assign(3 * numPoints, 0.0);
  out.height.assign(numPoints, 0.0);
  out.onHull.assign(numPoints, 0);
  std::vector<double> best(numPoints, -1.0);
  std::vector<uint32_t> bestTet(numPoints, kNoTet);
  // Chunk c > 0 scans its range of tets into its own arrays; merged in chunk
  // order with strict >, which keeps the first tet on ties as one scan would.
  const size_t chunks = std::min(kMaxPoleChunks, chunksFor(threads, numFinite));
  std::vector<std::vector<double>> bestOf(chunks - 1);
  std::vector<std::vector<uint32_t>> tetOf(chunks - 1);
  for (size_t c = 1; c < chunks; ++c) {
    bestOf[c - 1].assign(numPoints, -1.0);
    tetOf[c - 1].assign(numPoints, kNoTet);
  }
  parallelChunks(threads, numFinite, chunks, [&](size_t c, size_t b, size_t e) {
    double* bst = c == 0 ? best.data() : bestOf[c - 1].data();
    uint32_t* bt = c == 0 ? bestTet.data() : tetOf[c - 1].data();
    forEachBlock(b, e, [&](size_t b0, size_t e0) CRUSTFILL_OUT_OF_LINE {
      farthestVertices(xyz, tets, centers, b0, e0, bst, bt);
    });
  });
  for (size_t c = 1; c < chunks; ++c) {
    const double* ob = bestOf[c - 1].data();
    const uint32_t* ot = tetOf[c - 1].data();
    parallelFor(threads, numPoints, [&](size_t, size_t b, size_t e) {
      for (size_t p = b; p < e; ++p)
        if (ob[p] > best[p]) {
          best[p] = ob[p];
          bestTet[p] = ot[p];
        }
    });
    std::vector<uint32_t>().swap(tetOf[c - 1]);
  }
  // Hull normals are summed in tet order, as the per-point lists did.
  for (size_t t = numFinite; t < numTets; ++t) {
    const uint32_t* tv = &tets.tetVerts[4 * t];
    double n[3];
    hullFacetNormal(xyz, tv, n);
    for (int i = 0; i < 4; ++i) {
      const uint32_t v = tv[i];
      if (v == kInfiniteVertex) continue;
      out.onHull[v] = 1;
      for (int k = 0; k < 3; ++k) out.direction[3 * size_t(v) + k] += n[k];
    }
  }
  for (size_t p = 0; p < numPoints; ++p) {
    double* dir = &out.direction[3 * p];
    double len = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
    // Interior samples, and hull normals that cancel (a needle-like hull
    // corner): the farthest finite Voronoi vertex.
    if (!(len > 0) && bestTet[p] != kNoTet) {
      const double* c = &centers[3 * size_t(bestTet[p])];
      for (int k = 0; k < 3; ++k) dir[k] = c[k] - xyz[3 * p + k];
      len = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
    }
    if (!(len > 0)) {  // in no tetrahedron
      dir[0] = dir[1] = dir[2] = 0;
      best[p] = -1;
      continue;
    }
    for (int k = 0; k < 3; ++k) dir[k] /= len;
    best[p] = 0;  // from here on: the squared height
  }
  // Pass 2: the negative pole, the farthest Voronoi vertex on the other side.
  // Chunk c > 0 again into its own array (pass 1's), merged by max: max is
  // exact, so the split does not matter; a point without a pole (best -1)
  // is written 0 only, or merged with max(-1, 0) = 0: height 0. (An atomic max
  // on `best` cost more CPU than the second thread saved.)
  for (size_t c = 1; c < chunks; ++c) bestOf[c - 1].assign(numPoints, 0.0);
  parallelChunks(threads, numFinite, chunks, [&](size_t c, size_t b, size_t e) {
    double* bst = c == 0 ? best.data() : bestOf[c - 1].data();
    forEachBlock(b, e, [&](size_t b0, size_t e0) CRUSTFILL_OUT_OF_LINE {
#if defined(__SSE2__) && !defined(__EMSCRIPTEN__)
      // The loop below two vertices at a time: the side's dot product and
      // the max as _mm_max_pd(y, old), (y > old) ? y : old, std::max(old, y).
      forVertexPairs(xyz, tets, centers, b0, e0,
                     [&](size_t, uint32_t v0, uint32_t v1, const VertexPair& vp) {
                       const double* n0 = &out.direction[3 * size_t(v0)];
                       const double* n1 = &out.direction[3 * size_t(v1)];
                       __m128d side = _mm_mul_pd(vp.d[0], _mm_set_pd(n1[0], n0[0]));
                       side = _mm_add_pd(side, _mm_mul_pd(vp.d[1], _mm_set_pd(n1[1], n0[1])));
                       side = _mm_add_pd(side, _mm_mul_pd(vp.d[2], _mm_set_pd(n1[2], n0[2])));
                       // !(side >= 0)
                       const __m128d far = _mm_cmpnge_pd(side, _mm_setzero_pd());
                       const __m128d old = _mm_set_pd(bst[v1], bst[v0]);
                       const __m128d now = _mm_max_pd(_mm_and_pd(far, vp.d2), old);
                       _mm_storel_pd(bst + v0, now);
                       _mm_storeh_pd(bst + v1, now);
                     });
#else
      for (size_t t = b0; t < e0; ++t) {
        const uint32_t* tv = &tets.tetVerts[4 * t];
        const double* cc = &centers[3 * t];
        for (int i = 0; i < 4; ++i) {
          const uint32_t v = tv[i];
          const double* dir = &out.direction[3 * size_t(v)];
          const double* pp = xyz + 3 * size_t(v);
          const double d[3] = {cc[0] - pp[0], cc[1] - pp[1], cc[2] - pp[2]};
          // Every vertex is written, with 0 (which the max keeps or turns
          // into the height 0 of a point without a pole) where the Voronoi
          // vertex is not on the far side: no branch on the side (data:
          // 33k mispredictions on blobby.xyz). A point without a pole has a
          // zero direction, so its dot product is 0 and it gets 0, the
          // height it had when it was skipped.
          const uint64_t far = 0 - uint64_t(!(d[0] * dir[0] + d[1] * dir[1] + d[2] * dir[2] >= 0));
          const double d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
          bst[v] = std::max(bst[v], bitsToDouble(doubleBits(d2) & far));  // d2 or +0
        }
      }
#endif
    });
  });
  mergeMaxInto(threads, best, bestOf);
  parallelFor(threads, numPoints, [&](size_t, size_t b, size_t e) {
    for (size_t p = b; p < e; ++p) out.height[p] = best[p] > 0 ? std::sqrt(best[p]) : 0.0;
  });
}

}  // namespace crustfill
