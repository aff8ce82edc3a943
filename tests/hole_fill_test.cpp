// Hole tracing and filling (core/src/boundary_loops.cpp, ear_fill3d.cpp,
// min_weight.cpp, refine_fair.cpp, fill_holes.cpp). Holes are cut out of
// generated meshes whose topology and geometry are known; the tests assert
// properties of the result (closed, manifold, oriented, Euler characteristic,
// no self-intersection, distance to the true surface, untouched input), never
// a particular triangulation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "crustfill/crustfill.h"
#include "halfedge.h"
#include "hole_fill.h"
#include "intersect.h"
#include "predicates.h"
#include "test_meshes.h"

using namespace crustfill;
using namespace crustfill::testing;

namespace {

struct Topology {
  size_t borderEdges = 0, nonManifoldEdges = 0, misorientedEdges = 0, nonManifoldVertices = 0;
  long long euler = 0;
};

// Halfedge-based checks: border / non-manifold / inconsistently oriented
// edges, vertices whose faces form more than one fan, V - E + F.
Topology topologyOf(const Mesh& m) {
  Topology t;
  Halfedges he;
  buildHalfedges(m.tri.data(), m.numTriangles(), m.numVertices(), he);
  std::set<std::pair<uint32_t, uint32_t>> edges;
  std::vector<uint8_t> used(m.numVertices(), 0);
  for (uint32_t e = 0; e < 3 * m.numTriangles(); ++e) {
    const uint32_t a = he.origin(e), b = he.target(e);
    used[a] = 1;
    edges.insert({std::min(a, b), std::max(a, b)});
    if (he.twin[e] == kBorderHalfedge)
      ++t.borderEdges;
    else if (he.twin[e] == kNonManifoldHalfedge)
      ++t.nonManifoldEdges;
    else if (he.origin(uint32_t(he.twin[e])) != b)
      ++t.misorientedEdges;
  }
  // Fans: walk around each vertex through twins of previous halfedges.
  std::vector<uint8_t> seen(3 * m.numTriangles(), 0);
  for (uint32_t v = 0; v < m.numVertices(); ++v) {
    int fans = 0;
    for (uint32_t i = he.outOffset[v]; i < he.outOffset[v + 1]; ++i) {
      uint32_t e = he.outgoing[i];
      if (seen[e]) continue;
      ++fans;
      // Walk both ways from e over manifold, consistently oriented edges.
      std::vector<uint32_t> stack{e};
      while (!stack.empty()) {
        uint32_t x = stack.back();
        stack.pop_back();
        if (seen[x]) continue;
        seen[x] = 1;
        const int32_t tp = he.twin[prevHalfedge(x)];  // incoming edge's twin leaves v
        if (tp >= 0 && he.origin(uint32_t(tp)) == v) stack.push_back(uint32_t(tp));
        const int32_t tx = he.twin[x];
        if (tx >= 0 && he.target(uint32_t(tx)) == v) stack.push_back(nextHalfedge(uint32_t(tx)));
      }
    }
    if (fans > 1) ++t.nonManifoldVertices;
  }
  size_t usedCount = 0;
  for (uint8_t u : used) usedCount += u;
  t.euler = (long long)usedCount - (long long)edges.size() + (long long)m.numTriangles();
  return t;
}

size_t selfIntersections(const Mesh& m) {
  return countSelfIntersections(m.xyz.data(), m.numVertices(), m.tri.data(), m.numTriangles());
}

// Removes the faces whose centroid is within `radius` of `center`.
Mesh cutDisc(const Mesh& m, const double* center, double radius) {
  return removeFaces(m, [&](size_t f) {
    double c[3];
    faceCentroid(m, f, c);
    const double d = std::hypot(c[0] - center[0], c[1] - center[1], c[2] - center[2]);
    return d < radius;
  });
}

FillResult fill(const Mesh& m, const FillOptions& o) {
  FillResult r;
  Result st = fillHoles(m.xyz.data(), m.numVertices(), m.tri.data(), m.numTriangles(), o, r);
  EXPECT_TRUE(st.ok()) << st.message;
  return r;
}

// The input is a prefix of the output, bit for bit.
void expectInputKept(const Mesh& in, const FillResult& r) {
  ASSERT_GE(r.mesh.xyz.size(), in.xyz.size());
  ASSERT_GE(r.mesh.tri.size(), in.tri.size());
  EXPECT_TRUE(std::equal(in.xyz.begin(), in.xyz.end(), r.mesh.xyz.begin()));
  EXPECT_TRUE(std::equal(in.tri.begin(), in.tri.end(), r.mesh.tri.begin()));
  EXPECT_EQ(r.patchOf.size(), r.mesh.numTriangles());
  for (size_t f = 0; f < in.numTriangles(); ++f) EXPECT_EQ(r.patchOf[f], 0u);
}

void expectClosedManifold(const Mesh& m, long long euler) {
  const Topology t = topologyOf(m);
  EXPECT_EQ(t.borderEdges, 0u);
  EXPECT_EQ(t.nonManifoldEdges, 0u);
  EXPECT_EQ(t.misorientedEdges, 0u);
  EXPECT_EQ(t.nonManifoldVertices, 0u);
  EXPECT_EQ(t.euler, euler);
  EXPECT_EQ(selfIntersections(m), 0u);
}

FillOptions withStrategy(FillStrategy s) {
  FillOptions o;
  o.strategy = s;
  return o;
}

constexpr FillStrategy kFillingStrategies[] = {FillStrategy::Angle, FillStrategy::Length,
                                               FillStrategy::Neighbours, FillStrategy::MinWeight};

}  // namespace

TEST(TraceHoles, ClosedMeshHasNoLoop) {
  Mesh m = makeIcosphere(2);
  std::vector<std::vector<uint32_t>> loops;
  ASSERT_TRUE(
      traceHoles(m.xyz.data(), m.numVertices(), m.tri.data(), m.numTriangles(), loops).ok());
  EXPECT_TRUE(loops.empty());
}

TEST(TraceHoles, LoopsFollowBorderHalfedgesAndCoverEachOnce) {
  Mesh m = makeSaddle(10);
  const double c1[3] = {0.3, 0.3, 0}, c2[3] = {-0.4, -0.5, 0};
  m = cutDisc(cutDisc(m, c1, 0.25), c2, 0.2);
  std::vector<std::vector<uint32_t>> loops;
  ASSERT_TRUE(
      traceHoles(m.xyz.data(), m.numVertices(), m.tri.data(), m.numTriangles(), loops).ok());
  std::set<std::pair<uint32_t, uint32_t>> border;
  Halfedges he;
  buildHalfedges(m.tri.data(), m.numTriangles(), m.numVertices(), he);
  for (uint32_t e = 0; e < he.twin.size(); ++e)
    if (he.isBorder(e)) border.insert({he.origin(e), he.target(e)});
  std::set<std::pair<uint32_t, uint32_t>> traced;
  for (const auto& loop : loops)
    for (size_t i = 0; i < loop.size(); ++i) {
      auto edge = std::make_pair(loop[i], loop[(i + 1) % loop.size()]);
      EXPECT_TRUE(border.count(edge)) << "loop edge is not a border halfedge";
      EXPECT_TRUE(traced.insert(edge).second) << "border edge traced twice";
    }
  EXPECT_EQ(traced, border);
  EXPECT_EQ(loops.size(), 3u);  // the outer boundary and two holes
}

// Paper Fig. 3.1: vertex v4 has four empty edges, because a second hole (here
// the removed corner cell of the grid, which opens the outer boundary) touches
// the small hole v1..v6 at v4. The halfspace rule must trace the small hole
// as its own 6-edge loop.
//
//   the grid corner:   +---+---+---+         cells (1,1), (2,1) removed: a
//                      |   |   |   |         hole of 6 edges; cell (0,0)
//                      +---v4--+---+         removed: the outer boundary
//                      |   |XXXXXXX|         passes through v4 = (1,1) too
//                      +---+XXXXXXX|
//                      |XXX|   |   |
//                      +---+---+---+
TEST(TraceHoles, PaperFig31SmallHoleAtSharedVertex) {
  const int n = 6;
  Mesh grid = makeParametric(n, n, false, false, [](double u, double v, double* p) {
    p[0] = 6 * u;
    p[1] = 6 * v;
    p[2] = 0.05 * std::sin(3 * u + 2 * v);  // not planar: a real 3D rule
  });
  // makeParametric emits cell (i, j) as faces 2*(j*n+i), 2*(j*n+i)+1.
  auto removed = [&](size_t f) {
    const size_t cell = f / 2, i = cell % n, j = cell / n;
    return (i == 0 && j == 0) || (j == 1 && (i == 1 || i == 2));
  };
  Mesh m = removeFaces(grid, removed);
  std::vector<std::vector<uint32_t>> loops;
  ASSERT_TRUE(
      traceHoles(m.xyz.data(), m.numVertices(), m.tri.data(), m.numTriangles(), loops).ok());
  ASSERT_EQ(loops.size(), 2u);
  auto id = [&](int i, int j) { return uint32_t(j * (n + 1) + i); };
  const std::set<uint32_t> small{id(1, 1), id(2, 1), id(3, 1), id(3, 2), id(2, 2), id(1, 2)};
  const auto& a = loops[0].size() < loops[1].size() ? loops[0] : loops[1];
  EXPECT_EQ(a.size(), 6u);
  EXPECT_EQ(std::set<uint32_t>(a.begin(), a.end()), small);
  const auto& b = loops[0].size() < loops[1].size() ? loops[1] : loops[0];
  EXPECT_EQ(b.size(), 4u * n);  // outer boundary, around the missing corner cell
}

TEST(FillHoles, SingleTriangleHoleGetsItsTriangleBack) {
  Mesh sphere = makeIcosphere(2);
  Mesh m = removeFaces(sphere, [](size_t f) { return f == 17; });
  FillResult r = fill(m, FillOptions{});
  ASSERT_EQ(r.found, 1u);
  EXPECT_EQ(r.filled, 1u);
  ASSERT_EQ(r.holes.size(), 1u);
  EXPECT_EQ(r.holes[0].edges, 3u);
  EXPECT_EQ(r.holes[0].outcome, HoleOutcome::Filled);
  EXPECT_EQ(r.holes[0].trianglesAdded, 1u);
  expectInputKept(m, r);
  const uint32_t* t = &r.mesh.tri[3 * (r.mesh.numTriangles() - 1)];
  std::vector<uint32_t> got(t, t + 3), want(&sphere.tri[3 * 17], &sphere.tri[3 * 17] + 3);
  std::rotate(got.begin(), std::min_element(got.begin(), got.end()), got.end());
  std::rotate(want.begin(), std::min_element(want.begin(), want.end()), want.end());
  EXPECT_EQ(got, want);  // same vertices, same orientation
  expectClosedManifold(r.mesh, 2);
}

// Holes of 3 to ~50 edges on a sphere, every strategy: closed, manifold,
// oriented, genus kept, no self-intersection, and each patch face within the
// cap it replaces (a face spanning a cap of angular radius t lies between the
// sphere and the plane of the cap rim: radius in [cos t, 1]).
TEST(FillHoles, SphereHolesEveryStrategy) {
  const Mesh sphere = makeIcosphere(4);
  const double centers[][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, 0, 0}, {0, -0.7, -0.7}};
  const double radii[] = {0.05, 0.12, 0.2, 0.3, 0.38};
  Mesh m = sphere;
  for (int i = 0; i < 5; ++i) {
    double c[3];
    const double l = std::hypot(centers[i][0], centers[i][1], centers[i][2]);
    for (int k = 0; k < 3; ++k) c[k] = centers[i][k] / l;
    m = cutDisc(m, c, radii[i]);
  }
  for (FillStrategy s : kFillingStrategies) {
    SCOPED_TRACE(fillStrategyName(s));
    FillResult r = fill(m, withStrategy(s));
    EXPECT_EQ(r.found, 5u);
    EXPECT_EQ(r.filled, 5u);
    size_t maxEdges = 0, minEdges = 1000;
    for (const HoleReport& h : r.holes) {
      EXPECT_EQ(h.outcome, HoleOutcome::Filled);
      EXPECT_EQ(h.trianglesAdded, h.edges - 2);  // a disc with no new vertex
      maxEdges = std::max<size_t>(maxEdges, h.edges);
      minEdges = std::min<size_t>(minEdges, h.edges);
    }
    EXPECT_LE(minEdges, 6u);
    EXPECT_GE(maxEdges, 30u);
    EXPECT_LE(maxEdges, 50u);
    expectInputKept(m, r);
    expectClosedManifold(r.mesh, 2);
    for (size_t f = m.numTriangles(); f < r.mesh.numTriangles(); ++f) {
      double c[3];
      faceCentroid(r.mesh, f, c);
      const double rad = std::hypot(c[0], c[1], c[2]);
      EXPECT_LE(rad, 1.0 + 1e-12);
      EXPECT_GE(rad, std::cos(0.38 / 0.9) - 1e-3);  // the largest cap, chord 0.38
    }
  }
}

// Holes across the sharp edges and a corner of a cube.
TEST(FillHoles, CubeHolesAcrossSharpEdges) {
  const Mesh cube = makeCube(8);
  const double edgeMid[3] = {1, 1, 0}, corner[3] = {-1, -1, -1}, face[3] = {0, 0, 1};
  Mesh m = cutDisc(cutDisc(cutDisc(cube, edgeMid, 0.45), corner, 0.5), face, 0.3);
  for (FillStrategy s : kFillingStrategies) {
    SCOPED_TRACE(fillStrategyName(s));
    FillResult r = fill(m, withStrategy(s));
    EXPECT_EQ(r.found, 3u);
    EXPECT_EQ(r.filled, 3u);
    expectInputKept(m, r);
    expectClosedManifold(r.mesh, 2);
    // Patch faces stay inside the cube (their vertices are on its surface
    // and the cube is convex).
    for (size_t f = m.numTriangles(); f < r.mesh.numTriangles(); ++f) {
      double c[3];
      faceCentroid(r.mesh, f, c);
      for (int k = 0; k < 3; ++k) EXPECT_LE(std::fabs(c[k]), 1.0 + 1e-12);
    }
  }
  // The paper's claim for `neighbours`: the patch of a hole across an edge
  // (the loop still has a vertex on the edge at both ends) keeps the sharp
  // edge, so every patch face lies in a face plane of the cube.
  const Mesh edgeHole = cutDisc(cube, edgeMid, 0.45);
  FillResult r = fill(edgeHole, FillOptions{});
  ASSERT_EQ(r.filled, 1u);
  for (size_t f = edgeHole.numTriangles(); f < r.mesh.numTriangles(); ++f) {
    const uint32_t* t = &r.mesh.tri[3 * f];
    bool inPlane = false;
    for (int k = 0; k < 3 && !inPlane; ++k)
      for (double side : {-1.0, 1.0}) {
        bool all = true;
        for (int i = 0; i < 3; ++i) all = all && r.mesh.xyz[3 * t[i] + k] == side;
        inPlane = inPlane || all;
      }
    EXPECT_TRUE(inPlane) << "patch face " << f << " cuts a sharp edge";
  }
}

TEST(FillHoles, TorusHolesKeepGenusOne) {
  const Mesh torus = makeTorus(48, 24);
  const double outer[3] = {1.35, 0, 0}, inner[3] = {0, 0.65, 0}, top[3] = {-1, 0, 0.35};
  Mesh m = cutDisc(cutDisc(cutDisc(torus, outer, 0.2), inner, 0.12), top, 0.25);
  FillResult r = fill(m, FillOptions{});
  EXPECT_EQ(r.found, 3u);
  EXPECT_EQ(r.filled, 3u);
  expectInputKept(m, r);
  expectClosedManifold(r.mesh, 0);
}

// Two holes touching at one vertex (diagonal cells of a flat cube face):
// traced as two 4-edge loops, both closed, the vertex manifold again.
TEST(FillHoles, HolesTouchingAtAVertex) {
  const Mesh cube = makeCube(6);
  // Cells of the z = +1 face with centres (x, y) = (-1/6, -1/6) and (1/6, 1/6)
  // share the vertex (0, 0, 1).
  Mesh m = removeFaces(cube, [&](size_t f) {
    double c[3];
    faceCentroid(cube, f, c);
    if (c[2] != 1.0) return false;
    const double cx = std::floor(c[0] * 3) / 3 + 1.0 / 6, cy = std::floor(c[1] * 3) / 3 + 1.0 / 6;
    return (std::fabs(cx + 1.0 / 6) < 1e-9 && std::fabs(cy + 1.0 / 6) < 1e-9) ||
           (std::fabs(cx - 1.0 / 6) < 1e-9 && std::fabs(cy - 1.0 / 6) < 1e-9);
  });
  ASSERT_EQ(m.numTriangles(), cube.numTriangles() - 4);
  EXPECT_EQ(topologyOf(m).nonManifoldVertices, 1u);
  FillResult r = fill(m, FillOptions{});
  ASSERT_EQ(r.found, 2u);
  EXPECT_EQ(r.holes[0].edges, 4u);
  EXPECT_EQ(r.holes[1].edges, 4u);
  EXPECT_EQ(r.filled, 2u);
  expectClosedManifold(r.mesh, 2);
}

// Large holes (up to 200 edges) with the limit raised: closed by every
// strategy (minweight falls back to ear cutting above minWeightMaxEdges).
TEST(FillHoles, LargeHolesUpTo200Edges) {
  const Mesh sphere = makeIcosphere(5);
  const double c1[3] = {0, 0, 1}, c2[3] = {0, 0, -1};
  Mesh m = cutDisc(cutDisc(sphere, c1, 0.8), c2, 0.35);
  for (FillStrategy s : kFillingStrategies) {
    SCOPED_TRACE(fillStrategyName(s));
    FillOptions o;
    o.strategy = s;
    o.maxHoleEdges = 250;
    o.minWeightMaxEdges = 120;
    FillResult r = fill(m, o);
    ASSERT_EQ(r.found, 2u);
    EXPECT_EQ(r.filled, 2u);
    const uint32_t big = std::max(r.holes[0].edges, r.holes[1].edges);
    EXPECT_GE(big, 150u);
    EXPECT_LE(big, 200u);
    if (s == FillStrategy::MinWeight) {
      for (const HoleReport& h : r.holes)
        EXPECT_EQ(h.strategy, h.edges <= 120 ? FillStrategy::MinWeight : FillStrategy::Neighbours);
    }
    expectClosedManifold(r.mesh, 2);
  }
}

// A loop longer than maxHoleEdges is a boundary: only notch-closing ears.
TEST(FillHoles, BoundaryGetsOnlyNotchEars) {
  const int n = 16;
  Mesh saddle = makeSaddle(n);
  // Remove one face on the boundary row: a notch in the 64-edge boundary.
  Mesh m = removeFaces(saddle, [](size_t f) { return f == 2 * 7; });
  FillResult r = fill(m, FillOptions{});
  ASSERT_EQ(r.found, 1u);
  EXPECT_EQ(r.boundary, 1u);
  EXPECT_EQ(r.holes[0].outcome, HoleOutcome::Boundary);
  EXPECT_GE(r.holes[0].trianglesAdded, 1u);
  EXPECT_LE(r.holes[0].trianglesAdded, 3u);
  expectInputKept(m, r);
  const Topology t = topologyOf(r.mesh);
  EXPECT_EQ(t.nonManifoldEdges, 0u);
  EXPECT_EQ(t.misorientedEdges, 0u);
  EXPECT_EQ(selfIntersections(r.mesh), 0u);
  // Without a notch nothing is added.
  FillResult plain = fill(saddle, FillOptions{});
  EXPECT_EQ(plain.holes[0].trianglesAdded, 0u);
  FillOptions off;
  off.improveBoundaries = false;
  EXPECT_EQ(fill(m, off).holes[0].trianglesAdded, 0u);
}

// A triangle hole pierced by a needle: its only triangulation intersects the
// needle, so the mesh comes back bit-identical.
TEST(FillHoles, UnfillableHoleLeavesMeshUnchanged) {
  Mesh sphere = makeIcosphere(2);
  Mesh m = removeFaces(sphere, [](size_t f) { return f == 5; });
  double c[3];
  faceCentroid(sphere, 5, c);
  const uint32_t base = uint32_t(m.numVertices());
  m.xyz.insert(m.xyz.end(), {0.8 * c[0], 0.8 * c[1], 0.8 * c[2], 1.2 * c[0], 1.2 * c[1], 1.2 * c[2],
                             1.2 * c[0] + 0.01, 1.2 * c[1], 1.2 * c[2]});
  m.tri.insert(m.tri.end(), {base, base + 1, base + 2});
  for (FillStrategy s : kFillingStrategies) {
    SCOPED_TRACE(fillStrategyName(s));
    FillResult r = fill(m, withStrategy(s));
    ASSERT_EQ(r.found, 2u);  // the hole and the needle's own boundary
    EXPECT_EQ(r.filled, 0u);
    EXPECT_EQ(r.mesh.xyz, m.xyz);
    EXPECT_EQ(r.mesh.tri, m.tri);
  }
  // An angle limit of 0 admits no ear at all.
  Mesh open = removeFaces(makeIcosphere(3), [](size_t f) { return f < 12; });
  FillOptions strict;
  strict.holeAngleLimit = 0;
  FillResult r = fill(open, strict);
  EXPECT_EQ(r.filled, 0u);
  EXPECT_EQ(r.mesh.tri, open.tri);
}

// Refinement adds vertices at the density around the hole; fairing then
// bends the patch onto the sphere it replaces.
TEST(FillHoles, RefineAndFairFollowTheSphere) {
  const Mesh sphere = makeIcosphere(4);
  const double c[3] = {0, 0, 1};
  Mesh m = cutDisc(sphere, c, 0.4);
  auto meanPatchError = [&](const FillResult& r) {
    double sum = 0;
    size_t count = 0;
    for (size_t f = m.numTriangles(); f < r.mesh.numTriangles(); ++f) {
      double p[3];
      faceCentroid(r.mesh, f, p);
      sum += std::fabs(std::hypot(p[0], p[1], p[2]) - 1.0);
      ++count;
    }
    return count ? sum / double(count) : 1.0;
  };
  FillResult flat = fill(m, FillOptions{});
  ASSERT_EQ(flat.filled, 1u);
  FillOptions ro;
  ro.refine = true;
  FillResult refined = fill(m, ro);
  ASSERT_EQ(refined.filled, 1u);
  EXPECT_GT(refined.mesh.numVertices(), m.numVertices());
  expectClosedManifold(refined.mesh, 2);
  for (FairWeights w : {FairWeights::Uniform, FairWeights::Cotangent}) {
    FillOptions fo = ro;
    fo.fair = true;
    fo.fairWeights = w;
    FillResult faired = fill(m, fo);
    ASSERT_EQ(faired.filled, 1u);
    expectInputKept(m, faired);
    expectClosedManifold(faired.mesh, 2);
    EXPECT_LT(meanPatchError(faired), 0.5 * meanPatchError(flat));
  }
}

// A hole that holds an island (faces kept in its middle, connected to the
// rest only through one vertex) and a degenerate sliver on a loop: nothing
// crashes, nothing added is wrong, the input is kept.
TEST(FillHoles, IslandAndNonManifoldVertexAndSliver) {
  const int n = 8;
  Mesh grid = makeParametric(n, n, false, false, [](double u, double v, double* p) {
    p[0] = u;
    p[1] = v;
    p[2] = 0.1 * u * v;
  });
  auto cellOf = [&](size_t f) { return std::make_pair(int(f / 2 % n), int(f / 2 / n)); };
  const std::set<std::pair<int, int>> ring{{1, 1}, {2, 1}, {3, 1}, {3, 2}, {3, 3},
                                           {2, 3}, {1, 2}, {5, 5}, {6, 5}, {5, 6}};
  Mesh m = removeFaces(grid, [&](size_t f) { return ring.count(cellOf(f)) > 0; });
  // A zero-area sliver on the edge of the second hole: vertex x at the exact
  // midpoint of a hole edge.
  const uint32_t a = uint32_t(5 * (n + 1) + 7), b = uint32_t(6 * (n + 1) + 7);
  const uint32_t x = uint32_t(m.numVertices());
  for (int k = 0; k < 3; ++k) m.xyz.push_back(0.5 * (m.xyz[3 * a + k] + m.xyz[3 * b + k]));
  m.tri.insert(m.tri.end(), {a, b, x});  // pairs with the border halfedge b -> a
  for (FillStrategy s : kFillingStrategies) {
    SCOPED_TRACE(fillStrategyName(s));
    FillResult r = fill(m, withStrategy(s));
    EXPECT_GE(r.found, 3u);
    expectInputKept(m, r);
    const Topology t = topologyOf(r.mesh);
    EXPECT_EQ(t.nonManifoldEdges, 0u);
    EXPECT_EQ(t.misorientedEdges, 0u);
    EXPECT_EQ(selfIntersections(r.mesh), 0u);
  }
}

TEST(FillHoles, ProgressIsReportedAndCanCancel) {
  Mesh sphere = makeIcosphere(3);
  Mesh m = removeFaces(sphere, [](size_t f) { return f % 97 == 0; });
  FillOptions o;
  int calls = 0;
  o.progress = [&](const char* stage, double frac) {
    EXPECT_STREQ(stage, "fill");
    EXPECT_GE(frac, 0.0);
    EXPECT_LE(frac, 1.0);
    ++calls;
    return true;
  };
  FillResult r = fill(m, o);
  EXPECT_EQ(calls, int(r.found) + 1);
  o.progress = [](const char*, double) { return false; };
  FillResult c;
  Result st = fillHoles(m.xyz.data(), m.numVertices(), m.tri.data(), m.numTriangles(), o, c);
  EXPECT_EQ(st.status, Status::Cancelled);
  EXPECT_TRUE(c.mesh.tri.empty());
}

TEST(FillHoles, BadInputIsNamed) {
  Mesh m = makeIcosphere(1);
  FillResult r;
  Mesh bad = m;
  bad.tri[7] = 9999;
  Result st = fillHoles(bad.xyz.data(), bad.numVertices(), bad.tri.data(), bad.numTriangles(),
                        FillOptions{}, r);
  EXPECT_EQ(st.status, Status::InvalidArgument);
  EXPECT_NE(st.message.find("9999"), std::string::npos);
  EXPECT_TRUE(r.mesh.tri.empty());
  bad = m;
  bad.xyz[4] = std::nan("");
  st = fillHoles(bad.xyz.data(), bad.numVertices(), bad.tri.data(), bad.numTriangles(),
                 FillOptions{}, r);
  EXPECT_EQ(st.status, Status::NonFiniteInput);
  EXPECT_NE(st.message.find("vertex 1"), std::string::npos);
  std::vector<std::vector<uint32_t>> loops;
  EXPECT_EQ(traceHoles(nullptr, 3, m.tri.data(), 1, loops).status, Status::InvalidArgument);
  FillOptions o;
  o.holeAngleLimit = std::nan("");
  EXPECT_EQ(fillHoles(m.xyz.data(), m.numVertices(), m.tri.data(), m.numTriangles(), o, r).status,
            Status::InvalidArgument);
  // Empty input is fine: nothing to do.
  EXPECT_TRUE(fillHoles(nullptr, 0, nullptr, 0, FillOptions{}, r).ok());
  EXPECT_EQ(r.found, 0u);
}

// The coordinate check works on bit patterns: its ends are exact, the sign
// and zeros of either sign do not matter.
TEST(FillHoles, CoordinateRangeEndsAreExact) {
  const Mesh m = makeIcosphere(1);
  auto statusWith = [&](double x) {
    Mesh bad = m;
    bad.xyz[5] = x;
    FillResult r;
    return fillHoles(bad.xyz.data(), bad.numVertices(), bad.tri.data(), bad.numTriangles(),
                     FillOptions{}, r)
        .status;
  };
  for (double x : {0.0, -0.0, 1e-30, -1e-30, 1e30, -1e30})
    EXPECT_EQ(statusWith(x), Status::Ok) << x;
  for (double x : {std::nextafter(1e-30, 0.0), -std::nextafter(1e-30, 0.0), 5e-324,
                   std::nextafter(1e30, 1e300), -std::nextafter(1e30, 1e300)})
    EXPECT_EQ(statusWith(x), Status::InvalidArgument) << x;
  for (double x : {HUGE_VAL, -HUGE_VAL, std::nan("")})
    EXPECT_EQ(statusWith(x), Status::NonFiniteInput) << x;
}

TEST(FillHoles, NoneOnlyTracesAndClassifies) {
  Mesh m = removeFaces(makeIcosphere(2), [](size_t f) { return f == 3; });
  FillOptions o;
  o.strategy = FillStrategy::None;
  FillResult r = fill(m, o);
  ASSERT_EQ(r.found, 1u);
  EXPECT_EQ(r.holes[0].outcome, HoleOutcome::Skipped);
  EXPECT_EQ(r.mesh.tri, m.tri);
}

// Regression (elephant-with-holes left 18 loops partial): greedy ears can
// leave a last quad whose both diagonals fold beyond the angle limit. The ear
// rules then fall back to minweight, which closes the hole correctly.
TEST(FillHoles, GreedyEarsFoldedLastQuadFallsBackToMinWeight) {
  Mesh torus = makeTorus(48, 24);
  jitterVertices(torus, 0.02, 15);
  const double c[3] = {1.35, 0, 0};
  const Mesh m = cutDisc(torus, c, 0.3);
  FillOptions greedy;
  greedy.minWeightMaxEdges = 0;  // no fallback: the greedy ears alone
  FillResult stuck = fill(m, greedy);
  ASSERT_EQ(stuck.found, 1u);
  EXPECT_EQ(stuck.holes[0].outcome, HoleOutcome::Partial);  // the failure being fixed
  expectInputKept(m, stuck);
  EXPECT_EQ(selfIntersections(stuck.mesh), 0u);  // what was kept is correct
  FillResult r = fill(m, FillOptions{});
  EXPECT_EQ(r.holes[0].outcome, HoleOutcome::Filled);
  EXPECT_EQ(r.holes[0].strategy, FillStrategy::MinWeight);
  expectClosedManifold(r.mesh, 0);
}

// One face flipped next to a hole: its border halfedges no longer chain head
// to tail. Tracing still puts every border edge in one chain, and filling
// adds nothing that breaks the mesh further.
TEST(FillHoles, InconsistentOrientationNextToHoleIsSafe) {
  const Mesh sphere = makeIcosphere(3);
  const double c[3] = {0, 0, 1};
  Mesh m = cutDisc(sphere, c, 0.25);
  // Flip a face that has a border edge.
  Halfedges he;
  buildHalfedges(m.tri.data(), m.numTriangles(), m.numVertices(), he);
  size_t flip = 0;
  while (flip < m.numTriangles() && !he.isBorder(uint32_t(3 * flip)) &&
         !he.isBorder(uint32_t(3 * flip + 1)) && !he.isBorder(uint32_t(3 * flip + 2)))
    ++flip;
  ASSERT_LT(flip, m.numTriangles());
  std::swap(m.tri[3 * flip + 1], m.tri[3 * flip + 2]);
  std::vector<std::vector<uint32_t>> loops;
  ASSERT_TRUE(
      traceHoles(m.xyz.data(), m.numVertices(), m.tri.data(), m.numTriangles(), loops).ok());
  size_t traced = 0;
  for (const auto& l : loops) traced += l.size();
  size_t border = 0;
  buildHalfedges(m.tri.data(), m.numTriangles(), m.numVertices(), he);
  for (uint32_t e = 0; e < he.twin.size(); ++e) border += he.isBorder(e);
  EXPECT_EQ(traced, border);
  FillResult r = fill(m, FillOptions{});
  expectInputKept(m, r);
  EXPECT_EQ(topologyOf(r.mesh).nonManifoldEdges, 0u);
  EXPECT_EQ(selfIntersections(r.mesh), 0u);
}

// Fairing moves the patch out of the loop's bounding box, where the checks
// have gathered no faces yet: a closed tetrahedron there, straddling the
// sphere the faired cap would follow, must still be seen. The faired patch is
// then dropped for the refined one (flat, inside the box): filled, nothing
// intersects.
TEST(FillHoles, FairedPatchLeavingTheLoopBoxIsChecked) {
  const double c[3] = {0, 0, 1};
  Mesh m = cutDisc(makeIcosphere(4), c, 0.4);
  double loopTop = -1;
  {
    std::vector<std::vector<uint32_t>> loops;
    ASSERT_TRUE(traceHoles(m.xyz.data(), m.numVertices(), m.tri.data(), m.numTriangles(), loops)
                    .ok());
    ASSERT_EQ(loops.size(), 1u);
    for (uint32_t v : loops[0]) loopTop = std::max(loopTop, m.xyz[3 * v + 2]);
  }
  ASSERT_LT(loopTop, 0.95);
  const uint32_t t0 = uint32_t(m.numVertices());
  const double tet[4][3] = {{0.05, 0, 0.96}, {-0.03, 0.04, 0.96}, {-0.03, -0.04, 0.96}, {0, 0, 1.04}};
  for (const auto& p : tet) m.xyz.insert(m.xyz.end(), p, p + 3);
  // Outward orientation: base seen from below, sides from outside.
  const uint32_t faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}};
  for (const auto& f : faces) m.tri.insert(m.tri.end(), {t0 + f[0], t0 + f[1], t0 + f[2]});
  ASSERT_EQ(selfIntersections(m), 0u);
  for (FillStrategy s : {FillStrategy::MinWeight, FillStrategy::Neighbours}) {
    SCOPED_TRACE(fillStrategyName(s));
    FillOptions o = withStrategy(s);
    o.refine = o.fair = true;
    FillResult r = fill(m, o);
    EXPECT_EQ(r.filled, 1u);
    expectInputKept(m, r);
    EXPECT_EQ(selfIntersections(r.mesh), 0u);
    // The patch that was kept stays below the tetrahedron's base.
    for (size_t f = m.numTriangles(); f < r.mesh.numTriangles(); ++f)
      for (int i = 0; i < 3; ++i) EXPECT_LT(r.mesh.xyz[3 * r.mesh.tri[3 * f + i] + 2], 0.96);
  }
}

// The patch-edge table (open addressing, deletion by backward shift) agrees
// with a map under adds and removes that collide.
TEST(PatchMesh, EdgeCounterMatchesAMap) {
  EdgeCounter counter;
  std::map<std::pair<uint32_t, uint32_t>, uint32_t> expected;
  uint32_t seed = 1;
  auto next = [&] { return seed = seed * 1664525u + 1013904223u; };
  std::vector<std::pair<uint32_t, uint32_t>> added;
  for (int step = 0; step < 20000; ++step) {
    if (added.empty() || next() % 3 != 0) {
      const uint32_t a = next() % 64, b = next() % 64;
      if (a == b) continue;
      counter.add(a, b);
      ++expected[{std::min(a, b), std::max(a, b)}];
      added.push_back({a, b});
    } else {
      const size_t i = next() % added.size();
      const auto [a, b] = added[i];
      added[i] = added.back();
      added.pop_back();
      counter.remove(b, a);
      if (--expected[{std::min(a, b), std::max(a, b)}] == 0) expected.erase({std::min(a, b), std::max(a, b)});
    }
    if (step % 97 == 0)
      for (uint32_t a = 0; a < 64; ++a)
        for (uint32_t b = a + 1; b < 64; ++b) {
          auto it = expected.find({a, b});
          ASSERT_EQ(counter.count(b, a), it == expected.end() ? 0u : it->second);
        }
  }
}

// The corner grid finds every face of extent at most r whose box overlaps a
// query box when asked for the box grown by r.
TEST(PatchMesh, CornerGridFindsEveryNearbyFace) {
  const Mesh m = makeTorus(40, 16);
  std::vector<uint32_t> faces;
  double r = 0;
  for (uint32_t f = 0; f < m.numTriangles(); ++f) {
    faces.push_back(f);
    const Box3 b = faceBox(m.xyz.data(), &m.tri[3 * f]);
    for (int k = 0; k < 3; ++k) r = std::max(r, b.hi[k] - b.lo[k]);
  }
  for (double cell : {0.5 * r, r, 3 * r}) {
    CornerGrid grid;
    grid.build(m.xyz.data(), m.tri.data(), faces.data(), faces.size(), cell);
    uint32_t seed = 7;
    auto unit = [&] { return (seed = seed * 1664525u + 1013904223u) / 4294967296.0; };
    for (int q = 0; q < 200; ++q) {
      Box3 box;
      for (int k = 0; k < 3; ++k) {
        const double x = 3 * unit() - 1.5, w = 0.3 * unit();
        box.lo[k] = x;
        box.hi[k] = x + w;
      }
      Box3 wide = box;
      for (int k = 0; k < 3; ++k) wide.lo[k] -= r, wide.hi[k] += r;
      std::set<uint32_t> found;
      grid.query(wide, [&](uint32_t f) { found.insert(f); });
      for (uint32_t f = 0; f < m.numTriangles(); ++f)
        if (boxesOverlap(faceBox(m.xyz.data(), &m.tri[3 * f]), box)) ASSERT_TRUE(found.count(f)) << f;
    }
  }
}

// Reference for coplanar faces: closed segments and triangles in the
// projection dropping `axis` (injective on the plane), by edge crossings and
// containment, the formulation the separating-edge and cone tests replaced.
namespace {

bool refOnSegment(const double* p, const double* q, const double* r, int axis) {
  const int u = (axis + 1) % 3, w = (axis + 2) % 3;
  return std::min(p[u], q[u]) <= r[u] && r[u] <= std::max(p[u], q[u]) &&
         std::min(p[w], q[w]) <= r[w] && r[w] <= std::max(p[w], q[w]);
}

bool refSegments(const double* p, const double* q, const double* a, const double* b, int axis) {
  const int d1 = orient2dProjected(p, q, a, axis), d2 = orient2dProjected(p, q, b, axis);
  const int d3 = orient2dProjected(a, b, p, axis), d4 = orient2dProjected(a, b, q, axis);
  if (d1 * d2 < 0 && d3 * d4 < 0) return true;
  return (d1 == 0 && refOnSegment(p, q, a, axis)) || (d2 == 0 && refOnSegment(p, q, b, axis)) ||
         (d3 == 0 && refOnSegment(a, b, p, axis)) || (d4 == 0 && refOnSegment(a, b, q, axis));
}

bool refInside(const double* r, const double* a, const double* b, const double* c, int axis) {
  const int o = orient2dProjected(a, b, c, axis);
  const int x = orient2dProjected(a, b, r, axis), y = orient2dProjected(b, c, r, axis),
            z = orient2dProjected(c, a, r, axis);
  return o != 0 && (x == 0 || x == o) && (y == 0 || y == o) && (z == 0 || z == o);
}

// Closed segment pq against the closed non-degenerate triangle abc.
bool refSegmentTriangle(const double* p, const double* q, const double* a, const double* b,
                        const double* c, int axis) {
  return refInside(p, a, b, c, axis) || refInside(q, a, b, c, axis) ||
         refSegments(p, q, a, b, axis) || refSegments(p, q, b, c, axis) ||
         refSegments(p, q, c, a, axis);
}

}  // namespace

// Coplanar pairs (an axis-aligned plane, found by comparisons, and a tilted
// one, found by orient3d) on a small integer lattice, so that collinear and
// touching configurations are frequent: facesIntersect agrees with the
// edge-crossing reference for disjoint faces, faces sharing a vertex and
// faces sharing an edge.
TEST(FacesIntersect, CoplanarFastPathsMatchEdgeCrossingReference) {
  uint32_t seed = 11;
  auto coord = [&] { return double((seed = seed * 1664525u + 1013904223u) >> 29); };  // 0..7
  for (int plane = 0; plane < 2; ++plane) {
    size_t checked[3] = {0, 0, 0}, hits[3] = {0, 0, 0};
    for (int trial = 0; trial < 6000; ++trial) {
      std::vector<double> xyz;
      for (int i = 0; i < 6; ++i) {
        const double x = coord(), y = coord();
        if (plane == 0)
          xyz.insert(xyz.end(), {x, y, 3.0});
        else
          xyz.insert(xyz.end(), {x, y, x + 2 * y - 5});
      }
      const double* P[6];
      for (int i = 0; i < 6; ++i) P[i] = &xyz[3 * i];
      const int axis = 2;  // both planes project injectively onto xy
      auto flat = [&](int a, int b, int c) { return orient2dProjected(P[a], P[b], P[c], axis) == 0; };
      for (int shared = 0; shared < 3; ++shared) {
        // s = (0, 1, 2); t shares its first `shared` corners with s.
        const uint32_t s[3] = {0, 1, 2};
        uint32_t t[3] = {3, 4, 5};
        if (shared >= 1) t[0] = 0;
        if (shared == 2) t[1] = 1, std::swap(t[0], t[1]);  // t = (1, 0, 5): edge 0-1 reversed
        if (flat(s[0], s[1], s[2]) || flat(int(t[0]), int(t[1]), int(t[2]))) continue;
        bool expected;
        if (shared == 0) {
          expected = false;
          for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
              expected = expected || refSegments(P[s[i]], P[s[(i + 1) % 3]], P[t[j]],
                                                 P[t[(j + 1) % 3]], axis);
          expected = expected || refInside(P[t[0]], P[0], P[1], P[2], axis) ||
                     refInside(P[0], P[t[0]], P[t[1]], P[t[2]], axis);
        } else if (shared == 1) {
          // Beyond the shared corner 0: the edge opposite it in one face
          // meets the other face.
          expected = refSegmentTriangle(P[4], P[5], P[0], P[1], P[2], axis) ||
                     refSegmentTriangle(P[1], P[2], P[0], P[4], P[5], axis);
        } else {
          // Folded onto each other: the third corners on one side of 0-1.
          expected = orient2dProjected(P[0], P[1], P[2], axis) ==
                     orient2dProjected(P[0], P[1], P[5], axis);
        }
        ++checked[shared];
        hits[shared] += expected;
        ASSERT_EQ(facesIntersect(xyz.data(), s, t), expected)
            << "plane " << plane << " shared " << shared << " trial " << trial;
        ASSERT_EQ(facesIntersect(xyz.data(), t, s), expected);
      }
    }
    for (int k = 0; k < 3; ++k) {  // both outcomes occur often enough to mean something
      EXPECT_GT(hits[k], checked[k] / 20) << plane << " " << k;
      EXPECT_LT(hits[k], checked[k] - checked[k] / 20) << plane << " " << k;
    }
  }
}

// The edge index of the hole stages agrees with the halfedges on border
// halfedges and on edge existence, on a mesh with holes, a non-manifold edge
// (a third face on an edge) and a reversed face.
TEST(EdgeIndex, BorderAndEdgesMatchHalfedges) {
  Mesh m = removeFaces(makeTorus(20, 10), [](size_t f) { return f % 17 == 3 || f == 40; });
  m.tri.insert(m.tri.end(), {m.tri[0], m.tri[1], m.tri[5 * 3 + 2]});
  std::swap(m.tri[3 * 9 + 1], m.tri[3 * 9 + 2]);
  Halfedges he;
  buildHalfedges(m.tri.data(), m.numTriangles(), m.numVertices(), he);
  EdgeIndex ei;
  ASSERT_TRUE(buildEdgeIndex(m.tri.data(), m.numTriangles(), m.numVertices(), ei));
  std::vector<uint32_t> border;
  for (uint32_t e = 0; e < he.twin.size(); ++e)
    if (he.isBorder(e)) border.push_back(e);
  EXPECT_EQ(ei.border, border);
  ASSERT_EQ(ei.borderByOrigin.size(), border.size());
  for (size_t i = 0; i < border.size(); ++i) {
    EXPECT_EQ(uint32_t(ei.borderByOrigin[i] >> 32), he.origin(uint32_t(ei.borderByOrigin[i])));
    if (i > 0) EXPECT_LT(ei.borderByOrigin[i - 1], ei.borderByOrigin[i]);
  }
  std::set<std::pair<uint32_t, uint32_t>> edges;
  for (uint32_t e = 0; e < he.twin.size(); ++e)
    edges.insert({std::min(he.origin(e), he.target(e)), std::max(he.origin(e), he.target(e))});
  for (uint32_t a = 0; a < m.numVertices(); ++a)
    for (uint32_t b = 0; b < m.numVertices(); ++b)
      ASSERT_EQ(ei.hasEdge(a, b), edges.count({std::min(a, b), std::max(a, b)}) > 0) << a << " " << b;
  std::vector<uint32_t> offset, outgoing;
  buildOutgoing(m.tri.data(), m.numTriangles(), m.numVertices(), offset, outgoing);
  EXPECT_EQ(offset, he.outOffset);
  EXPECT_EQ(outgoing, he.outgoing);
  // A face with a repeated index is refused (the caller leaves it out).
  m.tri.insert(m.tri.end(), {m.tri[3], m.tri[4], m.tri[3]});
  EXPECT_FALSE(buildEdgeIndex(m.tri.data(), m.numTriangles(), m.numVertices(), ei));
}

// The faces near each hole are gathered in one pass for all loops (a plan
// grid of loop boxes), loops too large for it from the input grids: holes
// spread over the mesh, some with a needle through them (unfillable), one
// large cap: every other hole closes, the needles' holes stay open, and no
// patch intersects anything.
TEST(FillHoles, PlannedAndUnplannedHolesSeeTheFacesNearThem) {
  const Mesh sphere = makeIcosphere(4);
  // Single-face holes away from the cap and from each other (no shared vertex).
  std::vector<size_t> single;
  std::set<uint32_t> usedVerts;
  for (size_t f = 100; f < sphere.numTriangles(); f += 397) {
    double c[3];
    faceCentroid(sphere, f, c);
    const uint32_t* t = &sphere.tri[3 * f];
    if (c[2] > 0.6 || usedVerts.count(t[0]) || usedVerts.count(t[1]) || usedVerts.count(t[2]))
      continue;
    single.push_back(f);
    usedVerts.insert(t, t + 3);
  }
  ASSERT_GE(single.size(), 8u);
  Mesh m = removeFaces(sphere, [&](size_t f) {
    double c[3];
    faceCentroid(sphere, f, c);
    return std::count(single.begin(), single.end(), f) > 0 || c[2] > 0.8;
  });
  size_t needles = 0;
  for (size_t i = 0; i < single.size(); i += 2, ++needles) {
    double c[3];
    faceCentroid(sphere, single[i], c);
    const uint32_t base = uint32_t(m.numVertices());
    m.xyz.insert(m.xyz.end(), {0.9 * c[0], 0.9 * c[1], 0.9 * c[2], 1.1 * c[0], 1.1 * c[1],
                               1.1 * c[2], 1.1 * c[0] + 0.002, 1.1 * c[1], 1.1 * c[2]});
    m.tri.insert(m.tri.end(), {base, base + 1, base + 2});
  }
  ASSERT_EQ(selfIntersections(m), 0u);
  for (FillStrategy s : kFillingStrategies) {
    SCOPED_TRACE(fillStrategyName(s));
    FillOptions o = withStrategy(s);
    o.maxHoleEdges = 200;
    FillResult r = fill(m, o);
    expectInputKept(m, r);
    // Loops: the single-face holes, the cap, one per needle.
    ASSERT_EQ(r.found, single.size() + 1 + needles);
    EXPECT_EQ(r.filled, single.size() + 1 - needles);
    EXPECT_EQ(selfIntersections(r.mesh), 0u);
    EXPECT_EQ(topologyOf(r.mesh).nonManifoldEdges, 0u);
  }
}

// Loops whose boxes span most of the mesh (a tilted band cut out of a
// sphere) are left out of the one-pass gathering and see the faces near
// them through the input grids: a needle across both rims blocks the
// middle of both patches, and nothing intersects.
TEST(FillHoles, UnplannedLoopsSeeTheFacesNearThem) {
  const Mesh sphere = makeIcosphere(4);
  Mesh m = removeFaces(sphere, [&](size_t f) {
    double c[3];
    faceCentroid(sphere, f, c);
    return std::fabs(c[0] + c[1] + c[2]) < 0.12;
  });
  const uint32_t base = uint32_t(m.numVertices());
  m.xyz.insert(m.xyz.end(), {-0.3, -0.3, -0.3, 0.3, 0.3, 0.3, 0.31, 0.3, 0.3});
  m.tri.insert(m.tri.end(), {base, base + 1, base + 2});
  ASSERT_EQ(selfIntersections(m), 0u);
  for (FillStrategy s : kFillingStrategies) {
    SCOPED_TRACE(fillStrategyName(s));
    FillOptions o = withStrategy(s);
    o.maxHoleEdges = 400;
    o.minWeightMaxEdges = 400;
    FillResult r = fill(m, o);
    expectInputKept(m, r);
    ASSERT_EQ(r.found, 3u);  // two rims and the needle's boundary
    EXPECT_GT(r.mesh.numTriangles(), m.numTriangles());
    EXPECT_LT(r.filled, 2u);  // the needle crosses both rims' planes
    EXPECT_EQ(selfIntersections(r.mesh), 0u);
    EXPECT_EQ(topologyOf(r.mesh).nonManifoldEdges, 0u);
  }
}
