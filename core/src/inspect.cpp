// Surface inspection and validation of an indexed triangle soup.
//
// Combinatorial checks on the halfedge structure of core/src/halfedge.h
// (conventions in docs/data-structures.md), after the usual definitions of
// a 2-manifold with boundary (e.g. Botsch et al., "Polygon Mesh Processing",
// 2010, ch. 2): an edge is manifold when at most two faces share it, a
// vertex when its faces form a single fan, and an orientable manifold is
// consistently oriented when each interior edge is used once in each
// direction. For a consistently oriented manifold with c components and b
// boundary loops, chi = V - E + F = 2c - 2g - b gives the genus g.
//
// Degenerate faces: a repeated vertex index, or three distinct vertices that
// are collinear (zero area), decided exactly: the three points are collinear
// iff their projections on the three coordinate planes are, i.e. iff every
// component of (b - a) x (c - a) is zero (orient2dProjected, predicates.cpp).
// Faces with a repeated index take no part in the topology (edges,
// components, fans, boundary, Euler characteristic); every other face does,
// zero-area faces and duplicates included.
#include <algorithm>
#include <string>
#include <vector>

#include "crustfill/crustfill.h"
#include "halfedge.h"
#include "input_checks.h"
#include "predicates.h"
#include "union_find.h"

namespace crustfill {
namespace {

bool hasRepeatedIndex(const uint32_t* t) {
  return t[0] == t[1] || t[1] == t[2] || t[0] == t[2];
}

bool isCollinear(const double* a, const double* b, const double* c) {
  return orient2dProjected(a, b, c, 0) == 0 && orient2dProjected(a, b, c, 1) == 0 &&
         orient2dProjected(a, b, c, 2) == 0;
}

// The halfedge of face(h) that leaves v, for h an edge of that face with v as
// one of its endpoints: the corner of the face at v.
uint32_t cornerAt(const Halfedges& he, uint32_t h, uint32_t v) {
  return he.origin(h) == v ? h : nextHalfedge(h);
}

struct EdgeKey {
  uint32_t lo, hi, e;
  bool operator<(const EdgeKey& o) const {
    return lo != o.lo ? lo < o.lo : hi != o.hi ? hi < o.hi : e < o.e;
  }
  bool sameEdge(const EdgeKey& o) const { return lo == o.lo && hi == o.hi; }
};

// Boundary loops: follow border halfedges a -> b. At b the next border
// halfedge is found by rotating around b through the faces, starting from the
// face of the incoming halfedge:
//
//         b ------ c        incoming a->b (face f on its left); rotate from
//        / \  f2  /         next(a->b) = b->x across twins until a border
//   ... /   \    /          halfedge leaving b is found: on a manifold
//      /  f  \  /           boundary that is the loop's continuation even at
//     a ------ x            a vertex where two loops touch.
//
// When the rotation is blocked (non-manifold edge, inconsistent orientation)
// any unused border halfedge leaving b is taken; a walk that cannot continue
// closes its chain as a loop, so every border halfedge is in one loop.
std::vector<uint32_t> boundaryLoopSizes(const Halfedges& he) {
  const size_t numHalfedges = he.twin.size();
  std::vector<bool> used(numHalfedges, false);
  std::vector<uint32_t> sizes;
  for (size_t start = 0; start < numHalfedges; ++start) {
    if (!he.isBorder(uint32_t(start)) || used[start]) continue;
    uint32_t size = 0;
    uint32_t e = uint32_t(start);
    for (;;) {
      used[e] = true;
      ++size;
      const uint32_t b = he.target(e);
      int64_t next = -1;
      bool blocked = true;
      uint32_t h = nextHalfedge(e);
      for (size_t steps = 0; steps < numHalfedges; ++steps) {
        if (he.isBorder(h)) {
          blocked = false;
          if (!used[h]) next = h;  // else the loop is closed
          break;
        }
        const int32_t t = he.twin[h];
        if (t < 0 || he.origin(uint32_t(t)) == b) break;  // non-manifold or inconsistent
        h = nextHalfedge(uint32_t(t));
      }
      if (blocked)
        for (uint32_t i = he.outOffset[b]; i < he.outOffset[b + 1]; ++i) {
          const uint32_t o = he.outgoing[i];
          if (he.isBorder(o) && !used[o]) {
            next = o;
            break;
          }
        }
      if (next < 0) break;
      e = uint32_t(next);
    }
    sizes.push_back(size);
  }
  return sizes;
}

}  // namespace

Result inspectSurface(const double* xyz, size_t numVertices, const uint32_t* tri,
                      size_t numTriangles, SurfaceReport& report) {
  report = SurfaceReport();
  if (numTriangles > 0 && tri == nullptr)
    return Result::failure(Status::InvalidArgument, "tri is null but numTriangles > 0");
  if (numVertices > 0 && xyz == nullptr)
    return Result::failure(Status::InvalidArgument, "xyz is null but numVertices > 0");
  if (numVertices >= 0xFFFFFFFFull || numTriangles > 0x2AAAAAAAull)
    return Result::failure(Status::InvalidArgument, "mesh too large for 32-bit indices");
  if (Result r = checkTriangleIndices(tri, numTriangles, numVertices); !r.ok()) return r;
  report.vertices = numVertices;
  report.faces = numTriangles;

  // Used vertices, degenerate and duplicate faces.
  std::vector<bool> used(numVertices, false);
  std::vector<uint32_t> proper;  // faces with three distinct indices
  proper.reserve(3 * numTriangles);
  for (size_t f = 0; f < numTriangles; ++f) {
    const uint32_t* t = tri + 3 * f;
    for (int k = 0; k < 3; ++k) used[t[k]] = true;
    if (hasRepeatedIndex(t)) {
      ++report.degenerateFaces;
      continue;
    }
    if (isCollinear(xyz + 3 * size_t(t[0]), xyz + 3 * size_t(t[1]), xyz + 3 * size_t(t[2])))
      ++report.degenerateFaces;
    proper.insert(proper.end(), t, t + 3);
  }
  report.usedVertices = size_t(std::count(used.begin(), used.end(), true));
  {
    struct Sorted {
      uint32_t v[3];
      bool operator<(const Sorted& o) const {
        return std::lexicographical_compare(v, v + 3, o.v, o.v + 3);
      }
      bool operator==(const Sorted& o) const { return std::equal(v, v + 3, o.v); }
    };
    std::vector<Sorted> keys(numTriangles);
    for (size_t f = 0; f < numTriangles; ++f) {
      std::copy(tri + 3 * f, tri + 3 * f + 3, keys[f].v);
      std::sort(keys[f].v, keys[f].v + 3);
    }
    std::sort(keys.begin(), keys.end());
    for (size_t i = 1; i < keys.size(); ++i) report.duplicateFaces += keys[i] == keys[i - 1];
  }

  const size_t numFaces = proper.size() / 3;
  Halfedges he;
  buildHalfedges(proper.data(), numFaces, numVertices, he);
  const size_t numHalfedges = 3 * numFaces;

  // Edges, orientation, non-manifold edge groups.
  bool oppositeTwins = true;
  std::vector<EdgeKey> nonManifold;
  for (size_t e = 0; e < numHalfedges; ++e) {
    const int32_t t = he.twin[e];
    if (t == kBorderHalfedge) {
      ++report.edges;
      ++report.boundaryEdges;
    } else if (t == kNonManifoldHalfedge) {
      const uint32_t a = he.origin(uint32_t(e)), b = he.target(uint32_t(e));
      nonManifold.push_back({std::min(a, b), std::max(a, b), uint32_t(e)});
    } else if (size_t(t) > e) {
      ++report.edges;
      oppositeTwins &= he.origin(uint32_t(t)) == he.target(uint32_t(e));
    }
  }
  std::sort(nonManifold.begin(), nonManifold.end());

  // Components (faces joined across shared edges) and fans (corners joined
  // around their vertex across shared edges).
  UnionFind faces(numFaces), corners(numHalfedges);
  auto joinAcross = [&](uint32_t h, uint32_t t) {
    faces.unite(faceOf(h), faceOf(t));
    const uint32_t a = he.origin(h), b = he.target(h);
    corners.unite(cornerAt(he, h, a), cornerAt(he, t, a));
    corners.unite(cornerAt(he, h, b), cornerAt(he, t, b));
  };
  for (size_t e = 0; e < numHalfedges; ++e)
    if (he.twin[e] >= 0 && size_t(he.twin[e]) > e) joinAcross(uint32_t(e), uint32_t(he.twin[e]));
  for (size_t i = 0; i < nonManifold.size();) {
    size_t j = i + 1;
    while (j < nonManifold.size() && nonManifold[j].sameEdge(nonManifold[i])) {
      joinAcross(nonManifold[i].e, nonManifold[j].e);
      ++j;
    }
    ++report.edges;
    ++report.nonManifoldEdges;
    i = j;
  }
  for (size_t f = 0; f < numFaces; ++f) report.components += faces.find(uint32_t(f)) == f;
  std::vector<uint32_t> roots;
  size_t properVertices = 0;
  for (size_t v = 0; v < numVertices; ++v) {
    roots.clear();
    for (uint32_t i = he.outOffset[v]; i < he.outOffset[v + 1]; ++i)
      roots.push_back(corners.find(he.outgoing[i]));
    if (roots.empty()) continue;
    ++properVertices;
    std::sort(roots.begin(), roots.end());
    if (std::unique(roots.begin(), roots.end()) - roots.begin() > 1) ++report.nonManifoldVertices;
  }

  report.boundaryLoopSizes = boundaryLoopSizes(he);
  report.edgeManifold = report.nonManifoldEdges == 0;
  report.manifold = report.edgeManifold && report.nonManifoldVertices == 0;
  report.oriented = report.edgeManifold && oppositeTwins;
  report.closed = report.manifold && report.boundaryEdges == 0 && numFaces > 0;
  report.eulerCharacteristic =
      (long long)properVertices - (long long)report.edges + (long long)numFaces;
  if (report.manifold && report.oriented && numFaces > 0) {
    const long long twiceGenus = 2 * (long long)report.components -
                                 (long long)report.boundaryLoopSizes.size() -
                                 report.eulerCharacteristic;
    if (twiceGenus >= 0 && twiceGenus % 2 == 0) report.genus = twiceGenus / 2;
  }
  return Result::success();
}

Result validateSurface(const double* xyz, size_t numVertices, const uint32_t* tri,
                       size_t numTriangles, const SurfaceRequirements& req) {
  SurfaceReport r;
  Result res = inspectSurface(xyz, numVertices, tri, numTriangles, r);
  if (!res.ok()) return res;
  std::vector<std::string> failures;
  if (req.manifold && !r.manifold)
    failures.push_back("not manifold (" + std::to_string(r.nonManifoldEdges) +
                       " non-manifold edges, " + std::to_string(r.nonManifoldVertices) +
                       " non-manifold vertices)");
  if (req.oriented && !r.oriented) failures.push_back("not consistently oriented");
  if (req.closed && !r.closed)
    failures.push_back("not closed (" + std::to_string(r.boundaryEdges) + " boundary edges in " +
                       std::to_string(r.boundaryLoopSizes.size()) + " loops)");
  if (req.noDegenerate && r.degenerateFaces > 0)
    failures.push_back(std::to_string(r.degenerateFaces) + " degenerate faces");
  if (req.noDuplicate && r.duplicateFaces > 0)
    failures.push_back(std::to_string(r.duplicateFaces) + " duplicate faces");
  if (req.noSelfIntersections) {
    const size_t n = countSelfIntersections(xyz, numVertices, tri, numTriangles);
    if (n > 0) failures.push_back(std::to_string(n) + " self-intersecting face pairs");
  }
  if (failures.empty()) return Result::success();
  std::string msg = "invalid surface: ";
  for (size_t i = 0; i < failures.size(); ++i) msg += (i ? "; " : "") + failures[i];
  return Result::failure(Status::InvalidMesh, msg);
}

}  // namespace crustfill
