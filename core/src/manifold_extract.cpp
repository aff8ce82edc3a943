// Manifold extraction from cocone candidate triangles.
//
// Sources: N. Amenta, S. Choi, T. K. Dey, N. Leekha, "A simple algorithm for
// homeomorphic surface reconstruction", SoCG 2000 (pruning at sharp edges,
// then walking the outside of the candidates); I. Kolingerova, M. Varnuska,
// "Improvements to surface reconstruction by CRUST" / "Simple holes
// triangulation in surface reconstruction" (manifold extraction from the
// outside, boundary-aware pruning).
//
// 1. Pruning. An edge is sharp when its candidates, in their order around the
//    edge, leave two consecutive ones more than 3pi/2 apart (a fold). The
//    candidates at a sharp edge are removed, until no sharp edge remains.
//    Sharpness only grows when candidates go, so the result does not depend
//    on the order. Unlike Cocone, an edge with a single candidate is not
//    sharp: on real data the candidate set has holes, and pruning their rims
//    erodes the whole surface; dangling candidates ("fins", with two edges
//    that no other candidate shares) are avoided by the walk instead.
// 2. Walk. Seeds are candidate hull facets, oriented towards the infinite
//    side (outward), then any other candidate that touches no vertex of the
//    surface so far. From a surface triangle T = (a, b, c), whose front side
//    faces tetrahedron t, the walk turns around edge ab through the
//    tetrahedra on T's front side; the first candidate F it meets is the
//    neighbour of T across ab, oriented (b, a, x) so that its front faces the
//    last tetrahedron passed (a fin is taken only when nothing else is met):
//
//            x                 T's front side is swept from T towards F;
//           / \  F             F's front faces the swept wedge, so the
//          /   \               surface stays oriented and the walk stays on
//      b ------- a             the outside of the candidate set.
//          \   /
//           \ /  T
//            c
//
//    The turn uses only the tetrahedral adjacency. F is passed when it is in
//    the surface already, when one of its other edges already has two
//    triangles or one of the same direction, or when its normal turns by
//    more than walkMaxTurn from T's (a floating-point threshold that keeps
//    the walk from wrapping around the rim of a sheet onto a close parallel
//    sheet); the next candidate around the edge is tried, and an edge with
//    none becomes a boundary edge.
// 3. Vertex repair. A vertex whose triangles form several fans keeps its
//    largest fan; the others are removed (repeated until none is left).
// 4. Gap closing with other Delaunay facets (closeGaps below).
// 5. Components of fewer than minComponentTriangles triangles are dropped
//    (debris of noisy regions); components without a hull facet are
//    oriented by the sign of their floating-point enclosed volume
//    (orientation only, not topology).
//
// Every candidate is a Delaunay facet, so no two output triangles overlap or
// intersect other than in a shared vertex or edge.
//
// Not supported: choosing between several extractable sheets by a global
// criterion (the first facet met from the outside wins); repairing the holes
// left where a candidate was rejected (the hole filling does that).
#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <unordered_map>

#include "debug_assert.h"
#include "halfedge.h"
#include "reconstruct_stages.h"

namespace crustfill {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr uint32_t kNone = 0xFFFFFFFFu;

// Vertices of the face opposite local vertex i, ordered so that the normal
// points into the tetrahedron (finite tets have orient3d(v0,v1,v2,v3) > 0).
constexpr int kInwardFace[4][3] = {{1, 3, 2}, {0, 2, 3}, {0, 3, 1}, {0, 1, 2}};

using RankKey = std::array<uint32_t, 3>;

struct Extractor {
  const double* xyz;
  const TetMesh& tets;
  const std::vector<uint32_t>& facets;
  const std::vector<uint8_t>& boundary;

  size_t numCand = 0;
  std::vector<uint32_t> candVerts;        // #C*3, unordered
  std::vector<uint8_t> alive;             // #C
  std::vector<uint8_t> aliveMask;         // #T, bit i: facet opposite local i is alive
  std::vector<uint32_t> vOffset, vCands;  // candidates per vertex, CSR
  std::vector<uint32_t> rank;             // #P lexicographic rank of the point

  // Surface state.
  std::vector<uint8_t> inSurf;      // #C
  std::vector<uint32_t> surfTri;    // #C*3, ordered when inSurf
  std::vector<uint32_t> front;      // #C, tet the normal points into
  std::vector<uint32_t> comp;       // #C, component (seed) id
  std::vector<uint8_t> vertexUsed;  // #P
  std::vector<uint8_t> compFromHull;
  double walkTurnCos = -1;  // cos(ExtractOptions::walkMaxTurn)

  Extractor(const double* x, const TetMesh& t, const std::vector<uint32_t>& f,
            const std::vector<uint8_t>& b)
      : xyz(x), tets(t), facets(f), boundary(b) {}

  uint32_t findCandidate(uint32_t key) const {
    uint32_t canon = canonicalFacetKey(tets, key);
    auto it = std::lower_bound(facets.begin(), facets.end(), canon);
    if (it == facets.end() || *it != canon) return kNone;
    return uint32_t(it - facets.begin());
  }

  RankKey rankKey(const uint32_t* v) const {
    RankKey k{rank[v[0]], rank[v[1]], rank[v[2]]};
    std::sort(k.begin(), k.end());
    return k;
  }

  void setAlive(uint32_t c, bool on) {
    alive[c] = on ? 1 : 0;
    const uint32_t keys[2] = {facets[c], oppositeFacetKey(tets, facets[c])};
    for (uint32_t key : keys) {
      if (on)
        aliveMask[key / 4] |= uint8_t(1u << (key % 4));
      else
        aliveMask[key / 4] &= uint8_t(~(1u << (key % 4)));
    }
  }

  bool contains(uint32_t c, uint32_t v) const {
    return candVerts[3 * c] == v || candVerts[3 * c + 1] == v || candVerts[3 * c + 2] == v;
  }

  void build() {
    numCand = facets.size();
    const size_t numPoints = tets.numPoints;
    candVerts.resize(3 * numCand);
    alive.assign(numCand, 0);
    aliveMask.assign(tets.numTets(), 0);
    vOffset.assign(numPoints + 1, 0);
    for (size_t c = 0; c < numCand; ++c) {
      const uint32_t t = facets[c] / 4, lv = facets[c] % 4;
      int k = 0;
      for (uint32_t i = 0; i < 4; ++i)
        if (i != lv) candVerts[3 * c + k++] = tets.tetVerts[4 * size_t(t) + i];
      for (int i = 0; i < 3; ++i) ++vOffset[candVerts[3 * c + i] + 1];
      setAlive(uint32_t(c), true);
    }
    for (size_t p = 0; p < numPoints; ++p) vOffset[p + 1] += vOffset[p];
    vCands.resize(vOffset[numPoints]);
    std::vector<uint32_t> fill(vOffset.begin(), vOffset.end() - 1);
    for (size_t c = 0; c < numCand; ++c)
      for (int i = 0; i < 3; ++i) vCands[fill[candVerts[3 * c + i]]++] = uint32_t(c);

    // Lexicographic ranks make every choice below independent of the input
    // order of the points.
    std::vector<uint32_t> order;
    order.reserve(numPoints);
    for (size_t p = 0; p < numPoints; ++p)
      if (tets.representative.empty() || tets.representative[p] == p) order.push_back(uint32_t(p));
    std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
      return std::lexicographical_compare(xyz + 3 * size_t(a), xyz + 3 * size_t(a) + 3,
                                          xyz + 3 * size_t(b), xyz + 3 * size_t(b) + 3);
    });
    rank.assign(numPoints, 0);
    for (size_t i = 0; i < order.size(); ++i) rank[order[i]] = uint32_t(i);
  }

  // Alive candidates containing edge {a, b}.
  void candidatesAtEdge(uint32_t a, uint32_t b, std::vector<uint32_t>& out) const {
    out.clear();
    for (uint32_t k = vOffset[a]; k < vOffset[a + 1]; ++k) {
      uint32_t c = vCands[k];
      if (alive[c] && contains(c, b)) out.push_back(c);
    }
  }

  // Cosine of the angle between the normals of (a, b, x) and (b, a, w).
  double turnCos(uint32_t a, uint32_t b, uint32_t x, uint32_t w) const {
    const double* pa = xyz + 3 * size_t(a);
    const double* pb = xyz + 3 * size_t(b);
    const double* px = xyz + 3 * size_t(x);
    const double* pw = xyz + 3 * size_t(w);
    const double u[3] = {pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]};
    const double s[3] = {px[0] - pa[0], px[1] - pa[1], px[2] - pa[2]};
    const double t[3] = {pw[0] - pa[0], pw[1] - pa[1], pw[2] - pa[2]};
    // n1 = u x s, n2 = (a - b) x (w - b) = t x u.
    const double n1[3] = {u[1] * s[2] - u[2] * s[1], u[2] * s[0] - u[0] * s[2],
                          u[0] * s[1] - u[1] * s[0]};
    const double n2[3] = {t[1] * u[2] - t[2] * u[1], t[2] * u[0] - t[0] * u[2],
                          t[0] * u[1] - t[1] * u[0]};
    const double l = std::sqrt((n1[0] * n1[0] + n1[1] * n1[1] + n1[2] * n1[2]) *
                               (n2[0] * n2[0] + n2[1] * n2[1] + n2[2] * n2[2]));
    return l > 0 ? (n1[0] * n2[0] + n1[1] * n2[1] + n1[2] * n2[2]) / l : -1;
  }

  uint32_t thirdVertex(uint32_t c, uint32_t a, uint32_t b) const {
    for (int i = 0; i < 3; ++i) {
      uint32_t v = candVerts[3 * c + i];
      if (v != a && v != b) return v;
    }
    return kNone;
  }

  bool isSharp(uint32_t a, uint32_t b, const std::vector<uint32_t>& around,
               std::vector<double>& angles) const {
    // A lone candidate is not pruned: pruning it would erode every hole of
    // the candidate set until nothing is left. The walk avoids fins instead.
    if (around.size() < 2) return false;
    const double* pa = xyz + 3 * size_t(a);
    const double* pb = xyz + 3 * size_t(b);
    double u[3] = {pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]};
    const double ul = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    for (double& x : u) x /= ul;
    double e1[3] = {0, 0, 0}, e2[3];
    angles.clear();
    for (size_t i = 0; i < around.size(); ++i) {
      const double* px = xyz + 3 * size_t(thirdVertex(around[i], a, b));
      double w[3] = {px[0] - pa[0], px[1] - pa[1], px[2] - pa[2]};
      const double wu = w[0] * u[0] + w[1] * u[1] + w[2] * u[2];
      for (int k = 0; k < 3; ++k) w[k] -= wu * u[k];
      if (i == 0) {
        const double wl = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
        for (int k = 0; k < 3; ++k) e1[k] = w[k] / wl;
        e2[0] = u[1] * e1[2] - u[2] * e1[1];
        e2[1] = u[2] * e1[0] - u[0] * e1[2];
        e2[2] = u[0] * e1[1] - u[1] * e1[0];
      }
      angles.push_back(std::atan2(w[0] * e2[0] + w[1] * e2[1] + w[2] * e2[2],
                                  w[0] * e1[0] + w[1] * e1[1] + w[2] * e1[2]));
    }
    std::sort(angles.begin(), angles.end());
    double maxGap = angles.front() + 2 * kPi - angles.back();
    for (size_t i = 1; i < angles.size(); ++i) maxGap = std::max(maxGap, angles[i] - angles[i - 1]);
    return maxGap > 1.5 * kPi;
  }

  bool prune(const StageProgress& progress, size_t& pruned) {
    std::vector<uint32_t> stack(numCand);
    std::vector<uint8_t> queued(numCand, 1);
    for (size_t c = 0; c < numCand; ++c) stack[c] = uint32_t(numCand - 1 - c);
    std::vector<uint32_t> around, neighbours;
    std::vector<double> angles;
    size_t steps = 0;
    while (!stack.empty()) {
      if (progress && ++steps % 65536 == 0 &&
          !progress(0.5 * double(numCand - std::min(numCand, stack.size())) / double(numCand)))
        return false;
      const uint32_t c = stack.back();
      stack.pop_back();
      queued[c] = 0;
      if (!alive[c]) continue;
      for (int e = 0; e < 3 && alive[c]; ++e) {
        const uint32_t a = candVerts[3 * c + e], b = candVerts[3 * c + (e + 1) % 3];
        candidatesAtEdge(a, b, around);
        if (!isSharp(a, b, around, angles)) continue;
        for (uint32_t k : around) {
          setAlive(k, false);
          ++pruned;
        }
        for (uint32_t k : around)
          for (int f = 0; f < 3; ++f) {
            candidatesAtEdge(candVerts[3 * k + f], candVerts[3 * k + (f + 1) % 3], neighbours);
            for (uint32_t n : neighbours)
              if (!queued[n]) {
                queued[n] = 1;
                stack.push_back(n);
              }
          }
      }
    }
    return true;
  }

  // Surface triangles on edge {a, b}; `sameDir` is set when one of them runs
  // a -> b.
  int surfaceAtEdge(uint32_t a, uint32_t b, bool& sameDir) const {
    int count = 0;
    sameDir = false;
    for (uint32_t k = vOffset[a]; k < vOffset[a + 1]; ++k) {
      uint32_t c = vCands[k];
      if (!inSurf[c] || !contains(c, b)) continue;
      ++count;
      const uint32_t* s = &surfTri[3 * size_t(c)];
      for (int i = 0; i < 3; ++i)
        if (s[i] == a && s[(i + 1) % 3] == b) sameDir = true;
    }
    return count;
  }

  void addToSurface(uint32_t c, uint32_t v0, uint32_t v1, uint32_t v2, uint32_t frontTet,
                    uint32_t component) {
    inSurf[c] = 1;
    surfTri[3 * size_t(c)] = v0;
    surfTri[3 * size_t(c) + 1] = v1;
    surfTri[3 * size_t(c) + 2] = v2;
    front[c] = frontTet;
    comp[c] = component;
    vertexUsed[v0] = vertexUsed[v1] = vertexUsed[v2] = 1;
  }

  // Orders candidate c so that its normal points into the tet on side
  // `frontKey` (a key of the facet), rotated to start at its lowest rank.
  void orientSeed(uint32_t c, uint32_t frontKey, uint32_t component) {
    uint32_t t = frontKey / 4, lv = frontKey % 4;
    uint32_t v[3];
    if (tets.isInfinite(t)) {
      // Inward for the infinite side is outward for the finite side.
      const uint32_t other = oppositeFacetKey(tets, frontKey);
      const uint32_t* tv = &tets.tetVerts[4 * size_t(other / 4)];
      const int* f = kInwardFace[other % 4];
      v[0] = tv[f[0]];
      v[1] = tv[f[2]];
      v[2] = tv[f[1]];
    } else {
      const uint32_t* tv = &tets.tetVerts[4 * size_t(t)];
      const int* f = kInwardFace[lv];
      for (int i = 0; i < 3; ++i) v[i] = tv[f[i]];
    }
    int first = 0;
    for (int i = 1; i < 3; ++i)
      if (rank[v[i]] < rank[v[first]]) first = i;
    addToSurface(c, v[first], v[(first + 1) % 3], v[(first + 2) % 3], t, component);
  }

  void walk(uint32_t seed, size_t& rejected) {
    std::deque<std::pair<uint32_t, int>> queue;
    std::vector<uint32_t> scratch1, scratch2;
    for (int e = 0; e < 3; ++e) queue.emplace_back(seed, e);
    while (!queue.empty()) {
      const uint32_t c = queue.front().first;
      const int e = queue.front().second;
      queue.pop_front();
      const uint32_t* s = &surfTri[3 * size_t(c)];
      const uint32_t a = s[e], b = s[(e + 1) % 3], x = s[(e + 2) % 3];
      bool sameDir;
      if (surfaceAtEdge(a, b, sameDir) >= 2) continue;
      // Turn around ab through the tets on T's front side.
      uint32_t cur = front[c];
      int exitLv = localIndex(tets, cur, x);
      // The first candidate met that can join wins, except that a fin (a
      // candidate whose two other edges have no other candidate) only wins
      // when nothing else is met before coming back to T. A candidate that
      // cannot join (one of its other edges already has two surface
      // triangles, or one of the same direction) is passed.
      uint32_t found = kNone, foundTet = kNone, foundW = kNone;
      uint32_t fin = kNone, finTet = kNone, finW = kNone;
      bool passed = false;
      for (size_t guard = 0; guard < tets.numTets() + 1; ++guard) {
        const uint32_t* tv = &tets.tetVerts[4 * size_t(cur)];
        // The exit face holds a, b and w (w may be the infinite vertex).
        uint32_t w = kNone;
        int numOthers = 0;
        for (int i = 0; i < 4; ++i)
          if (i != exitLv && tv[i] != a && tv[i] != b) w = tv[i], ++numOthers;
        CRUSTFILL_DEBUG_ASSERT(numOthers == 1);
        if (aliveMask[cur] >> exitLv & 1) {
          const uint32_t id = findCandidate(uint32_t(4 * cur + exitLv));
          if (id == c) break;  // a full turn
          // New triangle (b, a, w): halfedges b->a, a->w, w->b.
          bool dir1, dir2;
          const int n1 = surfaceAtEdge(a, w, dir1), n2 = surfaceAtEdge(w, b, dir2);
          const bool fits = !inSurf[id] && n1 < 2 && n2 < 2 && !(n1 == 1 && dir1) &&
                            !(n2 == 1 && dir2) && turnCos(a, b, x, w) >= walkTurnCos;
          if (fits) {
            candidatesAtEdge(a, w, scratch1);
            candidatesAtEdge(w, b, scratch2);
            if (scratch1.size() > 1 || scratch2.size() > 1) {
              found = id, foundTet = cur, foundW = w;
              break;
            }
            if (fin == kNone) fin = id, finTet = cur, finW = w;
          } else {
            passed = true;
          }
        }
        const uint32_t nb = tets.tetNeighbors[4 * size_t(cur) + exitLv];
        exitLv = localIndex(tets, nb, w);
        cur = nb;
        CRUSTFILL_DEBUG_ASSERT(exitLv < 4);
      }
      if (found == kNone) found = fin, foundTet = finTet, foundW = finW;
      if (passed) ++rejected;
      if (found == kNone) continue;
      const uint32_t w = foundW;
      cur = foundTet;
      addToSurface(found, b, a, w, cur, comp[c]);
      queue.emplace_back(found, 1);
      queue.emplace_back(found, 2);
    }
  }
};

// Removes every fan but the largest at each vertex (ties: the fan holding the
// triangle of smallest rank key). Returns the number of triangles removed.
size_t repairVertices(size_t numPoints, std::vector<uint32_t>& tri, std::vector<uint32_t>& triComp,
                      std::vector<uint32_t>& triFront, const std::vector<uint32_t>& rank) {
  size_t removedTotal = 0;
  for (int round = 0; round < 64; ++round) {
    const size_t numFaces = tri.size() / 3;
    Halfedges he;
    buildHalfedges(tri.data(), numFaces, numPoints, he);
    std::vector<uint8_t> removeFace(numFaces, 0);
    std::vector<uint32_t> fanOf(3 * numFaces, kNone);
    bool any = false;
    std::vector<uint32_t> fanSize, fanBest;
    std::vector<RankKey> fanKey;
    for (size_t v = 0; v < numPoints; ++v) {
      const uint32_t begin = he.outOffset[v], end = he.outOffset[v + 1];
      if (end - begin < 2) continue;
      fanSize.clear();
      fanKey.clear();
      for (uint32_t k = begin; k < end; ++k) {
        const uint32_t e0 = he.outgoing[k];
        if (fanOf[e0] != kNone) continue;
        const uint32_t id = uint32_t(fanSize.size());
        fanSize.push_back(0);
        RankKey best{kNone, kNone, kNone};
        auto mark = [&](uint32_t e) {
          fanOf[e] = id;
          ++fanSize[id];
          const uint32_t f = faceOf(e);
          RankKey key{rank[tri[3 * f]], rank[tri[3 * f + 1]], rank[tri[3 * f + 2]]};
          std::sort(key.begin(), key.end());
          best = std::min(best, key);
        };
        mark(e0);
        // Turn one way: the halfedge entering v in this face, then its twin.
        for (uint32_t e = e0;;) {
          const int32_t t = he.twin[prevHalfedge(e)];
          if (t < 0 || he.origin(uint32_t(t)) != v || fanOf[uint32_t(t)] == id) break;
          e = uint32_t(t);
          mark(e);
        }
        // Turn the other way: the twin of e enters v; its next leaves v.
        for (uint32_t e = e0;;) {
          const int32_t t = he.twin[e];
          if (t < 0) break;
          const uint32_t n = nextHalfedge(uint32_t(t));
          if (he.origin(n) != v || fanOf[n] == id) break;
          e = n;
          mark(e);
        }
        fanKey.push_back(best);
      }
      if (fanSize.size() < 2) continue;
      uint32_t keep = 0;
      for (uint32_t i = 1; i < fanSize.size(); ++i)
        if (fanSize[i] > fanSize[keep] || (fanSize[i] == fanSize[keep] && fanKey[i] < fanKey[keep]))
          keep = i;
      for (uint32_t k = begin; k < end; ++k) {
        const uint32_t e = he.outgoing[k];
        if (fanOf[e] != keep) {
          removeFace[faceOf(e)] = 1;
          any = true;
        }
      }
    }
    if (!any) break;
    size_t kept = 0;
    for (size_t f = 0; f < numFaces; ++f) {
      if (removeFace[f]) {
        ++removedTotal;
        continue;
      }
      for (int i = 0; i < 3; ++i) tri[3 * kept + i] = tri[3 * f + i];
      triComp[kept] = triComp[f];
      triFront[kept] = triFront[f];
      ++kept;
    }
    tri.resize(3 * kept);
    triComp.resize(kept);
    triFront.resize(kept);
  }
  return removedTotal;
}

// Gap closing: the candidate set has holes where the sampling is sparse or
// noisy. Across a border edge ab of triangle T whose ends are not both
// boundary samples, any Delaunay facet F = (b, a, w) may continue the
// surface when it fits (same edge and vertex rules as the walk, and w either
// unused or reached through an edge of its fan), its normal is within
// `maxTurn` of T's, and its longest edge is at most `maxGrowth` times T's.
// Among the facets around ab, the flattest continuation wins. Border edges
// are visited in rank order, new border edges after them.
size_t closeGaps(const double* xyz, const TetMesh& tets, const std::vector<uint8_t>& boundary,
                 const std::vector<uint32_t>& rank, const ExtractOptions& options,
                 std::vector<uint32_t>& tri, std::vector<uint32_t>& triComp,
                 std::vector<uint32_t>& triFront) {
  const size_t numPoints = tets.numPoints;
  // Triangles per vertex: CSR for the initial ones, lists for added ones.
  std::vector<uint32_t> offset(numPoints + 1, 0), around;
  for (uint32_t v : tri) ++offset[v + 1];
  for (size_t p = 0; p < numPoints; ++p) offset[p + 1] += offset[p];
  around.resize(offset[numPoints]);
  {
    std::vector<uint32_t> fill(offset.begin(), offset.end() - 1);
    for (size_t k = 0; k < tri.size(); ++k) around[fill[tri[k]]++] = uint32_t(k / 3);
  }
  std::unordered_map<uint32_t, std::vector<uint32_t>> added;
  auto forEachTri = [&](uint32_t v, auto&& fn) {
    for (uint32_t k = offset[v]; k < offset[v + 1]; ++k) fn(around[k]);
    auto it = added.find(v);
    if (it != added.end())
      for (uint32_t f : it->second) fn(f);
  };
  // Triangles on edge {a, b}; sameDir when one runs a -> b.
  auto atEdge = [&](uint32_t a, uint32_t b, bool& sameDir) {
    int count = 0;
    sameDir = false;
    forEachTri(a, [&](uint32_t f) {
      const uint32_t* t = &tri[3 * size_t(f)];
      for (int i = 0; i < 3; ++i) {
        if (t[i] == a && t[(i + 1) % 3] == b) {
          ++count;
          sameDir = true;
        } else if (t[i] == b && t[(i + 1) % 3] == a) {
          ++count;
        }
      }
    });
    return count;
  };
  auto used = [&](uint32_t v) {
    bool any = false;
    forEachTri(v, [&](uint32_t) { any = true; });
    return any;
  };
  auto normal = [&](uint32_t a, uint32_t b, uint32_t c, double* n) {
    const double* pa = xyz + 3 * size_t(a);
    const double* pb = xyz + 3 * size_t(b);
    const double* pc = xyz + 3 * size_t(c);
    const double e1[3] = {pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]};
    const double e2[3] = {pc[0] - pa[0], pc[1] - pa[1], pc[2] - pa[2]};
    n[0] = e1[1] * e2[2] - e1[2] * e2[1];
    n[1] = e1[2] * e2[0] - e1[0] * e2[2];
    n[2] = e1[0] * e2[1] - e1[1] * e2[0];
    const double l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (l > 0)
      for (int k = 0; k < 3; ++k) n[k] /= l;
    return l > 0;
  };
  auto longestEdge2 = [&](uint32_t a, uint32_t b, uint32_t c) {
    const uint32_t v[3] = {a, b, c};
    double best = 0;
    for (int i = 0; i < 3; ++i) {
      const double* p = xyz + 3 * size_t(v[i]);
      const double* q = xyz + 3 * size_t(v[(i + 1) % 3]);
      best = std::max(best, (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                                (p[2] - q[2]) * (p[2] - q[2]));
    }
    return best;
  };
  const double cosTurn = std::cos(options.maxTurn);
  const double growth2 = options.maxGrowth * options.maxGrowth;

  // Work list of halfedges (3f + i), border ones first in rank order.
  std::vector<uint32_t> work;
  for (uint32_t f = 0; f < tri.size() / 3; ++f)
    for (int i = 0; i < 3; ++i) {
      bool same;
      if (atEdge(tri[3 * f + i], tri[3 * f + (i + 1) % 3], same) == 1) work.push_back(3 * f + i);
    }
  std::sort(work.begin(), work.end(), [&](uint32_t x, uint32_t y) {
    auto key = [&](uint32_t e) {
      uint32_t a = rank[tri[e]], b = rank[tri[3 * (e / 3) + (e % 3 + 1) % 3]];
      return std::make_pair(std::min(a, b), std::max(a, b));
    };
    return key(x) < key(y);
  });
  // Length of the boundary loop of every border halfedge: short loops are
  // holes and get closed even between boundary samples.
  std::unordered_map<uint32_t, uint32_t> loopLength;
  {
    std::unordered_map<uint32_t, uint32_t> borderFrom;  // origin -> halfedge
    for (uint32_t e : work) borderFrom[tri[e]] = e;
    std::vector<uint32_t> loop;
    for (uint32_t e0 : work) {
      if (loopLength.count(e0)) continue;
      loop.clear();
      // The next border halfedge of the loop starts where this one ends.
      for (uint32_t e = e0;;) {
        loop.push_back(e);
        loopLength[e] = 0;
        auto it = borderFrom.find(tri[3 * (e / 3) + (e % 3 + 1) % 3]);
        if (it == borderFrom.end() || loopLength.count(it->second)) break;
        e = it->second;
      }
      for (uint32_t e : loop) loopLength[e] = uint32_t(loop.size());
    }
  }
  std::vector<uint32_t> workLoop(work.size());
  for (size_t k = 0; k < work.size(); ++k) workLoop[k] = loopLength[work[k]];
  size_t numAdded = 0;
  for (size_t k = 0; k < work.size(); ++k) {
    const uint32_t e = work[k], f = e / 3;
    const uint32_t a = tri[e], b = tri[3 * f + (e % 3 + 1) % 3], x = tri[3 * f + (e % 3 + 2) % 3];
    if (boundary[a] && boundary[b] && workLoop[k] > options.smallLoop) continue;
    bool same;
    if (atEdge(a, b, same) != 1) continue;
    double nT[3];
    if (!normal(a, b, x, nT)) continue;
    const double limit2 = growth2 * longestEdge2(a, b, x);
    // Turn around ab through all tets, starting on T's front side.
    uint32_t cur = triFront[f];
    int exitLv = localIndex(tets, cur, x);
    if (exitLv == 4) continue;
    uint32_t bestW = kNone, bestTet = kNone;
    double bestCos = cosTurn;
    for (size_t guard = 0; guard < 4096; ++guard) {
      const uint32_t* tv = &tets.tetVerts[4 * size_t(cur)];
      uint32_t w = kNone;
      for (int i = 0; i < 4; ++i)
        if (i != exitLv && tv[i] != a && tv[i] != b) w = tv[i];
      if (w == x) break;  // back at T
      if (w != kInfiniteVertex && w != kNone) {
        double nF[3];
        if (normal(b, a, w, nF)) {
          const double c = nT[0] * nF[0] + nT[1] * nF[1] + nT[2] * nF[2];
          if (c > bestCos && longestEdge2(a, b, w) <= limit2) {
            bool d1, d2;
            const int n1 = atEdge(a, w, d1), n2 = atEdge(w, b, d2);
            const bool fits = n1 < 2 && n2 < 2 && !(n1 == 1 && d1) && !(n2 == 1 && d2) &&
                              (n1 + n2 > 0 || !used(w));
            if (fits) {
              bestCos = c;
              bestW = w;
              bestTet = cur;
            }
          }
        }
      }
      const uint32_t nb = tets.tetNeighbors[4 * size_t(cur) + exitLv];
      exitLv = localIndex(tets, nb, w);
      cur = nb;
      if (exitLv == 4) break;
    }
    if (bestW == kNone) continue;
    const uint32_t nf = uint32_t(tri.size() / 3);
    tri.insert(tri.end(), {b, a, bestW});
    triComp.push_back(triComp[f]);
    triFront.push_back(bestTet);
    for (uint32_t v : {a, b, bestW}) added[v].push_back(nf);
    ++numAdded;
    work.push_back(3 * nf + 1);
    work.push_back(3 * nf + 2);
    workLoop.push_back(workLoop[k]);
    workLoop.push_back(workLoop[k]);
  }
  return numAdded;
}
}  // namespace

bool extractManifold(const double* xyz, const TetMesh& tets, const std::vector<uint32_t>& facets,
                     const std::vector<uint8_t>& boundary, const ExtractOptions& options,
                     const StageProgress& progress, ManifoldSurface& out) {
  Extractor ex(xyz, tets, facets, boundary);
  ex.walkTurnCos = std::cos(options.walkMaxTurn);
  ex.build();
  out = ManifoldSurface();
  out.hadCandidate.assign(tets.numPoints, 0);
  for (uint32_t v : ex.candVerts) out.hadCandidate[v] = 1;
  if (!ex.prune(progress, out.pruned)) return false;

  const size_t numCand = ex.numCand;
  ex.inSurf.assign(numCand, 0);
  ex.surfTri.assign(3 * numCand, kNone);
  ex.front.assign(numCand, kNone);
  ex.comp.assign(numCand, kNone);
  ex.vertexUsed.assign(tets.numPoints, 0);

  // Seeds in rank order: hull facets first, then the rest.
  std::vector<uint32_t> order;
  for (uint32_t c = 0; c < numCand; ++c)
    if (ex.alive[c]) order.push_back(c);
  std::vector<RankKey> keys(numCand);
  for (uint32_t c : order) keys[c] = ex.rankKey(&ex.candVerts[3 * size_t(c)]);
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return keys[a] < keys[b]; });
  uint32_t numComp = 0;
  size_t done = 0;
  for (int pass = 0; pass < 2; ++pass) {
    for (uint32_t c : order) {
      if (progress && ++done % 65536 == 0 &&
          !progress(0.5 + 0.25 * double(done) / (2.0 * order.size())))
        return false;
      if (ex.inSurf[c]) continue;
      const uint32_t* v = &ex.candVerts[3 * size_t(c)];
      if (ex.vertexUsed[v[0]] || ex.vertexUsed[v[1]] || ex.vertexUsed[v[2]]) continue;
      const uint32_t key = facets[c], other = oppositeFacetKey(tets, key);
      const bool hull = tets.isInfinite(key / 4) || tets.isInfinite(other / 4);
      if (pass == 0 && !hull) continue;
      uint32_t frontKey;
      if (hull) {
        frontKey = tets.isInfinite(key / 4) ? key : other;
      } else {
        // Front: the side whose opposite vertex has the higher rank.
        const uint32_t d1 = tets.tetVerts[key], d2 = tets.tetVerts[other];
        frontKey = ex.rank[d1] > ex.rank[d2] ? key : other;
      }
      ex.compFromHull.push_back(hull ? 1 : 0);
      ex.orientSeed(c, frontKey, numComp++);
      ex.walk(c, out.rejected);
    }
  }
  if (progress && !progress(0.8)) return false;

  std::vector<uint32_t> triComp, triFront;
  for (uint32_t c : order)
    if (ex.inSurf[c]) {
      out.tri.insert(out.tri.end(), &ex.surfTri[3 * size_t(c)], &ex.surfTri[3 * size_t(c)] + 3);
      triComp.push_back(ex.comp[c]);
      triFront.push_back(ex.front[c]);
    }
  out.rejected += repairVertices(tets.numPoints, out.tri, triComp, triFront, ex.rank);
  if (options.closeGaps) {
    out.gapTriangles = closeGaps(xyz, tets, boundary, ex.rank, options, out.tri, triComp, triFront);
    if (out.gapTriangles > 0)
      out.rejected += repairVertices(tets.numPoints, out.tri, triComp, triFront, ex.rank);
  }

  // Orientation of the face-connected components that no hull facet
  // seeded. Walks keep every shared edge consistently oriented, so turning a
  // whole component keeps it so.
  {
    const size_t numFaces = out.tri.size() / 3;
    Halfedges he;
    buildHalfedges(out.tri.data(), numFaces, tets.numPoints, he);
    std::vector<uint32_t> label(numFaces, kNone), stack;
    std::vector<uint8_t> dropFace(numFaces, 0);
    for (size_t f0 = 0; f0 < numFaces; ++f0) {
      if (label[f0] != kNone) continue;
      std::vector<uint32_t> members;
      bool fromHull = false;
      label[f0] = uint32_t(f0);
      stack.push_back(uint32_t(f0));
      while (!stack.empty()) {
        const uint32_t f = stack.back();
        stack.pop_back();
        members.push_back(f);
        fromHull = fromHull || ex.compFromHull[triComp[f]];
        for (int i = 0; i < 3; ++i) {
          const int32_t t = he.twin[3 * f + i];
          if (t >= 0 && label[faceOf(uint32_t(t))] == kNone) {
            label[faceOf(uint32_t(t))] = uint32_t(f0);
            stack.push_back(faceOf(uint32_t(t)));
          }
        }
      }
      if (members.size() < options.minComponentTriangles) {
        for (uint32_t f : members) dropFace[f] = 1;
        out.rejected += members.size();
        continue;
      }
      if (fromHull) continue;
      double volume = 0;
      for (uint32_t f : members) {
        const double* a = xyz + 3 * size_t(out.tri[3 * f]);
        const double* b = xyz + 3 * size_t(out.tri[3 * f + 1]);
        const double* c = xyz + 3 * size_t(out.tri[3 * f + 2]);
        volume += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                  a[2] * (b[0] * c[1] - b[1] * c[0]);
      }
      if (volume < 0)
        for (uint32_t f : members) std::swap(out.tri[3 * f + 1], out.tri[3 * f + 2]);
    }
    size_t kept = 0;
    for (size_t f = 0; f < numFaces; ++f) {
      if (dropFace[f]) continue;
      for (int i = 0; i < 3; ++i) out.tri[3 * kept + i] = out.tri[3 * f + i];
      ++kept;
    }
    out.tri.resize(3 * kept);
  }
  if (progress && !progress(1.0)) return false;
  return true;
}

}  // namespace crustfill
