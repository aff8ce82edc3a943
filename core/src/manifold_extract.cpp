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
//    Sharpness only grows when candidates go, except that an edge left with
//    one candidate is not sharp (below), so the visiting order (candidate
//    index, requeued neighbours first) can matter; it is kept fixed, and an
//    edge found not sharp is not tested again until a candidate on it goes
//    (the kEdgeKept bits). Unlike Cocone, an edge with a single candidate is not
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
//    The candidates' edges are numbered once (buildEdges) and the pruning
//    and the walk read them by id: the candidates on an edge, and the
//    surface triangles on it by direction.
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

#include "debug_assert.h"
#include "parallel.h"
#include "reconstruct_stages.h"
#include "slot_mask.h"
#include "vec3.h"

namespace crustfill {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr uint32_t kNone = 0xFFFFFFFFu;

// Vertices of the face opposite local vertex i, ordered so that the normal
// points into the tetrahedron (finite tets have orient3d(v0,v1,v2,v3) > 0).
constexpr int kInwardFace[4][3] = {{1, 3, 2}, {0, 2, 3}, {0, 3, 1}, {0, 1, 2}};

using RankKey = std::array<uint32_t, 3>;

// Per-candidate state bits.
constexpr uint8_t kAlive = 1;      // not pruned
constexpr uint8_t kInSurf = 2;     // in the surface
constexpr uint8_t kFlipped = 4;    // oriented (u0, u2, u1), else (u0, u1, u2)
constexpr uint8_t kFrontNb = 8;    // front tet: the neighbour across facets[c], else its own tet
constexpr uint8_t kFromHull = 16;  // its component was seeded by a hull facet
// During pruning only: bit kEdgeKept << e says that edge e (candVerts e, e+1)
// was found not sharp by a decision that no rounding can flip, and that no
// candidate on it has been pruned since; pruning skips such edges.
constexpr uint8_t kEdgeKept = 32;
constexpr uint8_t kEdgeKeptMask = 7 * kEdgeKept;

struct WalkEdge {
  uint32_t c, a, b;  // surface triangle c, its halfedge a -> b
};

struct Extractor {
  const double* xyz;
  const TetMesh& tets;
  const std::vector<uint32_t>& facets;

  size_t numCand = 0;
  std::vector<uint32_t> candVerts;  // #C*3 (u0, u1, u2): tet order without the opposite vertex
  std::vector<uint8_t> state;       // #C, k* bits above
  std::vector<uint8_t> aliveMask;   // #T, bit i: facet opposite local i is alive
  std::vector<uint32_t> vOffset, vCands;  // candidates per vertex, CSR
  size_t numFinite = 0;                   // tets [0, numFinite) are finite, the rest infinite
  std::vector<uint32_t> firstCand;        // #numFinite+1, candidates by canonical tet, CSR
  std::vector<uint32_t> hullCand;         // #(T-numFinite): hull facet's candidate, or kNone
  std::vector<uint32_t> rank;             // #P lexicographic rank of the point
  std::vector<uint8_t> vertexUsed;        // #P
  double walkTurnCos = -1;                // cos(ExtractOptions::walkMaxTurn)
  // The candidates' edges (buildEdges): an id per edge, the candidates on
  // each (for the pruning), and for the walk, per edge the surface
  // triangles on it by direction and whether it has more than one alive
  // candidate (prepareWalk).
  std::vector<uint32_t> candEdge;  // #C*3: id of edge slot e (candVerts e, e+1)
  std::vector<uint32_t> edgeOffset, edgeCands;  // candidates per edge, CSR (pruning only)
  std::vector<uint8_t> edgeState;  // #E: the kEdge* fields below (the walk)
  static constexpr uint8_t kEdgeFwd = 1;      // count of surface triangles running lo -> hi
  static constexpr uint8_t kEdgeBwd = 8;      // count of those running hi -> lo
  static constexpr uint8_t kEdgeShared = 64;  // more than one alive candidate on the edge

  Extractor(const double* x, const TetMesh& t, size_t nf, const std::vector<uint32_t>& f)
      : xyz(x), tets(t), facets(f), numFinite(nf) {}

  void release() {
    std::vector<uint32_t>().swap(candVerts);
    std::vector<uint8_t>().swap(state);
    std::vector<uint8_t>().swap(aliveMask);
    std::vector<uint32_t>().swap(vOffset);
    std::vector<uint32_t>().swap(vCands);
    std::vector<uint32_t>().swap(firstCand);
    std::vector<uint32_t>().swap(hullCand);
    std::vector<uint8_t>().swap(vertexUsed);
    std::vector<uint32_t>().swap(candEdge);
    std::vector<uint32_t>().swap(edgeOffset);
    std::vector<uint32_t>().swap(edgeCands);
    std::vector<uint8_t>().swap(edgeState);
  }

  bool alive(uint32_t c) const { return state[c] & kAlive; }
  bool inSurf(uint32_t c) const { return state[c] & kInSurf; }

  uint32_t findCandidate(uint32_t key) const {
    // Seen from an infinite tet only its hull facet (opposite the infinite
    // vertex) can be a candidate: one lookup instead of the finite side's
    // vertices and CSR, a chain of cache misses in the walk.
    if (key / 4 >= numFinite)
      return tets.tetVerts[key] == kInfiniteVertex ? hullCand[key / 4 - numFinite] : kNone;
    // The canonical key is the one of the tet with the smaller index; the
    // candidates of tet t are facets[firstCand[t] .. firstCand[t+1]).
    const uint32_t canon = tets.tetNeighbors[key] > key / 4 ? key : oppositeFacetKey(tets, key);
    const uint32_t t = canon / 4;
    for (uint32_t c = firstCand[t]; c < firstCand[t + 1]; ++c)
      if (facets[c] == canon) return c;
    return kNone;
  }

  RankKey rankKey(uint32_t c) const {
    const uint32_t* v = &candVerts[3 * size_t(c)];
    RankKey k{rank[v[0]], rank[v[1]], rank[v[2]]};
    std::sort(k.begin(), k.end());
    return k;
  }

  // Whether candidate c has vertex v (the debug checks), all three compared.
  bool contains(uint32_t c, uint32_t v) const {
    const uint32_t* u = &candVerts[3 * size_t(c)];
    return (u[0] == v) | (u[1] == v) | (u[2] == v);
  }

  // Oriented vertices of surface triangle c.
  void surfTri(uint32_t c, uint32_t* v) const {
    const uint32_t* u = &candVerts[3 * size_t(c)];
    const bool flip = state[c] & kFlipped;
    v[0] = u[0];
    v[1] = u[flip ? 2 : 1];
    v[2] = u[flip ? 1 : 2];
  }
  uint32_t frontTet(uint32_t c) const {
    return (state[c] & kFrontNb) ? tets.tetNeighbors[facets[c]] : facets[c] / 4;
  }

  void build() {
    numCand = facets.size();
    const size_t numPoints = tets.numPoints;
    candVerts.resize(3 * numCand);
    state.assign(numCand, 0);
    vOffset.assign(numPoints + 1, 0);
    hullCand.assign(tets.numTets() - numFinite, kNone);
    for (size_t c = 0; c < numCand; ++c) {
      const uint32_t key = facets[c];
      CRUSTFILL_DEBUG_ASSERT(key / 4 < numFinite);
      facetVertices(tets, key, &candVerts[3 * c]);
      for (int i = 0; i < 3; ++i) ++vOffset[candVerts[3 * c + i] + 1];
      state[c] = kAlive;
      const uint32_t other = oppositeFacetKey(tets, key);
      if (other / 4 >= numFinite) hullCand[other / 4 - numFinite] = uint32_t(c);
    }
    for (size_t p = 0; p < numPoints; ++p) vOffset[p + 1] += vOffset[p];
    vCands.resize(vOffset[numPoints]);
    std::vector<uint32_t> fill(vOffset.begin(), vOffset.end() - 1);
    for (size_t c = 0; c < numCand; ++c)
      for (int i = 0; i < 3; ++i) vCands[fill[candVerts[3 * c + i]]++] = uint32_t(c);
  }

  // Alive candidates on edge `id` (buildEdges), in increasing index.
  void candidatesOnEdge(uint32_t id, std::vector<uint32_t>& out) const {
    // Every candidate on the edge is copied, the count advanced only for
    // the alive ones (no branch on the answer). assign and the shrinking
    // erase run inline within the capacity: a resize that grows the vector
    // calls __append, which the threaded wasm build (Emscripten's JS
    // exceptions, wasm/CMakeLists.txt) reaches through a JS invoke_
    // trampoline (114k calls at 40k points).
    out.assign(edgeCands.begin() + edgeOffset[id], edgeCands.begin() + edgeOffset[id + 1]);
    size_t n = 0;
    for (size_t k = 0; k < out.size(); ++k) {
      const uint32_t c = out[k];
      out[n] = c;
      n += alive(c);
    }
    out.erase(out.begin() + n, out.end());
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

  // The vertex of candidate c other than a and b, which are both in c (every
  // caller passes an edge of c): the XOR of the three with a and b.
  uint32_t thirdVertex(uint32_t c, uint32_t a, uint32_t b) const {
    const uint32_t* u = &candVerts[3 * size_t(c)];
    CRUSTFILL_DEBUG_ASSERT(contains(c, a) && contains(c, b) && a != b);
    return u[0] ^ u[1] ^ u[2] ^ a ^ b;
  }

  mutable std::vector<double> wStore;  // isSharp's projected third vertices
  double* wScratch(size_t n) const {
    if (wStore.size() < 3 * n) wStore.resize(3 * n);
    return wStore.data();
  }

  // `settled` is set when the edge is not sharp by a count or by a dot
  // product far from zero: the same answer from either end of the edge, and
  // for as long as its candidates stay.
  bool isSharp(uint32_t a, uint32_t b, const std::vector<uint32_t>& around,
               std::vector<double>& angles, bool& settled) const {
    settled = false;
    // A lone candidate is not pruned: pruning it would erode every hole of
    // the candidate set until nothing is left. The walk avoids fins instead.
    if (around.size() < 2) return !(settled = true);
    const double* pa = xyz + 3 * size_t(a);
    const double* pb = xyz + 3 * size_t(b);
    double u[3] = {pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]};
    const double ul = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    for (double& x : u) x /= ul;
    auto across = [&](uint32_t c, double* w) {  // third vertex, orthogonal to ab
      const double* px = xyz + 3 * size_t(thirdVertex(c, a, b));
      for (int k = 0; k < 3; ++k) w[k] = px[k] - pa[k];
      const double wu = w[0] * u[0] + w[1] * u[1] + w[2] * u[2];
      for (int k = 0; k < 3; ++k) w[k] -= wu * u[k];
    };
    if (around.size() == 2) {
      // Two candidates leave gaps g and 2pi - g; one is above 3pi/2 exactly
      // when they are less than pi/2 apart. The sign of a dot product tells,
      // without atan2, unless they are within rounding of pi/2 (then the
      // angles below decide, as they always did).
      double w0[3], w1[3];
      across(around[0], w0);
      across(around[1], w1);
      const double d = w0[0] * w1[0] + w0[1] * w1[1] + w0[2] * w1[2];
      const double l2 = (w0[0] * w0[0] + w0[1] * w0[1] + w0[2] * w0[2]) *
                        (w1[0] * w1[0] + w1[1] * w1[1] + w1[2] * w1[2]);
      if (d * d > 1e-12 * l2) {
        settled = d <= 0;
        return d > 0;
      }
    }
    if (around.size() > 2) {
      // Two candidates clearly more than pi/2 apart (a dot product below
      // zero, not within rounding of it) split the turn around the edge into
      // two arcs shorter than 3pi/2, and every gap lies in one of them: not
      // sharp, by a decision no rounding flips (the angles below would say
      // the same, from either end).
      double* w = wScratch(around.size());
      for (size_t i = 0; i < around.size(); ++i) across(around[i], w + 3 * i);
      for (size_t i = 0; i < around.size(); ++i)
        for (size_t j = i + 1; j < around.size(); ++j) {
          const double* wi = w + 3 * i;
          const double* wj = w + 3 * j;
          const double d = wi[0] * wj[0] + wi[1] * wj[1] + wi[2] * wj[2];
          const double l2 = (wi[0] * wi[0] + wi[1] * wi[1] + wi[2] * wi[2]) *
                            (wj[0] * wj[0] + wj[1] * wj[1] + wj[2] * wj[2]);
          if (d < 0 && d * d > 1e-12 * l2) return !(settled = true);
        }
    }
    double e1[3] = {0, 0, 0}, e2[3];
    angles.clear();
    for (size_t i = 0; i < around.size(); ++i) {
      double w[3];
      across(around[i], w);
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
    // Candidates in increasing index, each requeued one right after the
    // candidate whose pruning requeued it (a stack on top of the sweep).
    std::vector<uint32_t> stack;
    std::vector<uint8_t> queued(numCand, 1);
    std::vector<uint32_t> around, neighbours;
    std::vector<double> angles;
    size_t next = 0, steps = 0;
    while (next < numCand || !stack.empty()) {
      if (progress && ++steps % 65536 == 0 && !progress(0.5 * double(next) / double(numCand)))
        return false;
      uint32_t c;
      if (!stack.empty()) {
        c = stack.back();
        stack.pop_back();
      } else {
        c = uint32_t(next++);
      }
      queued[c] = 0;
      if (!alive(c)) continue;
      for (int e = 0; e < 3 && alive(c); ++e) {
        if (state[c] & (kEdgeKept << e)) continue;
        const uint32_t a = candVerts[3 * c + e], b = candVerts[3 * c + (e + 1) % 3];
        candidatesOnEdge(candEdge[3 * size_t(c) + e], around);
        bool settled;
        if (!isSharp(a, b, around, angles, settled)) {
          // Each edge is then tested once, not once per candidate on it.
          if (settled)
            for (uint32_t k : around) state[k] |= uint8_t(kEdgeKept << edgeSlot(k, a, b));
          continue;
        }
        for (uint32_t k : around) {
          state[k] &= uint8_t(~kAlive);
          ++pruned;
        }
        for (uint32_t k : around)
          for (int f = 0; f < 3; ++f) {
            const uint32_t x = candVerts[3 * k + f], y = candVerts[3 * k + (f + 1) % 3];
            candidatesOnEdge(candEdge[3 * size_t(k) + f], neighbours);
            for (uint32_t n : neighbours) {
              state[n] &= uint8_t(~(kEdgeKept << edgeSlot(n, x, y)));
              if (!queued[n]) {
                queued[n] = 1;
                stack.push_back(n);
              }
            }
          }
      }
    }
    for (uint8_t& st : state) st &= uint8_t(~kEdgeKeptMask);
    return true;
  }

  // Slot e of edge {a, b} in candidate k (candVerts e and e + 1).
  int edgeSlot(uint32_t k, uint32_t a, uint32_t b) const {
    const uint32_t* u = &candVerts[3 * size_t(k)];
    // The slot opposite the vertex other than a and b, by arithmetic on the
    // comparisons (no branch on them): 1 when u0 is that vertex, 2 when u1
    // is, else 0.
    const int off0 = (u[0] != a) & (u[0] != b), off1 = (u[1] != a) & (u[1] != b);
    return off0 + 2 * off1;
  }
  // The id of the edge of candidate c opposite its vertex z: slot 1 when z
  // is u0, 2 when it is u1, else 0 (as edgeSlot, from one vertex known).
  uint32_t edgeOpposite(uint32_t c, uint32_t z) const {
    const uint32_t* u = &candVerts[3 * size_t(c)];
    return candEdge[3 * size_t(c) + uint32_t(u[0] == z) + 2 * uint32_t(u[1] == z)];
  }

  // Numbers the candidates' edges and lists the candidates on each, in
  // increasing index; the per-vertex candidate lists are then released.
  // Each edge gets its id at its smaller vertex u, from u's candidates:
  // lastId[v] is the id of edge {u, v} when it is at least the first id
  // given at u. Before, the pruning and the walk asked each edge by a scan
  // of one end's candidates (the walk once per edge it turned around and
  // twice per candidate it met; docs/reconstruction.md, "Session 14").
  void buildEdges() {
    const size_t numPoints = tets.numPoints;
    candEdge.assign(3 * numCand, kNone);
    std::vector<uint32_t> lastId(numPoints, kNone);
    uint32_t numEdges = 0;
    for (uint32_t u = 0; u < numPoints; ++u) {
      const uint32_t first = numEdges;
      for (uint32_t k = vOffset[u]; k < vOffset[u + 1]; ++k) {
        const uint32_t c = vCands[k];
        const uint32_t* w = &candVerts[3 * size_t(c)];
        // u's slot j: the edges at u are slot j (u -> w[j+1]) and slot j+2
        // (w[j+2] -> u). Whether the other end is above u (a coin: one
        // edge of u in two) and whether the edge has an id yet are masks,
        // not branches.
        const uint32_t j = uint32_t(w[1] == u) + 2 * uint32_t(w[2] == u);
        const uint32_t jn = j + 1 - 3 * uint32_t(j == 2), jp = j + 2 - 3 * uint32_t(j != 0);
        const uint32_t slots[2] = {j, jp}, ends[2] = {w[jn], w[jp]};
        for (int s = 0; s < 2; ++s) {
          const uint32_t v = ends[s];
          const uint32_t take = 0u - uint32_t(v > u);
          const uint32_t old = lastId[v];
          // An id below `first` is of an edge at an earlier vertex (kNone
          // wraps above every count).
          const uint32_t known = 0u - uint32_t(old - first < numEdges - first);
          const uint32_t id = (old & known) | (numEdges & ~known);
          lastId[v] = (id & take) | (old & ~take);
          uint32_t& slot = candEdge[3 * size_t(c) + slots[s]];
          slot = (id & take) | (slot & ~take);
          numEdges += take & ~known & 1u;
        }
      }
    }
    // The vertex lists go before the edge lists come: the extraction's
    // working set is the peak of a large closed run (1M points).
    std::vector<uint32_t>().swap(lastId);
    std::vector<uint32_t>().swap(vOffset);
    std::vector<uint32_t>().swap(vCands);
    // The offsets serve as the fill cursors (no copy of them: this is the
    // extraction's largest moment): starts, advanced to the ends, which are
    // the next lists' starts, so one shift gives the starts back.
    edgeOffset.assign(size_t(numEdges) + 1, 0);
    for (const uint32_t id : candEdge) ++edgeOffset[id];
    for (uint32_t id = 0, sum = 0; id <= numEdges; ++id) {
      const uint32_t n = edgeOffset[id];
      edgeOffset[id] = sum;
      sum += n;
    }
    edgeCands.resize(candEdge.size());
    for (size_t k = 0; k < candEdge.size(); ++k) edgeCands[edgeOffset[candEdge[k]]++] = uint32_t(k / 3);
    for (uint32_t id = numEdges; id > 0; --id) edgeOffset[id] = edgeOffset[id - 1];
    edgeOffset[0] = 0;
  }

  // After pruning, what the walk reads: whether each edge has more than one
  // alive candidate (the edge lists are released), the alive facets and
  // the candidates by tetrahedron, and the ranks (built only now: 9 B per
  // tetrahedron and 4 B per point that the pruning, the extraction's peak
  // on a large closed run, need not hold).
  void prepareWalk() {
    const size_t numEdges = edgeOffset.size() - 1;
    edgeState.assign(numEdges, 0);
    for (size_t id = 0; id < numEdges; ++id) {
      uint32_t n = 0;
      for (uint32_t k = edgeOffset[id]; k < edgeOffset[id + 1]; ++k) n += alive(edgeCands[k]);
      edgeState[id] = n > 1 ? kEdgeShared : 0;
    }
    std::vector<uint32_t>().swap(edgeOffset);
    std::vector<uint32_t>().swap(edgeCands);
    firstCand.assign(numFinite + 1, 0);
    for (uint32_t key : facets) ++firstCand[key / 4 + 1];
    for (size_t t = 0; t < numFinite; ++t) firstCand[t + 1] += firstCand[t];
    aliveMask.assign(tets.numTets(), 0);
    for (size_t c = 0; c < numCand; ++c) {
      if (!alive(uint32_t(c))) continue;
      const uint32_t key = facets[c], other = oppositeFacetKey(tets, key);
      aliveMask[key / 4] |= uint8_t(1u << (key % 4));
      aliveMask[other / 4] |= uint8_t(1u << (other % 4));
    }
    // Lexicographic ranks make every choice below independent of the input
    // order of the points.
    lexicographicRanks(xyz, tets.numPoints, rank);
  }

  // Surface triangles on edge `id` = {a, b} (buildEdges); `sameDir` is set
  // when one of them runs a -> b, `shared` when the edge has more than one
  // alive candidate (surface ones included: only alive candidates join).
  int surfaceAtEdge(uint32_t id, uint32_t a, uint32_t b, bool& sameDir, bool& shared) const {
    const uint32_t st = edgeState[id];
    const uint32_t fwd = st & 7, bwd = (st >> 3) & 7;
    // a -> b runs lo -> hi when a < b: the count of that direction, by a
    // mask rather than a select.
    const uint32_t m = 0u - uint32_t(a < b);
    sameDir = ((fwd & m) | (bwd & ~m)) != 0;
    shared = (st & kEdgeShared) != 0;
    return int(fwd + bwd);
  }

  // Puts candidate c in the surface oriented (v0, v1, v2), its front side
  // facing tet frontTetIndex.
  void addToSurface(uint32_t c, uint32_t v0, uint32_t v1, uint32_t v2, uint32_t frontTetIndex,
                    bool fromHull) {
    const uint32_t* u = &candVerts[3 * size_t(c)];
    // (v0, v1, v2) is a rotation of (u0, u1, u2) or of (u0, u2, u1).
    const bool same =
        (v0 == u[0] && v1 == u[1]) || (v0 == u[1] && v1 == u[2]) || (v0 == u[2] && v1 == u[0]);
    uint8_t s = uint8_t(state[c] | kInSurf);
    if (!same) s |= kFlipped;
    // Slot e runs u_e -> u_e+1, or the other way when flipped.
    for (int e = 0; e < 3; ++e) {
      const uint32_t p = u[e], q = u[(e + 1) % 3];
      const uint32_t id = candEdge[3 * size_t(c) + e];
      CRUSTFILL_DEBUG_ASSERT(id != kNone && (edgeState[id] & 7) + (edgeState[id] >> 3 & 7) < 2);
      edgeState[id] = uint8_t(edgeState[id] + (((p < q) == same) ? kEdgeFwd : kEdgeBwd));
    }
    if (frontTetIndex != facets[c] / 4) s |= kFrontNb;
    if (fromHull) s |= kFromHull;
    state[c] = s;
    vertexUsed[v0] = vertexUsed[v1] = vertexUsed[v2] = 1;
  }

  // Orders candidate c so that its normal points into the tet on side
  // `frontKey` (a key of the facet), starting at its lowest rank; returns
  // the oriented vertices in v.
  void orientSeed(uint32_t c, uint32_t frontKey, bool fromHull, uint32_t* v) {
    uint32_t t = frontKey / 4, lv = frontKey % 4;
    uint32_t w[3];
    if (t >= numFinite) {
      // Inward for the infinite side is outward for the finite side.
      const uint32_t other = oppositeFacetKey(tets, frontKey);
      const uint32_t* tv = &tets.tetVerts[4 * size_t(other / 4)];
      const int* f = kInwardFace[other % 4];
      w[0] = tv[f[0]];
      w[1] = tv[f[2]];
      w[2] = tv[f[1]];
    } else {
      const uint32_t* tv = &tets.tetVerts[4 * size_t(t)];
      const int* f = kInwardFace[lv];
      for (int i = 0; i < 3; ++i) w[i] = tv[f[i]];
    }
    int first = 0;
    for (int i = 1; i < 3; ++i)
      if (rank[w[i]] < rank[w[first]]) first = i;
    for (int i = 0; i < 3; ++i) v[i] = w[(first + i) % 3];
    addToSurface(c, v[0], v[1], v[2], t, fromHull);
  }

  // The turn around an edge starts with two dependent tetrahedron loads
  // (front tet, then its neighbour across the exit face), cache misses in
  // the BFS order of a large surface. They are requested a few queue entries
  // ahead: the front tet's rows 8 entries ahead, its neighbour's 4 ahead.
  // Loads only; no state changes.
  void prefetchTurn(const std::vector<WalkEdge>& queue, size_t head) const {
    if (head + 8 < queue.size()) {
      const uint32_t cur = frontTet(queue[head + 8].c);
      __builtin_prefetch(&tets.tetVerts[4 * size_t(cur)]);
      __builtin_prefetch(&tets.tetNeighbors[4 * size_t(cur)]);
    }
    if (head + 4 < queue.size()) {
      const WalkEdge& e = queue[head + 4];
      const uint32_t cur = frontTet(e.c);
      const int lv = localIndex(tets, cur, thirdVertex(e.c, e.a, e.b));
      if (lv < 4) {
        const uint32_t nb = tets.tetNeighbors[4 * size_t(cur) + lv];
        __builtin_prefetch(&tets.tetVerts[4 * size_t(nb)]);
        __builtin_prefetch(&tets.tetNeighbors[4 * size_t(nb)]);
        __builtin_prefetch(&aliveMask[nb]);
      }
    }
  }

  void walk(uint32_t seed, const uint32_t* sv, size_t& rejected, std::vector<WalkEdge>& queue) {
    // Breadth first: a FIFO of directed surface edges.
    queue.clear();
    for (int e = 0; e < 3; ++e) queue.push_back({seed, sv[e], sv[(e + 1) % 3]});
    const bool fromHull = state[seed] & kFromHull;
    for (size_t head = 0; head < queue.size(); ++head) {
      if (head >= 4096 && 2 * head >= queue.size()) {
        // Drop the processed part: the queue holds a front, not the surface.
        queue.erase(queue.begin(), queue.begin() + std::ptrdiff_t(head));
        head = 0;
      }
      prefetchTurn(queue, head);
      const uint32_t c = queue[head].c, a = queue[head].a, b = queue[head].b;
      const uint32_t x = thirdVertex(c, a, b);
      bool sameDir, shared;
      if (surfaceAtEdge(edgeOpposite(c, x), a, b, sameDir, shared) >= 2) continue;
      // Turn around ab through the tets on T's front side.
      uint32_t cur = frontTet(c);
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
        // The exit face holds a, b and w (w may be the infinite vertex): the
        // tet's vertex other than a, b and tv[exitLv] (every tet of the turn
        // holds edge ab).
        CRUSTFILL_DEBUG_ASSERT(exitLv < 4 && localIndex(tets, cur, a) < 4 &&
                               localIndex(tets, cur, b) < 4 && tv[exitLv] != a && tv[exitLv] != b);
        const uint32_t w = fourthVertex(tv, a, b, tv[exitLv]);
        if (aliveMask[cur] >> exitLv & 1) {
          const uint32_t id = findCandidate(uint32_t(4 * cur + exitLv));
          if (id == c) break;  // a full turn
          // New triangle (b, a, w): halfedges b->a, a->w, w->b.
          bool dir1, dir2, shared1, shared2;
          const int n1 = surfaceAtEdge(edgeOpposite(id, b), a, w, dir1, shared1);
          const int n2 = surfaceAtEdge(edgeOpposite(id, a), w, b, dir2, shared2);
          const bool fits = !inSurf(id) && n1 < 2 && n2 < 2 && !(n1 == 1 && dir1) &&
                            !(n2 == 1 && dir2) && turnCos(a, b, x, w) >= walkTurnCos;
          if (fits) {
            // Not a fin: another alive candidate shares one of its new edges.
            if (shared1 || shared2) {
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
      addToSurface(found, b, a, w, foundTet, fromHull);
      queue.push_back({found, a, w});
      queue.push_back({found, w, b});
    }
  }
};

// Triangles around each vertex (CSR), and per vertex the edges to its
// neighbours: the local view that replaces a halfedge structure for fans and
// components (a vertex has a handful of triangles, so quadratic scans over
// them are cheap and stay in cache).
struct VertexFans {
  const uint32_t* tri = nullptr;
  std::vector<uint32_t> offset, corners;  // corners 3f+i of vertex v: [offset[v], offset[v+1])

  void build(const std::vector<uint32_t>& t, size_t numPoints) {
    tri = t.data();
    offset.assign(numPoints + 1, 0);
    for (uint32_t v : t) ++offset[v + 1];
    for (size_t p = 0; p < numPoints; ++p) offset[p + 1] += offset[p];
    corners.resize(t.size());
    std::vector<uint32_t> fill(offset.begin(), offset.end() - 1);
    for (size_t k = 0; k < t.size(); ++k) corners[fill[t[k]]++] = uint32_t(k);
  }
  uint32_t face(uint32_t s) const { return corners[s] / 3; }
  // The vertices after and before v in the face of corner slot s.
  // (Arithmetic on k % 3, not a select: g++ made it a branch, 59k
  // mispredictions on v-fandisk.xyz.)
  uint32_t next(uint32_t s) const {
    const uint32_t k = corners[s];
    return tri[k + 1 - 3 * uint32_t(k % 3 == 2)];
  }
  uint32_t prev(uint32_t s) const {
    const uint32_t k = corners[s];
    return tri[k - 1 + 3 * uint32_t(k % 3 == 0)];
  }
  // Scratch of one thread: the neighbours of one vertex's slots (local
  // copies, so the quadratic scans below stay in registers and L1) and a
  // union-find over them. It only grows (no per-vertex resize calls).
  struct Scratch {
    std::vector<uint32_t> nx, pv, group;
    uint32_t numFans = 0;  // fans' count of groups (distinct roots) of the last vertex
    uint32_t findGroup(uint32_t s) {  // s relative to the vertex's first slot
      while (group[s] != s) s = group[s] = group[group[s]];
      return s;
    }
  };
  // The width of the scans below for a vertex of at most kWide slots: they
  // run over kWide slots, those past the vertex's padded with kNone (no
  // vertex), so their loops have a fixed trip count and no exit to
  // mispredict (with the variable counts, 4-8 on a surface, blobby.xyz's
  // extraction had 279k mispredictions, with these 236k).
  static constexpr uint32_t kWide = 8;
  static_assert(kWide == 8, "slotsEqual8 compares eight slots");
  // Loads the neighbours of v's slots into sc.nx/sc.pv; returns their number
  // k. When 1 <= k <= kWide, entries [k, kWide) are kNone.
  uint32_t gather(uint32_t v, Scratch& sc) const {
    const uint32_t begin = offset[v], end = offset[v + 1], k = end - begin;
    if (sc.nx.size() < std::max(k, kWide)) sc.nx.resize(std::max(k, kWide)), sc.pv.resize(std::max(k, kWide));
    if (k - 1 < kWide) {
      // Slots past the vertex's read slot `begin` again (a valid one) and
      // store kNone: masks, not a branch (as selects g++ made them a branch
      // per slot, mispredicted where the vertex's slots end).
      for (uint32_t s = 0; s < kWide; ++s) {
        const uint32_t in = 0u - uint32_t(s < k);  // all ones for the vertex's slots
        const uint32_t t = begin + (s & in);
        sc.nx[s] = next(t) | ~in;
        sc.pv[s] = prev(t) | ~in;
      }
      return k;
    }
    for (uint32_t s = begin; s < end; ++s) sc.nx[s - begin] = next(s), sc.pv[s - begin] = prev(s);
    return k;
  }
  // Groups the slots of v into fans (sc.group, indices relative to
  // offset[v]): faces joined across an edge {v, x} that has exactly these two
  // faces, oriented consistently (one runs v -> x, the other x -> v), as a
  // halfedge walk around v would. Returns whether an edge at v has other than
  // two faces (a border edge; more cannot occur, the walk keeps edges
  // manifold).
  bool fans(uint32_t v, Scratch& sc) const {
    const uint32_t k = gather(v, sc);
    return k - 1 < kWide ? fansOf<true>(k, sc) : fansOf<false>(k, sc);
  }
  // fans after gather; Wide: 1 <= k <= kWide, the scans over kWide slots.
  template <bool Wide>
  static bool fansOf(uint32_t k, Scratch& sc) {
    const uint32_t width = Wide ? kWide : k;
    if (sc.group.size() < width) sc.group.resize(width);
    bool border = false;
    for (uint32_t j = 0; j < width; ++j) sc.group[j] = j;
    // An edge {v, y} with y only among the pv (never a next vertex) is
    // counted below only when some next vertex repeats: if every next vertex
    // is distinct and on two faces, the k next vertices account for all 2k
    // slots' neighbours, so every edge at v has two faces.
    bool nextRepeats = false;
    uint32_t joins = 0;  // unions of two groups
    for (uint32_t j = 0; j < k; ++j) {
      // One scan: the faces on edge {v, x}, and the slot whose face runs
      // x -> v (the only one to join when {v, x} has two faces).
      // (Counts first, a loop the compiler vectorizes; the slot to join is
      // looked for only when {v, x} has one face each way, the only case
      // with two faces and a slot running x -> v.)
      const uint32_t x = sc.nx[j];
      const uint32_t* nx = sc.nx.data();
      const uint32_t* pv = sc.pv.data();
      // The sum of the slots r with pv[r] == x is that slot when np == 1
      // (no search loop after the counts: its exit was mispredicted 38k
      // times on v-fandisk.xyz).
      uint32_t nn = 0, np = 0, join = 0;
      if (Wide) {
        // The same counts from the slots' masks; join the lowest slot with
        // pv == x (the sum's value when np == 1, the only case it is used).
        const uint32_t mn = slotsEqual8(nx, x), mp = slotsEqual8(pv, x);
        const uint32_t counts = byteBitCounts16(mn | mp << 8);
        nn = counts & 0xFFu;
        np = counts >> 8;
        join = uint32_t(__builtin_ctz(mp | (1u << kWide)));
      } else {
        for (uint32_t r = 0; r < k; ++r) {
          nn += nx[r] == x;
          np += pv[r] == x;
          join += r & (0u - uint32_t(pv[r] == x));
        }
      }
      if (nn + np != 2) border = true;
      if (nn != 1) nextRepeats = true;
      if (nn == 1 && np == 1) {
        const uint32_t rj = sc.findGroup(j), rjoin = sc.findGroup(join);
        sc.group[rj] = rjoin;
        joins += rj != rjoin;
      }
    }
    sc.numFans = k - joins;
    if (border || !nextRepeats) return border;
    for (uint32_t j = 0; j < k; ++j) {
      const uint32_t y = sc.pv[j];
      int m = 0;
      if (Wide)
        m = int(bitCount16(slotsEqual8(sc.nx.data(), y) | slotsEqual8(sc.pv.data(), y) << 8));
      else
        for (uint32_t r = 0; r < k; ++r) m += (sc.nx[r] == y) + (sc.pv[r] == y);
      if (m != 2) return true;
    }
    return false;
  }
};

// What the vertex repairs know between their rounds and calls: only a vertex
// of a face removed (or added, by the gap closing) since its last check can
// have another fan structure or border status than then, so a round checks
// those vertices only (the first round of the first call checks all).
struct RepairState {
  static constexpr uint8_t kBorder = 1;  // an edge at v had other than two faces at v's last check
  static constexpr uint8_t kQueued = 2;  // v is in `check`
  std::vector<uint8_t> flags;            // #P, the bits above (one byte per point)
  std::vector<uint32_t> check;           // vertices whose faces changed since their last check
  bool all = true;  // check every vertex (first round, or after the round limit)

  void touch(uint32_t v) {
    if (!(flags[v] & kQueued)) flags[v] |= kQueued, check.push_back(v);
  }
};

// Removes every fan but the largest at each vertex (ties: the fan holding the
// triangle of smallest rank key). Returns the number of triangles removed;
// `border` tells whether the result has a border edge. On return `vf` holds
// the fans of the result unless the round limit was hit (then vf.tri is null
// and rs.all is set). Checking only the vertices in rs (above) gives the
// same removals and border as checking all: the others keep the single fan
// and the border status they had.
size_t repairVertices(size_t numPoints, std::vector<uint32_t>& tri, std::vector<uint32_t>& triComp,
                      std::vector<uint32_t>& triFront, const std::vector<uint32_t>& rank,
                      unsigned threads, VertexFans& vf, RepairState& rs, bool& border) {
  size_t removedTotal = 0;
  border = true;  // unless a round without removals finds none
  if (rs.flags.size() != numPoints) rs.flags.assign(numPoints, 0);
  // Per-vertex decisions read only the fans built before the round, so the
  // vertices are split between threads (parallel.h); a face marked by
  // several vertices is marked either way (an OR: same result), and each
  // vertex's border flag is written by one thread.
  struct Part {
    VertexFans::Scratch sc;
    std::vector<uint32_t> roots, size;
    std::vector<RankKey> key;
    bool any = false;
  };
  std::vector<Part> parts;
  std::vector<uint32_t> list;
  std::vector<uint8_t> removeFace;
  for (int round = 0; round < 64; ++round) {
    const size_t numFaces = tri.size() / 3;
    vf.build(tri, numPoints);
    removeFace.assign(numFaces, 0);
    list.swap(rs.check);
    rs.check.clear();
    for (uint32_t v : list) rs.flags[v] &= uint8_t(~RepairState::kQueued);
    const bool all = rs.all;
    rs.all = false;
    const size_t numCheck = all ? numPoints : list.size();
    const size_t chunks = chunksFor(threads, numCheck);
    if (parts.size() < chunks) parts.resize(chunks);
    const bool shared = chunks > 1;
    parallelChunks(threads, numCheck, chunks, [&](size_t c, size_t iBegin, size_t iEnd) {
      Part& pt = parts[c];
      pt.any = false;
      for (size_t i = iBegin; i < iEnd; ++i) {
        const uint32_t v = all ? uint32_t(i) : list[i];
        const uint32_t begin = vf.offset[v], end = vf.offset[v + 1];
        // v is not queued here (cleared above), and one thread writes its byte.
        rs.flags[v] = 0;
        if (end == begin) continue;
        if (vf.fans(v, pt.sc)) rs.flags[v] = RepairState::kBorder;
        if (end - begin < 2) continue;
        // One fan: all slots joined (fans counts the groups; no pass of
        // findGroup over the slots).
        if (pt.sc.numFans == 1) continue;
        pt.roots.clear();
        pt.size.clear();
        pt.key.clear();
        for (uint32_t s = begin; s < end; ++s) {
          const uint32_t g = pt.sc.findGroup(s - begin);
          const uint32_t f = vf.face(s);
          RankKey k{rank[tri[3 * f]], rank[tri[3 * f + 1]], rank[tri[3 * f + 2]]};
          std::sort(k.begin(), k.end());
          size_t j = std::find(pt.roots.begin(), pt.roots.end(), g) - pt.roots.begin();
          if (j == pt.roots.size()) {
            pt.roots.push_back(g);
            pt.size.push_back(0);
            pt.key.push_back(k);
          }
          ++pt.size[j];
          pt.key[j] = std::min(pt.key[j], k);
        }
        size_t keep = 0;
        for (size_t j = 1; j < pt.roots.size(); ++j)
          if (pt.size[j] > pt.size[keep] ||
              (pt.size[j] == pt.size[keep] && pt.key[j] < pt.key[keep]))
            keep = j;
        for (uint32_t s = begin; s < end; ++s)
          if (pt.sc.findGroup(s - begin) != pt.roots[keep]) {
            if (shared)
              __atomic_store_n(&removeFace[vf.face(s)], uint8_t(1), __ATOMIC_RELAXED);
            else
              removeFace[vf.face(s)] = 1;
            pt.any = true;
          }
      }
    });
    bool any = false;
    for (size_t c = 0; c < chunks; ++c) any |= parts[c].any;
    if (!any) {
      border = false;
      for (uint8_t f : rs.flags) border = border || (f & RepairState::kBorder);
      return removedTotal;
    }
    size_t kept = 0;
    for (size_t f = 0; f < numFaces; ++f) {
      if (removeFace[f]) {
        ++removedTotal;
        for (int i = 0; i < 3; ++i) rs.touch(tri[3 * f + i]);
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
  vf.tri = nullptr;  // stale
  rs.all = true;
  return removedTotal;
}

// Drops the face-connected components of fewer than minTriangles triangles
// and turns the components that no hull facet seeded (triFromHull 0 for all
// their triangles) to a positive enclosed volume. Faces are connected across
// edges with exactly two faces, whatever their orientation. Returns the
// number of triangles dropped. `triTet`, when given, is #F per-face values
// kept beside the faces (compacted as `tri` is).
// `vf` is rebuilt unless it holds the fans of `tri` already.
size_t orientComponents(const double* xyz, size_t numPoints,
                        const std::vector<uint32_t>& triFromHull, size_t minTriangles,
                        unsigned threads, VertexFans& vf, std::vector<uint32_t>& tri,
                        std::vector<uint32_t>* triTet) {
  const size_t numFaces = tri.size() / 3;
  std::vector<uint32_t> parent(numFaces);
  for (size_t f = 0; f < numFaces; ++f) parent[f] = uint32_t(f);
  auto find = [&](uint32_t f) {
    while (parent[f] != f) f = parent[f] = parent[parent[f]];
    return f;
  };
  {
    if (vf.tri != tri.data() || vf.corners.size() != tri.size()) vf.build(tri, numPoints);
    // The face pairs to join are found per vertex on `threads` (parallel.h),
    // a block of vertices at a time so that the lists stay small, and joined
    // in vertex order. Each edge {v, x} is taken from its smaller end only
    // (both ends see the same faces on it). The partition into components
    // does not depend on the join order, and nothing below depends on which
    // face is a component's root (sums run in face order).
    const size_t chunks = chunksFor(threads, numPoints);
    constexpr size_t kBlock = size_t(1) << 16;  // vertices per chunk and block
    std::vector<VertexFans::Scratch> sc(chunks);
    std::vector<std::vector<std::pair<uint32_t, uint32_t>>> pairs(chunks);
    for (size_t block = 0; block < numPoints; block += chunks * kBlock) {
      const size_t blockEnd = std::min(numPoints, block + chunks * kBlock);
      parallelChunks(threads, blockEnd - block, chunks, [&](size_t c, size_t b, size_t e) {
        pairs[c].clear();
        for (size_t v = block + b; v < block + e; ++v) {
          const uint32_t begin = vf.offset[v];
          const uint32_t k = vf.gather(uint32_t(v), sc[c]);
          const uint32_t* nx = sc[c].nx.data();
          const uint32_t* pv = sc[c].pv.data();
          const bool wide = k - 1 < VertexFans::kWide;
          for (uint32_t j = 0; j < k; ++j) {
            // Edge {v, x} with two faces: slot j's and the one other slot on it
            // (the last r != j with x as a neighbour).
            const uint32_t x = nx[j];
            if (x < v) continue;
            int n = 0;
            uint32_t other = k;
            if (wide) {
              // The same from the slots' masks (gather's kNone padding).
              const uint32_t mn = slotsEqual8(nx, x), mp = slotsEqual8(pv, x);
              n = int(bitCount16(mn | mp << 8));
              const uint32_t on = (mn | mp) & ~(1u << j);
              other = on != 0 ? 31 - uint32_t(__builtin_clz(on | 1u)) : k;
            } else {
              for (uint32_t r = 0; r < k; ++r) {
                const int on = (nx[r] == x) + (pv[r] == x);
                n += on;
                const uint32_t m = 0u - uint32_t((on != 0) & (r != j));  // no branch
                other = (other & ~m) | (r & m);
              }
            }
            if (n != 2 || other == k) continue;
            pairs[c].push_back({vf.face(begin + j), vf.face(begin + other)});
          }
        }
      });
      for (const auto& list : pairs)
        for (const auto& [fa, fb] : list) {
          const uint32_t a = find(fa), b = find(fb);
          parent[std::max(a, b)] = std::min(a, b);
        }
    }
  }
  std::vector<uint32_t> count(numFaces, 0);
  std::vector<uint8_t> fromHull(numFaces, 0);
  std::vector<double> volume(numFaces, 0.0);
  for (size_t f = 0; f < numFaces; ++f) {
    const uint32_t r = find(uint32_t(f));
    ++count[r];
    fromHull[r] |= triFromHull[f] ? 1 : 0;
    const double* a = xyz + 3 * size_t(tri[3 * f]);
    const double* b = xyz + 3 * size_t(tri[3 * f + 1]);
    const double* c = xyz + 3 * size_t(tri[3 * f + 2]);
    volume[r] += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                 a[2] * (b[0] * c[1] - b[1] * c[0]);
  }
  size_t kept = 0;
  for (size_t f = 0; f < numFaces; ++f) {
    const uint32_t r = find(uint32_t(f));
    if (count[r] < minTriangles) continue;
    const bool turn = !fromHull[r] && volume[r] < 0;
    const uint32_t a = tri[3 * f], b = tri[3 * f + 1], c = tri[3 * f + 2];
    tri[3 * kept] = a;
    tri[3 * kept + 1] = turn ? c : b;
    tri[3 * kept + 2] = turn ? b : c;
    if (triTet) (*triTet)[kept] = (*triTet)[f];
    ++kept;
  }
  tri.resize(3 * kept);
  if (triTet) triTet->resize(kept);
  return numFaces - kept;
}

// Gap closing: the candidate set has holes where the sampling is sparse or
// noisy. Across a border edge ab of triangle T whose ends are not both
// boundary samples, any Delaunay facet F = (b, a, w) may continue the
// surface when it fits (same edge and vertex rules as the walk, and w either
// unused or reached through an edge of its fan), its normal is within
// `maxTurn` of T's, and its longest edge is at most `maxGrowth` times T's.
// Among the facets around ab, the flattest continuation wins. Border edges
// are visited in rank order, new border edges after them. `borderFlags`, when
// given, are the vertex repair's flags for `tri` (RepairState::kBorder where an
// edge at the vertex has other than two faces): a halfedge from a vertex
// without that flag has two faces, so the search for border edges asks about
// the halfedges from flagged vertices only (on hippo2.ply a tenth of them).
size_t closeGaps(const double* xyz, const TetMesh& tets, const std::vector<uint8_t>& boundary,
                 const std::vector<uint32_t>& rank, const ExtractOptions& options,
                 const std::vector<uint8_t>* borderFlags, std::vector<uint32_t>& tri,
                 std::vector<uint32_t>& triComp, std::vector<uint32_t>& triFront) {
  const size_t numPoints = tets.numPoints;
  // Per vertex a, the other two vertices of each triangle at a as the pair
  // (the one after a, the one before a): CSR for the initial triangles, lists
  // for added ones. Faces are only appended here, so the pairs stay valid, and
  // an edge's count and direction need two compares per triangle at a instead
  // of a search of the triangle for a and b.
  struct Ends {
    uint32_t next, prev;
  };
  std::vector<uint32_t> offset(numPoints + 1, 0);
  std::vector<Ends> around;
  for (uint32_t v : tri) ++offset[v + 1];
  for (size_t p = 0; p < numPoints; ++p) offset[p + 1] += offset[p];
  // Padded by kWide entries of no vertex: atEdge reads kWide entries from a
  // vertex's first one.
  around.resize(offset[numPoints] + VertexFans::kWide, Ends{kNone, kNone});
  {
    std::vector<uint32_t> fill(offset.begin(), offset.end() - 1);
    for (size_t f = 0; f < tri.size() / 3; ++f) {
      const uint32_t* t = &tri[3 * f];
      around[fill[t[0]]++] = {t[1], t[2]};
      around[fill[t[1]]++] = {t[2], t[0]};
      around[fill[t[2]]++] = {t[0], t[1]};
    }
  }
  // Added triangles per vertex: singly linked lists (head per vertex; the
  // visiting order does not matter to the counts below).
  struct AddedNode {
    Ends ends;
    uint32_t next;
  };
  std::vector<uint32_t> addedHead(numPoints, kNone);
  std::vector<AddedNode> addedNodes;
  // Triangles on edge {a, b}; sameDir when one runs a -> b (not both ways in
  // one triangle: its vertices are distinct).
  auto atEdge = [&](uint32_t a, uint32_t b, bool& sameDir) {
    int count = 0;
    bool ab = false;
    const uint32_t begin = offset[a], numAt = offset[a + 1] - begin;
    if (numAt <= VertexFans::kWide) {
      // kWide entries (a fixed trip count: the loop's exit was ~19k of
      // blobby.xyz's mispredictions), those past a's masked off.
      static_assert(sizeof(Ends) == 2 * sizeof(uint32_t), "(next, prev) pairs");
      const uint32_t* e = &around[begin].next;
      // Bit 2r: entry r's next is b; bit 2r + 1: its prev.
      const uint32_t on = (slotsEqual8(e, b) | slotsEqual8(e + 8, b) << 8) &
                          ((1u << (2 * numAt)) - 1);
      count = int(bitCount16(on));
      ab = (on & 0x5555u) != 0;
    } else {
      for (uint32_t k = begin; k < begin + numAt; ++k) {
        const bool fwd = around[k].next == b;
        count += int(fwd) + int(around[k].prev == b);
        ab = ab | fwd;
      }
    }
    for (uint32_t n = addedHead[a]; n != kNone; n = addedNodes[n].next) {
      const bool fwd = addedNodes[n].ends.next == b;
      count += int(fwd) + int(addedNodes[n].ends.prev == b);
      ab = ab | fwd;
    }
    sameDir = ab;
    return count;
  };
  auto used = [&](uint32_t v) { return offset[v] < offset[v + 1] || addedHead[v] != kNone; };
  auto normal = [&](uint32_t a, uint32_t b, uint32_t c, double* n) {
    const double l = crossAt(xyz + 3 * size_t(a), xyz + 3 * size_t(b), xyz + 3 * size_t(c), n);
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
      const uint32_t a = tri[3 * f + i];
      if (borderFlags && !((*borderFlags)[a] & RepairState::kBorder)) continue;
      bool same;
      if (atEdge(a, tri[3 * f + (i + 1) % 3], same) == 1) work.push_back(3 * f + i);
    }
  {
    // Sorted by (lower rank, higher rank) in one 64-bit key: each border
    // edge has one key, so the radix sort gives the comparison sort's order.
    std::vector<KeyedIndex> keyed(work.size());
    for (size_t k = 0; k < work.size(); ++k) {
      const uint32_t e = work[k];
      const uint32_t a = rank[tri[e]], b = rank[tri[3 * (e / 3) + (e % 3 + 1) % 3]];
      keyed[k] = {uint64_t(std::min(a, b)) << 32 | std::max(a, b), e};
    }
    radixSortByKey(keyed);
    for (size_t k = 0; k < work.size(); ++k) work[k] = keyed[k].index;
  }
  // Length of the boundary loop of every border halfedge: short loops are
  // holes and get closed even between boundary samples.
  std::vector<uint32_t> workLoop(work.size(), 0);
  {
    std::vector<uint32_t> borderFrom(numPoints, kNone);  // origin -> work index (the last)
    for (size_t k = 0; k < work.size(); ++k) borderFrom[tri[work[k]]] = uint32_t(k);
    std::vector<uint8_t> seen(work.size(), 0);
    std::vector<uint32_t> loop;
    for (size_t k0 = 0; k0 < work.size(); ++k0) {
      if (seen[k0]) continue;
      loop.clear();
      // The next border halfedge of the loop starts where this one ends.
      for (uint32_t k = uint32_t(k0);;) {
        loop.push_back(k);
        seen[k] = 1;
        const uint32_t e = work[k];
        const uint32_t next = borderFrom[tri[3 * (e / 3) + (e % 3 + 1) % 3]];
        if (next == kNone || seen[next]) break;
        k = next;
      }
      for (uint32_t k : loop) workLoop[k] = uint32_t(loop.size());
    }
  }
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
      // Every tet of the turn holds a and b (the first holds T, each next
      // one the exit face a, b, w), so w is the fourth vertex: no loop of
      // branches on the vertices (26k mispredictions on blobby.xyz).
      const uint32_t w = fourthVertex(tv, a, b, tv[exitLv]);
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
    const uint32_t t[3] = {b, a, bestW};
    for (int i = 0; i < 3; ++i) {
      addedNodes.push_back({{t[(i + 1) % 3], t[(i + 2) % 3]}, addedHead[t[i]]});
      addedHead[t[i]] = uint32_t(addedNodes.size() - 1);
    }
    ++numAdded;
    work.push_back(3 * nf + 1);
    work.push_back(3 * nf + 2);
    workLoop.push_back(workLoop[k]);
    workLoop.push_back(workLoop[k]);
  }
  return numAdded;
}
}  // namespace

bool vertexFansForTest(const std::vector<uint32_t>& tri, size_t numPoints, uint32_t v, bool wide,
                       std::vector<uint32_t>& fan, uint32_t& numFans) {
  VertexFans vf;
  vf.build(tri, numPoints);
  VertexFans::Scratch sc;
  const uint32_t k = vf.gather(v, sc);
  const bool border = wide && k - 1 < VertexFans::kWide ? VertexFans::fansOf<true>(k, sc)
                                                        : VertexFans::fansOf<false>(k, sc);
  fan.resize(k);
  for (uint32_t s = 0; s < k; ++s) fan[s] = sc.findGroup(s);
  numFans = sc.numFans;
  return border;
}

bool extractManifold(const double* xyz, const TetMesh& tets, size_t numFinite,
                     const std::vector<uint32_t>& facets, const std::vector<uint8_t>& boundary,
                     const ExtractOptions& options, const StageProgress& progress,
                     ManifoldSurface& out) {
  Extractor ex(xyz, tets, numFinite, facets);
  ex.walkTurnCos = std::cos(options.walkMaxTurn);
  ex.build();
  out = ManifoldSurface();
  out.hadCandidate.assign(tets.numPoints, 0);
  for (uint32_t v : ex.candVerts) out.hadCandidate[v] = 1;
  ex.buildEdges();
  if (!ex.prune(progress, out.pruned)) return false;
  ex.prepareWalk();
  const size_t numCand = ex.numCand;
  ex.vertexUsed.assign(tets.numPoints, 0);

  // Seeds in rank-key order: hull facets first, then the rest. A candidate
  // stops being a seed once it or a vertex of it is in the surface, and never
  // becomes one again, so taking the smallest remaining seed each time gives
  // the same seeds as sorting them all; the remaining ones are sorted only
  // once few are left (usually after the first walk).
  auto eligible = [&](uint32_t c) {
    if (!ex.alive(c) || ex.inSurf(c)) return false;
    const uint32_t* v = &ex.candVerts[3 * size_t(c)];
    return !(ex.vertexUsed[v[0]] || ex.vertexUsed[v[1]] || ex.vertexUsed[v[2]]);
  };
  auto isHull = [&](uint32_t c) {
    // The canonical side is finite; the other is infinite exactly for a hull
    // facet (tets in LocalOrder: no vertex loads).
    return tets.tetNeighbors[facets[c]] >= numFinite;
  };
  std::vector<WalkEdge> queue;
  auto seedFrom = [&](uint32_t c) {
    const uint32_t key = facets[c], other = oppositeFacetKey(tets, key);
    const bool hull = key / 4 >= numFinite || other / 4 >= numFinite;
    uint32_t frontKey;
    if (hull) {
      frontKey = key / 4 >= numFinite ? key : other;
    } else {
      // Front: the side whose opposite vertex has the higher rank.
      const uint32_t d1 = tets.tetVerts[key], d2 = tets.tetVerts[other];
      frontKey = ex.rank[d1] > ex.rank[d2] ? key : other;
    }
    uint32_t v[3];
    ex.orientSeed(c, frontKey, hull, v);
    ex.walk(c, v, out.rejected, queue);
  };
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<uint32_t> seeds;
    for (uint32_t c = 0; c < numCand; ++c)
      if (eligible(c) && (pass == 1 || isHull(c))) seeds.push_back(c);
    for (int scan = 0; scan < 4 && seeds.size() > 64; ++scan) {
      uint32_t best = seeds[0];
      RankKey bestKey = ex.rankKey(best);
      for (uint32_t c : seeds) {
        const RankKey k = ex.rankKey(c);
        if (k < bestKey) best = c, bestKey = k;
      }
      seedFrom(best);
      size_t kept = 0;
      for (uint32_t c : seeds)
        if (eligible(c)) seeds[kept++] = c;
      seeds.resize(kept);
      if (progress && !progress(0.5 + 0.15 * pass)) return false;
    }
    std::vector<RankKey> keys(seeds.size());
    std::vector<uint32_t> idx(seeds.size());
    for (size_t i = 0; i < seeds.size(); ++i) keys[i] = ex.rankKey(seeds[i]), idx[i] = uint32_t(i);
    std::sort(idx.begin(), idx.end(), [&](uint32_t a, uint32_t b) { return keys[a] < keys[b]; });
    for (uint32_t i : idx)
      if (eligible(seeds[i])) seedFrom(seeds[i]);
  }
  if (progress && !progress(0.8)) return false;

  // The walk's state is released before the repairs.
  std::vector<WalkEdge>().swap(queue);
  std::vector<uint32_t> triComp, triFront;  // triComp: 1 when seeded from the hull
  size_t numSurf = 0;
  for (uint32_t c = 0; c < numCand; ++c) numSurf += ex.inSurf(c);
  out.tri.reserve(3 * numSurf);
  triComp.reserve(numSurf);
  triFront.reserve(numSurf);
  for (uint32_t c = 0; c < numCand; ++c)
    if (ex.inSurf(c)) {
      uint32_t v[3];
      ex.surfTri(c, v);
      out.tri.insert(out.tri.end(), v, v + 3);
      triComp.push_back((ex.state[c] & kFromHull) ? 1 : 0);
      triFront.push_back(ex.frontTet(c));
    }
  std::vector<uint32_t> rank = std::move(ex.rank);
  ex.release();
  bool border = true;
  VertexFans fans;
  RepairState repair;
  out.rejected += repairVertices(tets.numPoints, out.tri, triComp, triFront, rank, options.threads,
                                 fans, repair, border);
  // Without a border edge gap closing has nothing to do.
  if (options.closeGaps && border) {
    const size_t numFaces0 = out.tri.size() / 3;
    // The flags are those of out.tri unless the repair stopped at its round
    // limit (then it asks for a check of all vertices next time).
    out.gapTriangles = closeGaps(xyz, tets, boundary, rank, options,
                                 repair.all ? nullptr : &repair.flags, out.tri, triComp, triFront);
    // Only the vertices of the added faces can have several fans now.
    for (size_t k = 3 * numFaces0; k < out.tri.size(); ++k) repair.touch(out.tri[k]);
    if (out.gapTriangles > 0)
      out.rejected += repairVertices(tets.numPoints, out.tri, triComp, triFront, rank,
                                     options.threads, fans, repair, border);
  }
  repair = RepairState();
  // Dropping whole components leaves a closed surface closed.
  out.hasBorder = border;
  const bool front = options.closeGaps && border;
  if (front) {
    out.rank = std::move(rank);  // for the advancing front
  } else {
    std::vector<uint32_t>().swap(rank);
    std::vector<uint32_t>().swap(triFront);
  }
  out.rejected += orientComponents(xyz, tets.numPoints, triComp, options.minComponentTriangles,
                                   options.threads, fans, out.tri, front ? &triFront : nullptr);
  out.tet = std::move(triFront);
  if (progress && !progress(1.0)) return false;
  return true;
}

}  // namespace crustfill
