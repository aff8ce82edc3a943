// Halfedge adjacency of an indexed triangle mesh, built once from `tri`.
// Conventions (docs/data-structures.md):
//
//            v2
//           /  \          halfedge e = 3f + i runs from tri[e] to
//     e=3f+2    3f+1      tri[nextHalfedge(e)], so the face is on its left
//         /  f   \        seen from outside (CCW).
//       v0 ------ v1
//          3f+0
//
//   faceOf(e) = e / 3,  nextHalfedge(e) = e%3==2 ? e-2 : e+1.
//   twin[e] = the other halfedge of the same undirected edge when exactly
//   two faces share it (in either direction: orientation is checked
//   separately), kBorderHalfedge when e is alone, kNonManifoldHalfedge when
//   three or more halfedges share the edge.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace crustfill {

constexpr int32_t kBorderHalfedge = -1;
constexpr int32_t kNonManifoldHalfedge = -2;

inline uint32_t faceOf(uint32_t e) { return e / 3; }
inline uint32_t nextHalfedge(uint32_t e) { return e % 3 == 2 ? e - 2 : e + 1; }
inline uint32_t prevHalfedge(uint32_t e) { return e % 3 == 0 ? e + 2 : e - 1; }

struct Halfedges {
  const uint32_t* tri = nullptr;  // #F*3, not owned
  size_t numFaces = 0;
  size_t numVertices = 0;
  std::vector<int32_t> twin;  // #F*3
  // Outgoing halfedges of vertex v: outgoing[outOffset[v] .. outOffset[v+1]).
  std::vector<uint32_t> outOffset;  // #V+1
  std::vector<uint32_t> outgoing;   // #F*3

  uint32_t origin(uint32_t e) const { return tri[e]; }
  uint32_t target(uint32_t e) const { return tri[nextHalfedge(e)]; }
  bool isBorder(uint32_t e) const { return twin[e] == kBorderHalfedge; }
};

// O(F * max valence), linear on meshes. Precondition: every index in tri is < numVertices.
void buildHalfedges(const uint32_t* tri, size_t numFaces, size_t numVertices, Halfedges& out);

// What the hole stages need of the adjacency, cheaper to build than
// Halfedges (no twins, no outgoing lists): the undirected edges listed under
// their lower vertex and the border halfedges (alone on their edge, as
// kBorderHalfedge above). Halfedge ids and conventions as above.
struct EdgeIndex {
  const uint32_t* tri = nullptr;  // #F*3, not owned
  size_t numFaces = 0;
  size_t numVertices = 0;
  // Halfedges whose lower end is v: i in [offset[v], offset[v+1]), halfedge
  // id[i] with higher end hi[i].
  std::vector<uint32_t> offset;        // #V+1
  std::unique_ptr<uint32_t[]> hi, id;  // #F*3 each (not value-initialised: written once)
  // Border halfedges with origin != target, ascending.
  std::vector<uint32_t> border;
  // The same as (origin << 32 | id), sorted: those leaving a vertex.
  std::vector<uint64_t> borderByOrigin;

  uint32_t origin(uint32_t e) const { return tri[e]; }
  uint32_t target(uint32_t e) const { return tri[nextHalfedge(e)]; }
  // Some face has the undirected edge ab (a, b < numVertices).
  bool hasEdge(uint32_t a, uint32_t b) const {
    const uint32_t lo = a < b ? a : b, hi = a < b ? b : a;
    bool found = false;
    for (uint32_t i = offset[lo]; i < offset[lo + 1]; ++i) found |= this->hi[i] == hi;
    return found;
  }
};

// O(F): one pass to count, one to fill, one over the lists. Precondition: every index in tri is <
// numVertices. Returns false, with `out` unusable, when a face repeats an index (the caller leaves
// those out first).
bool buildEdgeIndex(const uint32_t* tri, size_t numFaces, size_t numVertices, EdgeIndex& out);

// Halfedges leaving each vertex (CSR, ascending ids), as Halfedges::outgoing.
void buildOutgoing(const uint32_t* tri, size_t numFaces, size_t numVertices,
                   std::vector<uint32_t>& offset, std::vector<uint32_t>& outgoing);

}  // namespace crustfill
