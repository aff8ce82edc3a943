// Surface reconstruction on samples of analytic surfaces (tests/surface_samplers.h):
// manifoldness, orientation, genus, boundary loops, distance to the true
// surface, use of the samples, and independence of the input order.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <set>

#include "crustfill/crustfill.h"
#include "halfedge.h"
#include "reconstruct_stages.h"
#include "surface_samplers.h"

namespace crustfill {
namespace {

using testing::SampledSurface;

// Topology of a triangle mesh from its halfedges (a checker of its own, so
// that these tests do not depend on the inspection stage).
struct Topology {
  size_t faces = 0, usedVertices = 0, edges = 0, borderEdges = 0;
  size_t nonManifoldEdges = 0, nonManifoldVertices = 0, misorientedEdges = 0;
  size_t duplicateFaces = 0, degenerateFaces = 0, components = 0, boundaryLoops = 0;
  long long chi = 0;
  long long genus() const {
    return (2 * (long long)components - (long long)boundaryLoops - chi) / 2;
  }
};

Topology inspect(const Mesh& m) {
  Topology t;
  const size_t numFaces = m.numTriangles(), numVerts = m.numVertices();
  t.faces = numFaces;
  Halfedges he;
  buildHalfedges(m.tri.data(), numFaces, numVerts, he);
  std::vector<uint8_t> used(numVerts, 0);
  std::set<std::array<uint32_t, 3>> seen;
  for (size_t f = 0; f < numFaces; ++f) {
    std::array<uint32_t, 3> k{m.tri[3 * f], m.tri[3 * f + 1], m.tri[3 * f + 2]};
    if (k[0] == k[1] || k[1] == k[2] || k[0] == k[2]) ++t.degenerateFaces;
    for (uint32_t v : k) used[v] = 1;
    std::sort(k.begin(), k.end());
    if (!seen.insert(k).second) ++t.duplicateFaces;
  }
  for (uint8_t u : used) t.usedVertices += u;
  size_t interiorHalfedges = 0;
  std::map<uint32_t, std::vector<uint32_t>> borderFrom;
  for (uint32_t e = 0; e < 3 * numFaces; ++e) {
    const int32_t tw = he.twin[e];
    if (tw == kBorderHalfedge) {
      ++t.borderEdges;
      borderFrom[he.origin(e)].push_back(e);
    } else if (tw == kNonManifoldHalfedge) {
      ++t.nonManifoldEdges;
    } else {
      ++interiorHalfedges;
      if (he.origin(uint32_t(tw)) != he.target(e)) ++t.misorientedEdges;
    }
  }
  t.misorientedEdges /= 2;
  t.edges = interiorHalfedges / 2 + t.borderEdges;
  // Fans per vertex.
  std::vector<uint8_t> visited(3 * numFaces, 0);
  for (size_t v = 0; v < numVerts; ++v) {
    int fans = 0;
    for (uint32_t k = he.outOffset[v]; k < he.outOffset[v + 1]; ++k) {
      uint32_t e0 = he.outgoing[k];
      if (visited[e0]) continue;
      ++fans;
      visited[e0] = 1;
      for (uint32_t e = e0;;) {
        int32_t tw = he.twin[prevHalfedge(e)];
        if (tw < 0 || visited[tw] || he.origin(uint32_t(tw)) != v) break;
        e = uint32_t(tw);
        visited[e] = 1;
      }
      for (uint32_t e = e0;;) {
        int32_t tw = he.twin[e];
        if (tw < 0) break;
        uint32_t n = nextHalfedge(uint32_t(tw));
        if (visited[n] || he.origin(n) != v) break;
        e = n;
        visited[e] = 1;
      }
    }
    if (fans > 1) ++t.nonManifoldVertices;
  }
  // Boundary loops: follow border halfedges head to tail.
  std::vector<uint8_t> inLoop(3 * numFaces, 0);
  for (auto& entry : borderFrom)
    for (uint32_t e0 : entry.second) {
      if (inLoop[e0]) continue;
      ++t.boundaryLoops;
      for (uint32_t e = e0; !inLoop[e];) {
        inLoop[e] = 1;
        auto it = borderFrom.find(he.target(e));
        if (it == borderFrom.end()) break;
        uint32_t next = e;
        for (uint32_t c : it->second)
          if (!inLoop[c]) next = c;
        e = next;
      }
    }
  // Components through shared edges.
  std::vector<uint32_t> parent(numFaces);
  std::iota(parent.begin(), parent.end(), 0u);
  std::function<uint32_t(uint32_t)> root = [&](uint32_t f) {
    while (parent[f] != f) f = parent[f] = parent[parent[f]];
    return f;
  };
  for (uint32_t e = 0; e < 3 * numFaces; ++e)
    if (he.twin[e] >= 0) parent[root(faceOf(e))] = root(faceOf(uint32_t(he.twin[e])));
  for (uint32_t f = 0; f < numFaces; ++f) t.components += root(f) == f;
  t.chi = (long long)t.usedVertices - (long long)t.edges + (long long)t.faces;
  return t;
}

bool delaunayBuilt() {
  const double xyz[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1};
  TetMesh tets;
  return delaunay3d(xyz, 5, DelaunayOptions(), tets).status != Status::NotImplemented;
}

#define REQUIRE_DELAUNAY() \
  if (!delaunayBuilt()) GTEST_SKIP() << "delaunay3d is not built in this branch yet"

// Every output triangle is a facet of the Delaunay tetrahedralization, which
// is what rules out overlaps and intersections between output triangles.
size_t countNonDelaunayTriangles(const std::vector<double>& xyz, const Mesh& m) {
  TetMesh tets;
  if (!delaunay3d(xyz.data(), xyz.size() / 3, DelaunayOptions(), tets).ok())
    return m.numTriangles();
  std::set<std::array<uint32_t, 3>> facets;
  for (size_t t = 0; t < tets.numTets(); ++t) {
    if (tets.isInfinite(t)) continue;
    for (int lv = 0; lv < 4; ++lv) {
      std::array<uint32_t, 3> k;
      int n = 0;
      for (int i = 0; i < 4; ++i)
        if (i != lv) k[n++] = tets.tetVerts[4 * t + i];
      std::sort(k.begin(), k.end());
      facets.insert(k);
    }
  }
  size_t bad = 0;
  for (size_t f = 0; f < m.numTriangles(); ++f) {
    std::array<uint32_t, 3> k{m.tri[3 * f], m.tri[3 * f + 1], m.tri[3 * f + 2]};
    std::sort(k.begin(), k.end());
    bad += facets.count(k) == 0;
  }
  return bad;
}

// Largest distance to the true surface over the vertices, edge midpoints and
// centroids of the triangles.
double maxDistance(const SampledSurface& s, const Mesh& m) {
  double worst = 0;
  for (size_t f = 0; f < m.numTriangles(); ++f) {
    const double* v[3];
    for (int i = 0; i < 3; ++i) v[i] = &m.xyz[3 * size_t(m.tri[3 * f + i])];
    double q[3];
    for (int i = 0; i < 3; ++i) {
      for (int a = 0; a < 3; ++a) q[a] = 0.5 * (v[i][a] + v[(i + 1) % 3][a]);
      worst = std::max(worst, s.distance(q));
    }
    for (int a = 0; a < 3; ++a) q[a] = (v[0][a] + v[1][a] + v[2][a]) / 3;
    worst = std::max(worst, s.distance(q));
  }
  return worst;
}

// Outward orientation of a closed mesh: positive enclosed volume.
double signedVolume(const Mesh& m) {
  double v = 0;
  for (size_t f = 0; f < m.numTriangles(); ++f) {
    const double* a = &m.xyz[3 * size_t(m.tri[3 * f])];
    const double* b = &m.xyz[3 * size_t(m.tri[3 * f + 1])];
    const double* c = &m.xyz[3 * size_t(m.tri[3 * f + 2])];
    v += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
         a[2] * (b[0] * c[1] - b[1] * c[0]);
  }
  return v / 6;
}

struct Expect {
  bool closed = true;
  int genus = 0;
  size_t boundaryLoops = 0;  // when not closed
  size_t components = 1;
  double minUsed = 0.99;       // fraction of samples used as vertices
  double maxDistance = 0.005;  // relative to the bounding-box diagonal
};

ReconstructResult reconstructChecked(const SampledSurface& s, const Expect& e) {
  ReconstructResult r;
  Result res = reconstruct(s.xyz.data(), s.numPoints(), ReconstructOptions(), r);
  EXPECT_TRUE(res.ok()) << res.message;
  const Topology t = inspect(r.mesh);
  EXPECT_EQ(r.mesh.xyz, s.xyz) << "the mesh interpolates the input points";
  EXPECT_GT(t.faces, 0u);
  EXPECT_EQ(t.nonManifoldEdges, 0u);
  EXPECT_EQ(t.nonManifoldVertices, 0u);
  EXPECT_EQ(t.misorientedEdges, 0u);
  EXPECT_EQ(t.duplicateFaces, 0u);
  EXPECT_EQ(t.degenerateFaces, 0u);
  EXPECT_EQ(countNonDelaunayTriangles(s.xyz, r.mesh), 0u);
  EXPECT_EQ(countSelfIntersections(r.mesh.xyz.data(), r.mesh.numVertices(), r.mesh.tri.data(),
                                   r.mesh.numTriangles()),
            0u);
  EXPECT_EQ(t.components, e.components);
  if (e.closed) {
    EXPECT_EQ(t.borderEdges, 0u);
    EXPECT_EQ(t.boundaryLoops, 0u);
    EXPECT_EQ(t.genus(), e.genus) << "chi " << t.chi;
    EXPECT_GT(signedVolume(r.mesh), 0) << "normals point outwards";
  } else {
    EXPECT_EQ(t.boundaryLoops, e.boundaryLoops);
  }
  EXPECT_GE(double(t.usedVertices), e.minUsed * double(s.numPoints()))
      << t.usedVertices << " of " << s.numPoints();
  EXPECT_LE(maxDistance(s, r.mesh), e.maxDistance * s.diagonal);
  // Left-out samples are exactly the unused ones.
  EXPECT_EQ(r.leftOut.size(), s.numPoints() - t.usedVertices);
  EXPECT_EQ(r.leftOut.size(), r.leftOutReason.size());
  EXPECT_EQ(r.poleNormals.size(), 3 * s.numPoints());
  return r;
}

TEST(Reconstruct, SphereAtTwoDensities) {
  REQUIRE_DELAUNAY();
  for (double spacing : {0.065, 0.04}) {
    SCOPED_TRACE(spacing);
    SampledSurface s = testing::sampleSphere(spacing);
    ASSERT_GT(s.numPoints(), 1500u);
    reconstructChecked(s, Expect());
  }
}

TEST(Reconstruct, PoleNormalsFollowTheSurfaceNormal) {
  REQUIRE_DELAUNAY();
  SampledSurface s = testing::sampleSphere(0.05);
  ReconstructResult r = reconstructChecked(s, Expect());
  size_t good = 0;
  for (size_t p = 0; p < s.numPoints(); ++p) {
    const double* q = &s.xyz[3 * p];
    const float* n = &r.poleNormals[3 * p];
    const double c = (q[0] * n[0] + q[1] * n[1] + q[2] * n[2]) / testing::norm3(q);
    good += c > std::cos(0.2);  // outward, within about 11 degrees
  }
  EXPECT_GE(double(good), 0.99 * double(s.numPoints()));
}

TEST(Reconstruct, Ellipsoid124) {
  REQUIRE_DELAUNAY();
  SampledSurface s = testing::sampleEllipsoid(0.03);
  ASSERT_GT(s.numPoints(), 2000u);
  reconstructChecked(s, Expect());
}

TEST(Reconstruct, TorusAtTwoDensities) {
  REQUIRE_DELAUNAY();
  for (double spacing : {0.06, 0.04}) {
    SCOPED_TRACE(spacing);
    SampledSurface s = testing::sampleTorus(spacing);
    Expect e;
    e.genus = 1;
    reconstructChecked(s, e);
  }
}

TEST(Reconstruct, Genus2) {
  REQUIRE_DELAUNAY();
  SampledSurface s = testing::sampleGenus2(0.035);
  Expect e;
  e.genus = 2;
  reconstructChecked(s, e);
}

// The flat faces of a rounded box are a known weak spot of the cocone (the
// Voronoi cells of nearly coplanar samples are degenerate): a few small holes
// may stay there, for the hole filling to close.
TEST(Reconstruct, RoundedCube) {
  REQUIRE_DELAUNAY();
  SampledSurface s = testing::sampleRoundedCube(0.05, 0.3);
  ReconstructResult r;
  ASSERT_TRUE(reconstruct(s.xyz.data(), s.numPoints(), ReconstructOptions(), r).ok());
  const Topology t = inspect(r.mesh);
  EXPECT_EQ(t.nonManifoldEdges, 0u);
  EXPECT_EQ(t.nonManifoldVertices, 0u);
  EXPECT_EQ(t.misorientedEdges, 0u);
  EXPECT_EQ(t.components, 1u);
  EXPECT_EQ(countNonDelaunayTriangles(s.xyz, r.mesh), 0u);
  EXPECT_GE(double(t.usedVertices), 0.99 * double(s.numPoints()));
  EXPECT_LE(double(t.borderEdges), 0.03 * double(t.edges));
  EXPECT_LE(maxDistance(s, r.mesh), 0.005 * s.diagonal);
  EXPECT_GT(signedVolume(r.mesh), 0);
}

// Sharp edges break the smoothness the cocone relies on: the result may have
// holes near the edges, but stays a clean oriented manifold over the samples
// and cuts the edges by less than the sample spacing.
TEST(Reconstruct, SharpCubeStaysManifold) {
  REQUIRE_DELAUNAY();
  const double spacing = 0.06;
  SampledSurface s = testing::sampleSharpCube(spacing);
  ReconstructResult r;
  ASSERT_TRUE(reconstruct(s.xyz.data(), s.numPoints(), ReconstructOptions(), r).ok());
  const Topology t = inspect(r.mesh);
  EXPECT_EQ(t.nonManifoldEdges, 0u);
  EXPECT_EQ(t.nonManifoldVertices, 0u);
  EXPECT_EQ(t.misorientedEdges, 0u);
  EXPECT_EQ(t.components, 1u);
  EXPECT_EQ(countNonDelaunayTriangles(s.xyz, r.mesh), 0u);
  EXPECT_GE(double(t.usedVertices), 0.97 * double(s.numPoints()));
  EXPECT_LE(double(t.borderEdges), 0.03 * double(t.edges));
  EXPECT_LE(maxDistance(s, r.mesh), spacing);
}

TEST(Reconstruct, OpenHemisphereHasOneBoundaryLoop) {
  REQUIRE_DELAUNAY();
  SampledSurface s = testing::sampleHemisphere(0.05);
  Expect e;
  e.closed = false;
  e.boundaryLoops = 1;
  e.minUsed = 0.97;      // a few rim samples may be left out as boundary samples
  e.maxDistance = 0.01;  // chords along the rim
  reconstructChecked(s, e);
}

TEST(Reconstruct, TerrainHasOneBoundaryLoop) {
  REQUIRE_DELAUNAY();
  SampledSurface s = testing::sampleTerrain(0.04);
  Expect e;
  e.closed = false;
  e.boundaryLoops = 1;
  e.minUsed = 0.97;
  e.maxDistance = 0.01;  // chords along the border
  reconstructChecked(s, e);
}

TEST(Reconstruct, TwoCloseSheetsStaySeparate) {
  REQUIRE_DELAUNAY();
  const double spacing = 0.04;
  SampledSurface lower = testing::sampleTerrain(spacing, 0.0, 9);
  SampledSurface upper = testing::sampleTerrain(spacing, 0.1, 10);
  SampledSurface both = lower;
  both.xyz.insert(both.xyz.end(), upper.xyz.begin(), upper.xyz.end());
  both.distance = [&](const double* p) { return std::min(lower.distance(p), upper.distance(p)); };
  Expect e;
  e.closed = false;
  e.boundaryLoops = 2;
  e.components = 2;
  e.minUsed = 0.97;
  e.maxDistance = 0.015;  // chords along the borders
  ReconstructResult r = reconstructChecked(both, e);
  const uint32_t split = uint32_t(lower.numPoints());
  size_t bridging = 0;
  for (size_t f = 0; f < r.mesh.numTriangles(); ++f) {
    int upperCount = 0;
    for (int i = 0; i < 3; ++i) upperCount += r.mesh.tri[3 * f + i] >= split;
    bridging += upperCount != 0 && upperCount != 3;
  }
  EXPECT_EQ(bridging, 0u) << "triangles joining the two sheets";
}

// Noise of 10% of the spacing: the cocone misses a few triangles; what is
// left is a clean manifold with at most a few small holes.
TEST(Reconstruct, NoisySphere) {
  REQUIRE_DELAUNAY();
  SampledSurface s = testing::sampleNoisySphere(0.05, 0.005);
  ReconstructResult r;
  ASSERT_TRUE(reconstruct(s.xyz.data(), s.numPoints(), ReconstructOptions(), r).ok());
  const Topology t = inspect(r.mesh);
  EXPECT_EQ(t.nonManifoldEdges, 0u);
  EXPECT_EQ(t.nonManifoldVertices, 0u);
  EXPECT_EQ(t.misorientedEdges, 0u);
  EXPECT_EQ(t.components, 1u);
  EXPECT_EQ(countNonDelaunayTriangles(s.xyz, r.mesh), 0u);
  EXPECT_GE(double(t.usedVertices), 0.99 * double(s.numPoints()));
  EXPECT_LE(t.boundaryLoops, 5u);
  EXPECT_LE(double(t.borderEdges), 0.005 * double(t.edges));
  EXPECT_LE(maxDistance(s, r.mesh), 0.005 * s.diagonal);
  EXPECT_GT(signedVolume(r.mesh), 0);
}

TEST(Reconstruct, SameTrianglesForAPermutedInput) {
  REQUIRE_DELAUNAY();
  SampledSurface s = testing::sampleTorus(0.06, 11);
  const size_t n = s.numPoints();
  std::vector<uint32_t> perm(n);
  std::iota(perm.begin(), perm.end(), 0u);
  testing::SampleRng rng(99);
  for (size_t i = n - 1; i > 0; --i) std::swap(perm[i], perm[rng.next() % (i + 1)]);
  std::vector<double> permuted(3 * n);
  for (size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) permuted[3 * i + a] = s.xyz[3 * size_t(perm[i]) + a];
  ReconstructResult r1, r2;
  ASSERT_TRUE(reconstruct(s.xyz.data(), n, ReconstructOptions(), r1).ok());
  ASSERT_TRUE(reconstruct(permuted.data(), n, ReconstructOptions(), r2).ok());
  // Oriented triangles in original indices, rotated to start at the smallest.
  auto canonical = [](uint32_t a, uint32_t b, uint32_t c) {
    std::array<uint32_t, 3> t{a, b, c};
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    return t;
  };
  std::set<std::array<uint32_t, 3>> t1, t2;
  for (size_t f = 0; f < r1.mesh.numTriangles(); ++f)
    t1.insert(canonical(r1.mesh.tri[3 * f], r1.mesh.tri[3 * f + 1], r1.mesh.tri[3 * f + 2]));
  for (size_t f = 0; f < r2.mesh.numTriangles(); ++f)
    t2.insert(canonical(perm[r2.mesh.tri[3 * f]], perm[r2.mesh.tri[3 * f + 1]],
                        perm[r2.mesh.tri[3 * f + 2]]));
  EXPECT_GT(t1.size(), 0u);
  EXPECT_EQ(t1, t2);
}

TEST(Reconstruct, DuplicatesAreLeftOutAsDuplicates) {
  REQUIRE_DELAUNAY();
  SampledSurface s = testing::sampleSphere(0.08);
  const size_t n = s.numPoints();
  std::vector<double> xyz = s.xyz;
  xyz.insert(xyz.end(), s.xyz.begin(), s.xyz.begin() + 30);  // points 0..9 again
  ReconstructResult r;
  ASSERT_TRUE(reconstruct(xyz.data(), n + 10, ReconstructOptions(), r).ok());
  EXPECT_EQ(r.delaunay.duplicatesMerged, 10u);
  for (uint32_t p = uint32_t(n); p < n + 10; ++p) {
    auto it = std::find(r.leftOut.begin(), r.leftOut.end(), p);
    ASSERT_NE(it, r.leftOut.end());
    EXPECT_EQ(r.leftOutReason[size_t(it - r.leftOut.begin())], LeftOutReason::Duplicate);
  }
}

TEST(Reconstruct, RejectsBadInputWithANamedError) {
  ReconstructResult r;
  ReconstructOptions o;
  EXPECT_EQ(reconstruct(nullptr, 0, o, r).status, Status::EmptyInput);
  EXPECT_EQ(reconstruct(nullptr, 4, o, r).status, Status::InvalidArgument);
  std::vector<double> xyz = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1};
  xyz[7] = std::nan("");
  Result res = reconstruct(xyz.data(), 5, o, r);
  EXPECT_EQ(res.status, Status::NonFiniteInput);
  EXPECT_NE(res.message.find("point 2"), std::string::npos) << res.message;
  xyz[7] = 1;
  o.coconeAngle = 2;
  EXPECT_EQ(reconstruct(xyz.data(), 5, o, r).status, Status::InvalidArgument);
  o = ReconstructOptions();
  o.boundaryRatio = -1;
  EXPECT_EQ(reconstruct(xyz.data(), 5, o, r).status, Status::InvalidArgument);
  EXPECT_TRUE(r.mesh.xyz.empty());
}

TEST(Reconstruct, DegenerateInputFailsCleanly) {
  REQUIRE_DELAUNAY();
  ReconstructResult r;
  std::vector<double> plane;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) plane.insert(plane.end(), {double(i), double(j), 0.0});
  EXPECT_EQ(reconstruct(plane.data(), 100, ReconstructOptions(), r).status, Status::AllCoplanar);
  const double few[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  EXPECT_EQ(reconstruct(few, 3, ReconstructOptions(), r).status, Status::TooFewPoints);
  // Four points: a tetrahedron, the smallest closed surface.
  const double tet[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  ASSERT_TRUE(reconstruct(tet, 4, ReconstructOptions(), r).ok());
  const Topology t = inspect(r.mesh);
  EXPECT_EQ(t.nonManifoldEdges + t.nonManifoldVertices + t.misorientedEdges, 0u);
}

TEST(Reconstruct, ProgressReportsStagesAndCancels) {
  REQUIRE_DELAUNAY();
  SampledSurface s = testing::sampleSphere(0.08);
  std::set<std::string> stages;
  ReconstructOptions o;
  o.progress = [&](const char* stage, double f) {
    EXPECT_GE(f, 0.0);
    EXPECT_LE(f, 1.0);
    stages.insert(stage);
    return true;
  };
  ReconstructResult r;
  ASSERT_TRUE(reconstruct(s.xyz.data(), s.numPoints(), o, r).ok());
  for (const char* st : {"poles", "cocone", "boundary", "manifold"})
    EXPECT_EQ(stages.count(st), 1u);
  o.progress = [](const char* stage, double) { return std::string(stage) != "cocone"; };
  Result res = reconstruct(s.xyz.data(), s.numPoints(), o, r);
  EXPECT_EQ(res.status, Status::Cancelled);
  EXPECT_TRUE(r.mesh.tri.empty());
}

// The interval test behind the cocone, against cases worked by hand.
TEST(CoconeStage, SegmentMeetsCocone) {
  const double p[3] = {0, 0, 0}, n[3] = {0, 0, 1};
  const double sin2 = std::pow(std::sin(3.14159265358979 / 8), 2);
  double far2;
  // A horizontal segment through the apex plane: inside, farthest at an end.
  const double c1[3] = {1, 0, 0}, d1[3] = {1, 0, 0};
  EXPECT_TRUE(segmentMeetsCocone(p, n, sin2, c1, d1, false, far2));
  EXPECT_NEAR(far2, 4.0, 1e-12);
  // A vertical segment far above: outside (angle to n below pi/2 - theta).
  const double c2[3] = {0.1, 0, 1}, d2[3] = {0, 0, 1};
  EXPECT_FALSE(segmentMeetsCocone(p, n, sin2, c2, d2, false, far2));
  // A vertical segment crossing the band: enters at z = tan(theta) * x.
  const double c3[3] = {1, 0, -1}, d3[3] = {0, 0, 2};
  ASSERT_TRUE(segmentMeetsCocone(p, n, sin2, c3, d3, false, far2));
  const double zEdge = std::tan(3.14159265358979 / 8);
  EXPECT_NEAR(far2, 1 + zEdge * zEdge, 1e-12);
  // A horizontal ray stays in the band forever.
  const double d4[3] = {0, 1, 0};
  ASSERT_TRUE(segmentMeetsCocone(p, n, sin2, c1, d4, true, far2));
  EXPECT_TRUE(std::isinf(far2));
  // A ray going up leaves the band: bounded.
  const double c5[3] = {1, 0, 0}, d5[3] = {0, 0, 1};
  ASSERT_TRUE(segmentMeetsCocone(p, n, sin2, c5, d5, true, far2));
  EXPECT_NEAR(far2, 1 + zEdge * zEdge, 1e-12);
}

}  // namespace
}  // namespace crustfill
