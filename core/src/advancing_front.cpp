// Advancing-front gap closing over all Delaunay facets, after manifold
// extraction.
//
// Source: D. Cohen-Steiner, F. Da, "A greedy Delaunay-based surface
// reconstruction algorithm", The Visual Computer 20 (2004): a front of border
// edges grows the surface with Delaunay facets in order of a plausibility
// score, accepting a facet only where the surface stays an oriented
// 2-manifold. Here the front starts from the border of the extracted cocone
// surface, so it fills what the cocone candidates missed (noise,
// non-uniform sampling, debris that the extraction dropped) and merges
// components; it never starts new components.
//
// For a border halfedge a -> b of triangle (a, b, x), the candidates are the
// Delaunay facets (a, b, w) around the edge, taken as (b, a, w). One is
// admissible when
//   - its directed edges b->a, a->w, w->b are all absent (edge manifold and
//     consistent orientation);
//   - w is unused, or glued to the surface along a->w or w->b, or on the
//     border of the surface (a pinch, kept only when later triangles join
//     the two fans; the rest are removed at the end);
//   - at a vertex where both of its edges are glued, the two glued edges are
//     the ends of one fan only when that fan is the vertex's only one
//     (closing a fan beside another would leave a closed and an open fan);
//   - its normal turns by at most `maxTurn` from the triangle it continues
//     (`maxEarTurn` for an ear glued along two edges, `maxCloseTurn` for a
//     facet closing a triangular hole, both against the flatter neighbour),
//     and, where it adds edges, its longest edge is at most `maxEdgeFactor`
//     times the local spacing (the largest nearest-neighbour distance of its
//     vertices along Delaunay edges) and at most `maxGrowth` times the
//     longest edge of the triangle it continues;
//   - across a border edge between two boundary samples on a loop of more
//     than `smallLoop` edges (the border of an open surface), w is unused,
//     or the facet is an ear or a pinch onto another component, turning by
//     at most `frozenEarTurn`;
//   - with `keepGenus`, a join of two fans at a vertex does not merge two
//     border loops of one component (that would add a handle).
// The score is circumradius / spacing + (1 - cos(turn)), plus
// `pinchPenalty` for a pinch: small, flat continuations first, as AFSR's
// radius order with its angle plausibility; pinches after what is near them.
// Every border edge keeps its best candidate in one priority queue; a
// candidate found stale when popped is replaced by the edge's new best.
//
// After the queue runs dry: pinches still open are undone (the fan with
// extracted triangles stays; with `banPinched` the facets undone are not
// taken again), components under `minComponentTriangles` go, and border
// loops of 3 to `slitLoop` edges are closed with a fan of the triangles they
// bound when these pass an exact intersection test against the mesh
// (intersect.h; the only triangles that need not be Delaunay facets). Then,
// for up to `rounds` rounds and while the loops of at most `foldLoop` edges
// get fewer, the triangles along those loops are removed where every vertex
// stays one fan, and the front runs again near them; facets removed around
// loops of at most `banLoop` edges are banned (the greedy order would choose
// them again).
//
// All other triangles are Delaunay facets of one tetrahedralization, so none
// of them intersect except in a shared vertex or edge. Geometry is computed
// on the vertices in lexicographic order and ties are broken by that order,
// so the result does not depend on the input order. Cost: per candidate
// evaluation one walk around an edge (k tetrahedra), lookups of a vertex's
// outgoing edges (a row of 8 per vertex, an open-addressing table beyond)
// only for edges not yet in a face (a face's
// opposite halfedge is kept in `twin`, its normal cached); O(E k log E) for
// E evaluations, about twice the triangles added. Per round O(F) for the
// loop marking, components, pinch and debris passes; the slit grid is built
// once.
//
// Not supported: starting new components from unused samples; re-choosing
// extracted triangles other than those along short loops; keeping the genus
// under heavy noise (tunnels closed into handles, as with AFSR).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include "debug_assert.h"
#include "intersect.h"
#include "reconstruct_stages.h"
#include "slot_mask.h"
#include "vec3.h"

namespace crustfill {

void SlitIndex::build(const double* xyz, const std::vector<uint32_t>& tri,
                      const std::vector<uint8_t>& dead, uint32_t numFaces) {
  std::vector<double> extent(numFaces, 0.0);
  double sum = 0, scale = 0;
  size_t live = 0;
  for (uint32_t f = 0; f < numFaces; ++f) {
    if (dead[f]) continue;
    const Box3 b = faceBox(xyz, &tri[3 * size_t(f)]);
    for (int k = 0; k < 3; ++k) {
      extent[f] = std::max(extent[f], b.hi[k] - b.lo[k]);
      scale = std::max({scale, std::abs(b.lo[k]), std::abs(b.hi[k])});
    }
    sum += extent[f];
    ++live;
  }
  // Two mean extents, as FaceGrid's cell. Queries grow their box by 1.5
  // reach: half a reach of margin over the rounding of the growth and of
  // the extents, which the guard keeps far above an ulp of the
  // coordinates (else every face is in the visited list).
  reach_ = live ? 2 * sum / double(live) : 0;
  const bool usable = reach_ > 1e-9 * scale && std::isfinite(reach_);
  std::vector<uint32_t> near;
  wide_.clear();
  later_.clear();
  for (uint32_t f = 0; f < numFaces; ++f) {
    if (dead[f]) continue;
    (usable && extent[f] <= reach_ ? near : wide_).push_back(f);
  }
  corners_.build(xyz, tri.data(), near.data(), near.size(), usable ? reach_ : 1.0);
  built_ = numFaces;
}

namespace {

constexpr uint32_t kNone = 0xFFFFFFFFu;

// Directed edge (a << 32 | b) -> halfedge, open addressing with linear
// probing: VertexEdges' edges beyond a vertex's row. At most 3/4 full: half
// full measured fewer instructions but twice the fresh pages, and a page
// fault costs more than the probes it saves (benchmarks.md, session 5).
class EdgeTable {
 public:
  void reserve(size_t n) {
    size_t cap = 16;
    while (3 * cap < 4 * n) cap *= 2;  // load at most 3/4
    keys_.assign(cap, kEmpty);
    values_.assign(cap, 0);
    used_ = 0;
  }
  uint32_t find(uint64_t key) const {
    for (size_t i = slot(key);; i = (i + 1) & (keys_.size() - 1)) {
      if (keys_[i] == key) return values_[i];
      if (keys_[i] == kEmpty) return 0xFFFFFFFFu;
    }
  }
  void insert(uint64_t key, uint32_t value) {
    if (4 * (used_ + 1) > 3 * keys_.size()) grow();
    size_t i = slot(key);
    while (keys_[i] != kEmpty && keys_[i] != kTomb && keys_[i] != key)
      i = (i + 1) & (keys_.size() - 1);
    if (keys_[i] == kEmpty) ++used_;
    keys_[i] = key;
    values_[i] = value;
  }
  void erase(uint64_t key) {
    for (size_t i = slot(key);; i = (i + 1) & (keys_.size() - 1)) {
      if (keys_[i] == key) {
        keys_[i] = kTomb;  // still counted in used_ until the next growth
        return;
      }
      if (keys_[i] == kEmpty) return;
    }
  }

 private:
  static constexpr uint64_t kEmpty = ~uint64_t(0), kTomb = ~uint64_t(0) - 1;
  size_t slot(uint64_t key) const {
    return size_t((key * 0x9e3779b97f4a7c15ull) >> 32) & (keys_.size() - 1);
  }
  void grow() {
    std::vector<uint64_t> keys;
    std::vector<uint32_t> values;
    keys.swap(keys_);
    values.swap(values_);
    size_t live = 0;
    for (uint64_t k : keys) live += k != kEmpty && k != kTomb;
    reserve(live + live / 2 + 16);
    for (size_t i = 0; i < keys.size(); ++i)
      if (keys[i] != kEmpty && keys[i] != kTomb) insert(keys[i], values[i]);
  }
  std::vector<uint64_t> keys_;
  std::vector<uint32_t> values_;
  size_t used_ = 0;  // slots not empty (live or tombstones)
};

// Directed edge a -> b -> halfedge, for the front's many lookups: up to
// kSlots outgoing edges of each vertex in a row of its own (targets, then
// halfedges), the rest of a vertex's edges in an EdgeTable. A lookup
// compares the kSlots targets of a at once (slotsHolding: a bit mask, no
// branch on the answer) and probes the table only for a vertex with edges there (its
// overflow count; a surface vertex has kSlots triangles or fewer but at a
// few irregular samples and pinches). The hash table alone missed the L1
// cache on almost every lookup on blobby.xyz (a random slot per query;
// 219k of the front's 746k simulated read misses) and mispredicted its
// probe loop's exits (230k); the rows are those of vertices near each other
// in the local order, as the queries are. 8 slots x 8 B = 64 B per point,
// less than the table's 2-4 slots of 12 B per halfedge that it replaces.
// The contents are those of one table of all edges (an insert of an edge
// present replaces its halfedge), so every answer is the same.
class VertexEdges {
 public:
  static constexpr uint32_t kSlots = 8;
  static_assert(kSlots == 8, "slotsHolding compares a row of eight slots");
  void reserve(size_t numPoints) {
    // One 64-byte row per vertex (kSlots targets, then their halfedges),
    // rows aligned to cache lines.
    rows_.assign(2 * kSlots * numPoints + 15, kNone);
    base_ = rows_.data();
    while (reinterpret_cast<uintptr_t>(base_) % 64 != 0) ++base_;
    overflow_.assign(numPoints, 0);
    table_.reserve(0);
  }
  uint32_t find(uint32_t a, uint32_t b) const {
    const uint32_t* t = row(a);
    // At most one slot holds b: its halfedge, or all ones (kNone) when none
    // does (slot 0's halfedge or-ed with the mask of "none"), no branch on
    // the answer.
    const uint32_t m = slotsHolding(t, b);
    uint32_t r = t[kSlots + (uint32_t(__builtin_ctz(m | (1u << kSlots))) & (kSlots - 1))] |
                 (0u - uint32_t(m == 0));
    // One branch on both conditions (with && each was its own, 13k of
    // blobby's mispredictions): the table only for a vertex with edges in it
    // and b not in the row.
    if ((overflow_[a] != 0) & (r == kNone)) r = table_.find(key(a, b));
    return r;
  }
  // Returns whether a -> b was there (its halfedge is replaced).
  // The row's cases inline, the table's out of line: in the threaded wasm
  // build (Emscripten's JS exceptions, wasm/CMakeLists.txt) every call that
  // may throw from a frame with destructors goes through a JS invoke_
  // trampoline, and the whole insert was one such call per halfedge (228k
  // at 40k points in the boundary and manifold stages).
  bool insert(uint32_t a, uint32_t b, uint32_t value) {
    uint32_t* t = row(a);
    if (const uint32_t m = slotsHolding(t, b)) {
      t[kSlots + uint32_t(__builtin_ctz(m))] = value;
      return true;
    }
    if (overflow_[a] == 0) {
      if (const uint32_t free = slotsHolding(t, kNone)) {  // the first free slot
        const uint32_t k = uint32_t(__builtin_ctz(free));
        t[k] = b;
        t[kSlots + k] = value;
        return false;
      }
    }
    return insertSlow(a, b, value);
  }
  void erase(uint32_t a, uint32_t b) {
    uint32_t* t = row(a);
    if (const uint32_t m = slotsHolding(t, b)) {
      t[__builtin_ctz(m)] = kNone;
      return;
    }
    if (overflow_[a] != 0 && table_.find(key(a, b)) != kNone) {
      table_.erase(key(a, b));
      --overflow_[a];
    }
  }

 private:
  static uint64_t key(uint32_t a, uint32_t b) { return (uint64_t(a) << 32) | b; }
  uint32_t* row(uint32_t a) const { return base_ + 2 * kSlots * size_t(a); }
  // insert's cases that may touch the table: b not in a's row, and a with
  // edges in the table or no free slot.
  __attribute__((noinline)) bool insertSlow(uint32_t a, uint32_t b, uint32_t value) {
    uint32_t* t = row(a);
    if (overflow_[a] != 0 && table_.find(key(a, b)) != kNone) {
      table_.insert(key(a, b), value);
      return true;
    }
    if (const uint32_t free = slotsHolding(t, kNone)) {  // the first free slot
      const uint32_t k = uint32_t(__builtin_ctz(free));
      t[k] = b;
      t[kSlots + k] = value;
      return false;
    }
    table_.insert(key(a, b), value);
    ++overflow_[a];
    return false;
  }
  // The slots of row t that hold x as a bit mask (the rows are 64-byte
  // aligned). A lookup by a scan was ~74 instructions with g++'s code for
  // the scalar loop, most of the front's 7.5 M in find on blobby.xyz.
  static uint32_t slotsHolding(const uint32_t* t, uint32_t x) { return slotsEqual8<true>(t, x); }
  std::vector<uint32_t> rows_;    // rows from base_; a target kNone is a free slot
  uint32_t* base_ = nullptr;
  std::vector<uint32_t> overflow_;  // #P, edges of the vertex in table_
  EdgeTable table_;
};

// True when some edge of `tri` has one triangle: sorted undirected keys,
// each twice on a closed surface. 8 bytes per halfedge, released on return
// (less than the front's tables, which a closed result does not need).
bool hasBorder(const std::vector<uint32_t>& tri) {
  std::vector<uint64_t> keys(tri.size());
  for (size_t k = 0; k < tri.size(); ++k) {
    const uint32_t a = tri[k], b = tri[k % 3 == 2 ? k - 2 : k + 1];
    keys[k] = (uint64_t(std::min(a, b)) << 32) | std::max(a, b);
  }
  std::sort(keys.begin(), keys.end());
  for (size_t k = 0; k < keys.size();) {
    size_t j = k;
    while (j < keys.size() && keys[j] == keys[k]) ++j;
    if (j - k != 2) return true;
    k = j;
  }
  return false;
}

struct Front {
  const double* xyz;
  const TetMesh& tets;
  const FrontOptions& options;
  const std::vector<uint8_t>& boundary;
  std::vector<uint32_t>& tri;
  std::vector<uint8_t> smallLoop;  // #F*3, 1 for a border halfedge on a short loop

  std::vector<uint32_t> rank;       // #P lexicographic rank of the point
  std::vector<double> nearest2;     // #P nearestNeighbour2, given or computed in build()
  std::vector<double> spacing;      // #P nearest-neighbour distance
  mutable std::vector<uint32_t> oneTet;  // #P a tetrahedron with the vertex, see tetWithFace
  std::vector<uint32_t> useCount;   // #P triangles at the vertex
  std::vector<uint32_t> borderOut;  // #P outgoing border halfedges (fans)
  VertexEdges edges;                // directed edge -> halfedge 3f+i
  std::vector<uint32_t> twin;       // #F*3 opposite halfedge, kNone on the border
  // Every halfedge that became a border halfedge (twin kNone) since the last
  // collectBorder, besides those on the border then; stale entries (no
  // longer border, dead, or beyond the faces after undoLast) and repeats
  // are dropped by collectBorder. The per-round passes over the border then
  // cost O(border) instead of O(#F*3).
  mutable std::vector<uint32_t> borderList;
  mutable std::vector<uint64_t> borderBits;  // collectBorder's scratch, all zero between calls
  std::vector<uint8_t> added;       // #F, 1 for triangles of this stage
  std::vector<uint8_t> dead;        // #F, 1 for removed triangles (until compact)
  std::vector<uint8_t> touched;     // #P, changed since the last seeding
  bool seedAll = true;
  mutable std::vector<uint32_t> faceTet;         // #F, see tetWithFace
  mutable std::vector<uint32_t> stamp, scratch;  // #T visit marks of tetWithFace (built at need)
  mutable uint32_t stampId = 0;
  // Facet keys (both sides) banned from later rounds, one bit per key (#T*4
  // bits): a byte per key was 84 KB on blobby.xyz, whose reads in evaluate
  // missed the L1 cache 21k times.
  std::vector<uint64_t> banned;
  bool isBanned(uint32_t key) const { return (banned[key >> 6] >> (key & 63)) & 1; }
  void setBanned(uint32_t key) { banned[key >> 6] |= uint64_t(1) << (key & 63); }
  std::vector<double> faceNormal;    // #F*3 unit normals (rank order), see normal()
  std::vector<uint8_t> faceNormalOk; // #F, 0 for a degenerate face
  // Components of the surface during one grow(): union-find over face
  // labels (comp[f] is a face's label, parent the forest over labels) and a
  // live face at every used vertex, both rebuilt in each grow() when a rule
  // first asks (ensureComponents; without keepGenus most rounds never do).
  mutable std::vector<uint32_t> comp, vertFace;
  mutable std::vector<uint32_t> parent;  // path halving in findComp
  // Until then: the faces grow() started with (compFaces) and its joins so
  // far, in order (pendingJoins: new face, face it continues).
  mutable bool compPending = false;
  mutable uint32_t compFaces = 0;
  mutable std::vector<std::pair<uint32_t, uint32_t>> pendingJoins;
  // closeSlits' intersection tests: scans of the live faces (scansDone of
  // them so far) until an index is built; faces [0, gridFaces) are in it.
  SlitIndex grid;
  bool gridBuilt = false;
  uint32_t gridFaces = 0;
  size_t scansDone = 0;
  double cosTurn = 0, cosCloseTurn = 0, cosEarTurn = 0, cosFrozenEarTurn = 0;

  struct Entry {
    double score;
    std::array<uint32_t, 3> key;  // ranks of the facet's vertices, sorted
    uint32_t he, w;
    uint32_t tet;                           // a tetrahedron with the facet
    // A total order: priority_queue pops the largest, and entries that tie
    // would come out in an order of the library's heap (the same facet is
    // often the best of two border halfedges with the same score): libc++
    // (wasm) and libstdc++ (native) then added the same triangles in other
    // orders, and on sphere_20k.xyz other triangles (tests/js/
    // native-parity.test.js, "tied front entries"). Ties go to the lower
    // halfedge, then the lower tetrahedron.
    bool operator<(const Entry& o) const {
      if (score != o.score) return score > o.score;
      if (key != o.key) return key > o.key;
      if (he != o.he) return he > o.he;
      return tet > o.tet;
    }
  };
  std::priority_queue<Entry> queue;

  Front(const double* x, const TetMesh& t, const FrontOptions& o, const std::vector<uint8_t>& b,
        std::vector<uint32_t>& tr)
      : xyz(x), tets(t), options(o), boundary(b), tri(tr) {}

  bool hasEdge(uint32_t a, uint32_t b) const { return edges.find(a, b) != kNone; }
  uint32_t edgeAt(uint32_t a, uint32_t b) const { return edges.find(a, b); }
  const double* pt(uint32_t v) const { return xyz + 3 * size_t(v); }
  double dist2(uint32_t a, uint32_t b) const {
    const double* p = pt(a);
    const double* q = pt(b);
    return (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
           (p[2] - q[2]) * (p[2] - q[2]);
  }

  // The edge table, twins, use and border counts of `tri`. Returns whether
  // some edge has other than two triangles (nothing to grow otherwise): a
  // halfedge without twin, or, when a directed edge repeats (never after
  // the extraction), the count of sorted keys.
  bool buildEdges() {
    const size_t numPoints = tets.numPoints;
    useCount.assign(numPoints, 0);
    borderOut.assign(numPoints, 0);
    const size_t numFaces = tri.size() / 3;
    edges.reserve(numPoints);
    bool repeated = false;  // a directed edge inserted twice
    for (uint32_t f = 0; f < numFaces; ++f)
      for (int i = 0; i < 3; ++i) {
        repeated |= edges.insert(tri[3 * f + i], tri[3 * f + (i + 1) % 3], 3 * f + uint32_t(i));
        ++useCount[tri[3 * f + i]];
      }
    // Per halfedge the table holds (the last of repeated directed edges, as
    // a pass over the table's entries would see them): no pass over the
    // whole table, which is larger. Without repeats every halfedge is its
    // edge's (no lookup to tell).
    twin.assign(tri.size(), kNone);
    bool border = false;
    for (uint32_t he = 0; he < tri.size(); ++he) {
      const uint32_t a = tri[he], b = tri[nextHe(he)];
      if (repeated && edgeAt(a, b) != he) continue;
      twin[he] = edgeAt(b, a);
      if (twin[he] == kNone) ++borderOut[a], border = true;
    }
    return repeated ? hasBorder(tri) : border;
  }

  // Everything else the front needs; after buildEdges.
  void build() {
    const size_t numPoints = tets.numPoints;
    if (rank.size() != numPoints) lexicographicRanks(xyz, numPoints, rank);
    if (nearest2.size() != numPoints) nearestNeighbour2(xyz, tets, nearest2);
    spacing.resize(numPoints);
    for (size_t p = 0; p < numPoints; ++p) spacing[p] = std::sqrt(nearest2[p]);
    std::vector<double>().swap(nearest2);
    const size_t numFaces = tri.size() / 3;
    added.assign(numFaces, 0);
    dead.assign(numFaces, 0);
    faceNormal.resize(3 * numFaces);
    faceNormalOk.resize(numFaces);
    for (uint32_t f = 0; f < numFaces; ++f)
      faceNormalOk[f] = normal(tri[3 * f], tri[3 * f + 1], tri[3 * f + 2], &faceNormal[3 * size_t(f)]);
    if (faceTet.size() != numFaces) faceTet.assign(numFaces, kNone);
    touched.assign(numPoints, 0);
    banned.assign((4 * tets.numTets() + 63) / 64, 0);
    cosTurn = std::cos(options.maxTurn);
    cosCloseTurn = std::cos(options.maxCloseTurn);
    cosEarTurn = std::cos(options.maxEarTurn);
    cosFrozenEarTurn = std::cos(options.frozenEarTurn);
    borderList.clear();
    for (uint32_t he = 0; he < twin.size(); ++he)
      if (twin[he] == kNone) borderList.push_back(he);
  }

  // Unit normal of (p, q, r), computed on the vertices in rank order so that
  // it does not depend on which vertex comes first. False when degenerate.
  bool normal(uint32_t p, uint32_t q, uint32_t r, double* n, double* length = nullptr) const {
    // Sorted by rank; the orientation flips with the parity of the
    // inversions (what a sort's swaps count). Each vertex goes to the slot
    // of its rank's position: no branch on the ranks (data, mispredicted
    // in one call of two). A repeated vertex (equal ranks) leaves the slots
    // holding p, q, r in some order, degenerate as the triangle is.
    const uint32_t r0 = rank[p], r1 = rank[q], r2 = rank[r];
    const int i01 = r0 > r1, i02 = r0 > r2, i12 = r1 > r2;
    uint32_t s[3] = {p, q, r};
    s[i01 + i02] = p;
    s[1 - i01 + i12] = q;
    s[2 - i02 - i12] = r;
    const bool flip = (i01 + i02 + i12) & 1;
    const double l = crossAt(pt(s[0]), pt(s[1]), pt(s[2]), n);
    if (!(l > 0)) return false;
    if (length) *length = l;
    // The sign as arithmetic (exactly -1 or 1): g++ made the select a
    // branch on the parity, mispredicted 19k times on blobby.xyz.
    const double s1 = (1.0 - 2.0 * double(flip)) / l;
    for (int k = 0; k < 3; ++k) n[k] *= s1;
    return true;
  }

  std::array<uint32_t, 3> rankKey(uint32_t a, uint32_t b, uint32_t c) const {
    std::array<uint32_t, 3> k{rank[a], rank[b], rank[c]};
    std::sort(k.begin(), k.end());
    return k;
  }

  // At vertex v, gluing incoming halfedge `in` (u -> v) and outgoing `out`
  // (v -> t) with one new triangle: allowed unless they close a fan while
  // another fan is at v.
  bool joinAllowed(uint32_t v, uint32_t out, uint32_t in) const {
    if (borderOut[v] <= 1) return true;
    return prevBorder(out) != in;
  }

  static uint32_t nextHe(uint32_t h) { return h % 3 == 2 ? h - 2 : h + 1; }
  static uint32_t prevHe(uint32_t h) { return h % 3 == 0 ? h + 2 : h - 1; }
  // The border halfedge after (before) border halfedge h on its loop,
  // turning around h's target (origin) through its fan; kNone on a guard.
  // prevBorder(out) is the incoming border halfedge that ends the fan
  // starting with `out`.
  uint32_t stepBorder(uint32_t h, bool forward) const {
    uint32_t e = forward ? nextHe(h) : prevHe(h);
    for (int guard = 0; guard < 4096; ++guard) {
      const uint32_t g = twin[e];
      if (g == kNone) return e;
      e = forward ? nextHe(g) : prevHe(g);
    }
    return kNone;
  }
  uint32_t nextBorder(uint32_t h) const { return stepBorder(h, true); }
  uint32_t prevBorder(uint32_t h) const { return stepBorder(h, false); }
  uint32_t findComp(uint32_t c) const {
    while (parent[c] != c) c = parent[c] = parent[parent[c]];
    return c;
  }
  // Is border halfedge `to` within options.pinchSteps border edges after
  // `from` along its loop (turning through fans, so a vertex with several
  // fans counts once per fan)?
  bool loopReaches(uint32_t from, uint32_t to) const {
    uint32_t e = from;
    for (uint32_t step = 0; step < options.pinchSteps && e != kNone; ++step) {
      e = nextBorder(e);
      if (e == to) return true;
      if (e == from) return false;
    }
    return false;
  }
  // Topology of a join at vertex v of incoming border halfedge `in` and
  // outgoing `out` of two different fans: it merges the two copies of v.
  // Euler's formula: that adds a handle exactly when both fans are on one
  // component but on two border loops; on one loop it splits the loop, on
  // two components it merges them. Loops are followed for at most
  // options.pinchSteps edges either way (farther counts as another loop:
  // whole loops of thousands of edges per candidate would cost too much).
  bool joinKeepsGenus(uint32_t in, uint32_t out) const {
    ensureComponents();
    if (findComp(comp[in / 3]) != findComp(comp[out / 3])) return true;
    return loopReaches(out, in) || loopReaches(in, out);
  }
  // Is w (used, not glued) on another component than he's face?
  bool joinsComponents(uint32_t he, uint32_t w) const {
    ensureComponents();
    return vertFace[w] != kNone && findComp(comp[vertFace[w]]) != findComp(comp[he / 3]);
  }
  // A pinch of w onto border halfedge he is only useful if w's fans can be
  // joined later without a handle: w on another component, or near on
  // he's loop.
  bool pinchKeepsGenus(uint32_t he, uint32_t w) const {
    ensureComponents();
    if (vertFace[w] == kNone || joinsComponents(he, w)) return true;
    uint32_t fwd = he, back = he;
    for (uint32_t step = 0; step < options.pinchSteps; ++step) {
      if (fwd != kNone) fwd = nextBorder(fwd);
      if (back != kNone) back = prevBorder(back);
      if ((fwd != kNone && tri[fwd] == w) || (back != kNone && tri[back] == w)) return true;
      if (fwd == he || back == he) return false;  // the whole loop, without w
    }
    return false;
  }

  // Is (b, a, w) admissible, continuing border halfedge a -> b?
  bool admissible(uint32_t a, uint32_t b, uint32_t w) const {
    if (hasEdge(b, a) || hasEdge(a, w) || hasEdge(w, b)) return false;
    return admissibleGlue(a, b, w, edgeAt(w, a), edgeAt(b, w), edgeAt(a, b));
  }
  // The rest of admissible once b->a, a->w and w->b are known to be absent,
  // with the halfedges wa, bw and ab of the table (kNone when absent).
  bool admissibleGlue(uint32_t a, uint32_t b, uint32_t w, uint32_t wa, uint32_t bw,
                      uint32_t ab) const {
    if (useCount[w] > 0 && wa == kNone && bw == kNone) {
      if (borderOut[w] == 0) return false;  // inside the surface
      if (!options.allowPinch) return false;
    }
    // Closing fans: at a (in w->a, out a->b), at b (in a->b, out b->w),
    // at w (in b->w, out w->a).
    if (wa != kNone && !joinAllowed(a, ab, wa)) return false;
    if (bw != kNone && !joinAllowed(b, bw, ab)) return false;
    if (wa != kNone && bw != kNone && !joinAllowed(w, wa, bw)) return false;
    if (options.keepGenus) {
      if (wa != kNone && borderOut[a] > 1 && !joinKeepsGenus(wa, ab)) return false;
      if (bw != kNone && borderOut[b] > 1 && !joinKeepsGenus(ab, bw)) return false;
      if (wa != kNone && bw != kNone && borderOut[w] > 1 && !joinKeepsGenus(bw, wa)) return false;
    }
    return true;
  }

  // A tetrahedron with all of face f's vertices (one with its first two
  // when f is no Delaunay facet), cached per face; kNone if none is found.
  // The extraction's faces and the front's own Delaunay facets come with
  // one (faceTet); the star search is for the slit closers' faces and for
  // callers that give none, and its per-point and per-tetrahedron arrays
  // are built at its first call (one pass over all tetrahedra, which most
  // runs then never make). A cached tetrahedron holds its face (each one
  // stored is checked or comes from a turn around one of its edges), so it
  // is returned unchecked: one inline load per turn.
  uint32_t tetWithFace(uint32_t f) const {
    const uint32_t t = faceTet[f];
    CRUSTFILL_DEBUG_ASSERT(t == kNone || (localIndex(tets, t, tri[3 * size_t(f)]) < 4 &&
                                          localIndex(tets, t, tri[3 * size_t(f) + 1]) < 4 &&
                                          localIndex(tets, t, tri[3 * size_t(f) + 2]) < 4));
    return t != kNone ? t : searchTetWithFace(f);
  }
  CRUSTFILL_OUT_OF_LINE uint32_t searchTetWithFace(uint32_t f) const {
    const uint32_t* v = &tri[3 * size_t(f)];
    auto has = [&](uint32_t t, int n) {
      for (int k = 0; k < n; ++k)
        if (localIndex(tets, t, v[k]) == 4) return false;
      return true;
    };
    if (oneTet.empty()) {
      oneTet.assign(tets.numPoints, kNone);
      for (size_t t = 0; t < tets.numTets(); ++t) {
        const uint32_t* tv = &tets.tetVerts[4 * t];
        for (int i = 0; i < 4; ++i)
          if (tv[i] != kInfiniteVertex) oneTet[tv[i]] = uint32_t(t);
      }
      stamp.assign(tets.numTets(), 0);
    }
    // Search the star of v[0] (tetrahedra through it, across faces with it).
    if (++stampId == 0) std::fill(stamp.begin(), stamp.end(), 0), stampId = 1;
    uint32_t withEdge = kNone;
    std::vector<uint32_t>& stack = scratch;
    stack.assign(1, oneTet[v[0]]);
    stamp[oneTet[v[0]]] = stampId;
    while (!stack.empty()) {
      const uint32_t t = stack.back();
      stack.pop_back();
      if (has(t, 3)) return faceTet[f] = t;
      if (withEdge == kNone && has(t, 2)) withEdge = t;
      const int l0 = localIndex(tets, t, v[0]);
      for (int k = 0; k < 4; ++k) {
        const uint32_t nb = tets.tetNeighbors[4 * size_t(t) + k];
        if (k == l0 || stamp[nb] == stampId) continue;
        stamp[nb] = stampId;
        stack.push_back(nb);
      }
    }
    return withEdge;
  }

  // Best admissible candidate across border halfedge `he`; false if none.
  bool best(uint32_t he, Entry& out) const {
    const uint32_t f = he / 3, i = he % 3;
    const uint32_t a = tri[3 * f + i], b = tri[3 * f + (i + 1) % 3], x = tri[3 * f + (i + 2) % 3];
    if (!faceNormalOk[f]) return false;
    const double* nT = &faceNormal[3 * size_t(f)];
    const double longestT2 = std::max({dist2(a, b), dist2(b, x), dist2(x, a)});
    // Every candidate needs b->a absent; a->b's halfedge is the same for all.
    if (hasEdge(b, a)) return false;
    const uint32_t ab = edgeAt(a, b);
    uint32_t start = tetWithFace(f);
    if (start == kNone) return false;
    if (options.turnFromOtherSide && localIndex(tets, start, x) < 4) {  // start holds the face
      const uint32_t d = fourthVertex(&tets.tetVerts[4 * size_t(start)], a, b, x);
      start = tets.tetNeighbors[4 * size_t(start) + localIndex(tets, start, d)];
    }
    bool found = false;
    // Turn around ab: in tet cur, leave through the face opposite `p` (one
    // of the two vertices other than a and b); the other one, q, is a
    // vertex of the link of ab.
    uint32_t cur = start;
    const uint32_t* tv = &tets.tetVerts[4 * size_t(cur)];
    // When the start holds a and b, so does every tet of the turn (each is
    // entered across a face with a and b): q is then the vertex other than
    // a, b and p, an XOR and a select instead of a loop of branches on the
    // vertices (mispredicted about once per tet). Otherwise (a face that is
    // no Delaunay facet) the loop below, as it always was.
    const bool holdsEdge = localIndex(tets, start, a) < 4 && localIndex(tets, start, b) < 4;
    // When it also holds x (the face is a Delaunay facet, the start one of
    // its tetrahedra), the turn leaves it first through the face opposite
    // x: it then meets the link of ab in order from the start's fourth
    // vertex and ends in the tetrahedron across (a, b, x), whose q is x,
    // every other q a link vertex other than x. Its exit (the next
    // tetrahedron is the start) then skips x too: one branch on the data
    // where the other order has two (x's place in the turn, first or last
    // by the start's vertex order, was a coin flip for the predictor: 13k
    // of blobby.xyz's mispredictions, and the search for p 10k more).
    // Entries are totally ordered (Entry::operator<) and evaluate's only
    // state is the components' lazy labels, so the order in which the
    // candidates come does not change the best one.
    const bool fromX = holdsEdge && localIndex(tets, start, x) < 4;
    uint32_t p = fromX ? x : kNone;
    for (int k = 0; k < 4 && p == kNone; ++k)
      if (tv[k] != a && tv[k] != b) p = tv[k];
    for (size_t guard = 0; guard < 1024; ++guard) {
      tv = &tets.tetVerts[4 * size_t(cur)];
      uint32_t q = kNone;
      int lp = 4;
      if (holdsEdge) {
        lp = localIndex(tets, cur, p);
        q = fourthVertex(tv, a, b, p);
      } else {
        for (int k = 0; k < 4; ++k) {
          if (tv[k] == a || tv[k] == b) continue;
          if (tv[k] == p)
            lp = k;
          else
            q = tv[k];
        }
        if (q == kNone) break;  // no other vertex (kInfiniteVertex is kNone too)
      }
      // With holdsEdge q is always a vertex, the infinite one included: the
      // turn goes on past it, so a hull edge sees the candidates on both
      // sides of the infinite vertex whichever tetrahedron it starts from.
      if (lp == 4) break;
      const uint32_t nb = tets.tetNeighbors[4 * size_t(cur) + lp];
      if (fromX && nb == start) break;  // q is x
      if (q != kInfiniteVertex && (fromX || q != x)) {
        Entry e;  // Entry's operator< means "popped later"
        if (evaluate(a, b, q, ab, cur, 4 * cur + uint32_t(lp), nT, longestT2, he, e) &&
            (!found || out < e)) {
          out = e;
          found = true;
        }
      }
      p = q;
      cur = nb;
      if (cur == start) break;
    }
    return found;
  }

  // Bans face f (a Delaunay facet; others are never candidates) from the
  // later rounds, on both sides.
  void ban(uint32_t f) {
    const uint32_t t = tetWithFace(f);
    if (t == kNone) return;
    const uint32_t* v = &tri[3 * size_t(f)];
    for (uint32_t l = 0; l < 4; ++l) {
      const uint32_t u = tets.tetVerts[4 * size_t(t) + l];
      if (u == v[0] || u == v[1] || u == v[2]) continue;
      const uint32_t key = 4 * t + l;
      setBanned(key);
      setBanned(oppositeFacetKey(tets, key));
    }
  }

  // b->a is absent and ab is a->b's halfedge (best() looked them up once).
  // The tests are all conjunctive and have no side effects, so the cheap
  // ones come first; each edge is looked up once.
  bool evaluate(uint32_t a, uint32_t b, uint32_t w, uint32_t ab, uint32_t tet, uint32_t facet,
                const double* nT, double longestT2, uint32_t he, Entry& e) const {
    if (isBanned(facet)) return false;
    // Cheap refusals first: an edge already taken in this direction. An
    // unused w has no edge in the table.
    const bool wUsed = useCount[w] > 0;
    if (wUsed && (hasEdge(a, w) || hasEdge(w, b))) return false;
    double nF[3], twiceArea;
    if (!normal(b, a, w, nF, &twiceArea)) return false;
    // Turn against the flattest of the triangles it is glued to.
    double c = nT[0] * nF[0] + nT[1] * nF[1] + nT[2] * nF[2];
    int glued = 1;
    const uint32_t wa = wUsed ? edgeAt(w, a) : kNone, bw = wUsed ? edgeAt(b, w) : kNone;
    for (const uint32_t g : {wa, bw}) {
      if (g == kNone) continue;
      ++glued;
      const uint32_t fg = g / 3;
      const double* nG = &faceNormal[3 * size_t(fg)];
      if (faceNormalOk[fg]) c = std::max(c, nG[0] * nF[0] + nG[1] * nF[1] + nG[2] * nF[2]);
    }
    if (c < (glued == 3 ? cosCloseTurn : glued == 2 ? cosEarTurn : cosTurn)) return false;
    const double l2[3] = {dist2(a, b), dist2(a, w), dist2(b, w)};
    const double longest2 = std::max({l2[0], l2[1], l2[2]});
    const double s = std::max({spacing[a], spacing[b], spacing[w]});
    // Size limits on the new edges only: closing a triangular hole adds none.
    if (glued < 3 && longest2 > options.maxGrowth * options.maxGrowth * longestT2) return false;
    if ((glued == 1 || (onlyUnused && glued == 2)) &&
        longest2 > options.maxEdgeFactor * options.maxEdgeFactor * s * s)
      return false;
    if (onlyUnused && useCount[w] > 0 && !(glued >= 2 && c >= cosFrozenEarTurn) &&
        !(glued == 1 && c >= cosFrozenEarTurn && joinsComponents(he, w)))
      return false;
    if (!admissibleGlue(a, b, w, wa, bw, ab)) return false;
    if (glued == 1 && useCount[w] > 0 && options.keepGenus && !pinchKeepsGenus(he, w)) return false;
    // Circumradius = (|ab| |aw| |bw|) / (4 area), the area from the normal's
    // cross product (rank order).
    const double radius = std::sqrt(l2[0] * l2[1] * l2[2]) / (2 * twiceArea);
    e.score = radius / s + (1 - c);
    // Pinches after the continuations near them: the fronts then meet
    // where they can be joined, and fewer pinches are undone.
    if (glued == 1 && useCount[w] > 0) e.score += options.pinchPenalty;
    e.key = rankKey(a, b, w);
    e.he = he;
    e.w = w;
    e.tet = tet;
    return true;
  }

  // Origin -> border halfedge in borderAt (#P, kNone for no border; one
  // per vertex once the surface is manifold); returns the origins, whose
  // entries the next call resets (no per-call hash map). Afterwards
  // borderList holds exactly the border halfedges, in increasing order.
  mutable std::vector<uint32_t> borderAt, borderOrigins;
  const std::vector<uint32_t>& collectBorder() const {
    if (borderAt.empty()) borderAt.assign(tets.numPoints, kNone);
    for (uint32_t v : borderOrigins) borderAt[v] = kNone;
    borderOrigins.clear();
    // The list entries still on the border, once each, in increasing order:
    // the halfedges a pass over all of them would see, in its order. A
    // bitmap over the halfedges sorts them and drops repeats (a sort of the
    // list cost more than the old pass on blobby.xyz, where the front adds
    // half of the surface); its words are cleared again as they are read.
    borderBits.resize((tri.size() + 63) / 64, 0);
    for (const uint32_t he : borderList)
      if (he < tri.size() && twin[he] == kNone && !dead[he / 3])
        borderBits[he / 64] |= uint64_t(1) << (he % 64);
    borderList.clear();
    for (size_t w = 0; w < borderBits.size(); ++w)
      for (uint64_t bits = borderBits[w]; bits != 0; bits &= bits - 1)
        borderList.push_back(uint32_t(64 * w + size_t(__builtin_ctzll(bits))));
    std::fill(borderBits.begin(), borderBits.end(), 0);
    for (const uint32_t he : borderList) {
      const uint32_t o = tri[he];
      if (borderAt[o] == kNone) borderOrigins.push_back(o);
      borderAt[o] = he;
    }
    return borderOrigins;
  }

  // Border halfedges between two boundary samples on a long loop are the
  // border of an open surface: the front does not cross them.
  // One branch-free AND (as two branches, the first was mispredicted 9k
  // times on blobby.xyz: boundary samples are scattered along the border).
  bool frozen(uint32_t he) const {
    return (unsigned(boundary[tri[he]] != 0) & unsigned(boundary[tri[nextHe(he)]] != 0) &
            unsigned(smallLoop[he] == 0)) != 0;
  }
  // Across a frozen halfedge only unused samples may be taken in (the
  // border of an open surface has none beyond it; a hole between boundary
  // samples may), or ears that turn by at most frozenEarTurn and stay within
  // maxEdgeFactor times the spacing (2x growth per ear would let a chain of
  // ears run along the border of a sheet).
  void push(uint32_t he) {
    Entry e;
    onlyUnused = frozen(he);
    if (best(he, e)) queue.push(e);
    onlyUnused = false;
  }
  mutable bool onlyUnused = false;
  // `again`: the best candidate now (again.he is kNone when there is none).
  bool stillBest(const Entry& e, Entry& again) const {
    onlyUnused = true;
    const bool found = best(e.he, again);
    onlyUnused = false;
    if (!found) again.he = kNone;
    return found && again.w == e.w;
  }
  // Marks the border halfedges of loops of at most options.smallLoop edges.
  void markSmallLoops() {
    const std::vector<uint32_t>& origins = collectBorder();
    smallLoop.assign(tri.size(), 0);
    std::vector<uint8_t> seen(tri.size(), 0);
    std::vector<uint32_t> loop;
    for (const uint32_t origin : origins) {
      if (seen[borderAt[origin]]) continue;
      loop.clear();
      for (uint32_t he = borderAt[origin];;) {
        loop.push_back(he);
        seen[he] = 1;
        const uint32_t next = borderAt[tri[nextHe(he)]];
        if (next == kNone || seen[next]) break;
        he = next;
      }
      const uint8_t small = loop.size() <= options.smallLoop ? 1 : 0;
      for (uint32_t he : loop) smallLoop[he] = small;
    }
  }

  void addEdge(uint32_t u, uint32_t v, uint32_t he) {
    edges.insert(u, v, he);
    const uint32_t g = edgeAt(v, u);
    twin[he] = g;
    if (g != kNone) twin[g] = he;
    if (g != kNone)
      --borderOut[v];
    else
      ++borderOut[u], borderList.push_back(he);
  }
  void removeEdge(uint32_t u, uint32_t v) {
    const uint32_t he = edgeAt(u, v);
    edges.erase(u, v);
    const uint32_t g = he == kNone ? kNone : twin[he];
    if (he != kNone) twin[he] = kNone;
    if (g != kNone) twin[g] = kNone;
    if (g != kNone)
      ++borderOut[v], borderList.push_back(g), lostNeighbour.push_back(g / 3);
    else
      --borderOut[u];
  }

  // The labels grow() would have had from its start: those of its first
  // faces, then its joins in the order it made them. Exact: grow() only
  // adds faces, so the old faces' twins among themselves are those of its
  // start, and a face's twins to older faces those of when it was added.
  void ensureComponents() const {
    if (!compPending) return;
    compPending = false;
    labelComponents(compFaces);
    for (const auto& [nf, f] : pendingJoins) joinComponents(nf, f);
    pendingJoins.clear();
  }

  // Component labels of the live faces among [0, numFaces) (joined only
  // across twins within them) and a live face of them per used vertex.
  void labelComponents(uint32_t numFaces) const {
    comp.assign(numFaces, kNone);
    vertFace.assign(tets.numPoints, kNone);
    parent.clear();
    // A depth-first search with the pushes counted, not branched on: about
    // one twin in two is labelled already (a coin for the predictor). Every
    // twin is written above the top, which moves past the unlabelled ones
    // only; a face is pushed once, so numFaces + 1 entries suffice. A twin
    // that is none or among later faces reads as f itself (labelled), and
    // the label written is the min of the old one and id, the largest so
    // far: kNone becomes id, a label stays. Same pushes in the same order.
    std::vector<uint32_t>& stack = compStack;
    stack.resize(size_t(numFaces) + 1);
    for (uint32_t f0 = 0; f0 < numFaces; ++f0) {
      if (dead[f0] || comp[f0] != kNone) continue;
      const uint32_t id = uint32_t(parent.size());
      parent.push_back(id);
      comp[f0] = id;
      size_t top = 0;
      stack[top++] = f0;
      while (top != 0) {
        const uint32_t f = stack[--top];
        for (int i = 0; i < 3; ++i) {
          vertFace[tri[3 * f + i]] = f;
          const uint32_t g = twin[3 * f + i];
          // kNone / 3 is beyond any face count: one compare, as a mask (a
          // select on it was a branch, 12k of blobby's mispredictions).
          const uint32_t gq = g / 3, inside = 0u - uint32_t(gq < numFaces);
          const uint32_t gf = (gq & inside) | (f & ~inside);
          const bool take = comp[gf] == kNone;
          comp[gf] = std::min(comp[gf], id);
          stack[top] = gf;
          top += take;
        }
      }
    }
  }
  mutable std::vector<uint32_t> compStack;  // labelComponents' scratch

  std::vector<uint32_t> seeds;  // grow's scratch
  // Grows the front from every border halfedge until no candidate is left.
  void grow() {
    markSmallLoops();
    compPending = true;
    compFaces = uint32_t(tri.size() / 3);
    pendingJoins.clear();
    // After the first round only the border near what changed is seeded:
    // elsewhere the last round left no admissible candidate. markSmallLoops
    // left the border halfedges in borderList, in increasing order (a copy:
    // push does not change the border, but the list is the front's).
    seeds.assign(borderList.begin(), borderList.end());
    for (const uint32_t he : seeds) {
      const uint32_t a = tri[he], b = tri[nextHe(he)];
      if (seedAll || touched[a] || touched[b]) push(he);
    }
    std::fill(touched.begin(), touched.end(), 0);
    seedAll = false;
    while (!queue.empty()) {
      const Entry e = queue.top();
      queue.pop();
      const uint32_t f = e.he / 3, i = e.he % 3;
      const uint32_t a = tri[3 * f + i], b = tri[3 * f + (i + 1) % 3];
      if (dead[f] || twin[e.he] != kNone) continue;  // no longer a border edge
      if (!admissible(a, b, e.w)) {
        push(e.he);
        continue;
      }
      // Frozen halfedges: their rules depend on w's use, so ask again. When
      // the answer differs, it is what push(e.he) would queue (the same
      // search in the same state), so it is queued as it is.
      if (frozen(e.he)) {
        Entry again;
        if (!stillBest(e, again)) {
          if (again.he != kNone) queue.push(again);
          continue;
        }
      }
      const uint32_t nf = addTriangle(b, a, e.w, e.tet);
      if (compPending)
        pendingJoins.push_back({nf, f});
      else
        joinComponents(nf, f);
      const uint8_t small = smallLoop[e.he];
      for (uint32_t k : {3 * nf + 1, 3 * nf + 2}) {
        smallLoop[k] = small;
        if (twin[k] == kNone) push(k);
      }
    }
  }

  // New face nf continues face f: same label, merged with the labels of
  // the faces it is glued to (sharing a vertex only does not join: a
  // pinch's fans are apart until a join glues them).
  // Only the twins in older faces count: those nf was glued to when added
  // (ensureComponents replays this later, when nf may have newer twins).
  void joinComponents(uint32_t nf, uint32_t f) const {
    comp.resize(tri.size() / 3, kNone);
    const uint32_t c = findComp(comp[f]);
    comp[nf] = c;
    for (int i = 0; i < 3; ++i) {
      const uint32_t g = twin[3 * nf + i];
      if (g != kNone && g / 3 < nf) parent[findComp(comp[g / 3])] = c;
      const uint32_t v = tri[3 * nf + i];
      if (vertFace[v] == kNone) vertFace[v] = nf;
    }
  }

  uint32_t addTriangle(uint32_t p, uint32_t q, uint32_t r, uint32_t tet = kNone) {
    const uint32_t nf = uint32_t(tri.size() / 3);
    tri.insert(tri.end(), {p, q, r});
    twin.insert(twin.end(), {kNone, kNone, kNone});
    added.push_back(1);
    dead.push_back(0);
    double n[3] = {0, 0, 0};
    faceNormalOk.push_back(normal(p, q, r, n));
    faceNormal.insert(faceNormal.end(), n, n + 3);
    faceTet.push_back(tet);
    smallLoop.insert(smallLoop.end(), {0, 0, 0});
    addEdge(p, q, 3 * nf);
    addEdge(q, r, 3 * nf + 1);
    addEdge(r, p, 3 * nf + 2);
    for (uint32_t v : {p, q, r}) ++useCount[v], touched[v] = 1;
    if (!faceHead.empty()) listFace(nf);
    return nf;
  }
  void removeTriangle(uint32_t f) {
    dead[f] = 1;
    for (int i = 0; i < 3; ++i) touched[tri[3 * f + i]] = 1;
    for (int i = 0; i < 3; ++i) {
      removeEdge(tri[3 * f + i], tri[3 * f + (i + 1) % 3]);
      --useCount[tri[3 * f + i]];
    }
  }

  // Border loops of at most maxEdges edges, each as its halfedges starting
  // at the loop's vertex of smallest rank, in rank order of that vertex.
  std::vector<std::vector<uint32_t>> shortLoops(uint32_t maxEdges) const {
    const std::vector<uint32_t>& origins = collectBorder();
    std::vector<std::vector<uint32_t>> loops;
    std::vector<uint32_t> loop;
    // Every border halfedge is walked once: a walk ends at a halfedge an
    // earlier walk took (a long loop, already given up).
    std::vector<uint8_t> walked(tri.size(), 0);
    for (const uint32_t origin : origins) {
      const uint32_t start = borderAt[origin];
      if (walked[start]) continue;
      loop.clear();
      bool closed = false;
      for (uint32_t he = start; loop.size() <= maxEdges;) {
        loop.push_back(he);
        walked[he] = 1;
        he = borderAt[tri[nextHe(he)]];
        if (he == kNone) break;
        if (he == start) {
          closed = true;
          break;
        }
        if (walked[he]) break;
      }
      if (!closed || loop.size() < 3 || loop.size() > maxEdges) continue;
      // Start at the vertex of smallest rank.
      size_t first = 0;
      for (size_t k = 1; k < loop.size(); ++k)
        if (rank[tri[loop[k]]] < rank[tri[loop[first]]]) first = k;
      std::rotate(loop.begin(), loop.begin() + long(first), loop.end());
      loops.push_back(loop);
    }
    std::sort(loops.begin(), loops.end(),
              [&](const std::vector<uint32_t>& x, const std::vector<uint32_t>& y) {
                return rank[tri[x[0]]] < rank[tri[y[0]]];
              });
    return loops;
  }

  // Opens the folds around the short loops the front and closeSlits left:
  // removes the triangles along them where that keeps every vertex a single
  // fan (at the third vertex the triangle ends its fan, or the fan is
  // closed), so that the next round can cover the place anew. Returns how
  // many triangles went.
  size_t openFolds(const std::vector<std::vector<uint32_t>>& loops) {
    size_t removed = 0;
    for (const auto& loop : loops)
      for (uint32_t he : loop) {
        const uint32_t f = he / 3;
        if (dead[f]) continue;
        const uint32_t x = tri[prevHe(he)];
        if (twin[he] != kNone) continue;  // no longer on the border
        const bool endsFan = twin[nextHe(he)] == kNone || twin[prevHe(he)] == kNone;
        if (borderOut[x] > 0 && !endsFan) continue;
        removeTriangle(f);
        // Around a slit closeSlits could not close, the same facets would
        // come back: they are banned from the next rounds.
        if (loop.size() <= options.banLoop) ban(f);
        ++removed;
      }
    return removed;
  }

  size_t run() {
    const size_t numFaces0 = tri.size() / 3;
    size_t foldLoops = std::numeric_limits<size_t>::max();
    for (uint32_t round = 0;; ++round) {
      grow();
      removePinches();
      removeDebris();
      if (options.closeSlits) closeSlits();
      if (round + 1 >= options.rounds) break;
      // Another round only while the short loops get fewer: the rounds
      // after that rebuild the same folds.
      const auto loops = shortLoops(options.foldLoop);
      if (loops.size() >= foldLoops) break;
      foldLoops = loops.size();
      if (openFolds(loops) == 0) break;
      // What is there now is vertex-manifold: the next pinch removal keeps it.
      std::fill(added.begin(), added.end(), 0);
    }
    compact();
    const size_t numFaces = tri.size() / 3;
    return numFaces > numFaces0 ? numFaces - numFaces0 : 0;
  }

  // Faces that lost a neighbour across an edge (removeEdge) since the last
  // removeDebris, which looks at all faces only the first time.
  std::vector<uint32_t> lostNeighbour;
  bool debrisAll = true;

  // Drops the face-connected components of fewer than
  // options.minComponentTriangles triangles (what the pinch removal cut
  // off), as the extraction does with its own debris. Returns how many
  // triangles went, added ones counted.
  // After the first call every component has at least that many triangles,
  // and the front's triangles are all glued to one (a continuation across a
  // border edge, a slit fan across its loop's edges), so a component can
  // only fall below it by losing triangles: it then holds a face that lost a
  // neighbour (lostNeighbour). Only those faces' components are searched,
  // each until it has the limit's worth of triangles or reaches one that
  // has (an earlier search that stopped: the small ones are gone). The
  // components dropped are the same; the order they go in changes no state
  // the front reads (counts, flags, the edge table's contents).
  size_t removeDebris() {
    const uint32_t numFaces = uint32_t(tri.size() / 3);
    std::vector<uint32_t> label(numFaces, kNone), members, stack, seeds;
    const bool all = debrisAll;
    debrisAll = false;
    seeds.swap(lostNeighbour);
    const size_t numSeeds = all ? numFaces : seeds.size();
    const size_t minSize = options.minComponentTriangles;
    size_t removed = 0;
    for (size_t s = 0; s < numSeeds; ++s) {
      const uint32_t f0 = all ? uint32_t(s) : seeds[s];
      if (f0 >= numFaces || dead[f0] || label[f0] != kNone) continue;
      members.clear();
      label[f0] = f0;
      stack.assign(1, f0);
      bool large = false;
      while (!stack.empty() && !large) {
        const uint32_t f = stack.back();
        stack.pop_back();
        members.push_back(f);
        if (!all && members.size() >= minSize) large = true;
        for (int i = 0; i < 3; ++i) {
          const uint32_t g = twin[3 * f + i];
          if (g == kNone) continue;
          if (label[g / 3] == kNone) {
            label[g / 3] = f0;
            stack.push_back(g / 3);
          } else if (label[g / 3] != f0) {
            large = true;  // another search's faces: a large component
          }
        }
      }
      if (large || members.size() >= minSize) continue;
      for (uint32_t f : members) {
        removed += added[f];
        removeTriangle(f);
      }
    }
    // This call's removals were of whole components: no live face lost a
    // neighbour.
    lostNeighbour.clear();
    return removed;
  }

  // Closes the border loops of 3 to options.slitLoop edges that no Delaunay
  // facet closed with a fan of triangles from one of their vertices (for 4
  // edges a -> b -> c -> d, a the vertex of smallest rank: over the diagonal
  // a-c, else b-d), when those triangles are not degenerate, fold by at most
  // maxCloseTurn against each neighbour and intersect no triangle of the
  // mesh (exact test, intersect.h). These are the only triangles of the stage that need not be
  // Delaunay facets. Returns how many were added.
  size_t closeSlits() {
    const auto loops = shortLoops(options.slitLoop);
    if (loops.empty()) return 0;
    // Intersection candidates: while the tests this call can make (at most
    // maxTests for a loop of n edges) keep the total within
    // options.slitScans,
    // each test scans the live faces (box overlap, then the exact test);
    // otherwise the grid is built, once, and kept for all rounds, the faces
    // added since inserted. Both give the same answer (whether any live face
    // intersects), so the output does not depend on which is used. Most
    // scans see a handful of tests (hippo2.ply: 2 over 8,500 faces), where
    // the grid's build was 6.6 M instructions and a scan is ~0.35 M.
    auto maxTests = [](size_t n) { return n == 3 ? 1 : n == 4 ? 4 : n * (n - 2); };
    size_t bound = 0;
    for (const auto& loop : loops) bound += maxTests(loop.size());
    const uint32_t numFaces = uint32_t(tri.size() / 3);
    if (!gridBuilt && scansDone + bound > options.slitScans) {
      grid.build(xyz, tri, dead, numFaces);
      gridBuilt = true;
      gridFaces = numFaces;
    }
    if (gridBuilt) {
      for (; gridFaces < numFaces; ++gridFaces)
        if (!dead[gridFaces]) grid.add(gridFaces);
      if (grid.stale()) grid.build(xyz, tri, dead, numFaces);
    }
    auto meetsMesh = [&](const uint32_t* v) {
      const Box3 box = faceBox(xyz, v);
      bool hit = false;
      if (!gridBuilt) {
        ++scansDone;
        const uint32_t faces = uint32_t(tri.size() / 3);
        for (uint32_t id = 0; id < faces && !hit; ++id)
          hit = !dead[id] && boxesOverlap(box, faceBox(xyz, &tri[3 * size_t(id)])) &&
                facesIntersect(xyz, v, &tri[3 * size_t(id)]);
        return hit;
      }
      grid.query(box, [&](uint32_t id) {
        if (!hit && !dead[id] && boxesOverlap(box, faceBox(xyz, &tri[3 * size_t(id)])) &&
            facesIntersect(xyz, v, &tri[3 * size_t(id)]))
          hit = true;
      });
      return hit;
    };
    // Not degenerate, no fold beyond maxCloseTurn against a neighbour across
    // its edges, no intersection with a live triangle.
    auto fits = [&](uint32_t p, uint32_t q, uint32_t r) {
      double n[3];
      if (!normal(p, q, r, n)) return false;
      const uint32_t v[3] = {p, q, r};
      for (int i = 0; i < 3; ++i) {
        const uint32_t g = edgeAt(v[(i + 1) % 3], v[i]);
        if (g == kNone) continue;
        const double* nG = &faceNormal[3 * size_t(g / 3)];
        if (faceNormalOk[g / 3] && n[0] * nG[0] + n[1] * nG[1] + n[2] * nG[2] < cosCloseTurn)
          return false;
      }
      return !meetsMesh(v);
    };
    auto add = [&](uint32_t p, uint32_t q, uint32_t r) {
      const uint32_t f = addTriangle(p, q, r);
      if (gridBuilt) {
        grid.add(f);
        ++gridFaces;
      }
    };
    size_t numAdded = 0;
    for (const auto& loop : loops) {
      bool open = true;  // still a border loop after the closings before it
      for (uint32_t he : loop)
        open = open && !dead[he / 3] && twin[he] == kNone;
      if (!open) continue;
      // Fans from the vertices in turn (the loop starts at its vertex of
      // smallest rank): apex u0 of u0 -> u1 -> ... -> u(n-1) gives the
      // triangles (u0, u(j+1), u(j)). For 4 edges the fans from a and b are
      // the two diagonals (the others repeat them).
      const uint32_t n = uint32_t(loop.size());
      for (uint32_t k = 0; k < (n == 3 ? 1 : n == 4 ? 2 : n); ++k) {
        auto u = [&](uint32_t j) { return tri[loop[(k + j) % n]]; };
        uint32_t made = 0;
        for (uint32_t j = 1; j + 1 < n; ++j) {
          const bool diagonal = j + 2 < n;  // edge u0-u(j+1) is new
          if (diagonal && (hasEdge(u(0), u(j + 1)) || hasEdge(u(j + 1), u(0)))) break;
          if (!fits(u(0), u(j + 1), u(j))) break;
          add(u(0), u(j + 1), u(j));
          ++made;
        }
        if (made == n - 2) {
          numAdded += made;
          break;
        }
        for (; made > 0; --made) undoLast();
      }
    }
    return numAdded;
  }

  // Takes back the newest triangle (closeSlits' last one: also in the grid).
  void undoLast() {
    const uint32_t f = uint32_t(tri.size() / 3 - 1);
    if (gridBuilt) {
      grid.undoLast();
      --gridFaces;
    }
    removeTriangle(f);
    if (!faceHead.empty())  // its nodes are the newest, at the heads of its vertices' lists
      for (int i = 2; i >= 0; --i) {
        faceHead[tri[3 * size_t(f) + i]] = faceNodes.back().second;
        faceNodes.pop_back();
      }
    tri.resize(3 * size_t(f));
    twin.resize(tri.size());
    added.pop_back();
    dead.pop_back();
    faceNormalOk.pop_back();
    faceNormal.resize(tri.size());
    faceTet.pop_back();
    smallLoop.resize(tri.size());
  }

  // Removes the dead triangles from `tri`.
  void compact() {
    size_t kept = 0;
    for (size_t f = 0; f < tri.size() / 3; ++f) {
      if (dead[f]) continue;
      for (int i = 0; i < 3; ++i) tri[3 * kept + i] = tri[3 * f + i];
      ++kept;
    }
    tri.resize(3 * kept);
  }

  // The faces at each vertex, for removePinches: a CSR of the faces there
  // at its first call with a pinch (faceOffset, faceAround; the memory of
  // the CSR it used to build per call, O(#F) a round) and per-vertex lists
  // (newest first) of the faces added since, kept up to date by addTriangle
  // and undoLast (which only takes back faces added after the CSR: those of
  // the closeSlits call it is in); dead faces stay listed.
  std::vector<uint32_t> faceOffset, faceAround;            // #P+1, #F*3 at the build
  std::vector<uint32_t> faceHead;                          // #P, node or kNone
  std::vector<std::pair<uint32_t, uint32_t>> faceNodes;  // (face, next node)
  void listFace(uint32_t f) {
    for (int i = 0; i < 3; ++i) {
      const uint32_t v = tri[3 * size_t(f) + i];
      faceNodes.push_back({f, faceHead[v]});
      faceHead[v] = uint32_t(faceNodes.size() - 1);
    }
  }

  // At every vertex left with several fans, keeps the fan that holds
  // extracted triangles (or, without any, the largest) and removes the added
  // triangles of the others; repeated while removals leave new pinches. The
  // extracted surface alone is vertex-manifold, so this ends.
  size_t removePinches() {
    std::vector<uint32_t> work;
    for (uint32_t v = 0; v < borderOut.size(); ++v)
      if (borderOut[v] > 1) work.push_back(v);
    if (work.empty()) return 0;
    if (faceHead.empty()) {
      faceOffset.assign(tets.numPoints + 1, 0);
      for (uint32_t v : tri) ++faceOffset[v + 1];
      for (size_t p = 0; p < tets.numPoints; ++p) faceOffset[p + 1] += faceOffset[p];
      faceAround.resize(tri.size());
      faceHead.assign(faceOffset.begin(), faceOffset.end() - 1);  // as the fill positions
      for (size_t k = 0; k < tri.size(); ++k) faceAround[faceHead[tri[k]]++] = uint32_t(k / 3);
      faceHead.assign(tets.numPoints, kNone);
    }
    size_t removed = 0;
    std::vector<uint32_t> faces, fan, stack, size, original;  // scratch, reused per vertex
    std::vector<std::array<uint32_t, 3>> key;
    while (!work.empty()) {
      const uint32_t v = work.back();
      work.pop_back();
      if (borderOut[v] <= 1) continue;
      faces.clear();
      for (uint32_t k = faceOffset[v]; k < faceOffset[v + 1]; ++k)
        if (!dead[faceAround[k]]) faces.push_back(faceAround[k]);
      for (uint32_t n = faceHead[v]; n != kNone; n = faceNodes[n].second)
        if (!dead[faceNodes[n].first]) faces.push_back(faceNodes[n].first);
      std::sort(faces.begin(), faces.end());  // in face order, as a pass over the faces lists them
      // Fans: triangles at v joined across their edges at v.
      fan.assign(faces.size(), kNone);
      size.clear();
      original.clear();
      key.clear();
      for (size_t s0 = 0; s0 < faces.size(); ++s0) {
        if (fan[s0] != kNone) continue;
        const uint32_t id = uint32_t(size.size());
        size.push_back(0);
        original.push_back(0);
        key.push_back({kNone, kNone, kNone});
        fan[s0] = id;
        stack.assign(1, uint32_t(s0));
        while (!stack.empty()) {
          const uint32_t s1 = stack.back();
          stack.pop_back();
          const uint32_t f = faces[s1];
          ++size[id];
          original[id] += added[f] ? 0 : 1;
          key[id] = std::min(key[id], rankKey(tri[3 * f], tri[3 * f + 1], tri[3 * f + 2]));
          for (int i = 0; i < 3; ++i) {
            const uint32_t p = tri[3 * f + i], q = tri[3 * f + (i + 1) % 3];
            if (p != v && q != v) continue;
            const uint32_t g = twin[3 * f + i];
            if (g == kNone) continue;
            const auto it = std::find(faces.begin(), faces.end(), g / 3);
            const size_t s2 = size_t(it - faces.begin());
            if (it != faces.end() && fan[s2] == kNone) {
              fan[s2] = id;
              stack.push_back(uint32_t(s2));
            }
          }
        }
      }
      uint32_t keep = 0;
      for (uint32_t id = 1; id < size.size(); ++id) {
        const auto better = [&](uint32_t x, uint32_t y) {  // is fan x better than fan y?
          if ((original[x] > 0) != (original[y] > 0)) return original[x] > 0;
          if (size[x] != size[y]) return size[x] > size[y];
          return key[x] < key[y];
        };
        if (better(id, keep)) keep = id;
      }
      for (size_t s1 = 0; s1 < faces.size(); ++s1) {
        const uint32_t f = faces[s1];
        if (fan[s1] == keep || !added[f]) continue;
        if (options.banPinched) ban(f);
        removeTriangle(f);
        ++removed;
        for (int i = 0; i < 3; ++i)
          if (borderOut[tri[3 * f + i]] > 1) work.push_back(tri[3 * f + i]);
      }
    }
    return removed;
  }
};

}  // namespace


size_t advanceFront(const double* xyz, const TetMesh& tets, const std::vector<uint8_t>& boundary,
                    const FrontOptions& options, std::vector<uint32_t>& tri,
                    std::vector<uint32_t>&& rank, std::vector<double>&& nearest2,
                    std::vector<uint32_t>&& faceTet) {
  if (tri.empty()) return 0;
  Front front(xyz, tets, options, boundary, tri);
  if (!front.buildEdges()) return 0;
  front.rank = std::move(rank);
  front.nearest2 = std::move(nearest2);
  front.faceTet = std::move(faceTet);
  front.build();
  return front.run();
}

}  // namespace crustfill
