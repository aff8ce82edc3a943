// 3D Delaunay tetrahedralization by incremental Bowyer-Watson insertion.
//
// Sources: A. Bowyer, "Computing Dirichlet tessellations", Comput. J. 24
// (1981); D. F. Watson, "Computing the n-dimensional Delaunay tessellation",
// Comput. J. 24 (1981); N. Amenta, S. Choi, G. Rote, "Incremental
// constructions con BRIO", SoCG 2003 (insertion order); O. Devillers,
// S. Pion, M. Teillaud, "Walking in a triangulation", IJFCS 13 (2002)
// (visibility walk); O. Devillers, M. Teillaud, "Perturbations for Delaunay
// and weighted Delaunay 3D triangulations", CGTA 44 (2011) (symbolic
// perturbation, which makes the output unique). The flat array layout
// follows B. Levy's geogram Delaunay3d and CGAL's Triangulation_3 infinite
// vertex convention.
//
// What it does: merges exact duplicates (first input index wins), orders the
// distinct points by BRIO rounds on a Hilbert curve, builds a first
// tetrahedron and four infinite ones, then inserts each point: a visibility
// walk from the last created tetrahedron finds one tetrahedron in conflict,
// the cavity (all tetrahedra whose perturbed circumsphere contains the
// point) grows through adjacency, and is replaced by the star of the point:
//
//      cavity boundary face F = (a, b, c), old outside neighbour N:
//
//          a-------c              a-------c
//           \  old / \             \ \   / \       each boundary face gets a
//            \tets/   \     ->      \  p    \      new tet (F, p); new tets
//             \  /  N  \             \ | /  N \     are linked to N across F
//              b--------             b--------     and to each other across
//                                                  the edges of F (p, edge)
//
// An infinite tetrahedron (a, b, c, inf) is in conflict with p when p is
// strictly beyond its hull facet; when p is on the facet's plane it is in
// conflict exactly when the finite tetrahedron across the facet is (the
// limit of its circumsphere), which keeps the perturbed triangulation
// consistent on coplanar hull facets.
//
// Not supported: more than kMaxPoints points; coordinates outside the range
// of predicates.h (rejected with InvalidArgument); inputs with no
// tetrahedralization (all collinear or coplanar, fewer than 4 distinct
// points) give their status. Single-threaded.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>
#include <new>
#include <numeric>
#include <string>
#include <vector>
#if defined(__SSE2__) && !defined(__EMSCRIPTEN__)
#include <emmintrin.h>
#elif defined(__wasm_simd128__)
#include <wasm_simd128.h>
#endif

#include "crustfill/crustfill.h"
#include "debug_assert.h"
#include "predicates.h"
#include "prefault.h"
#include "spatial_sort.h"
#include "tet_mesh.h"

namespace crustfill {

bool TetMesh::isInfinite(size_t t) const {
  return tet::infinitePosition(&tetVerts[4 * t]) >= 0;
}

namespace {

using tet::faceOfRef;
using tet::faceRef;
using tet::kFaceVertex;
using tet::tetOfRef;

// Face references are 4 * t + f in uint32: at most 2^30 tetrahedra, about
// 6.7 per point for uniform points, plus a margin.
constexpr size_t kMaxPoints = 100000000;

// Inside the builder the top bit of a vertex entry is a flag, so the state of
// a tetrahedron costs no memory and shares the cache line of its vertices
// (and, in the builder's records below, of its neighbours):
// bit 31 of vertex 0 = in the cavity, of vertex 1 = tested, not in conflict,
// of vertex 2 = free slot. Vertex ids are below 2^31 - 1 (kMaxPoints) and the
// infinite vertex is kBuilderInfinite until compaction.
constexpr uint32_t kFlag = 0x80000000u;
constexpr uint32_t kVertexMask = 0x7FFFFFFFu;
constexpr uint32_t kBuilderInfinite = 0x7FFFFFFFu;
enum FlagSlot : int { kInCavity = 0, kOutside = 1, kFree = 2 };

// The star's faces around p: a new tetrahedron has p at local vertex f and
// the boundary face's vertices a_m = kFaceVertex[f][m]; its face k = a_m is
// (f, x, y) with the directed edge x -> y = a_(m+2) -> a_(m+1) (indices mod
// 3) after f in that face's cyclic order (kFaceVertex[k]), checked below.
// The tetrahedron across face k lists the same three vertices in the
// opposite cyclic order, so when it has p at its own local f it holds y -> x.
// As one rule for every f, the linking needs no table per f: the local
// numbers of a_0, a_1, a_2 stay in registers.
constexpr bool starRuleHolds() {
  for (int f = 0; f < 4; ++f) {
    for (int m = 0; m < 3; ++m) {
      const int k = kFaceVertex[f][m], x = kFaceVertex[f][(m + 2) % 3],
                y = kFaceVertex[f][(m + 1) % 3];
      const int* face = kFaceVertex[k];
      int at = 0;
      while (face[at] != f) ++at;
      if (face[(at + 1) % 3] != x || face[(at + 2) % 3] != y) return false;
    }
  }
  return true;
}
static_assert(starRuleHolds(), "the star's edge rule of kFaceVertex");

// Local numbers of the cavity boundary's vertices (one byte per point, kNoLocal
// when unnumbered): 0..kMaxLocal-1, the star table's entry for the pair (x, y)
// at x * kLocalStride + y. A boundary with more vertices links through the
// hash; the vertices it leaves unnumbered keep kNoLocal = kMaxLocal, the last
// row and column, where nothing reads: the table has kStarTableSize entries,
// up to the pair (kNoLocal, kNoLocal), 16 KB. (kNoLocal was 0xFF until session
// 10, which made the table 65 KB: on the 325-point half scan that took the
// heap's top over glibc's trim threshold, so every run gave its pages back
// and faulted them in again, ~0.05 of its 0.35 ms.) The rows of a typical
// cavity span 2-5 KB (4-20 KB with the stride of 256 of session 5, a 4 KB page
// per row in use): more than 63 boundary vertices are rare (100k sphere 54 of
// 100k insertions, radar 6 of 21k, the 100k cube none).
constexpr size_t kLocalStride = 64;
constexpr uint32_t kMaxLocal = kLocalStride - 1;
constexpr uint8_t kNoLocal = uint8_t(kMaxLocal);
constexpr size_t kStarTableSize = size_t(kNoLocal) * kLocalStride + kNoLocal + 1;

// kEdgeWithout[f][k]: the two local vertices other than f and k (k != f).
constexpr uint8_t kEdgeWithout[4][4][2] = {
    {{0, 0}, {2, 3}, {1, 3}, {1, 2}},
    {{2, 3}, {0, 0}, {0, 3}, {0, 2}},
    {{1, 3}, {0, 3}, {0, 0}, {0, 1}},
    {{1, 2}, {0, 2}, {0, 1}, {0, 0}},
};

std::string pointName(size_t i) {
  return "point " + std::to_string(i);
}

// Index of the first point with the same coordinates (-0 equals +0), by an
// open-addressing hash table. O(n) expected.
size_t mergeDuplicates(const double* xyz, size_t n, std::vector<uint32_t>& rep) {
  resizePrefaulted(rep, n);
  size_t cap = 16;
  while (cap < 2 * n) cap *= 2;
  std::vector<uint32_t> table;
  assignPrefaulted(table, cap, kInfiniteVertex);
  size_t merged = 0;
  for (size_t i = 0; i < n; ++i) {
    const double* p = xyz + 3 * i;
    uint64_t h = 0x243f6a8885a308d3ull;
    for (int k = 0; k < 3; ++k) {
      double v = p[k] + 0.0;  // -0 -> +0
      uint64_t bits;
      std::memcpy(&bits, &v, sizeof bits);
      h = (h ^ bits) * 0x9e3779b97f4a7c15ull;
      h ^= h >> 29;
    }
    size_t slot = size_t(h) & (cap - 1);
    for (;;) {
      uint32_t j = table[slot];
      if (j == kInfiniteVertex) {
        table[slot] = uint32_t(i);
        rep[i] = uint32_t(i);
        break;
      }
      const double* q = xyz + 3 * size_t(j);
      if (q[0] == p[0] && q[1] == p[1] && q[2] == p[2]) {
        rep[i] = j;
        ++merged;
        break;
      }
      slot = (slot + 1) & (cap - 1);
    }
  }
  return merged;
}

bool collinear(const double* a, const double* b, const double* c) {
  return orient2dProjected(a, b, c, 0) == 0 && orient2dProjected(a, b, c, 1) == 0 &&
         orient2dProjected(a, b, c, 2) == 0;
}

// A reusable stack whose push is a compare and a store (std::vector's
// push_back is not always inlined into the insertion loop); grows out of line.
template <class T>
class Stack {
 public:
  void clear() { n_ = 0; }
  void push(const T& x) {
    if (n_ == buf_.size()) grow();
    buf_[n_++] = x;
  }
  T pop() { return buf_[--n_]; }
  bool empty() const { return n_ == 0; }
  size_t size() const { return n_; }
  T& operator[](size_t i) { return buf_[i]; }
  T* begin() { return buf_.data(); }
  T* end() { return buf_.data() + n_; }
  T& back() { return buf_[n_ - 1]; }
  // Room for `total` entries in all without growing (keeps the entries up
  // to the capacity, not only the first size(): see setSize).
  void reserve(size_t total) {
    if (total > buf_.size()) grow(total);
  }
  size_t capacity() const { return buf_.size(); }
  // Sets the size to n (within reserve's room), for a caller that wrote
  // the entries through begin() with its own top pointer (searchCavity()).
  void setSize(size_t n) { n_ = n; }

 private:
  __attribute__((noinline)) void grow(size_t atLeast = 0) {
    buf_.resize(std::max({size_t(64), 2 * buf_.size(), atLeast}));
  }
  std::vector<T> buf_;
  size_t n_ = 0;
};

// The builder's two layouts of its tetrahedra. Both give the same slots, so
// the same output (tests/delaunay3d_test.cpp compares them); each has four
// vertex entries (with the flags) and four neighbours' face references per
// tetrahedron, and two buffers that compact() leaves as the TetMesh's
// tetVerts and tetNeighbors:
//
// TetArrays, natively: those two arrays from the start. A visit reads a
// line of each, the second one prefetched.
//
// TetRecords, in wasm: one record of 8 words per tetrahedron, the vertices
// then the neighbours, 32 bytes aligned to 32, so a visit (the flags, the
// vertices, then the neighbours of a tetrahedron that joins the cavity)
// touches one cache line. WebAssembly has no prefetch, and with two arrays
// most of the cavity search's time in wasm was the wait on the second line
// (docs/benchmarks.md, sessions 11 and 12: 190k torus 17% less CPU time
// under Node with records). The records of even tetrahedra fill one buffer
// and those of odd ones the other, so the conversion to the two arrays is in
// place (compact()): the second half of even record k (the neighbours of
// 2k) trades places with the first half of odd record k (the vertices of
// 2k + 1), and each buffer is then its array; the peak memory is that of the
// two arrays. The price is a select of the buffer on every access, on the
// path of the search's dependent loads: natively, where the prefetch hides
// the second line, records ran 7-11% slower (100k sphere, 190k torus).
struct TetArrays {
  static constexpr bool kRecords = false;
  uint32_t* verts;  // 4 t .. 4 t + 3: tetrahedron t's vertex entries
  uint32_t* nbrs;   // 4 t + f: the face reference across face f of t
  uint32_t* vertsOf(uint32_t t) const { return verts + 4 * size_t(t); }
  uint32_t* nbrsOf(uint32_t t) const { return nbrs + 4 * size_t(t); }
  // The same, given v = vertsOf(t) (TetRecords derive it from v).
  uint32_t* nbrsOf(uint32_t t, uint32_t* /*v*/) const { return nbrsOf(t); }
  const uint32_t* nbrsOf(uint32_t t, const uint32_t* /*v*/) const { return nbrsOf(t); }
  // The vertex entries of the tetrahedron of face reference r (4 t + f).
  uint32_t* vertsOfRef(uint32_t r) const { return verts + size_t(r & ~3u); }
  // The neighbour entry of face reference r.
  uint32_t& nbr(uint32_t r) const { return nbrs[r]; }
};

struct TetRecords {
  static constexpr bool kRecords = true;
  uint32_t* even;  // the first record (32-byte aligned) of each buffer
  uint32_t* odd;
  uint32_t* vertsOf(uint32_t t) const { return ((t & 1) ? odd : even) + 8 * size_t(t >> 1); }
  uint32_t* nbrsOf(uint32_t t) const { return vertsOf(t) + 4; }
  uint32_t* nbrsOf(uint32_t /*t*/, uint32_t* v) const { return v + 4; }
  const uint32_t* nbrsOf(uint32_t /*t*/, const uint32_t* v) const { return v + 4; }
  uint32_t* vertsOfRef(uint32_t r) const { return ((r & 4) ? odd : even) + size_t(r & ~7u); }
  // vertsOfRef(r) + 4 + faceOfRef(r).
  uint32_t& nbr(uint32_t r) const { return ((r & 4) ? odd : even)[size_t(r & ~4u) + 4]; }
};

template <class Tets>
class Builder {
 public:
  // xyz: the points, all inside the box [lo, hi] (for insphere's semi-static
  // bound). even, odd: the two buffers of Tets (TetArrays: the vertices and
  // the neighbours), left as the TetMesh's tetVerts and tetNeighbors by
  // compact().
  Builder(const double* xyz, const double* lo, const double* hi, std::vector<uint32_t>& even,
          std::vector<uint32_t>& odd)
      : xyz_(xyz),
        even_(even),
        odd_(odd) {
    insphere_.boxBound = insphereBoxBound(lo, hi);
    orientBoxBound_ = orient3dBoxBound(lo, hi);
    for (int k = 0; k < 3; ++k) insphere_.centre[k] = 0.5 * (lo[k] + hi[k]);
  }

  void reserve(size_t numPoints) {
    numPoints_ = numPoints;
    // The infinite vertex is numbered at the last entry.
    assignPrefaulted(localId_, numPoints + 1, kNoLocal);
    // Not initialised, not prefaulted: every entry read was written by the
    // same insertion (insert()), and a typical cavity writes the first rows
    // only (2-5 KB of the 65 KB), so only those pages are ever mapped. The
    // zeroing resize had written all 65 KB on every call.
    edgeByLocal_.reset(new uint32_t[kStarTableSize]);
    const size_t words = bufferWords(initialTetReservation(numPoints));
    reserveBuffer(even_, evenPad_, words, 0);
    reserveBuffer(odd_, oddPad_, words, 0);
  }

  // Tetrahedron slots reserved before the first insertion: 7 per point,
  // enough for uniform points (cube 6.75 with the infinite ones, sphere
  // 5.02). Natively the pages of a reservation are only mapped when written,
  // so an oversized one costs nothing and one that is outgrown early (the
  // probe in growArrays) is cheap to leave. Under Emscripten the heap never
  // shrinks and a freed block stays a hole of the wasm memory: the 7 per point
  // that the 951k torus outgrew (21.7 per point) remained a 213 MB hole beside
  // the final arrays. There, from kProbeMinPoints on, only the probe's rounds
  // (about 1/32 of the points, plus one chunk of growth) are reserved, and the
  // probe reserves the rest once.
  static size_t initialTetReservation(size_t numPoints) {
    size_t all = numPoints * 7 + 64;
#ifdef __EMSCRIPTEN__
    if (numPoints >= kProbeMinPoints) return std::min(all, numPoints * 7 / 32 + 65536);
#endif
    return all;
  }

  // The first tetrahedron (a, b, c, d), orient3d > 0, and its four infinite
  // neighbours.
  void start(uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
    uint32_t t0 = newTet();
    uint32_t inf[4];
    for (int f = 0; f < 4; ++f) inf[f] = newTet();
    uint32_t* v = tets_.vertsOf(t0);
    v[0] = a, v[1] = b, v[2] = c, v[3] = d;
    for (int f = 0; f < 4; ++f) {
      uint32_t* w = tets_.vertsOf(inf[f]);
      for (int i = 0; i < 4; ++i) w[i] = v[i];
      w[f] = kBuilderInfinite;
      // Swapping two facet vertices flips the facet: outside is positive.
      std::swap(w[kFaceVertex[f][0]], w[kFaceVertex[f][1]]);
    }
    // Link the five tetrahedra. Their five vertices are a, b, c, d and the
    // infinite one, each tetrahedron has four of them, so any two share
    // exactly one face: the one opposite the vertex that the other lacks.
    // (Matching all 20 faces by sorted vertex triples took 133k instructions
    // and 1.3k mispredicted branches, a third of the fixed costs on the
    // 325-point half scan.)
    const uint32_t all[5] = {t0, inf[0], inf[1], inf[2], inf[3]};
    for (int i = 0; i < 5; ++i) {
      for (int j = i + 1; j < 5; ++j) {
        const int fs = vertexNotIn(all[i], all[j]), fu = vertexNotIn(all[j], all[i]);
        tets_.nbr(faceRef(all[i], fs)) = faceRef(all[j], fu);
        tets_.nbr(faceRef(all[j], fu)) = faceRef(all[i], fs);
      }
    }
    last_ = t0;
    // The first tetrahedron's centroid (rounded) is inside every later hull,
    // which only grows: the hull walk's centre of projection.
    for (int k = 0; k < 3; ++k) {
      interior_[k] = 0.25 * (pt(a)[k] + pt(b)[k] + pt(c)[k] + pt(d)[k]);
    }
  }

  // Out of line on purpose: this function holds no object with a
  // destructor, so under Emscripten's JS exceptions (-fexceptions) its calls
  // into the predicates are plain calls. Inlined into triangulate(), whose
  // vectors need cleanup, every predicate call became an invoke_* round trip
  // through JavaScript. Its three parts, the walk, the cavity search and the
  // star, are out of line too, so that a profile (perf natively, V8's
  // --perf-basic-prof or --cpu-prof in wasm) gives each its own time: on
  // the 190k torus the search is 2.8x native's time in wasm, the walk 1.4x,
  // the star 1.6x (docs/benchmarks.md, session 11). The three calls per point
  // cost 0.2% more instructions natively, none in wasm (47k torus).
  __attribute__((noinline)) void insert(uint32_t pi) {
    const double* p = tet::point(xyz_, pi);
    inserted_ = pi;
    const uint32_t t0 = locate(p);
    CRUSTFILL_DEBUG_ASSERT(inConflict(t0, p));
    const uint32_t numLocal = searchCavity(t0, pi);
    buildStar(t0, numLocal);
  }

  // The cavity of p = point pi from t0, in conflict with it (cavity_, its
  // boundary faces in boundary_, the tested tetrahedra outside it in
  // touched_), with the boundary's vertices numbered (localId_, localVerts_);
  // returns how many were numbered.
  __attribute__((noinline)) uint32_t searchCavity(uint32_t t0, uint32_t pi) {
    const double* p = tet::point(xyz_, pi);
    cavity_.clear();
    boundary_.clear();
    touched_.clear();
    // The cavity holds face references 4 u + g: u joined through its face
    // g, so all of u's vertices but vertex g are those of the tetrahedron
    // it joined from (t0: its face 0, all four vertices numbered first).
    cavity_.push(faceRef(t0, 0));
    setFlag(t0, kInCavity);
    // No tetrahedron is allocated during the search: raw pointers stay valid.
    const Tets tets = tets_;
    // Prefetches: a tetrahedron's neighbour references when it joins the
    // cavity (TetArrays; TetRecords have them on the line of the flags, read
    // already), its neighbours' vertex entries (the flags) one tetrahedron
    // ahead of its turn in the queue; the cube's search otherwise waits on
    // these loads (perf: the flag test after the load took 13% of insert).
    // In wasm they are touch loads (see touch()): 190k torus 2-8% less wall
    // time under Node on the quiet machine (10-20% in loaded runs), 100k
    // cube no clear change.
    uint32_t touched = 0;  // the touch loads' sum (see touch())
    uint8_t* const localId = localId_.data();
    const uint32_t lastId = uint32_t(localId_.size() - 1);  // the infinite vertex's entry
    uint32_t numLocal = 0;
    // Gives vertex u the next local number when it has none (see the loop).
    auto number = [&](uint32_t u) {
      uint8_t* l = localId + std::min(u, lastId);
      const uint32_t had = *l;
      const uint32_t fresh = uint32_t(had == kNoLocal) & uint32_t(numLocal < kMaxLocal);
      localVerts_[numLocal] = u;  // kept when fresh (numLocal advances)
      *l = uint8_t(fresh ? numLocal : had);
      numLocal += fresh;
    };
    for (int j = 0; j < 4; ++j) number(tets_.vertsOf(t0)[j] & kVertexMask);
    // Room in the three stacks, checked once per cavity tetrahedron: each
    // tetrahedron pushes at most four entries on each, so before the i-th
    // they hold at most 4 i + 1 (the cavity: t0 and up to four per
    // tetrahedron) and 4 i + 5 entries leave room for its pushes (a top entry
    // is written before the test that keeps it).
    // (Three room checks per tetrahedron were 2.5% of kitten's
    // instructions.)
    //
    // The three stacks are pushed through local top pointers (cur: the next
    // cavity tetrahedron to visit), their sizes stored back after the loop;
    // limit is the first cur at which the room is grown. Kept in the
    // members, the stacks' pointers and sizes were reloaded after every
    // store that may alias them (the byte stores of the numbering, the
    // boundary face's memcpy) and after every call out of line; tops
    // instead of a base and a count keep one register per stack (base and
    // count made g++ spill: +0.7% instructions on the 100k cube).
    uint32_t* cur = cavity_.begin();
    uint32_t* cavTop = cur + 1;
    uint32_t* tchTop = touched_.begin();
    BoundaryFace* bndTop = boundary_.begin();
    auto limitOf = [&](uint32_t* base) {
      const size_t room = std::min({cavity_.capacity(), touched_.capacity(), boundary_.capacity()});
      return base + (room < 5 ? 0 : (room - 5) / 4 + 1);
    };
    uint32_t* limit = limitOf(cur);
    for (; cur < cavTop; ++cur) {
      if (cur >= limit) {
        const size_t i = size_t(cur - cavity_.begin()), nc = size_t(cavTop - cavity_.begin());
        const size_t nt = size_t(tchTop - touched_.begin()), nb = size_t(bndTop - boundary_.begin());
        cavity_.reserve(8 * i + 8);
        touched_.reserve(8 * i + 8);
        boundary_.reserve(8 * i + 8);
        cur = cavity_.begin() + i, cavTop = cavity_.begin() + nc;
        tchTop = touched_.begin() + nt, bndTop = boundary_.begin() + nb;
        limit = limitOf(cavity_.begin());
      }
      const uint32_t t = tetOfRef(*cur);
      if (cur + 1 < cavTop) {
        const uint32_t* next = tets.nbrsOf(tetOfRef(cur[1]));
        for (int f = 0; f < 4; ++f) touched += touch(tets.vertsOfRef(next[f]));
      }
      // The faces whose neighbour is not in the cavity yet, as a bit mask
      // from the four flags at once, then a loop over its bits; the
      // bookkeeping of a tested neighbour (into the cavity, or marked outside
      // with a boundary face) is done without branching on the test's
      // answer. A test of each face's flag mispredicted ~0.8 times per face
      // (kitten: 64 of the 132 mispredictions per point were in this loop):
      // which neighbours are already in the cavity follows no pattern.
      // The faces are still visited in increasing order, so the cavity and
      // its boundary come out in the same order as one test per face.
      const uint32_t* vt = tets.vertsOf(t);
      const uint32_t* nt = tets.nbrsOf(t, vt);
      uint32_t row[4];  // t's vertices without the flags: each boundary face's start
      for (int j = 0; j < 4; ++j) row[j] = vt[j] & kVertexMask;
      // t's vertices get their local numbers for the star here: they are
      // the vertices of the cavity's boundary (no vertex lies inside a
      // cavity), and the numbering is a chain of dependent loads and stores
      // (a vertex's entry is read right after a face before wrote it) that
      // here runs beside the predicates' arithmetic; in the star's loop it
      // was the critical path (half: a sixth of insert's time in perf on
      // the three lines of the numbering). Only the vertex opposite the face
      // t joined by can be new: the other three are vertices of the
      // tetrahedron it joined from, numbered when that one was visited, so
      // the numbers come out in the same order as when all four were
      // numbered here (until session 16: 3 of every 4 lookups found a
      // number; v-fandisk -3.3% instructions). A vertex met for the first
      // time gets the next number, without a branch: a sixth of the tests
      // are first meetings, in no pattern the predictor learns (kitten: 14
      // mispredictions per point on this test).
      number(row[faceOfRef(*cur)]);
      unsigned inCavity = 0, known = 0;  // of the neighbours: in the cavity, known outside
      uint32_t* nv[4];                    // the neighbours' vertex entries
#if defined(__SSE2__) && !defined(__EMSCRIPTEN__)
      // The two flag words of each neighbour (entries kInCavity = 0 and
      // kOutside = 1) in the lanes of two vectors, then each mask as the
      // sign bits of one shuffle: 8 instructions for the 16 of four
      // neighbours' shifts and ors (session 16: v-elephant -2.2% instructions).
      static_assert(kInCavity == 0 && kOutside == 1, "the lanes of the flag words");
      for (int f = 0; f < 4; ++f) nv[f] = tets.vertsOfRef(nt[f]);
      const __m128 w01 = _mm_castsi128_ps(
          _mm_unpacklo_epi64(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(nv[0])),
                             _mm_loadl_epi64(reinterpret_cast<const __m128i*>(nv[1]))));
      const __m128 w23 = _mm_castsi128_ps(
          _mm_unpacklo_epi64(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(nv[2])),
                             _mm_loadl_epi64(reinterpret_cast<const __m128i*>(nv[3]))));
      inCavity = unsigned(_mm_movemask_ps(_mm_shuffle_ps(w01, w23, _MM_SHUFFLE(2, 0, 2, 0))));
      known = unsigned(_mm_movemask_ps(_mm_shuffle_ps(w01, w23, _MM_SHUFFLE(3, 1, 3, 1))));
#elif defined(__wasm__)
      // wasm (little-endian): each neighbour's two flag words as one i64
      // load, kInCavity's flag at bit 31 and kOutside's at bit 63; one shift
      // and one and move them to bits f and 32 + f, and the two masks are the
      // halves of the or. V8 (x64, one register per i64): 4 loads, 4 shifts,
      // 4 ands with their 64-bit constants, 3 ors and a shift, where the form
      // below was 8 loads, 8 shifts, 6 ands and 6 ors (session 16: Node's
      // instructions on the 100k cube -0.2%; the SIMD forms were slower).
      static_assert(kInCavity == 0 && kOutside == 1, "the halves of the flag words");
      uint64_t both = 0;
      for (int f = 0; f < 4; ++f) {
        uint32_t* vu = nv[f] = tets.vertsOfRef(nt[f]);
        uint64_t w;
        std::memcpy(&w, vu, sizeof w);
        both |= (w >> (31 - f)) & (0x100000001ull << f);
      }
      inCavity = uint32_t(both);
      known = uint32_t(both >> 32);
#else
      for (int f = 0; f < 4; ++f) {
        uint32_t* vu = nv[f] = tets.vertsOfRef(nt[f]);
        inCavity |= (vu[kInCavity] >> 31) << f;
        known |= (vu[kOutside] >> 31) << f;
      }
#endif
      for (unsigned todo = inCavity ^ 0xFu; todo != 0; todo &= todo - 1) {
        const int f = __builtin_ctz(todo);
        const uint32_t ref = nt[f], u = tetOfRef(ref);
        bool conflict = false;
        if (!((known >> f) & 1)) {
          uint32_t* vu = nv[f];
          conflict = inConflict(tets, u, vu, p);
          // Both flag words are written, the answer in the values: a store
          // whose address waited for the predicate kept the loads of the
          // next tetrahedra's flags (often u's) from going ahead of it.
          vu[kInCavity] |= uint32_t(conflict) << 31;
          vu[kOutside] |= uint32_t(!conflict) << 31;
          *cavTop = ref;
          cavTop += conflict;
          *tchTop = u;
          tchTop += !conflict;
          // Needed only if it joined; no branch.
          if (!Tets::kRecords) touched += touch(tets.nbrsOf(u));
        }
        BoundaryFace& b = *bndTop;
        std::memcpy(b.v, row, sizeof row);
        b.v[f] = pi;
        b.f = uint16_t(f);
        b.outside = ref;
        bndTop += !conflict;
      }
    }
    cavity_.setSize(size_t(cavTop - cavity_.begin()));
    touched_.setSize(size_t(tchTop - touched_.begin()));
    boundary_.setSize(size_t(bndTop - boundary_.begin()));
    touchSink_ += touched;
    for (uint32_t u : touched_) tets.vertsOf(u)[kOutside] &= kVertexMask;
    return numLocal;
  }

  // Replaces the cavity found by searchCavity() from t0 by the star of its
  // point, numLocal boundary vertices numbered.
  __attribute__((noinline)) void buildStar(uint32_t t0, uint32_t numLocal) {
    uint8_t* const localId = localId_.data();
    const uint32_t lastId = uint32_t(localId_.size() - 1);  // the infinite vertex's entry
    // Read before t0's slot is reused (see last_ below).
    const bool seekInfinite = isInfinite(tets_.vertsOf(t0));
    // The star: one new tetrahedron per boundary face, linked to the outside
    // across the face, and to its three neighbours around p by the boundary
    // edges: each directed edge x -> y of a new face (p, x, y) is written to
    // edgeByLocal_[x, y] by the local numbers of x and y; the neighbour's
    // face holds y -> x. Every entry read was written by this insertion (the
    // boundary is a closed surface), so the table is never cleared.
    //
    // The slots first, in newTet()'s order as if the cavity had been freed
    // first (its tetrahedra, last freed first, then the free list's, then
    // fresh ones): loops instead of newTet()'s test of the free list per
    // face, which mispredicted once per insertion where the list ran dry;
    // the cavity's slots taken directly (a push and a pop each until
    // session 16), only those left over go to the free list, in the same
    // order as before. No allocation below, so the writes go through raw
    // pointers (the byte stores of the local numbers would otherwise make
    // the compiler reload every vector's data pointer after each one).
    BoundaryFace* const faces = boundary_.begin();
    const size_t numFaces = boundary_.size();
    const uint32_t* const cavity = cavity_.begin();
    const size_t numCavity = cavity_.size();
    const size_t direct = std::min(numCavity, numFaces);
    for (size_t i = 0; i < direct; ++i) faces[i].tet = tetOfRef(cavity[numCavity - 1 - i]);
    for (size_t i = 0; i + direct < numCavity; ++i) {
      setFlag(tetOfRef(cavity[i]), kFree);
      free_.push(tetOfRef(cavity[i]));
    }
    const size_t reused = direct + std::min(free_.size(), numFaces - direct);
    for (size_t i = direct; i < reused; ++i) faces[i].tet = free_.pop();
    for (size_t i = reused; i < numFaces; ++i) faces[i].tet = newSlot();
    const Tets tets = tets_;
    uint32_t* edges = edgeByLocal_.get();
    for (size_t i = 0; i < numFaces; ++i) {
      BoundaryFace& b = faces[i];
      const uint32_t n = b.tet;
      uint32_t* v = tets.vertsOf(n);
      std::memcpy(v, b.v, sizeof b.v);  // one 16-byte move (the loop was four)
      tets.nbrsOf(n, v)[b.f] = b.outside;
      tets.nbr(b.outside) = faceRef(n, b.f);
      // The face's local numbers (given in the cavity search).
      const int* a = kFaceVertex[b.f];
      uint32_t local[3];  // of a_0, a_1, a_2
      for (int m = 0; m < 3; ++m) local[m] = localId[std::min(b.v[a[m]], lastId)];
      // Face a_m holds a_(m+2) -> a_(m+1) (starRuleHolds); its neighbour
      // around p writes the reverse pair, read back in the second loop.
      const uint32_t r = faceRef(n, 0);
      edges[local[2] * kLocalStride + local[1]] = r + uint32_t(a[0]);
      edges[local[0] * kLocalStride + local[2]] = r + uint32_t(a[1]);
      edges[local[1] * kLocalStride + local[0]] = r + uint32_t(a[2]);
      b.across[0] = uint16_t(local[1] * kLocalStride + local[2]);
      b.across[1] = uint16_t(local[2] * kLocalStride + local[0]);
      b.across[2] = uint16_t(local[0] * kLocalStride + local[1]);
    }
    if (numLocal < kMaxLocal) {
      for (size_t i = 0; i < numFaces; ++i) {
        const BoundaryFace& b = faces[i];
        const int* a = kFaceVertex[b.f];
        uint32_t* nb = tets.nbrsOf(b.tet);
        for (int m = 0; m < 3; ++m) nb[a[m]] = edges[b.across[m]];
      }
    } else {
      // More than kMaxLocal - 1 boundary vertices (a point that sees much of
      // a large hull, or a centre of cospherical points): link by vertex pairs.
      prepareEdgeTable(numFaces);
      for (size_t i = 0; i < numFaces; ++i) {
        const BoundaryFace& b = faces[i];
        for (int k = 0; k < 4; ++k) {
          if (k == b.f) continue;
          const uint8_t* e = kEdgeWithout[b.f][k];
          linkAcrossEdge(b.v[e[0]], b.v[e[1]], faceRef(b.tet, k));
        }
      }
      clearEdgeTable();
    }
    for (uint32_t i = 0; i < numLocal; ++i) localId[std::min(localVerts_[i], lastId)] = kNoLocal;
    // After a point outside the hull the next walk starts on the hull (see
    // locate()): on inputs in convex position (radar, points on a sphere) the
    // next point is outside too, near this one's new hull facets. (Waiting
    // for a run of two such points changed the other scans' instructions by
    // 0.2% or less, either way.) p is outside the hull when the walk ended
    // in an infinite tetrahedron (the facet sees p): then the walk starts at
    // the first new infinite one, else at the first new finite one. Found
    // after the star (until session 16 two tests per face in its loop).
    last_ = kNoTet;
    if (seekInfinite) {
      for (size_t i = 0; i < numFaces && last_ == kNoTet; ++i) {
        if (isInfinite(faces[i].v)) last_ = faces[i].tet;
      }
    }
    for (size_t i = 0; i < numFaces && last_ == kNoTet; ++i) {
      if (!isInfinite(faces[i].v)) last_ = faces[i].tet;
    }
    if (last_ == kNoTet) last_ = tetOfRef(boundary_.back().outside);
    maxCavity_ = std::max(maxCavity_, cavity_.size());
  }

  // Inserts points begin..end-1. Out of line and without destructors, like
  // insert(): under Emscripten's JS exceptions triangulate()'s calls are
  // invoke_* round trips through JavaScript, so it calls this once per
  // progress step instead of insert() once per point.
  __attribute__((noinline)) void insertRange(size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) insert(uint32_t(i));
  }

  size_t maxCavity() const { return maxCavity_; }

  // Stage 2b's |p - centre|^2 of every point, formed once
  // (insphereCentredSquares) instead of five times per call that reaches
  // the stage. The caller turns it on once the stage has decided more calls
  // than points were inserted (spheres: about 11 per point; cubes, the torus
  // and the scans: never), so the 16 B per point are spent only where the
  // stage runs: the 1M cube keeps its 246 B/pt.
  bool hasCentredSquares() const { return centredSquares_ != nullptr; }
  void cacheCentredSquares() {
    centredSquares_.reset(new double[2 * numPoints_]);
    prefault(centredSquares_.get(), centredSquares_.get() + 2 * numPoints_);
    insphereCentredSquares(insphere_, xyz_, numPoints_, centredSquares_.get());
  }
  void releaseCentredSquares() {
    insphere_.points = insphere_.squares = nullptr;
    centredSquares_.reset();
  }

  // Moves the live tetrahedra to the front, converts TetRecords to the two
  // arrays of the TetMesh (the even buffer becomes the vertices, the odd one
  // the neighbours), then turns face references into tetrahedron
  // indices and builder vertex ids (positions in the insertion order) into
  // input indices, inputIndex[id]. In place: no second copy of the mesh at
  // the peak.
  void compact(const std::vector<uint32_t>& inputIndex) {
    size_t live = numSlots_;
    size_t hole = 0;
    const Tets tets = tets_;
    for (;;) {
      while (hole < live && !hasFlag(uint32_t(hole), kFree)) ++hole;
      while (live > hole && hasFlag(uint32_t(live - 1), kFree)) --live;
      if (hole >= live) break;
      uint32_t from = uint32_t(live - 1), to = uint32_t(hole);
      const uint32_t *a = tets.vertsOf(from), *an = tets.nbrsOf(from);
      uint32_t *b = tets.vertsOf(to), *bn = tets.nbrsOf(to);
      for (int f = 0; f < 4; ++f) {
        b[f] = a[f];
        const uint32_t r = an[f];
        bn[f] = r;
        tets.nbr(r) = faceRef(to, f);
      }
      setFlag(from, kFree);
      --live;
    }
    // Even record k holds (v(2k), n(2k)), odd record k (v(2k+1), n(2k+1)):
    // the arrays' entries 8k..8k+7 are (v(2k), v(2k+1)) and (n(2k), n(2k+1)).
    // The records start at the buffers' alignment pads, at or after the
    // arrays' starts, so a pass in increasing k reads each record before any
    // write reaches it. Past an odd count, odd record k's words are never
    // read later (the arrays end at 4 * live).
    if constexpr (Tets::kRecords) {
      uint32_t* const ev = even_.data();
      uint32_t* const od = odd_.data();
      for (size_t k = 0; 2 * k < live; ++k) {
        uint32_t e[8], o[8];
        std::memcpy(e, tets.even + 8 * k, sizeof e);
        std::memcpy(o, tets.odd + 8 * k, sizeof o);
        std::memcpy(ev + 8 * k, e, 4 * sizeof(uint32_t));
        std::memcpy(ev + 8 * k + 4, o, 4 * sizeof(uint32_t));
        std::memcpy(od + 8 * k, e + 4, 4 * sizeof(uint32_t));
        std::memcpy(od + 8 * k + 4, o + 4, 4 * sizeof(uint32_t));
      }
    }
    std::vector<uint32_t>& verts = even_;
    std::vector<uint32_t>& nbrs = odd_;
    verts.resize(4 * live);
    nbrs.resize(4 * live);
    tets_ = Tets{nullptr, nullptr};
    numSlots_ = slotCapacity_ = 0;  // the builder holds no tetrahedra now
    for (uint32_t& r : nbrs) r = tetOfRef(r);
    // Without a branch on the infinite vertex, which mispredicted on inputs
    // with many hull facets (half: 741 of its 14.7k mispredictions): the
    // lookup is clamped to be safe for it, and kInfiniteVertex is all ones,
    // so or-ing the all-ones mask of "infinite" selects it.
    static_assert(kInfiniteVertex == ~0u, "the mask selects kInfiniteVertex");
    const uint32_t lastId = uint32_t(inputIndex.size() - 1);
    for (uint32_t& v : verts) {
      CRUSTFILL_DEBUG_ASSERT((v & kFlag) == 0 || v == kBuilderInfinite);
      v = inputIndex[std::min(v, lastId)] | (0u - uint32_t(v == kBuilderInfinite));
    }
  }

 private:
  struct BoundaryFace {
    uint32_t v[4];     // the new tetrahedron: the cavity tet with p at f
    uint32_t outside;  // face reference of the neighbour outside the cavity
    uint32_t tet;      // the new tetrahedron
    uint16_t f;        // not a byte: byte stores may alias anything, so the
                       // search would reload its pointers after each one
    uint16_t across[3];  // star table entry of the neighbour across face kFaceVertex[f][m]
  };

  // A prefetch of the cache line at x. WebAssembly has no prefetch
  // instruction (__builtin_prefetch compiles to nothing there), so under
  // Emscripten this is a plain load whose value only feeds touchSink_: the
  // CPU issues the miss early and the search goes on without waiting for it
  // (no branch depends on the value). Returns what to add to the sink.
  static uint32_t touch(const uint32_t* x) {
#ifdef __EMSCRIPTEN__
    return *x;
#else
    __builtin_prefetch(x);
    return 0;
#endif
  }

  // A slot for a tetrahedron: the last freed one, else a fresh one. The
  // caller overwrites the vertices, clearing the flags.
  uint32_t newTet() { return free_.empty() ? newSlot() : free_.pop(); }

  // A fresh slot at the end of the arrays.
  uint32_t newSlot() {
    if (numSlots_ == slotCapacity_) growArrays();
    return uint32_t(numSlots_++);
  }

  // A buffer with room for `slots` tetrahedra. TetArrays: 4 words each;
  // TetRecords: half of them rounded up, 8 words each, and 8 words for the
  // alignment pad.
  static size_t bufferWords(size_t slots) {
    return Tets::kRecords ? 8 * ((slots + 1) / 2) + 8 : 4 * slots;
  }
  // The tetrahedra that two buffers of `words` words each hold (TetRecords:
  // an even count).
  static size_t bufferSlots(size_t words) {
    if (!Tets::kRecords) return words / 4;
    return words < 8 ? 0 : 2 * ((words - 8) / 8);
  }
  // Words from v.data() to its first 32-byte aligned word (TetRecords; 0
  // for TetArrays).
  static size_t alignmentPad(const std::vector<uint32_t>& v) {
    if (!Tets::kRecords) return 0;
    return ((32 - (uintptr_t(v.data()) & 31)) & 31) / sizeof(uint32_t);
  }
  // Reserves `words` in buffer v, whose `records` records of 8 words
  // (TetArrays: 4 tetrahedra) start at its pad of `pad` words, and moves
  // them to the pad of the new allocation, which may differ from the old
  // one's.
  static void reserveBuffer(std::vector<uint32_t>& v, size_t& pad, size_t words,
                            size_t records) {
    v.reserve(words);
    const size_t newPad = alignmentPad(v);
    if (newPad != pad && records > 0) {
      std::memmove(v.data() + newPad, v.data() + pad, 8 * records * sizeof(uint32_t));
    }
    pad = newPad;
  }

  // Grows the arrays in chunks (no per-tet vector bookkeeping). Within the
  // reservation growing costs no copy, so small chunks keep the touched
  // (resident) memory close to what is used. Beyond it a reallocation holds
  // two copies at once, so it is done early, when the arrays are small: the
  // probe (probedReservation) predicts the final count from the first BRIO
  // rounds. When the prediction falls short, the count so far is extrapolated
  // to all points plus a quarter (growth by 1/8 is the floor, 4x the cap).
  // The torus of bench/run-delaunay.sh (~20 tetrahedra per point against the
  // 7 reserved) took nine reallocations by 1/8 in session 6, then one at a
  // third of the points (213 MB copied at 951k points); with the probe one
  // at 1/32 of the points (15 MB).
  __attribute__((noinline)) void growArrays() {
    size_t reserved = bufferSlots(std::min(even_.capacity(), odd_.capacity()));
    size_t want = std::max(reserved, probedReservation(reserved));
    if (numSlots_ >= want) {
      want = numSlots_ + std::max<size_t>(4096, numSlots_ / 8);
      if (inserted_ > 0) {
        double extrapolated = double(numSlots_) * double(numPoints_) / double(inserted_) * 1.25;
        want = std::max(want, size_t(std::min(extrapolated, 4.0 * double(numSlots_))));
      }
    }
    if (want > reserved) {
      const size_t records = slotCapacity_ / 2;
      reserveBuffer(even_, evenPad_, bufferWords(want), records);
      reserveBuffer(odd_, oddPad_, bufferWords(want), records);
      reserved = bufferSlots(std::min(even_.capacity(), odd_.capacity()));
    }
    // The next chunk, but not past what the remaining points need at the
    // rate so far plus a quarter (and at least 1024 slots): the chunk's
    // pages are touched (prefaulted and zeroed) whether used or not, and a
    // fresh page costs 15-17 us on the benchmark VM even after
    // MADV_POPULATE_WRITE (shadow paging; 0.5 us for a second touch). The
    // last chunk had run to the reservation: kitten 2,877 slots (92 KB) past
    // the 33,657 used, half 873 of 2,339 (when inserted_ is still 0, the
    // reservation is the estimate).
    size_t grown = std::min(numSlots_ + 16384, reserved);
    if (inserted_ > 0 && numPoints_ > inserted_) {
      const double rate = double(numSlots_) / double(inserted_);
      const double rest = rate * double(numPoints_ - inserted_) * 1.25 + 1024.0;
      if (rest < double(grown - numSlots_)) grown = numSlots_ + size_t(rest);
    }
    resizePrefaulted(even_, bufferWords(grown));
    resizePrefaulted(odd_, bufferWords(grown));
    slotCapacity_ = bufferSlots(std::min(even_.size(), odd_.size()));
    tets_ = Tets{even_.data() + evenPad_, odd_.data() + oddPad_};
  }

  // Inputs from which the probe runs (smaller ones have too few growArrays
  // calls, one per 16384 slots, before a quarter of their points).
  static constexpr size_t kProbeMinPoints = size_t(1) << 16;

  // The tetrahedra per point (slots so far / points inserted) of the BRIO
  // order grow about linearly in the log of the points inserted: on the
  // torus 11.2, 12.5, 13.9, 15.3, 16.4, 17.5, 18.6, 19.7 at 1.5k, 3.9k, 8k,
  // 17k, 35k, 70k, 141k, 283k of 951k points (21.7 at the end), on the cube
  // 6.59 ... 6.75, on the sphere 5.02 throughout. So the ratio is sampled
  // twice, at the first calls from 1/256 and from 1/32 of the points (and at
  // least two doublings apart, or one when the reservation is full), and extended to all points along that slope,
  // plus one more doubling's growth and 2%: torus 951k 23.4 per point, 190k
  // 19.7 (19.1 at the end), cube 7.05, sphere 5.12. Called once per
  // growArrays; returns the slots to reserve when the prediction exceeds
  // `reserved`, else 0. Capped at twice the ratio so far per point, where
  // the fallback of growArrays takes over.
  size_t probedReservation(size_t reserved) {
    if (probe_.done || numPoints_ < kProbeMinPoints || inserted_ == 0) return 0;
    if (probe_.inserted == 0) {
      if (inserted_ >= numPoints_ / 256) probe_.inserted = inserted_, probe_.slots = numSlots_;
      return 0;
    }
    // The second sample; earlier when the reservation is full (under
    // Emscripten it holds only the probe's rounds, which the torus outgrows
    // at 1/53 of its points), so the probe, not the fallback, reallocates.
    const bool full = numSlots_ >= reserved;
    if (inserted_ < std::max(numPoints_ / 32, 4 * probe_.inserted) &&
        !(full && inserted_ >= 2 * probe_.inserted)) {
      return 0;
    }
    probe_.done = true;
    if (4 * inserted_ > numPoints_) return 0;  // too late to save much
    double before = double(probe_.slots) / double(probe_.inserted);
    double now = double(numSlots_) / double(inserted_);
    double slope =
        std::max(0.0, (now - before) / std::log2(double(inserted_) / double(probe_.inserted)));
    double perPoint = now + slope * std::log2(double(numPoints_) / double(inserted_));
    if (perPoint * double(numPoints_) <= double(reserved)) return 0;
    perPoint = std::min((perPoint + slope) * 1.02, 2.0 * now);
    return size_t(perPoint * double(numPoints_)) + 64;
  }

  struct Probe {
    size_t inserted = 0, slots = 0;  // the first sample (0: not taken yet)
    bool done = false;
  };
  Probe probe_;

  // The local index of the vertex of s that u does not have (start(): the
  // two tetrahedra share the other three).
  int vertexNotIn(uint32_t s, uint32_t u) const {
    const uint32_t* vs = tets_.vertsOf(s);
    const uint32_t* vu = tets_.vertsOf(u);
    int i = 0;
    while (i < 3 && (vs[i] == vu[0] || vs[i] == vu[1] || vs[i] == vu[2] || vs[i] == vu[3])) ++i;
    return i;
  }

  const double* pt(uint32_t v) const { return tet::point(xyz_, v & kVertexMask); }

  bool hasFlag(uint32_t t, FlagSlot slot) const {
    return (tets_.vertsOf(t)[slot] & kFlag) != 0;
  }
  void setFlag(uint32_t t, FlagSlot slot) { tets_.vertsOf(t)[slot] |= kFlag; }

  // Bit i set when local vertex i of the entries v is the infinite vertex
  // (flags ignored: kBuilderInfinite with the flag bit or-ed in is all ones).
  // One compare of the four entries at once where SSE2 is there: the test
  // runs for every tetrahedron tested or walked through, and on inputs whose
  // points all lie on the hull (radar, sphere) a third of those are infinite;
  // a loop over the entries mispredicted on the infinite vertex's position.
  // In wasm the same by i32x4.bitmask (V8: one movmskps): LLVM turned the
  // portable form into a compare, four lane extracts and three selects.
  static int infiniteMask(const uint32_t* v) {
#if defined(__SSE2__) && !defined(__EMSCRIPTEN__)
    const __m128i x = _mm_or_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(v)),
                                   _mm_set1_epi32(int(kFlag)));
    return _mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(x, _mm_set1_epi32(-1))));
#elif defined(__wasm_simd128__)
    const v128_t x = wasm_v128_or(wasm_v128_load(v), wasm_i32x4_splat(int32_t(kFlag)));
    return int(wasm_i32x4_bitmask(wasm_i32x4_eq(x, wasm_i32x4_splat(-1))));
#else
    return int((v[0] | kFlag) == ~0u) | int((v[1] | kFlag) == ~0u) << 1 |
           int((v[2] | kFlag) == ~0u) << 2 | int((v[3] | kFlag) == ~0u) << 3;
#endif
  }

  static bool isInfinite(const uint32_t* v) { return infiniteMask(v) != 0; }

  int orientFace(uint32_t t, int f, const double* p) const {
    return orientFace(tets_.vertsOf(t), f, p);
  }
  // The same for the vertex entries v.
  int orientFace(const uint32_t* v, int f, const double* p) const {
    return orient3d(pt(v[kFaceVertex[f][0]]), pt(v[kFaceVertex[f][1]]), pt(v[kFaceVertex[f][2]]),
                    p, orientBoxBound_);
  }

  // The tetrahedron of vertex entries v against p.
  bool finiteInConflict(const uint32_t* v, const double* p) const {
    return insphereSoSPositive(pt(v[0]), pt(v[1]), pt(v[2]), pt(v[3]), p, insphere_);
  }

  // Tetrahedron t, of vertex entries v, against p.
  bool inConflict(const Tets& tets, uint32_t t, const uint32_t* v, const double* p) const {
    const int inf = infiniteMask(v);
    if (!inf) return finiteInConflict(v, p);
    const int k = __builtin_ctz(unsigned(inf));
    int o = orientFace(v, k, p);
    if (o != 0) return o > 0;
    return onFacetInConflict(tets.vertsOfRef(tets.nbrsOf(t)[k]), p);
  }
  // p on the plane of an infinite tetrahedron's facet: the answer of the
  // finite tetrahedron across it, of vertex entries w, from its flags when
  // the search has tested it already (in the search they are its
  // insphereSoS answer). The cavity search reaches an infinite tetrahedron
  // mostly from that one (the only finite tetrahedron it shares a face
  // with), in the cavity: on the coplanar hull facets of v-fandisk's CAD
  // part 3 times per point, each an insphere call until session 16. Out of
  // line: inlined, the search's own code grew (half +2.3% instructions).
  __attribute__((noinline)) bool onFacetInConflict(const uint32_t* w, const double* p) const {
    if (w[kInCavity] & kFlag) return true;
    if (w[kOutside] & kFlag) return false;
    return finiteInConflict(w, p);
  }
  bool inConflict(uint32_t t, const double* p) const {
    return inConflict(tets_, t, tets_.vertsOf(t), p);
  }

  // Visibility walk: cross a face only when p is strictly beyond it. Ends in
  // a finite tetrahedron containing p (closed), which is in conflict since p
  // is not one of its vertices, or in an infinite one whose facet sees p.
  // From an infinite tetrahedron it first walks over the hull (walkHull()),
  // and enters the interior only where that walk stops on a facet that does
  // not see p.
  __attribute__((noinline)) uint32_t locate(const double* p) {
    uint32_t t = last_;
    // The faces of t the walk may leave by: all but the one it came in by.
    // The tests then run over these bits in the random order, instead of a
    // test per face for the way back (which mispredicted: its position in
    // the random order is random; kitten 3.6 per point). Same faces, same
    // order, same walk.
    unsigned open = 0xFu;
    auto enter = [&](uint32_t ref) {
      t = tetOfRef(ref);
      open = 0xFu ^ (1u << faceOfRef(ref));
    };
    if (const int inf = infiniteMask(tets_.vertsOf(t))) {
      int k = __builtin_ctz(unsigned(inf));
      t = walkHull(t, k, p);
      if (k < 0) return t;
      enter(tets_.nbrsOf(t)[k]);
    }
    for (;;) {
      const uint32_t* v = tets_.vertsOf(t);
      const uint32_t* n = tets_.nbrsOf(t, v);
      if (const int inf = infiniteMask(v)) {
        const int k = __builtin_ctz(unsigned(inf));
        if (orientFace(v, k, p) > 0) return t;
        enter(n[k]);
        continue;
      }
      rng_ = rng_ * 6364136223846793005ull + 1442695040888963407ull;
      const int first = int(rng_ >> 62);
      // Bit j: face (first + j) & 3 (open rotated right by first).
      unsigned order = ((open >> first) | (open << (4 - first))) & 0xFu;
      bool moved = false;
      for (; order != 0; order &= order - 1) {
        const int f = (__builtin_ctz(order) + first) & 3;
        if (orientFace(v, f, p) < 0) {
          enter(n[f]);
          moved = true;
          break;
        }
      }
      if (!moved) return t;
    }
  }

  // Walk over the hull's facets (the infinite tetrahedra) toward p, from the
  // infinite tetrahedron t with the infinite vertex at local k. Returns the
  // first one whose facet sees p (orient3d > 0), with k set to -1, or the one
  // where the walk stops, with k set to its infinite vertex. The walk is a
  // visibility walk in the central projection of the hull from interior_, a
  // point strictly inside it: the cone from interior_ over a facet holds the
  // points that project into it, and a point outside the hull that lies in a
  // facet's cone sees that facet (the segment from interior_ leaves the hull
  // through it). Sources: O. Devillers, S. Pion, M. Teillaud, "Walking in a
  // triangulation" (the visibility walk and its termination by randomness).
  // Replacing the infinite vertex of t by interior_ gives a negatively
  // oriented tetrahedron (interior_ is behind the facet), so p is beyond the
  // plane through interior_ and the hull edge of face j when orient3d of that
  // face with p is positive: then cross to the infinite tetrahedron across j,
  // which has the same plane. Only the walk's path depends on these tests,
  // never the output: locate() still returns a tetrahedron in conflict by
  // the tests above (a facet that sees p, or the walk's end inside). The
  // projection's triangulation is not Delaunay, so like any visibility walk
  // it could cycle; the random face order and a step limit (then the
  // interior walk takes over) bound it.
  //
  // Why: on inputs in convex position (radar, points on a sphere) every point
  // is outside the hull built so far, and the interior walk from the last
  // finite tetrahedron crossed 8.3 tetrahedra and 13.5 orient3d per point
  // to reach the hull (session 6).
  uint32_t walkHull(uint32_t t, int& k, const double* p) {
    constexpr int kMaxSteps = 1024;
    uint32_t prev = kNoTet;
    for (int step = 0; step < kMaxSteps; ++step) {
      if (orientFace(t, k, p) > 0) {
        k = -1;
        return t;
      }
      const uint32_t* v = tets_.vertsOf(t);
      const uint32_t* n = tets_.nbrsOf(t, v);
      rng_ = rng_ * 6364136223846793005ull + 1442695040888963407ull;
      const int first = int(rng_ >> 62);
      bool moved = false;
      for (int i = 0; i < 4; ++i) {
        const int j = (first + i) & 3;
        if (j == k) continue;
        const uint32_t u = tetOfRef(n[j]);
        if (u == prev) continue;
        const double* q[3];
        for (int m = 0; m < 3; ++m) {
          const int l = kFaceVertex[j][m];
          q[m] = l == k ? interior_ : pt(v[l]);
        }
        if (orient3d(q[0], q[1], q[2], p, orientBoxBound_) > 0) {
          prev = t;
          t = u;
          k = __builtin_ctz(unsigned(infiniteMask(tets_.vertsOf(u))));
          moved = true;
          break;
        }
      }
      if (!moved) return t;
    }
    return t;
  }

  // Edge table for linking the new tetrahedra around p: each edge of the
  // cavity boundary is met by exactly two new faces.
  void prepareEdgeTable(size_t numFaces) {
    size_t want = 16;
    while (want < 4 * numFaces) want *= 2;
    if (edgeKeys_.size() < want) {
      edgeKeys_.assign(want, kEmptyKey);
      edgeRefs_.resize(want);
    }
    edgeMask_ = want - 1;
  }

  void linkAcrossEdge(uint32_t a, uint32_t b, uint32_t ref) {
    uint64_t key = a < b ? (uint64_t(a) << 32 | b) : (uint64_t(b) << 32 | a);
    size_t slot = size_t((key * 0x9e3779b97f4a7c15ull) >> 40) & edgeMask_;
    for (;;) {
      uint64_t k = edgeKeys_[slot];
      if (k == kEmptyKey) {
        edgeKeys_[slot] = key;
        edgeRefs_[slot] = ref;
        usedSlots_.push_back(slot);
        return;
      }
      if (k == key) {
        uint32_t other = edgeRefs_[slot];
        tets_.nbr(ref) = other;
        tets_.nbr(other) = ref;
        return;
      }
      slot = (slot + 1) & edgeMask_;
    }
  }

  void clearEdgeTable() {
    for (size_t s : usedSlots_) edgeKeys_[s] = kEmptyKey;
    usedSlots_.clear();
  }

  static constexpr uint64_t kEmptyKey = ~uint64_t(0);

  const double* xyz_;
  // insphere's semi-static bound for the input's bounding box, the box centre
  // (stage 2b's lifts are relative to it) and the run's adaptive stage order.
  mutable InsphereContext insphere_;
  std::unique_ptr<double[]> centredSquares_;  // insphere_.squares, when set
  // orient3d's semi-static bound for the box (interior_ is in it too).
  double orientBoxBound_ = 0.0;
  double interior_[3] = {0, 0, 0};  // inside every hull (start()): walkHull()'s centre
  std::vector<uint32_t>& even_;  // the two buffers (Tets)
  std::vector<uint32_t>& odd_;
  size_t evenPad_ = 0, oddPad_ = 0;  // words before each buffer's first record
  Tets tets_ = {nullptr, nullptr};   // the tetrahedra, updated when the buffers grow
  size_t slotCapacity_ = 0;          // tetrahedra the buffers' sizes hold
  Stack<uint32_t> free_;
  Stack<uint32_t> cavity_;   // face references 4 u + g, u joined by its face g (searchCavity)
  Stack<uint32_t> touched_;
  uint32_t localVerts_[kMaxLocal + 1];  // the numbered vertices by local number (one spare write)
  std::vector<uint8_t> localId_;       // per point (and the infinite vertex, last)
  std::unique_ptr<uint32_t[]> edgeByLocal_;  // face reference by local numbers (x, y)
  Stack<BoundaryFace> boundary_;
  std::vector<uint64_t> edgeKeys_;
  std::vector<uint32_t> edgeRefs_;
  std::vector<size_t> usedSlots_;
  size_t edgeMask_ = 0;
  uint32_t last_ = 0;
  uint64_t rng_ = 0x853c49e6748fea9bull;
  size_t maxCavity_ = 0;
  uint32_t touchSink_ = 0;  // keeps the touch loads (never read)
  size_t numSlots_ = 0;  // tetrahedra allocated; the arrays may be longer
  size_t numPoints_ = 0;  // points to insert (reserve())
  size_t inserted_ = 0;   // points inserted before the current one
};

Result fail(TetMesh& out, Status s, std::string msg) {
  out = TetMesh();
  return Result::failure(s, std::move(msg));
}

}  // namespace

template <class Tets>
static Result triangulate(const double* xyz, size_t numPoints, const DelaunayOptions& options,
                          TetMesh& out, DelaunayStats* stats) {
  auto startTime = std::chrono::steady_clock::now();
  out = TetMesh();
  if (numPoints > 0 && xyz == nullptr) {
    return fail(out, Status::InvalidArgument,
                "delaunay3d: xyz is null for " + std::to_string(numPoints) + " points");
  }
  if (numPoints > kMaxPoints) {
    return fail(out, Status::InvalidArgument,
                "delaunay3d: " + std::to_string(numPoints) + " points exceed the maximum of " +
                    std::to_string(kMaxPoints));
  }
  for (size_t i = 0; i < numPoints; ++i) {
    for (int k = 0; k < 3; ++k) {
      double v = xyz[3 * i + k];
      if (!std::isfinite(v)) {
        return fail(out, Status::NonFiniteInput,
                    "delaunay3d: " + pointName(i) + " has a non-finite coordinate (" +
                        std::string("xyz").substr(size_t(k), 1) + " = " + std::to_string(v) + ")");
      }
      double a = std::fabs(v);
      if (a != 0.0 && (a < kMinCoordinate || a > kMaxCoordinate)) {
        return fail(out, Status::InvalidArgument,
                    "delaunay3d: " + pointName(i) + " has a coordinate of magnitude " +
                        std::to_string(a) +
                        ", outside the supported range [1e-30, 1e30] (rescale the input)");
      }
    }
  }
  PredicateCounters countersBefore = predicateCounters();

  std::vector<uint32_t> rep;
  size_t merged = mergeDuplicates(xyz, numPoints, rep);
  std::vector<uint32_t> order;
  order.reserve(numPoints - merged);
  prefault(order.data(), order.data() + (numPoints - merged));
  for (size_t i = 0; i < numPoints; ++i) {
    if (rep[i] == i) order.push_back(uint32_t(i));
  }
  // The representatives are recomputed after the insertions (the same
  // deterministic pass, or none when there were no duplicates), so they do
  // not add to the peak memory.
  std::vector<uint32_t>().swap(rep);
  const size_t numDistinct = order.size();
  if (numDistinct < 4) {
    return fail(out, Status::TooFewPoints,
                "delaunay3d: " + std::to_string(numDistinct) + " distinct points (of " +
                    std::to_string(numPoints) + "); a tetrahedralization needs at least 4");
  }
  brioSort(xyz, order, options.seed);

  // A first non-degenerate tetrahedron from the front of the order.
  const double* p0 = tet::point(xyz, order[0]);
  const double* p1 = tet::point(xyz, order[1]);
  size_t k2 = 2;
  while (k2 < numDistinct && collinear(p0, p1, tet::point(xyz, order[k2]))) ++k2;
  if (k2 == numDistinct) {
    return fail(out, Status::AllCollinear,
                "delaunay3d: all " + std::to_string(numDistinct) +
                    " distinct points lie on one line; no tetrahedralization exists");
  }
  std::swap(order[2], order[k2]);
  const double* p2 = tet::point(xyz, order[2]);
  size_t k3 = 3;
  int o = 0;
  while (k3 < numDistinct && (o = orient3d(p0, p1, p2, tet::point(xyz, order[k3]))) == 0) ++k3;
  if (k3 == numDistinct) {
    return fail(out, Status::AllCoplanar,
                "delaunay3d: all " + std::to_string(numDistinct) +
                    " distinct points lie in one plane; no tetrahedralization exists");
  }
  std::swap(order[3], order[k3]);
  if (o < 0) std::swap(order[0], order[1]);

  // The builder works on a copy of the points in insertion order, numbered
  // 0..numDistinct-1: consecutive insertions then touch neighbouring memory
  // (the walk, the cavity and the predicates read the coordinates of nearby
  // points), instead of scattered rows of the input. compact() maps the ids
  // back to input indices.
  std::vector<double> sorted;
  resizePrefaulted(sorted, 3 * numDistinct);
  for (size_t i = 0; i < numDistinct; ++i) {
    std::memcpy(&sorted[3 * i], tet::point(xyz, order[i]), 3 * sizeof(double));
  }
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) lo[k] = hi[k] = sorted[k];
  for (size_t i = 0; i < numDistinct; ++i) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], sorted[3 * i + k]);
      hi[k] = std::max(hi[k], sorted[3 * i + k]);
    }
  }
  Builder<Tets> builder(sorted.data(), lo, hi, out.tetVerts, out.tetNeighbors);
  builder.reserve(numDistinct);
  builder.start(0, 1, 2, 3);
  const size_t progressStep = std::max<size_t>(numDistinct / 200, 4096);
  for (size_t i = 4; i < numDistinct;) {
    if (options.progress && i % progressStep == 0) {
      if (!options.progress("delaunay", double(i) / double(numDistinct))) {
        return fail(out, Status::Cancelled, "delaunay3d: cancelled by the progress callback");
      }
    }
    // Up to the next multiple of progressStep: the same calls as one per point.
    size_t end = std::min(numDistinct, (i / progressStep + 1) * progressStep);
    builder.insertRange(i, end);
    i = end;
    if (!builder.hasCentredSquares() &&
        predicateCounters().insphereCentred - countersBefore.insphereCentred >= end) {
      builder.cacheCentredSquares();
    }
  }
  builder.releaseCentredSquares();
  std::vector<double>().swap(sorted);
  builder.compact(order);
  std::vector<uint32_t>().swap(order);
  if (merged > 0) {
    mergeDuplicates(xyz, numPoints, out.representative);
  } else {
    // No duplicates (most inputs): every point represents itself, without
    // the second hashing pass and its table (8 MB of fresh pages at 1M
    // points, which this VM maps at ~10 us each on first touch).
    resizePrefaulted(out.representative, numPoints);
    std::iota(out.representative.begin(), out.representative.end(), 0u);
  }
  out.numPoints = numPoints;
  if (options.progress) options.progress("delaunay", 1.0);

  if (stats) {
    const PredicateCounters& c = predicateCounters();
    *stats = DelaunayStats();
    stats->points = numPoints;
    stats->duplicatesMerged = merged;
    // Counted without a branch per tetrahedron (a test per tetrahedron
    // mispredicted on inputs with many hull facets: half 712 times).
    const uint32_t* v = out.tetVerts.data();
    size_t infinite = 0;
    for (size_t t = 0; t < out.numTets(); ++t, v += 4) {
      infinite += size_t((v[0] == kInfiniteVertex) | (v[1] == kInfiniteVertex) |
                         (v[2] == kInfiniteVertex) | (v[3] == kInfiniteVertex));
    }
    stats->infiniteTets = infinite;
    stats->finiteTets = out.numTets() - infinite;
    stats->orientCalls = c.orientCalls - countersBefore.orientCalls;
    stats->orientStatic = c.orientStatic - countersBefore.orientStatic;
    stats->orientDynamic = c.orientDynamic - countersBefore.orientDynamic;
    stats->orientExact = c.orientExact - countersBefore.orientExact;
    stats->insphereCalls = c.insphereCalls - countersBefore.insphereCalls;
    stats->insphereStatic = c.insphereStatic - countersBefore.insphereStatic;
    stats->insphereDynamic = c.insphereDynamic - countersBefore.insphereDynamic;
    stats->insphereDoubleWord = c.insphereDoubleWord - countersBefore.insphereDoubleWord;
    stats->insphereExact = c.insphereExact - countersBefore.insphereExact;
    stats->insphereSymbolic = c.insphereSymbolic - countersBefore.insphereSymbolic;
    stats->maxCavity = builder.maxCavity();
    stats->ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - startTime)
            .count();
  }
  return Result::success();
}

// std::vector reports allocation failure by throwing; nothing leaves the
// core as an exception.
Result tet::delaunay3dWithLayout(const double* xyz, size_t numPoints,
                                 const DelaunayOptions& options, TetMesh& out,
                                 DelaunayStats* stats, bool records) {
  try {
    return records ? triangulate<TetRecords>(xyz, numPoints, options, out, stats)
                   : triangulate<TetArrays>(xyz, numPoints, options, out, stats);
  } catch (const std::bad_alloc&) {
    return fail(out, Status::OutOfMemory,
                "delaunay3d: out of memory for " + std::to_string(numPoints) + " points");
  }
}

Result delaunay3d(const double* xyz, size_t numPoints, const DelaunayOptions& options, TetMesh& out,
                  DelaunayStats* stats) {
  return tet::delaunay3dWithLayout(xyz, numPoints, options, out, stats, tet::kRecordsByDefault);
}

}  // namespace crustfill
