// Surface reconstruction on samples of analytic surfaces (tests/surface_samplers.h):
// manifoldness, orientation, genus, boundary loops, distance to the true
// surface, use of the samples, and independence of the input order; hard
// inputs (random, non-uniform, noisy samples) with and without the advancing
// front; the front alone on a cut sphere.
#include <gtest/gtest.h>
#if defined(__linux__)
#include <sched.h>
#endif

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <numeric>
#include <set>

#include "crustfill/crustfill.h"
#include "parallel.h"
#include "reconstruct_stages.h"
#include "slot_mask.h"
#include "surface_samplers.h"

namespace crustfill {
namespace {

using testing::SampledSurface;

SurfaceReport inspect(const Mesh& m) {
  SurfaceReport rep;
  Result r = inspectSurface(m.xyz.data(), m.numVertices(), m.tri.data(), m.numTriangles(), rep);
  EXPECT_TRUE(r.ok()) << r.message;
  return rep;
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

// What every reconstruction must give: an oriented manifold of Delaunay
// facets over the input points (hence no self-intersections), with the
// left-out samples accounted for.
SurfaceReport expectCleanManifold(const SampledSurface& s, const ReconstructResult& r) {
  const SurfaceReport t = inspect(r.mesh);
  EXPECT_EQ(r.mesh.xyz, s.xyz) << "the mesh interpolates the input points";
  EXPECT_GT(t.faces, 0u);
  EXPECT_EQ(t.nonManifoldEdges, 0u);
  EXPECT_EQ(t.nonManifoldVertices, 0u);
  EXPECT_TRUE(t.oriented);
  EXPECT_EQ(t.duplicateFaces, 0u);
  EXPECT_EQ(t.degenerateFaces, 0u);
  // Only the advancing front's slit closers (3- and 4-edge loops, checked
  // against intersections) may be other than Delaunay facets.
  EXPECT_LE(countNonDelaunayTriangles(s.xyz, r.mesh), r.gapTriangles);
  EXPECT_LE(countNonDelaunayTriangles(s.xyz, r.mesh), t.faces / 100);
  EXPECT_EQ(countSelfIntersections(r.mesh.xyz.data(), r.mesh.numVertices(), r.mesh.tri.data(),
                                   r.mesh.numTriangles()),
            0u);
  EXPECT_EQ(r.leftOut.size(), s.numPoints() - t.usedVertices);
  EXPECT_EQ(r.leftOut.size(), r.leftOutReason.size());
  EXPECT_EQ(r.poleNormals.size(), 3 * s.numPoints());
  return t;
}

ReconstructResult reconstructChecked(const SampledSurface& s, const Expect& e) {
  ReconstructResult r;
  Result res = reconstruct(s.xyz.data(), s.numPoints(), ReconstructOptions(), r);
  EXPECT_TRUE(res.ok()) << res.message;
  const SurfaceReport t = expectCleanManifold(s, r);
  EXPECT_EQ(t.components, e.components);
  if (e.closed) {
    EXPECT_TRUE(t.closed);
    EXPECT_EQ(t.boundaryEdges, 0u);
    EXPECT_EQ(t.genus, e.genus) << "chi " << t.eulerCharacteristic;
    EXPECT_GT(signedVolume(r.mesh), 0) << "normals point outwards";
  } else {
    EXPECT_EQ(t.boundaryLoopSizes.size(), e.boundaryLoops);
  }
  EXPECT_GE(double(t.usedVertices), e.minUsed * double(s.numPoints()))
      << t.usedVertices << " of " << s.numPoints();
  EXPECT_LE(maxDistance(s, r.mesh), e.maxDistance * s.diagonal);
  return r;
}

// Surfaces where the cocone is known to leave a few holes: a clean manifold
// with at most `maxBorderFraction` of its edges on a border.
void reconstructWithFewHoles(const SampledSurface& s, double maxBorderFraction, double maxDistance,
                             size_t maxLoops = 1000) {
  ReconstructResult r;
  ASSERT_TRUE(reconstruct(s.xyz.data(), s.numPoints(), ReconstructOptions(), r).ok());
  const SurfaceReport t = expectCleanManifold(s, r);
  EXPECT_EQ(t.components, 1u);
  EXPECT_GE(double(t.usedVertices), 0.97 * double(s.numPoints()));
  EXPECT_LE(double(t.boundaryEdges), maxBorderFraction * double(t.edges));
  EXPECT_LE(t.boundaryLoopSizes.size(), maxLoops);
  EXPECT_LE(::crustfill::maxDistance(s, r.mesh), maxDistance);
  EXPECT_GT(signedVolume(r.mesh), 0);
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
  reconstructWithFewHoles(s, 0.03, 0.005 * s.diagonal);
}

// Sharp edges break the smoothness the cocone relies on: the result may have
// holes near the edges, but stays a clean oriented manifold over the samples
// and cuts the edges by less than the sample spacing.
TEST(Reconstruct, SharpCubeStaysManifold) {
  REQUIRE_DELAUNAY();
  const double spacing = 0.06;
  SampledSurface s = testing::sampleSharpCube(spacing);
  reconstructWithFewHoles(s, 0.03, spacing);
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
  reconstructWithFewHoles(s, 0.005, 0.005 * s.diagonal, 5);
}

// --- Hard inputs (issue 4: fewer loops and components than AFSR) -----------
// Random samples without any minimum distance (clusters and gaps, as in
// scans), so the cocone candidates have holes and the advancing front
// (advancing_front.cpp) has to close them.

// Uniform random points on the unit sphere, kept with probability
// keep(z), with radial noise uniform in +-noise.
SampledSurface randomSphere(size_t tries, double noise, const std::function<double(double)>& keep,
                            uint64_t seed) {
  SampledSurface s;
  testing::SampleRng rng(seed);
  for (size_t t = 0; t < tries; ++t) {
    const double z = rng.uniform(-1, 1), phi = rng.uniform(0, 2 * 3.14159265358979323846);
    const double r = std::sqrt(std::max(0.0, 1 - z * z));
    const double f = 1 + rng.uniform(-noise, noise);
    if (rng.uniform() >= keep(z)) continue;
    s.xyz.insert(s.xyz.end(), {f * r * std::cos(phi), f * r * std::sin(phi), f * z});
  }
  s.distance = [](const double* p) { return std::abs(testing::norm3(p) - 1); };
  s.diagonal = 2 * std::sqrt(3.0);
  return s;
}

struct HardResult {
  SurfaceReport withFront, withoutFront;
};
// Reconstructs with and without gap closing: the front must leave a clean
// oriented manifold with one component and at most maxLoops loops, and
// strictly fewer loops than the extraction alone (so the test can fail).
HardResult reconstructHard(const SampledSurface& s, size_t maxLoops, double maxDistance) {
  HardResult h;
  ReconstructResult r, plain;
  EXPECT_TRUE(reconstruct(s.xyz.data(), s.numPoints(), ReconstructOptions(), r).ok());
  h.withFront = expectCleanManifold(s, r);
  ReconstructOptions off;
  off.closeGaps = false;
  EXPECT_TRUE(reconstruct(s.xyz.data(), s.numPoints(), off, plain).ok());
  h.withoutFront = inspect(plain.mesh);
  EXPECT_EQ(h.withFront.components, 1u);
  EXPECT_LE(h.withFront.boundaryLoopSizes.size(), maxLoops);
  if (h.withoutFront.boundaryLoopSizes.empty())
    EXPECT_TRUE(h.withFront.closed) << "the front must not open a closed result";
  else
    EXPECT_LT(h.withFront.boundaryLoopSizes.size(), h.withoutFront.boundaryLoopSizes.size());
  EXPECT_GE(double(h.withFront.usedVertices), 0.98 * double(s.numPoints()));
  EXPECT_LE(::crustfill::maxDistance(s, r.mesh), maxDistance * s.diagonal);
  EXPECT_GT(signedVolume(r.mesh), 0) << "normals point outwards";
  return h;
}

// Density falling 12-fold from the north pole to the south pole.
TEST(ReconstructHard, NonUniformSphere) {
  REQUIRE_DELAUNAY();
  SampledSurface s = randomSphere(
      9000, 0.0, [](double z) { return 0.02 + 0.98 * (z + 1) * (z + 1) / 4; }, 21);
  const HardResult h = reconstructHard(s, 8, 0.02);
  RecordProperty("loops", int(h.withFront.boundaryLoopSizes.size()));
}

// Uniform random samples with +-0.5% radial noise (the bench's noisy sphere,
// smaller): about a third of the mean spacing.
TEST(ReconstructHard, NoisyRandomSphere) {
  REQUIRE_DELAUNAY();
  SampledSurface s = randomSphere(
      5000, 0.005, [](double) { return 1.0; }, 22);
  reconstructHard(s, 8, 0.02);
}

// Well-spaced samples with a band |z| < 0.15 sampled at twice the spacing.
TEST(ReconstructHard, SphereWithASparseBand) {
  REQUIRE_DELAUNAY();
  SampledSurface dense = testing::sampleSphere(0.045, 23);
  SampledSurface s = dense;
  s.xyz.clear();
  const std::vector<double> band = testing::thinPoints(dense.xyz, 0.15);
  for (size_t p = 0; p < dense.numPoints(); ++p)
    if (std::abs(dense.xyz[3 * p + 2]) >= 0.15)
      s.xyz.insert(s.xyz.end(), &dense.xyz[3 * p], &dense.xyz[3 * p] + 3);
  for (size_t p = 0; p < band.size() / 3; ++p)
    if (std::abs(band[3 * p + 2]) < 0.15) s.xyz.insert(s.xyz.end(), &band[3 * p], &band[3 * p] + 3);
  reconstructHard(s, 4, 0.02);
}

// Regression: the front must grow into a hole cut into a clean closed surface
// (it once lost most of what it added to the removal of pinched vertices).
// It does not close such a large hole (measured: 35 of 181 cap samples taken
// in, 2 loops left): from a clean rim the 2x growth limit stops it early;
// large holes are for the hole filling.

// The triangles of `m` without a vertex above z = zMin: a hole around the pole.
std::vector<uint32_t> withoutPolarCap(const Mesh& m, double zMin) {
  std::vector<uint32_t> cut;
  for (size_t f = 0; f < m.numTriangles(); ++f) {
    bool inCap = false;
    for (int i = 0; i < 3; ++i) inCap = inCap || m.xyz[3 * size_t(m.tri[3 * f + i]) + 2] > zMin;
    if (!inCap) cut.insert(cut.end(), &m.tri[3 * f], &m.tri[3 * f] + 3);
  }
  return cut;
}

TEST(AdvancingFront, GrowsIntoAHoleCutIntoASphere) {
  REQUIRE_DELAUNAY();
  SampledSurface s = testing::sampleSphere(0.06, 24);
  ReconstructResult r;
  ASSERT_TRUE(reconstruct(s.xyz.data(), s.numPoints(), ReconstructOptions(), r).ok());
  ASSERT_TRUE(inspect(r.mesh).closed);
  // Cut out the triangles with a vertex in a polar cap.
  Mesh m;
  m.xyz = s.xyz;
  m.tri = withoutPolarCap(r.mesh, 0.8);
  const SurfaceReport before = inspect(m);
  ASSERT_EQ(before.boundaryLoopSizes.size(), 1u);
  const size_t capSamples = s.numPoints() - before.usedVertices;
  ASSERT_GT(capSamples, 100u);
  TetMesh tets;
  ASSERT_TRUE(delaunay3d(s.xyz.data(), s.numPoints(), DelaunayOptions(), tets).ok());
  const std::vector<uint8_t> boundary(s.numPoints(), 0);
  const size_t added = advanceFront(s.xyz.data(), tets, boundary, FrontOptions(), m.tri);
  EXPECT_GT(added, 0u);
  const SurfaceReport t = inspect(m);
  EXPECT_LE(t.boundaryLoopSizes.size(), 2u);
  EXPECT_GE(t.usedVertices, before.usedVertices + capSamples / 8) << "cap samples taken in";
  EXPECT_EQ(t.components, 1u);
  EXPECT_EQ(t.nonManifoldVertices, 0u);
  EXPECT_TRUE(t.oriented);
  EXPECT_EQ(countSelfIntersections(m.xyz.data(), m.numVertices(), m.tri.data(), m.numTriangles()),
            0u);
}

// The front decides "nothing to grow" from its own edge table (no sort of
// all halfedge keys): a closed surface must come back untouched.
TEST(AdvancingFront, LeavesAClosedSurfaceUnchanged) {
  REQUIRE_DELAUNAY();
  SampledSurface s = testing::sampleSphere(0.08, 5);
  ReconstructResult r;
  ASSERT_TRUE(reconstruct(s.xyz.data(), s.numPoints(), ReconstructOptions(), r).ok());
  ASSERT_TRUE(inspect(r.mesh).closed);
  TetMesh tets;
  ASSERT_TRUE(delaunay3d(s.xyz.data(), s.numPoints(), DelaunayOptions(), tets).ok());
  const std::vector<uint8_t> boundary(s.numPoints(), 0);
  std::vector<uint32_t> tri = r.mesh.tri;
  EXPECT_EQ(advanceFront(s.xyz.data(), tets, boundary, FrontOptions(), tri), 0u);
  EXPECT_EQ(tri, r.mesh.tri);
}

// The front on a reconstructed sphere with a hole cut around its pole, run
// by itself and with what `given` hands it (reconstruct passes values its
// earlier stages computed anyway): both runs must add the same triangles.
template <class Given>
void expectSameFrontWith(Given given) {
  SampledSurface s = testing::sampleSphere(0.07, 9);
  ReconstructResult r;
  ASSERT_TRUE(reconstruct(s.xyz.data(), s.numPoints(), ReconstructOptions(), r).ok());
  TetMesh tets;
  ASSERT_TRUE(delaunay3d(s.xyz.data(), s.numPoints(), DelaunayOptions(), tets).ok());
  const std::vector<uint8_t> boundary(s.numPoints(), 0);
  std::vector<uint32_t> own = withoutPolarCap(r.mesh, 0.7), other = own;
  const size_t addedOwn = advanceFront(s.xyz.data(), tets, boundary, FrontOptions(), own);
  const size_t addedOther = given(s, tets, boundary, other);
  EXPECT_GT(addedOwn, 0u);
  EXPECT_EQ(addedOwn, addedOther);
  EXPECT_EQ(own, other);
}

// The extraction's ranks, instead of the front computing them again.
TEST(AdvancingFront, SameResultWithTheCallersRanks) {
  REQUIRE_DELAUNAY();
  expectSameFrontWith([](const SampledSurface& s, const TetMesh& tets,
                         const std::vector<uint8_t>& boundary, std::vector<uint32_t>& tri) {
    std::vector<uint32_t> rank;
    lexicographicRanks(s.xyz.data(), s.numPoints(), rank);
    return advanceFront(s.xyz.data(), tets, boundary, FrontOptions(), tri, std::move(rank));
  });
}

// Sizes of the edge-connected components of a triangle list (faces sharing
// an edge in either direction are joined).
std::vector<size_t> componentSizes(const std::vector<uint32_t>& tri) {
  const size_t numFaces = tri.size() / 3;
  std::vector<size_t> parent(numFaces);
  std::iota(parent.begin(), parent.end(), size_t(0));
  auto find = [&](size_t f) {
    while (parent[f] != f) f = parent[f] = parent[parent[f]];
    return f;
  };
  std::vector<std::pair<uint64_t, size_t>> edges;
  for (size_t k = 0; k < tri.size(); ++k) {
    const uint32_t a = tri[k], b = tri[k % 3 == 2 ? k - 2 : k + 1];
    edges.push_back({(uint64_t(std::min(a, b)) << 32) | std::max(a, b), k / 3});
  }
  std::sort(edges.begin(), edges.end());
  for (size_t k = 1; k < edges.size(); ++k)
    if (edges[k].first == edges[k - 1].first)
      parent[find(edges[k].second)] = find(edges[k - 1].second);
  std::vector<size_t> count(numFaces, 0), sizes;
  for (size_t f = 0; f < numFaces; ++f) ++count[find(f)];
  for (size_t c : count)
    if (c > 0) sizes.push_back(c);
  return sizes;
}

// The slit closing's intersection tests give the same answers from scans
// of all faces and from the face index (FrontOptions::slitScans picks one),
// so the front's surface is the same either way; on the extraction of the
// hard random spheres, where the front closes slits (the only triangles
// that need not be Delaunay facets) and removes debris in several rounds:
// no component it leaves is below minComponentTriangles.
TEST(AdvancingFront, SlitIndexAndScansGiveTheSameSurface) {
  REQUIRE_DELAUNAY();
  const std::vector<SampledSurface> inputs = {
      randomSphere(
          5000, 0.005, [](double) { return 1.0; }, 22),
      randomSphere(
          9000, 0.0, [](double z) { return 0.02 + 0.98 * (z + 1) * (z + 1) / 4; }, 21),
      randomSphere(
          8000, 0.01, [](double) { return 1.0; }, 31)};
  size_t slitClosers = 0, added = 0;
  for (const SampledSurface& s : inputs) {
    ReconstructOptions off;
    off.closeGaps = false;
    ReconstructResult plain;
    ASSERT_TRUE(reconstruct(s.xyz.data(), s.numPoints(), off, plain).ok());
    TetMesh tets;
    ASSERT_TRUE(delaunay3d(s.xyz.data(), s.numPoints(), DelaunayOptions(), tets).ok());
    const std::vector<uint8_t> boundary(s.numPoints(), 0);
    FrontOptions scans, index;
    scans.slitScans = std::numeric_limits<size_t>::max();
    index.slitScans = 0;
    std::vector<uint32_t> byScans = plain.mesh.tri, byIndex = plain.mesh.tri;
    const size_t addedScans = advanceFront(s.xyz.data(), tets, boundary, scans, byScans);
    const size_t addedIndex = advanceFront(s.xyz.data(), tets, boundary, index, byIndex);
    added += addedIndex;
    EXPECT_EQ(addedScans, addedIndex);
    EXPECT_EQ(byScans, byIndex);
    Mesh m;
    m.xyz = s.xyz;
    m.tri = byIndex;
    slitClosers += countNonDelaunayTriangles(s.xyz, m);
    const SurfaceReport t = inspect(m);
    EXPECT_EQ(t.nonManifoldEdges, 0u);
    EXPECT_EQ(t.nonManifoldVertices, 0u);
    EXPECT_TRUE(t.oriented);
    EXPECT_EQ(countSelfIntersections(m.xyz.data(), m.numVertices(), m.tri.data(),
                                     m.numTriangles()),
              0u);
    for (size_t size : componentSizes(byIndex)) EXPECT_GE(size, index.minComponentTriangles);
  }
  EXPECT_GT(added, 0u);
  EXPECT_GT(slitClosers, 0u) << "no input made the front close a slit";
}

// The slit closing's face index (SlitIndex) must propose every live face
// whose box overlaps a query box: small faces (by their corner cell), wide
// ones, faces added after the build, not those taken back; on a soup of
// small and some long triangles far from the origin.
TEST(AdvancingFront, SlitIndexProposesEveryFaceOverlappingABox) {
  testing::SampleRng rng(41);
  const size_t numFaces = 3000, numLater = 100, numUndone = 10;
  std::vector<double> xyz;
  std::vector<uint32_t> tri;
  std::vector<uint8_t> dead(numFaces, 0);
  for (size_t f = 0; f < numFaces; ++f) {
    double p[3];
    for (double& x : p) x = 1000 + rng.uniform();
    xyz.insert(xyz.end(), p, p + 3);
    const bool wide = rng.uniform() < 0.05;
    for (int corner = 0; corner < 2; ++corner)
      for (int k = 0; k < 3; ++k)
        xyz.push_back(wide ? 1000 + rng.uniform() : p[k] + rng.uniform(-0.02, 0.02));
    for (uint32_t i = 0; i < 3; ++i) tri.push_back(uint32_t(3 * f + i));
    dead[f] = rng.uniform() < 0.1 ? 1 : 0;
  }
  SlitIndex index;
  index.build(xyz.data(), tri, dead, uint32_t(numFaces - numLater));
  for (size_t f = numFaces - numLater; f < numFaces; ++f) index.add(uint32_t(f));
  for (size_t k = 0; k < numUndone; ++k) index.undoLast();
  const size_t numIndexed = numFaces - numUndone;
  size_t overlaps = 0;
  for (int q = 0; q < 300; ++q) {
    Box3 box;
    for (int k = 0; k < 3; ++k) {
      const double c = 1000 + rng.uniform(), h = rng.uniform(0, 0.03);
      box.lo[k] = c - h;
      box.hi[k] = c + h;
    }
    std::vector<uint8_t> seen(numFaces, 0);
    index.query(box, [&](uint32_t id) {
      ASSERT_LT(id, numIndexed);
      seen[id] = 1;
    });
    for (size_t f = 0; f < numIndexed; ++f) {
      if (dead[f] || !boxesOverlap(box, faceBox(xyz.data(), &tri[3 * f]))) continue;
      ++overlaps;
      EXPECT_TRUE(seen[f]) << "query " << q << " face " << f;
    }
  }
  EXPECT_GT(overlaps, 300u);
}

// nearestNeighbour2 (the boundary filter's spacing, handed on to the front)
// is the squared distance to the true nearest sample: the nearest-neighbour
// graph is a subgraph of the Delaunay graph. Checked against a brute-force
// scan on a terrain (open, so many edges are also hull edges), and so is
// nearestNeighbourAt2, the same value from the tetrahedra around one sample
// (dropBoundaryFacets' path when few samples are flagged), from every
// tetrahedron of a sample's star as the start.
TEST(BoundaryStage, NearestNeighbourIsTheTrueNearestSample) {
  REQUIRE_DELAUNAY();
  SampledSurface s = testing::sampleTerrain(0.05);
  TetMesh tets;
  ASSERT_TRUE(delaunay3d(s.xyz.data(), s.numPoints(), DelaunayOptions(), tets).ok());
  std::vector<double> nearest2;
  nearestNeighbour2(s.xyz.data(), tets, nearest2);
  ASSERT_EQ(nearest2.size(), s.numPoints());
  for (size_t p = 0; p < s.numPoints(); ++p) {
    double best = std::numeric_limits<double>::infinity();
    for (size_t q = 0; q < s.numPoints(); ++q) {
      if (q == p) continue;
      double d2 = 0;
      for (int k = 0; k < 3; ++k) {
        const double d = s.xyz[3 * p + k] - s.xyz[3 * q + k];
        d2 += d * d;
      }
      best = std::min(best, d2);
    }
    ASSERT_DOUBLE_EQ(nearest2[p], best) << "point " << p;
  }
  std::vector<uint8_t> seen(tets.numTets(), 0);
  std::vector<uint32_t> stack, star;
  for (uint32_t t = 0; t < tets.numTets(); ++t)
    for (int i = 0; i < 4; ++i) {
      const uint32_t p = tets.tetVerts[4 * size_t(t) + i];
      if (p == kInfiniteVertex) continue;
      ASSERT_EQ(nearestNeighbourAt2(s.xyz.data(), tets, p, t, seen, stack, star), nearest2[p])
          << "point " << p << " from tet " << t;
    }
  EXPECT_EQ(std::count(seen.begin(), seen.end(), 0), std::ptrdiff_t(seen.size()));
}

// The boundary filter's spacing pass, instead of the front's own.
TEST(AdvancingFront, SameResultWithTheCallersSpacing) {
  REQUIRE_DELAUNAY();
  expectSameFrontWith([](const SampledSurface& s, const TetMesh& tets,
                         const std::vector<uint8_t>& boundary, std::vector<uint32_t>& tri) {
    std::vector<double> nearest2;
    nearestNeighbour2(s.xyz.data(), tets, nearest2);
    return advanceFront(s.xyz.data(), tets, boundary, FrontOptions(), tri, std::vector<uint32_t>(),
                        std::move(nearest2));
  });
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

// parallel.h: the threaded passes (poles, cocone test, output normals) give
// bit-identical results for 1, 2 and 3 threads (3: chunks of uneven size).
// The open hemisphere has boundary samples (left out) and interior samples
// whose poles are finite Voronoi vertices, plus duplicates (left out), so
// both pole passes, the hull normals and the left-out list take part.
TEST(Reconstruct, SameOutputForEveryThreadCount) {
  REQUIRE_DELAUNAY();
  SampledSurface s = testing::sampleHemisphere(0.0098);
  // Several chunks in every threaded pass, the per-point ones included.
  ASSERT_GE(s.numPoints(), kMinParallelItems);
  std::vector<double> xyz = s.xyz;
  xyz.insert(xyz.end(), s.xyz.begin(), s.xyz.begin() + 30);  // 10 duplicates, left out
  ReconstructResult r[3];
  for (unsigned k = 0; k < 3; ++k) {
    ReconstructOptions o;
    o.threads = k + 1;
    ASSERT_TRUE(reconstruct(xyz.data(), xyz.size() / 3, o, r[k]).ok());
  }
  EXPECT_GT(r[0].boundarySamples, 0u);
  EXPECT_GT(r[0].leftOut.size(), 0u);
  for (unsigned k = 1; k < 3; ++k) {
    EXPECT_EQ(r[k].mesh.tri, r[0].mesh.tri) << k + 1 << " threads";
    EXPECT_EQ(r[k].leftOut, r[0].leftOut);
    EXPECT_EQ(r[k].leftOutReason, r[0].leftOutReason);
    EXPECT_EQ(r[k].candidateTriangles, r[0].candidateTriangles);
    EXPECT_EQ(r[k].boundarySamples, r[0].boundarySamples);
    ASSERT_EQ(r[k].poleNormals.size(), r[0].poleNormals.size());
    EXPECT_EQ(std::memcmp(r[k].poleNormals.data(), r[0].poleNormals.data(),
                          r[0].poleNormals.size() * sizeof(float)),
              0);
  }
}

#if defined(__linux__)
// threads = 0 means the CPUs the process may run on, not all online CPUs: a
// run under `taskset -c N` (the benches pin their tools so) must not start
// two threads on one CPU. Pins the calling thread (sched_getaffinity(0) and
// resolveThreads read the calling thread's mask) and restores it.
TEST(Parallel, ZeroThreadsMeansTheCpusOfTheAffinityMask) {
  cpu_set_t saved;
  ASSERT_EQ(sched_getaffinity(0, sizeof saved, &saved), 0);
  EXPECT_EQ(resolveThreads(0), unsigned(CPU_COUNT(&saved)));
  int first = 0;
  while (!CPU_ISSET(first, &saved)) ++first;
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(first, &one);
  ASSERT_EQ(sched_setaffinity(0, sizeof one, &one), 0);
  const unsigned pinned = resolveThreads(0);
  const unsigned asked = resolveThreads(3);
  ASSERT_EQ(sched_setaffinity(0, sizeof saved, &saved), 0);
  EXPECT_EQ(pinned, 1u);
  EXPECT_EQ(asked, 3u);  // an explicit count is taken as it is
}
#endif

// The noisy test sphere through the Delaunay, the renumbering and the
// circumcentres: the inputs of the pole and cocone stages.
struct StageInputs {
  SampledSurface s;
  TetMesh tets;
  std::vector<double> local;
  LocalOrder order;
  std::vector<double> centers;
};
bool noisySphereStageInputs(StageInputs& in) {
  in.s = testing::sampleNoisySphere(0.03, 0.01);
  if (!delaunay3d(in.s.xyz.data(), in.s.numPoints(), DelaunayOptions(), in.tets).ok()) return false;
  renumberForLocality(in.s.xyz.data(), in.s.numPoints(), in.tets, in.local, in.order);
  finiteCircumcenters(in.local.data(), in.tets, in.order.numFinite, in.centers);
  return true;
}

// The same for the stage outputs that the result does not show (pole
// heights, cocone radii), compared bit for bit.
TEST(CoconeStage, PolesAndRadiiSameForEveryThreadCount) {
  REQUIRE_DELAUNAY();
  StageInputs in;
  ASSERT_TRUE(noisySphereStageInputs(in));
  auto& [s, tets, local, order, centers] = in;
  ASSERT_GE(order.numFinite, kMinParallelItems);
  Poles p[3];
  CoconeCandidates c[3];
  for (unsigned k = 0; k < 3; ++k) {
    computeVoronoiPoles(local.data(), tets, order.numFinite, centers, k + 1, p[k]);
    ASSERT_TRUE(selectCoconeTriangles(local.data(), tets, order.numFinite, centers, p[k],
                                      0.39269908169872414, k + 1, StageProgress(), c[k]));
  }
  auto same = [](const std::vector<double>& a, const std::vector<double>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
  };
  for (unsigned k = 1; k < 3; ++k) {
    EXPECT_TRUE(same(p[k].direction, p[0].direction)) << k + 1 << " threads";
    EXPECT_TRUE(same(p[k].height, p[0].height));
    EXPECT_EQ(p[k].onHull, p[0].onHull);
    EXPECT_EQ(c[k].facets, c[0].facets);
    EXPECT_TRUE(same(c[k].radius, c[0].radius));
  }
}

// The poles' two passes over the tetrahedra (two vertices of a tetrahedron
// at a time in SSE2 lanes) against plain loops of their definitions, bit for
// bit: the direction to the farthest Voronoi vertex (the first in tet order
// on ties) of the samples off the hull, and the height, the distance to the
// farthest Voronoi vertex on the other side.
TEST(CoconeStage, PolesMatchAPlainScanOfTheTetrahedra) {
  REQUIRE_DELAUNAY();
  StageInputs in;
  ASSERT_TRUE(noisySphereStageInputs(in));
  auto& [s, tets, local, order, centers] = in;
  Poles poles;
  computeVoronoiPoles(local.data(), tets, order.numFinite, centers, 1, poles);
  const size_t n = tets.numPoints;
  std::vector<double> far2(n, -1.0), neg2(n, 0.0);
  std::vector<uint32_t> farTet(n, kNoTet);
  auto toCentre = [&](size_t t, uint32_t v, double* d) {
    for (int k = 0; k < 3; ++k) d[k] = centers[3 * t + k] - local[3 * size_t(v) + k];
    return d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  };
  for (size_t t = 0; t < order.numFinite; ++t)
    for (int i = 0; i < 4; ++i) {
      const uint32_t v = tets.tetVerts[4 * t + i];
      double d[3];
      const double d2 = toCentre(t, v, d);
      if (d2 > far2[v]) far2[v] = d2, farTet[v] = uint32_t(t);
    }
  size_t inside = 0;
  for (uint32_t v = 0; v < n; ++v) {
    if (poles.onHull[v] || farTet[v] == kNoTet) continue;
    double d[3];
    toCentre(farTet[v], v, d);
    const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (int k = 0; k < 3; ++k) {
      const double x = d[k] / len;
      ASSERT_EQ(std::memcmp(&x, &poles.direction[3 * size_t(v) + k], sizeof x), 0) << "vertex " << v;
    }
    ++inside;
  }
  EXPECT_GT(inside, n / 2);
  for (size_t t = 0; t < order.numFinite; ++t)
    for (int i = 0; i < 4; ++i) {
      const uint32_t v = tets.tetVerts[4 * t + i];
      double d[3];
      const double d2 = toCentre(t, v, d);
      const double* dir = &poles.direction[3 * size_t(v)];
      if (!(d[0] * dir[0] + d[1] * dir[1] + d[2] * dir[2] >= 0)) neg2[v] = std::max(neg2[v], d2);
    }
  for (uint32_t v = 0; v < n; ++v) {
    const double h = neg2[v] > 0 ? std::sqrt(neg2[v]) : 0.0;
    ASSERT_EQ(std::memcmp(&h, &poles.height[v], sizeof h), 0) << "vertex " << v;
  }
}

// The scan runs in blocks of kTierBlock tetrahedra (one out-of-line call
// each) with its progress ticks between them: its candidates and radii must
// be those of one segmentMeetsCocone per facet and vertex, bit for bit.
TEST(CoconeStage, ScanMatchesOneTestPerFacetAndVertex) {
  REQUIRE_DELAUNAY();
  StageInputs in;
  ASSERT_TRUE(noisySphereStageInputs(in));
  auto& [s, tets, local, order, centers] = in;
  ASSERT_GT(order.numFinite, 4 * kTierBlock);
  Poles poles;
  computeVoronoiPoles(local.data(), tets, order.numFinite, centers, 1, poles);
  const double angle = 0.39269908169872414, sin2 = std::sin(angle) * std::sin(angle);
  std::vector<uint32_t> facets;
  std::vector<double> radius(tets.numPoints, 0.0);
  size_t hullFacets = 0;
  for (size_t t = 0; t < order.numFinite; ++t)
    for (uint32_t lv = 0; lv < 4; ++lv) {
      const uint32_t nb = tets.tetNeighbors[4 * t + lv];
      const bool ray = nb >= order.numFinite;
      if (!ray && nb < t) continue;
      hullFacets += ray;
      double d[3];
      if (ray)
        hullFacetNormal(local.data(), &tets.tetVerts[4 * size_t(nb)], d);
      else
        for (int k = 0; k < 3; ++k) d[k] = centers[3 * size_t(nb) + k] - centers[3 * t + k];
      bool all = true;
      for (uint32_t i = 0; i < 4; ++i) {
        if (i == lv) continue;
        const uint32_t v = tets.tetVerts[4 * t + i];
        double far2;
        if (segmentMeetsCocone(&local[3 * size_t(v)], &poles.direction[3 * size_t(v)], sin2,
                               &centers[3 * t], d, ray, far2))
          radius[v] = std::max(radius[v], far2);
        else
          all = false;
      }
      if (all) facets.push_back(uint32_t(4 * t + lv));
    }
  for (double& r : radius) r = std::sqrt(r);
  EXPECT_GT(hullFacets, 0u);
  EXPECT_GT(facets.size(), s.numPoints());
  for (unsigned threads : {1u, 2u}) {
    CoconeCandidates c;
    ASSERT_TRUE(selectCoconeTriangles(local.data(), tets, order.numFinite, centers, poles, angle,
                                      threads, StageProgress(), c));
    EXPECT_EQ(c.facets, facets) << threads << " threads";
    ASSERT_EQ(c.radius.size(), radius.size());
    EXPECT_EQ(std::memcmp(c.radius.data(), radius.data(), radius.size() * sizeof(double)), 0);
  }
}

// forEachBlock cuts a range into consecutive blocks of at most kTierBlock,
// in order, covering it once (an empty range gives no call).
TEST(ReconstructStages, ForEachBlockCoversTheRangeInOrder) {
  for (size_t begin : {size_t(0), size_t(5)})
    for (size_t n : {size_t(0), size_t(1), kTierBlock, kTierBlock + 1, 3 * kTierBlock + 7}) {
      size_t next = begin, calls = 0;
      forEachBlock(begin, begin + n, [&](size_t b, size_t e) {
        EXPECT_EQ(b, next);
        EXPECT_GT(e, b);
        EXPECT_LE(e - b, kTierBlock);
        next = e;
        ++calls;
      });
      EXPECT_EQ(next, begin + n);
      EXPECT_EQ(calls, (n + kTierBlock - 1) / kTierBlock);
    }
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
  const SurfaceReport t = inspect(r.mesh);
  EXPECT_TRUE(t.manifold);
  EXPECT_TRUE(t.oriented);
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

// The facet scan decides a segment by selects after the quick exits
// (segmentMeetsCoconeBySelects), every root computed and masked: the same
// answer and the same bits of far2 as the chain of branches of
// segmentMeetsCocone. Small integer coordinates with sin2 = 1/2 make the
// coefficients exact, so the degenerate branches are met (a == 0, b == 0, a
// zero discriminant and q == 0, an end exactly on the band's edge), then
// random segments and huge or tiny ones (the exits' magnitude bounds). The
// scan computes the roots two segments at a time (SSE2 lanes): all of them
// again in one batch, which pairs each with a neighbour of another kind (it
// fails when a lane's compare is off by the equal case, checked by mutation).
TEST(CoconeStage, SelectsMatchTheChainBitForBit) {
  uint64_t state = 987654321;
  auto next = [&]() {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return state >> 11;
  };
  auto uniform = [&]() { return double(next()) / double(uint64_t(1) << 52) - 1.0; };
  int hits = 0, misses = 0, linear = 0, doubleRoot = 0;
  // Every segment again in one batch (segmentsMeetCoconeBySelects: the
  // roots two at a time in SSE2 lanes, as in the scan): the same bits.
  std::vector<double> batch, batchSin2, batchFar2;
  std::vector<uint8_t> batchHit;
  for (int trial = 0; trial < 60000; ++trial) {
    double p[3], n[3], c[3], d[3], sin2;
    const int kind = trial % 3;
    if (kind == 0) {
      sin2 = 0.5;
      const double axes[3][3] = {{0, 0, 1}, {0, 1, 0}, {1, 0, 0}};
      for (int k = 0; k < 3; ++k) {
        p[k] = double(int(next() % 5) - 2);
        n[k] = axes[trial % 9 / 3][k];
        c[k] = double(int(next() % 5) - 2);
        d[k] = double(int(next() % 5) - 2);
      }
    } else {
      sin2 = std::pow(std::sin(0.1 + 1.3 * (uniform() + 1) / 2), 2);
      const double scale = kind == 1 ? 1.0 : std::pow(10.0, double(int(next() % 301) - 150));
      double nl = 0;
      for (int k = 0; k < 3; ++k) {
        p[k] = scale * uniform();
        n[k] = uniform();
        nl += n[k] * n[k];
        c[k] = scale * uniform();
        d[k] = scale * uniform() * (next() % 4 == 0 ? 1e-3 : 1.0);
      }
      nl = std::sqrt(nl);
      if (nl < 0.1) continue;
      for (double& x : n) x /= nl;
    }
    double far2 = -1, far2s = -2;
    const bool hit = segmentMeetsCocone(p, n, sin2, c, d, false, far2);
    const bool hitS = segmentMeetsCoconeBySelects(p, n, sin2, c, d, far2s);
    ASSERT_EQ(hit, hitS) << "trial " << trial;
    ASSERT_EQ(std::memcmp(&far2, &far2s, sizeof far2), 0)
        << "trial " << trial << ": " << far2 << " against " << far2s;
    batch.insert(batch.end(), {p[0], p[1], p[2], n[0], n[1], n[2], c[0], c[1], c[2], d[0], d[1], d[2]});
    batchSin2.push_back(sin2);
    batchFar2.push_back(far2);
    batchHit.push_back(hit);
    (hit ? hits : misses) += 1;
    if (kind == 0) {
      // The coefficients, exact here (as in cocone.cpp, u = c - p).
      const double u[3] = {c[0] - p[0], c[1] - p[1], c[2] - p[2]};
      const double dn = d[0] * n[0] + d[1] * n[1] + d[2] * n[2];
      const double un = u[0] * n[0] + u[1] * n[1] + u[2] * n[2];
      const double dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
      const double ud = u[0] * d[0] + u[1] * d[1] + u[2] * d[2];
      const double uu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
      const double a = dn * dn - sin2 * dd, b = un * dn - sin2 * ud, cc = un * un - sin2 * uu;
      linear += a == 0 && b != 0;
      doubleRoot += a != 0 && b == 0 && cc == 0;
    }
  }
  const size_t count = batchSin2.size();
  std::vector<double> pp(3 * count), nn(3 * count), cc(3 * count), dd(3 * count), far2(count);
  std::vector<uint8_t> hit(count);
  for (size_t k = 0; k < count; ++k)
    for (int j = 0; j < 3; ++j) {
      pp[3 * k + j] = batch[12 * k + j];
      nn[3 * k + j] = batch[12 * k + 3 + j];
      cc[3 * k + j] = batch[12 * k + 6 + j];
      dd[3 * k + j] = batch[12 * k + 9 + j];
    }
  segmentsMeetCoconeBySelects(count, pp.data(), nn.data(), batchSin2.data(), cc.data(), dd.data(),
                              far2.data(), hit.data());
  for (size_t k = 0; k < count; ++k) {
    ASSERT_EQ(hit[k] != 0, batchHit[k] != 0) << "segment " << k << " of the batch";
    ASSERT_EQ(std::memcmp(&far2[k], &batchFar2[k], sizeof(double)), 0)
        << "segment " << k << " of the batch: " << far2[k] << " against " << batchFar2[k];
  }
  EXPECT_GT(hits, 10000);
  EXPECT_GT(misses, 10000);
  EXPECT_GT(linear, 100);
  EXPECT_GT(doubleRoot, 100);
}

// The interval test against a long-double reference on random segments,
// many of them with both ends outside the band (where the early exits
// answer without roots): a miss exactly when no t in [0, 1] has f(t) <= 0,
// and the farthest point's squared distance where it meets. Cases within
// rounding of the band's edge (|min f| tiny against the coefficients) are
// left out: either answer is right there.
TEST(CoconeStage, SegmentMeetsCoconeMatchesReference) {
  const double sin2 = std::pow(std::sin(3.14159265358979 / 8), 2);
  uint64_t state = 12345;
  auto uniform = [&]() {  // [-1, 1)
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return double(state >> 11) / double(uint64_t(1) << 52) - 1.0;
  };
  int checked = 0, misses = 0, hits = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const double p[3] = {uniform(), uniform(), uniform()};
    double n[3] = {uniform(), uniform(), uniform()};
    const double nl = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (nl < 0.1) continue;
    for (double& x : n) x /= nl;
    const double scaleC = trial % 3 == 0 ? 0.01 : 1.0;  // some short segments
    const double c[3] = {uniform(), uniform(), uniform()};
    const double d[3] = {scaleC * uniform(), scaleC * uniform(), scaleC * uniform()};
    double far2 = -1;
    const bool hit = segmentMeetsCocone(p, n, sin2, c, d, false, far2);
    // f(t) = ((u + t d).n)^2 - sin2 |u + t d|^2, u = c - p, in long double.
    using L = long double;
    const L u[3] = {L(c[0]) - p[0], L(c[1]) - p[1], L(c[2]) - p[2]};
    const L un = u[0] * n[0] + u[1] * n[1] + u[2] * n[2];
    const L dn = L(d[0]) * n[0] + L(d[1]) * n[1] + L(d[2]) * n[2];
    const L uu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
    const L ud = u[0] * d[0] + u[1] * d[1] + u[2] * d[2];
    const L dd = L(d[0]) * d[0] + L(d[1]) * d[1] + L(d[2]) * d[2];
    const L A = dn * dn - sin2 * dd, B = un * dn - sin2 * ud, C = un * un - sin2 * uu;
    auto f = [&](L t) { return (A * t + 2 * B) * t + C; };
    auto dist2 = [&](L t) { return uu + 2 * t * ud + t * t * dd; };
    // The points of [0, 1] where f may change sign: the ends, the roots.
    std::vector<L> ts = {0, 1};
    const L disc = B * B - A * C;
    if (std::abs(A) > 0 && disc >= 0) {
      ts.push_back((-B - std::sqrt(disc)) / A);
      ts.push_back((-B + std::sqrt(disc)) / A);
    } else if (A == 0 && B != 0) {
      ts.push_back(-C / (2 * B));
    }
    L minF = std::min(f(0), f(1));
    if (std::abs(A) > 0 && -B / A > 0 && -B / A < 1) minF = std::min(minF, f(-B / A));
    const L coef = std::abs(A) + std::abs(B) + std::abs(C);
    if (std::abs(minF) < 1e-9L * coef) continue;  // within rounding of the edge
    ++checked;
    if (minF > 0) {
      ++misses;
      EXPECT_FALSE(hit) << "trial " << trial;
      EXPECT_EQ(far2, 0.0) << "trial " << trial;
      continue;
    }
    ++hits;
    EXPECT_TRUE(hit) << "trial " << trial;
    L best = 0;  // over the ends in the band and the roots in [0, 1]
    for (size_t k = 0; k < ts.size(); ++k)
      if (ts[k] >= 0 && ts[k] <= 1 && (k >= 2 || f(ts[k]) <= 0)) best = std::max(best, dist2(ts[k]));
    EXPECT_NEAR(far2, double(best), 1e-7 * (1 + double(best))) << "trial " << trial;
  }
  EXPECT_GT(misses, 1000);
  EXPECT_GT(hits, 1000);
  EXPECT_GT(checked, 15000);
}

// The facet helpers (selects and XORs, no loops of branches) against the
// definitions, on every facet of a noisy sphere's tetrahedralization,
// infinite tets included: localIndex finds each vertex where it is and
// reports a vertex of another tet absent; oppositeFacetKey gives the
// neighbour's facet with the same vertices, and back; fourthVertex the
// vertex off a facet.
TEST(FacetHelpers, MatchDefinitionsOnEveryFacet) {
  REQUIRE_DELAUNAY();
  SampledSurface s = testing::sampleSphere(0.08);
  for (size_t i = 0; i < s.xyz.size(); ++i) s.xyz[i] *= 1 + 0.01 * std::sin(double(7 * i));
  TetMesh tets;
  ASSERT_TRUE(delaunay3d(s.xyz.data(), s.numPoints(), DelaunayOptions(), tets).ok());
  ASSERT_GT(tets.numTets(), 1000u);
  for (uint32_t t = 0; t < tets.numTets(); ++t) {
    const uint32_t* tv = &tets.tetVerts[4 * size_t(t)];
    for (int i = 0; i < 4; ++i) EXPECT_EQ(localIndex(tets, t, tv[i]), i);
    const uint32_t* other = &tets.tetVerts[4 * size_t((t + 1) % tets.numTets())];
    for (int i = 0; i < 4; ++i)
      if (std::find(tv, tv + 4, other[i]) == tv + 4) EXPECT_EQ(localIndex(tets, t, other[i]), 4);
    for (uint32_t lv = 0; lv < 4; ++lv) {
      const uint32_t key = 4 * t + lv;
      std::array<uint32_t, 3> f;
      facetVertices(tets, key, f.data());
      EXPECT_EQ(fourthVertex(tv, f[0], f[1], f[2]), tv[lv]);
      const uint32_t opp = oppositeFacetKey(tets, key);
      ASSERT_EQ(opp / 4, tets.tetNeighbors[key]);
      std::array<uint32_t, 3> g;
      facetVertices(tets, opp, g.data());
      std::sort(f.begin(), f.end());
      std::sort(g.begin(), g.end());
      EXPECT_EQ(f, g) << "tet " << t << " facet " << lv;
      EXPECT_EQ(oppositeFacetKey(tets, opp), key);
    }
  }
}

// The extraction's counts of compare-mask bits (slot_mask.h: a bit-parallel
// sum where there is no popcount instruction) against a count bit by bit,
// over every 16-bit mask: each byte's count and the total.
TEST(ManifoldStage, MaskBitCountsMatchACountOfTheBits) {
  for (uint32_t m = 0; m < (1u << 16); ++m) {
    uint32_t lo = 0, hi = 0;
    for (uint32_t r = 0; r < 8; ++r) {
      lo += (m >> r) & 1u;
      hi += (m >> (8 + r)) & 1u;
    }
    ASSERT_EQ(byteBitCounts16(m), lo | hi << 8) << "mask " << m;
    ASSERT_EQ(bitCount16(m), lo + hi) << "mask " << m;
  }
}

// The vertex repairs' fans: the scans over 8 padded slots (gather's kNone
// padding, counts from compare masks) group a vertex's slots and flag its
// border exactly as the scans over its own slots, on hand-made fans (a
// closed fan of 8 slots, a bowtie of two closed fans, a fan with an edge of
// three faces' worth of repeats) and on 20k random sets of 1-10 triangles at
// vertex 0 (the count of fans too; half of them closed fans, some with a triangle flipped or left
// out, half random triangles over neighbours 1-10; faces not at 0 too).
TEST(ManifoldStage, WideFanScansMatchTheScansOverTheSlots) {
  auto sameFans = [](const std::vector<uint32_t>& tri, size_t numPoints, uint32_t v) {
    std::vector<uint32_t> wide, narrow;
    uint32_t fw = 0, fn = 0;
    const bool bw = vertexFansForTest(tri, numPoints, v, true, wide, fw);
    const bool bn = vertexFansForTest(tri, numPoints, v, false, narrow, fn);
    if (bw != bn || wide.size() != narrow.size() || fw != fn) return false;
    if (fw != std::set<uint32_t>(wide.begin(), wide.end()).size()) return false;
    for (size_t s = 0; s < wide.size(); ++s)
      for (size_t t = 0; t < wide.size(); ++t)
        if ((wide[s] == wide[t]) != (narrow[s] == narrow[t])) return false;
    return true;
  };
  auto groups = [](const std::vector<uint32_t>& fan) {
    return std::set<uint32_t>(fan.begin(), fan.end()).size();
  };
  std::vector<uint32_t> fan;
  uint32_t numFans = 0;
  // A closed fan of 8 triangles around 0 (neighbours 1-8): one fan, no border.
  std::vector<uint32_t> closed;
  for (uint32_t i = 0; i < 8; ++i) closed.insert(closed.end(), {0, 1 + i, 1 + (i + 1) % 8});
  EXPECT_FALSE(vertexFansForTest(closed, 9, 0, true, fan, numFans));
  EXPECT_EQ(groups(fan), 1u);
  EXPECT_TRUE(sameFans(closed, 9, 0));
  // A bowtie: two closed fans of 4 at 0 (neighbours 1-4 and 5-8): two fans.
  std::vector<uint32_t> bowtie;
  for (uint32_t i = 0; i < 4; ++i) bowtie.insert(bowtie.end(), {0, 1 + i, 1 + (i + 1) % 4});
  for (uint32_t i = 0; i < 4; ++i) bowtie.insert(bowtie.end(), {0, 5 + i, 5 + (i + 1) % 4});
  EXPECT_FALSE(vertexFansForTest(bowtie, 9, 0, true, fan, numFans));
  EXPECT_EQ(groups(fan), 2u);
  EXPECT_EQ(numFans, 2u);
  EXPECT_TRUE(sameFans(bowtie, 9, 0));
  // Open: the closed fan less one triangle: one fan, a border.
  std::vector<uint32_t> open(closed.begin(), closed.end() - 3);
  EXPECT_TRUE(vertexFansForTest(open, 9, 0, true, fan, numFans));
  EXPECT_EQ(groups(fan), 1u);
  uint64_t state = 12345;
  auto next = [&](uint32_t n) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return uint32_t((state >> 33) % n);
  };
  size_t borders = 0, several = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    std::vector<uint32_t> tri;
    if (trial % 2 == 0) {
      const uint32_t numAt = 1 + next(10);
      for (uint32_t f = 0; f < numAt; ++f) {
        const uint32_t a = 1 + next(7);
        uint32_t b = 1 + next(7);
        if (b == a) b = 1 + b % 7;
        if (next(2)) tri.insert(tri.end(), {0, a, b});
        else tri.insert(tri.end(), {b, 0, a});
      }
    } else {
      // One or two closed fans of 3-5 triangles (the second's neighbours
      // may repeat the first's), sometimes one triangle flipped or left out.
      const uint32_t numFans = 1 + next(2);
      uint32_t first = 1;
      for (uint32_t g = 0; g < numFans; ++g) {
        const uint32_t m = 3 + next(3);
        for (uint32_t i = 0; i < m; ++i) {
          const uint32_t a = first + i, b = first + (i + 1) % m;
          if (next(8) == 0) continue;
          if (next(8) == 0) tri.insert(tri.end(), {0, b, a});
          else tri.insert(tri.end(), {0, a, b});
        }
        first = 1 + next(m + 1);  // the next fan may share neighbours
      }
      if (tri.empty()) tri.insert(tri.end(), {0, 1, 2});
    }
    for (uint32_t f = next(3); f > 0; --f) tri.insert(tri.end(), {1, 2, 3});
    ASSERT_TRUE(sameFans(tri, 12, 0)) << "trial " << trial;
    borders += vertexFansForTest(tri, 12, 0, true, fan, numFans);
    several += groups(fan) > 1;
  }
  // Both outcomes occur in the random sets (the test sees both paths' cases).
  EXPECT_GT(borders, 1000u);
  EXPECT_LT(borders, 18000u);
  EXPECT_GT(several, 1000u);
}

}  // namespace
}  // namespace crustfill
