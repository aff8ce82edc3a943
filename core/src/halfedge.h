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

}  // namespace crustfill
