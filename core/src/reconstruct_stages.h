// Stages of the surface reconstruction (docs/reconstruction.md). Each stage
// is a free function from plain inputs to plain outputs; reconstruct.cpp is
// the only place that composes them. All stages work on one Delaunay
// tetrahedralization (TetMesh) and its circumcentres (tetCircumcenters).
//
// Facets are named by the pair (tet, local vertex opposite the facet); the
// facet key is 4*tet + local. Every facet has two keys, one per side; the
// canonical key is the smaller one.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <functional>
#include <vector>

#include "crustfill/crustfill.h"
#include "intersect.h"

namespace crustfill {

// Called with a fraction in [0, 1] of the running stage; false cancels.
// May be empty.
using StageProgress = std::function<bool(double)>;

// --- spatial_renumber.cpp ---------------------------------------------------

// Local numbering the stages run in: the distinct points in Morton order,
// the tetrahedra sorted by their smallest vertex with the finite ones first.
struct LocalOrder {
  std::vector<uint32_t> toInput;    // #L input index of local point i
  std::vector<uint32_t> fromInput;  // #P local index of the point's representative
  size_t numFinite = 0;             // tets [0, numFinite) are finite, the rest infinite
};
// Renumbers `tets` in place (vertices and tetrahedra; representative is
// released, numPoints becomes #L) and writes the local points (#L*3). O(T + P).
// The per-tetrahedron passes run on `threads` (parallel.h; same output).
void renumberForLocality(const double* xyz, size_t numPoints, TetMesh& tets,
                         std::vector<double>& localXyz, LocalOrder& order, unsigned threads = 1);

// A sort key and the index it belongs to.
struct KeyedIndex {
  uint64_t key;
  uint32_t index;
};
// Stable sort by key (LSD radix, 11-bit digits; digits that all keys share
// are skipped). O(n) time, one n-element buffer.
void radixSortByKey(std::vector<KeyedIndex>& items);
// rank[p]: position of point p in the lexicographic order of (x, y, z, p)
// over all numPoints points (-0 == +0). The stages use it as a tie-breaking
// order that does not depend on the input order. O(P) plus sorts of runs of
// equal x.
void lexicographicRanks(const double* xyz, size_t numPoints, std::vector<uint32_t>& rank);
// Unsigned key with the order of the finite double v; -0 and +0 get the same key.
inline uint64_t orderedKey(double v) {
  if (v == 0) v = 0;
  uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return (b >> 63) ? ~b : b | (uint64_t(1) << 63);
}

// Long passes entered once, cut into blocks. In wasm, V8 first runs a
// function as Liftoff (baseline) code and recompiles it with TurboFan once
// it has used its budget, but a call already running keeps its code (no
// on-stack replacement for wasm): a loop entered once ran unoptimized to its
// end. forEachBlock(begin, end, fn) calls fn(b, e) on consecutive ranges of
// at most kTierBlock items, in order; with fn a lambda marked
// CRUSTFILL_OUT_OF_LINE (its body one function of its own, called once per
// block) the blocks after the first few run as TurboFan code. The same
// items in the same order: the output does not change, and natively a block
// costs one call (docs/benchmarks.md, "Session 8: ... wasm").
#define CRUSTFILL_OUT_OF_LINE __attribute__((noinline))
constexpr size_t kTierBlock = 2048;
template <class Fn>
inline void forEachBlock(size_t begin, size_t end, Fn&& fn) {
  for (size_t b = begin; b < end; b += kTierBlock)
    fn(b, end - b < kTierBlock ? end : b + kTierBlock);
}

// Inline test for an infinite tetrahedron (TetMesh::isInfinite is out of line).
inline bool isInfiniteTet(const TetMesh& tets, size_t t) {
  const uint32_t* v = &tets.tetVerts[4 * t];
  return v[0] == kInfiniteVertex || v[1] == kInfiniteVertex || v[2] == kInfiniteVertex ||
         v[3] == kInfiniteVertex;
}

// --- circumcenter.cpp ---------------------------------------------------------

// Unit outward normal of the hull facet of the infinite tetrahedron with
// vertices `v` (what tetCircumcenters stores for it).
void hullFacetNormal(const double* xyz, const uint32_t* v, double* out);
// Circumcentres of tets [0, numFinite), which must all be finite (#numFinite*3).
// As tetCircumcenters, except that the denominator is the floating-point
// determinant wherever its error bound certifies a relative error below
// 2^-30 (exact elsewhere): the exact evaluation was most of the time of
// this stage on small inputs. Runs on `threads` (parallel.h): each centre is
// computed alone, so the output is the same for every count.
void finiteCircumcenters(const double* xyz, const TetMesh& tets, size_t numFinite,
                         std::vector<double>& centers, unsigned threads = 1);

// --- voronoi_poles.cpp ------------------------------------------------------

struct Poles {
  // #P*3 unit pole vector: towards the positive pole p+ (the farthest Voronoi
  // vertex), or for a hull sample the mean outward normal of its hull facets.
  // Zero for points that are in no tetrahedron (merged duplicates).
  std::vector<double> direction;
  // #P distance |p- - p| to the negative pole; 0 when there is none.
  std::vector<double> height;
  std::vector<uint8_t> onHull;  // #P, 1 for samples on the convex hull
};
// Tets in LocalOrder (finite ones first), `centers` from finiteCircumcenters.
// Two passes over the tetrahedra, no per-point lists. O(T). The finite
// passes run on `threads` (parallel.h; same output for every count).
void computeVoronoiPoles(const double* xyz, const TetMesh& tets, size_t numFinite,
                         const std::vector<double>& centers, unsigned threads, Poles& out);

// --- cocone.cpp -------------------------------------------------------------

struct CoconeCandidates {
  std::vector<uint32_t> facets;  // canonical facet keys, sorted, that pass the cocone test
  // #P distance from the sample to the farthest point of its cocone met by a
  // dual Voronoi edge of an incident facet (the DGLW cocone radius); +inf
  // when a Voronoi ray stays inside the cocone; 0 when no edge meets it.
  std::vector<double> radius;
};
// `coconeAngle` in (0, pi/2). Returns false when `progress` cancelled.
// Tets and `centers` as for computeVoronoiPoles.
bool selectCoconeTriangles(const double* xyz, const TetMesh& tets, size_t numFinite,
                           const std::vector<double>& centers, const Poles& poles,
                           double coconeAngle, unsigned threads, const StageProgress& progress,
                           CoconeCandidates& out);

// Interval test behind the cocone: does the segment (or ray when `isRay`)
// from `c` along `d` (t in [0, 1] for a segment c + t*d, t >= 0 for a ray
// with unit d) meet the double cone band around axis `n` (unit) at apex `p`
// of directions within pi/2 +- asin(sqrt(sin2)) of n? On a hit, `farthest2`
// is the largest squared distance from p of a point of the intersection
// (+inf when unbounded).
bool segmentMeetsCocone(const double* p, const double* n, double sin2, const double* c,
                        const double* d, bool isRay, double& farthest2);
// The same for a segment, by the selects the facet scan uses after the
// quick exits (cocone.cpp): the same bits, for tests.
bool segmentMeetsCoconeBySelects(const double* p, const double* n, double sin2, const double* c,
                                 const double* d, double& farthest2);
// segmentMeetsCoconeBySelects for `count` segments (p, n, c, d: 3 doubles
// each, one sin2 each), their roots in one batch as the scan's (two at a
// time with SSE2), for tests.
void segmentsMeetCoconeBySelects(size_t count, const double* p, const double* n,
                                 const double* sin2, const double* c, const double* d,
                                 double* farthest2, uint8_t* hit);

// --- boundary_filter.cpp ----------------------------------------------------

struct BoundaryOptions {
  double ratio = 1.3;          // radius > ratio * height: not long and thin
  double normalAngle = 0.785;  // pole lines further apart than this disagree
  double maxEdgeFactor = 3.0;  // see dropBoundaryFacets
  // A candidate longer than this times the spacing at each of its vertices
  // flags them (ReconstructOptions::undersampledEdgeFactor); 0 = off.
  double undersampledEdgeFactor = 10.0;
};
// #P flags, 1 for boundary/undersampled samples. A sample is flagged when its
// Voronoi cell fails the ratio test, when its pole line disagrees with the
// majority of its ratio-passing neighbours along candidate facets, or when
// it is a vertex of a candidate whose longest edge exceeds
// undersampledEdgeFactor times the spacing (longest edge of the second
// smallest candidate) of each of its vertices. O(T + C).
void detectBoundarySamples(const double* xyz, const TetMesh& tets, const Poles& poles,
                           const CoconeCandidates& candidates, const BoundaryOptions& options,
                           std::vector<uint8_t>& boundary);
// Removes the candidates whose three vertices are all boundary samples, and
// those with a boundary vertex whose longest edge is above `maxEdgeFactor`
// times the largest nearest-neighbour distance of their vertices. Returns
// how many were removed. O(T). `nearest2` gets nearestNeighbour2 when the
// rule needed it (a candidate with one or two boundary vertices) and more
// than 1/64 of the samples are boundary samples, else is left empty (the
// few needed are computed one by one): the advancing front takes it
// instead of computing it again.
size_t dropBoundaryFacets(const double* xyz, const TetMesh& tets,
                          const std::vector<uint8_t>& boundary, double maxEdgeFactor,
                          std::vector<uint32_t>& facets, std::vector<double>& nearest2);
// Squared distance of every sample to its nearest neighbour along Delaunay
// edges (#P; +inf for a point in no tetrahedron): the local spacing of the
// boundary filtering and of the advancing front. O(T).
void nearestNeighbour2(const double* xyz, const TetMesh& tets, std::vector<double>& nearest2);
// nearestNeighbour2's value for one sample p, from the tetrahedra around it
// (`tet` has p; `seen` #T zeros, left so; `stack`, `star` scratch). O(star).
double nearestNeighbourAt2(const double* xyz, const TetMesh& tets, uint32_t p, uint32_t tet,
                           std::vector<uint8_t>& seen, std::vector<uint32_t>& stack,
                           std::vector<uint32_t>& star);

// --- manifold_extract.cpp ---------------------------------------------------

struct ExtractOptions {
  // The walk passes a candidate whose normal turns by more than this
  // (radians) from the triangle it continues.
  double walkMaxTurn = 1.3;
  // Gap closing across border edges whose ends are not both boundary
  // samples: any Delaunay facet may continue the surface when its normal
  // turns by at most maxTurn from its neighbour's and its longest edge is at
  // most maxGrowth times the neighbour's.
  bool closeGaps = true;
  double maxTurn = 1.0471975511965976;  // pi/3
  double maxGrowth = 2.0;
  // Loops of at most this many edges are closed even between two boundary
  // samples (they are holes, not the border of an open surface).
  uint32_t smallLoop = 12;
  // Face-connected components with fewer triangles are dropped.
  size_t minComponentTriangles = 8;
  // Threads for the per-vertex fan checks of the vertex repair and the face
  // pairs of the component search (parallel.h; same output for every count;
  // 0 = hardware concurrency).
  unsigned threads = 1;
};

struct ManifoldSurface {
  std::vector<uint32_t> tri;          // #F*3 oriented triangles
  std::vector<uint8_t> hadCandidate;  // #P, 1 when a candidate used the sample
  size_t pruned = 0;                  // candidates removed at sharp edges
  size_t rejected = 0;                // candidates the walk could not add
  size_t gapTriangles = 0;            // Delaunay facets added by gap closing
  // False only when every edge of `tri` is known to have two triangles (the
  // vertex repair saw no border edge): nothing for the advancing front to grow.
  bool hasBorder = true;
  // #P lexicographicRanks of the points, kept for advanceFront when
  // hasBorder and closeGaps (empty otherwise): the front needs the same ranks.
  std::vector<uint32_t> rank;
  // #F, when hasBorder and closeGaps (empty otherwise): a tetrahedron that
  // has triangle f as a facet (the one on the side the walk or the gap
  // closing came from), for advanceFront's turns around f's edges.
  std::vector<uint32_t> tet;
};
// Sharp-edge pruning (an edge whose consecutive candidates leave a gap above
// 3pi/2), then a walk from the convex hull that adds, across each surface
// edge, the first candidate met when turning around the edge through the
// outside; then vertex repair. `boundary` (#P flags) is kept for the
// boundary-aware rules. Tets in LocalOrder (finite ones first), `facets`
// canonical keys as from selectCoconeTriangles. Returns false when
// `progress` cancelled.
bool extractManifold(const double* xyz, const TetMesh& tets, size_t numFinite,
                     const std::vector<uint32_t>& facets, const std::vector<uint8_t>& boundary,
                     const ExtractOptions& options, const StageProgress& progress,
                     ManifoldSurface& out);
// The vertex repairs' fans of vertex v in the triangles `tri` (#F x 3), for
// tests: fan[s] the root slot of slot s (v's corners in face order), returns
// whether an edge at v has other than two faces. `wide`: the scans over 8
// padded slots when v has at most 8 (what the repairs use), else the scans
// over v's slots. `numFans`: the count of fans that the scans kept (the
// repairs' "one fan" test).
bool vertexFansForTest(const std::vector<uint32_t>& tri, size_t numPoints, uint32_t v, bool wide,
                       std::vector<uint32_t>& fan, uint32_t& numFans);

// --- advancing_front.cpp ----------------------------------------------------

struct FrontOptions {
  // A facet continues a border triangle when its normal turns by at most
  // maxTurn (radians), its longest edge is at most maxEdgeFactor times the
  // local spacing and at most maxGrowth times the triangle's longest edge.
  double maxTurn = 1.0471975511965976;  // pi/3
  // The same for a facet glued along two edges (an ear of the border).
  double maxEarTurn = 1.5707963267948966;  // pi/2
  // A facet glued along all three edges closes a triangular hole: only a
  // fold beyond this turn (radians) from its flattest neighbour is refused.
  double maxCloseTurn = 2.0943951023931957;  // 2pi/3
  double maxEdgeFactor = 3.0;
  double maxGrowth = 2.0;
  // Allow a facet to touch the border at its third vertex only (to merge
  // fronts); pinches left at the end are removed.
  bool allowPinch = true;
  // Score added to a pinch, so that it comes after the continuations near
  // it (measured: fewer pinches undone, fewer loops on the noisy scans).
  double pinchPenalty = 0.5;
  // Facets the pinch removal takes out are not taken again in later rounds.
  bool banPinched = true;
  // Keep the genus: refuse a join of two fans at a vertex that would merge
  // two border loops of one component (a handle; Euler's formula), and a
  // pinch that could only be joined that way. Loops are followed for at most
  // pinchSteps edges (farther counts as another loop). Off by default: it
  // keeps the genus of the extracted surface but leaves more loops on noisy
  // scans (docs/reconstruction.md).
  bool keepGenus = false;
  uint32_t pinchSteps = 24;
  // Border edges between two boundary samples are not crossed unless their
  // loop has at most this many edges (a hole, not the border of an open
  // surface).
  uint32_t smallLoop = 12;
  // Across such a border edge only unused samples are taken in, or ears that
  // turn by at most this (radians) and stay within maxEdgeFactor x spacing.
  double frozenEarTurn = 0.5235987755982988;  // pi/6
  // Face-connected components with fewer triangles are dropped at the end.
  size_t minComponentTriangles = 8;
  // Close border loops of 3 to slitLoop edges with a fan of triangles when
  // these intersect nothing (not necessarily Delaunay facets).
  bool closeSlits = true;
  uint32_t slitLoop = 4;  // 5-6 measured: the loops left are sharp folds, no gain
  // The slits' intersection tests scan all faces while there are at most
  // this many of them in all; beyond, a face index (SlitIndex) answers them
  // (the same answers). A scan costs ~40 instructions per face; FaceGrid's
  // build cost ~800 (callgrind, hippo2.ply and blobby.xyz), the index's
  // ~200 (noisy sphere 20k, session 9): 8 scans cost about 1.6 builds, and
  // most runs need 1-7 tests in all.
  size_t slitScans = 8;
  // Rounds of growing; between two, the triangles along loops of at most
  // foldLoop edges are removed where that keeps the surface manifold.
  uint32_t rounds = 8;
  uint32_t foldLoop = 12;
  // Facets removed along loops of at most this many edges are not taken
  // again in later rounds.
  uint32_t banLoop = 4;
  // For tests: each turn around a border edge starts from the other
  // tetrahedron of its face. The front's result must not depend on it.
  bool turnFromOtherSide = false;
};

// closeSlits' index of the live faces for its intersection tests: the faces
// of box extent at most `reach` by the cell of their first corner (CornerGrid,
// intersect.h; a face whose box overlaps a query box B then has that corner
// in B grown by reach), the wider ones and those added since the build in
// lists visited by every query. One corner cell per face is a fifth of the
// instructions of FaceGrid's build, which lists a face in every cell its box
// meets (noisy sphere 20k: 30.5 M for 39.7k faces, for 47 queries). The
// index only proposes faces: the exact test decides, so the answer (does a
// live face intersect?) is the same as a scan's.
class SlitIndex {
 public:
  // Indexes the faces [0, numFaces) of `tri` that are not dead.
  void build(const double* xyz, const std::vector<uint32_t>& tri, const std::vector<uint8_t>& dead,
             uint32_t numFaces);
  // A face added after build (ids increase); undoLast takes the newest back.
  void add(uint32_t id) { later_.push_back(id); }
  void undoLast() { later_.pop_back(); }
  // Added faces outnumber a quarter of the indexed ones: worth a new build.
  bool stale() const { return later_.size() > 1024 + built_ / 4; }
  // visit(id) for every indexed face whose box may overlap `box`, and more
  // (dead faces included; possibly twice).
  template <class Visit>
  void query(const Box3& box, Visit&& visit) const {
    for (uint32_t id : wide_) visit(id);
    for (uint32_t id : later_) visit(id);
    Box3 grown = box;
    for (int k = 0; k < 3; ++k) grown.lo[k] -= 1.5 * reach_, grown.hi[k] += 1.5 * reach_;
    corners_.query(grown, visit);
  }

 private:
  CornerGrid corners_;
  std::vector<uint32_t> wide_, later_;
  double reach_ = 0;
  uint32_t built_ = 0;
};

// Grows the oriented manifold `tri` (#F*3, Delaunay facets of `tets`) from
// its border with other Delaunay facets, best first, keeping it an oriented
// 2-manifold (docs/reconstruction.md). Returns the number of triangles added.
// `rank`: lexicographicRanks of the points when the caller has them (moved
// from, the same values the front would compute), else empty; `nearest2`
// the same for nearestNeighbour2 (dropBoundaryFacets' output); `faceTet`
// #F tetrahedra with face f of `tri` as a facet (ManifoldSurface::tet),
// else empty (then the front searches the stars of the faces' vertices).
// The result does not depend on which tetrahedron of a face is given.
size_t advanceFront(const double* xyz, const TetMesh& tets, const std::vector<uint8_t>& boundary,
                    const FrontOptions& options, std::vector<uint32_t>& tri,
                    std::vector<uint32_t>&& rank = std::vector<uint32_t>(),
                    std::vector<double>&& nearest2 = std::vector<double>(),
                    std::vector<uint32_t>&& faceTet = std::vector<uint32_t>());

// --- reconstruct.cpp ----------------------------------------------------------

// The stages after the Delaunay tetrahedralization `tets` of the validated
// points; `tets` is consumed (renumbered, then released). Fills everything in
// `out` except `delaunay`.
Result reconstructFromTets(const double* xyz, size_t numPoints, TetMesh& tets,
                           const ReconstructOptions& options, ReconstructResult& out);

// --- shared facet helpers (manifold_extract.cpp) -----------------------------

// Local index in tet t of vertex v (its first, were it repeated), or 4 when
// absent. No branch on where v sits (data: a branch on it was mispredicted
// about every other call in the front's and the walk's turns around an
// edge): the four comparisons as a mask, bit 4 set for "absent", and its
// lowest set bit. (Written as four selects, g++ 12 compiled them into
// branches: 72k of blobby.xyz's 1.39 M mispredictions after the Delaunay.)
inline int localIndex(const TetMesh& tets, uint32_t t, uint32_t v) {
  const uint32_t* tv = &tets.tetVerts[4 * size_t(t)];
  const uint32_t m = uint32_t(tv[0] == v) | uint32_t(tv[1] == v) << 1 |
                     uint32_t(tv[2] == v) << 2 | uint32_t(tv[3] == v) << 3 | 16u;
  return __builtin_ctz(m);
}
// The one vertex of a tet outside three of its vertices a, b, c: the XOR of
// its four with theirs (the vertices of a tet are distinct).
inline uint32_t fourthVertex(const uint32_t* tv, uint32_t a, uint32_t b, uint32_t c) {
  return tv[0] ^ tv[1] ^ tv[2] ^ tv[3] ^ a ^ b ^ c;
}
// The key of the same facet seen from the neighbouring tet: the neighbour's
// vertex that is not on the shared facet, the XOR of its four vertices with
// the facet's three (those of tet t but tv[lv]).
inline uint32_t oppositeFacetKey(const TetMesh& tets, uint32_t key) {
  const uint32_t t = key / 4, lv = key % 4;
  const uint32_t nb = tets.tetNeighbors[key];
  const uint32_t* tv = &tets.tetVerts[4 * size_t(t)];
  const uint32_t* nv = &tets.tetVerts[4 * size_t(nb)];
  const uint32_t facetXor = tv[0] ^ tv[1] ^ tv[2] ^ tv[3] ^ tv[lv];
  const int j = localIndex(tets, nb, nv[0] ^ nv[1] ^ nv[2] ^ nv[3] ^ facetXor);
  return j < 4 ? 4 * nb + uint32_t(j) : key;  // j == 4: not a valid TetMesh
}
// The three vertices of facet `key` (4 * t + lv: the facet of tet t opposite
// its local vertex lv), in tet order.
// A table of the local indices, not a skip of lv in a loop of four (a branch
// on lv, mispredicted on every other facet: 32k on blobby.xyz).
inline void facetVertices(const TetMesh& tets, uint32_t key, uint32_t* v) {
  static constexpr uint8_t kLocal[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
  const uint32_t* tv = &tets.tetVerts[4 * size_t(key / 4)];
  const uint8_t* l = kLocal[key % 4];
  v[0] = tv[l[0]];
  v[1] = tv[l[1]];
  v[2] = tv[l[2]];
}
inline uint32_t canonicalFacetKey(const TetMesh& tets, uint32_t key) {
  uint32_t other = oppositeFacetKey(tets, key);
  return other < key ? other : key;
}

}  // namespace crustfill
