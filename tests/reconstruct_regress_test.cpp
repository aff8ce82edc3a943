// Regressions of the reconstruction's performance work (docs/reconstruction.md,
// Performance): the local renumbering must not change what the stages see,
// the filtered circumcentres must agree with the exact ones, and components
// that no hull facet seeds must come out oriented and whole. Regressions of
// the advancing front's quality work (docs/reconstruction.md, Advancing
// front): handles on noisy samples, and its result whatever its options.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <set>

#include "crustfill/crustfill.h"
#include "predicates.h"
#include "reconstruct_stages.h"
#include "surface_samplers.h"

namespace crustfill {
namespace {

using Tri = std::array<uint32_t, 3>;

// Oriented triangles rotated to start at their smallest index.
std::set<Tri> orientedSet(const std::vector<uint32_t>& tri) {
  std::set<Tri> out;
  for (size_t f = 0; f < tri.size() / 3; ++f) {
    Tri t{tri[3 * f], tri[3 * f + 1], tri[3 * f + 2]};
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    out.insert(t);
  }
  return out;
}

// The same tetrahedralization with its tetrahedra in another order and each
// one's vertices rotated by an even permutation (orientation kept).
TetMesh shuffledTets(const TetMesh& in, uint64_t seed) {
  const size_t n = in.numTets();
  std::vector<uint32_t> perm(n);
  std::iota(perm.begin(), perm.end(), 0u);
  testing::SampleRng rng(seed);
  for (size_t i = n - 1; i > 0; --i) std::swap(perm[i], perm[rng.next() % (i + 1)]);
  // Even permutations of (0, 1, 2, 3): new local i takes old local kEven[r][i].
  static const int kEven[3][4] = {{0, 1, 2, 3}, {1, 2, 0, 3}, {0, 2, 3, 1}};
  TetMesh out;
  out.numPoints = in.numPoints;
  out.representative = in.representative;
  out.tetVerts.resize(4 * n);
  out.tetNeighbors.resize(4 * n);
  std::vector<int> rot(n);
  for (size_t t = 0; t < n; ++t) rot[t] = int(rng.next() % 3);
  for (size_t t = 0; t < n; ++t)
    for (int i = 0; i < 4; ++i) {
      const int old = kEven[rot[t]][i];
      out.tetVerts[4 * size_t(perm[t]) + i] = in.tetVerts[4 * t + old];
      out.tetNeighbors[4 * size_t(perm[t]) + i] = perm[in.tetNeighbors[4 * t + old]];
    }
  return out;
}

// The Delaunay tetrahedralization of the samples, renumbered for locality.
struct Renumbered {
  TetMesh tets;
  std::vector<double> local;
  LocalOrder order;
};
bool renumbered(const testing::SampledSurface& s, Renumbered& r) {
  if (!delaunay3d(s.xyz.data(), s.numPoints(), DelaunayOptions(), r.tets).ok()) return false;
  renumberForLocality(s.xyz.data(), s.numPoints(), r.tets, r.local, r.order);
  return true;
}

// The radix sort that orders points (renumbering, extraction ranks): the
// same order as a stable comparison sort, on keys that share high digits
// (skipped passes), repeat (stability) and come from doubles of both signs.
TEST(ReconstructRegress, RadixSortMatchesAStableSortOnOrderedDoubleKeys) {
  std::vector<KeyedIndex> items;
  uint64_t state = 12345;
  auto next = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return state >> 11;
  };
  for (uint32_t i = 0; i < 20000; ++i) {
    const double v = (double(next() % 2001) - 1000.0) * 0.125;  // many ties, -0 and +0
    items.push_back({orderedKey(i % 7 == 0 ? -0.0 * v : v), i});
  }
  for (uint32_t i = 0; i < 5000; ++i)
    items.push_back({0xabcd000000000000ull | (next() & 0xfff), 20000 + i});
  // All of them, and short runs from both kinds of keys (below 512 items
  // the sort is a comparison sort).
  for (size_t n : {items.size(), size_t(511), size_t(512), size_t(300)}) {
    std::vector<KeyedIndex> some(items.begin(), items.begin() + std::ptrdiff_t(n / 2));
    some.insert(some.end(), items.end() - std::ptrdiff_t(n - n / 2), items.end());
    std::vector<KeyedIndex> expected = some;
    std::stable_sort(expected.begin(), expected.end(),
                     [](const KeyedIndex& a, const KeyedIndex& b) { return a.key < b.key; });
    radixSortByKey(some);
    ASSERT_EQ(some.size(), expected.size());
    for (size_t i = 0; i < some.size(); ++i) {
      ASSERT_EQ(some[i].key, expected[i].key) << n << " items, " << i;
      ASSERT_EQ(some[i].index, expected[i].index) << n << " items, " << i;
    }
  }
  // orderedKey keeps the order of doubles, and -0 == +0.
  EXPECT_EQ(orderedKey(-0.0), orderedKey(0.0));
  const double vals[] = {-1e300, -2.5, -1e-300, 0.0, 1e-300, 3.0, 1e300};
  for (size_t i = 0; i + 1 < sizeof vals / sizeof vals[0]; ++i)
    EXPECT_LT(orderedKey(vals[i]), orderedKey(vals[i + 1])) << vals[i];
}

TEST(ReconstructRegress, RenumberedTetsKeepTheirAdjacencyAndOrientation) {
  const testing::SampledSurface s = testing::sampleTorus(0.08, 21);
  Renumbered rn;
  ASSERT_TRUE(renumbered(s, rn));
  TetMesh& tets = rn.tets;
  const std::vector<double>& local = rn.local;
  const LocalOrder& order = rn.order;
  ASSERT_EQ(order.toInput.size(), s.numPoints());
  // The renumbered mesh has no duplicates and leaves representative empty.
  EXPECT_TRUE(tets.representative.empty());
  tets.representative.resize(order.toInput.size());
  std::iota(tets.representative.begin(), tets.representative.end(), 0u);
  const Result valid = validateTetMesh(local.data(), order.toInput.size(), tets);
  EXPECT_TRUE(valid.ok()) << valid.message;
  for (size_t t = 0; t < tets.numTets(); ++t)
    EXPECT_EQ(t >= order.numFinite, isInfiniteTet(tets, t)) << "tet " << t;
  for (size_t i = 0; i < order.toInput.size(); ++i) {
    EXPECT_EQ(order.fromInput[order.toInput[i]], i);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(local[3 * i + k], s.xyz[3 * order.toInput[i] + k]);
  }
}

TEST(ReconstructRegress, SameTrianglesWhateverTheTetOrder) {
  const testing::SampledSurface s = testing::sampleTorus(0.06, 11);
  TetMesh tets;
  ASSERT_TRUE(delaunay3d(s.xyz.data(), s.numPoints(), DelaunayOptions(), tets).ok());
  TetMesh shuffled = shuffledTets(tets, 5);
  ASSERT_TRUE(validateTetMesh(s.xyz.data(), s.numPoints(), shuffled).ok());
  ReconstructResult r1, r2;
  ASSERT_TRUE(
      reconstructFromTets(s.xyz.data(), s.numPoints(), tets, ReconstructOptions(), r1).ok());
  ASSERT_TRUE(
      reconstructFromTets(s.xyz.data(), s.numPoints(), shuffled, ReconstructOptions(), r2).ok());
  EXPECT_GT(r1.mesh.numTriangles(), 0u);
  EXPECT_EQ(orientedSet(r1.mesh.tri), orientedSet(r2.mesh.tri));
}

TEST(ReconstructRegress, FilteredCircumcentresMatchTheExactOnes) {
  // Samples of a sphere: flat tetrahedra along the surface, round ones inside.
  const testing::SampledSurface s = testing::sampleSphere(0.12, 3);
  Renumbered rn;
  ASSERT_TRUE(renumbered(s, rn));
  const TetMesh& tets = rn.tets;
  const std::vector<double>& local = rn.local;
  const LocalOrder& order = rn.order;
  std::vector<double> exact, filtered;
  tetCircumcenters(local.data(), tets, exact);
  finiteCircumcenters(local.data(), tets, order.numFinite, filtered);
  ASSERT_EQ(filtered.size(), 3 * order.numFinite);
  for (size_t t = 0; t < order.numFinite; ++t) {
    const double* a = &local[3 * size_t(tets.tetVerts[4 * t])];
    const double* e = &exact[3 * t];
    const double r = std::sqrt((e[0] - a[0]) * (e[0] - a[0]) + (e[1] - a[1]) * (e[1] - a[1]) +
                               (e[2] - a[2]) * (e[2] - a[2]));
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(filtered[3 * t + k], e[k], 1e-10 * r) << "tet " << t;
  }
  for (size_t t = order.numFinite; t < tets.numTets(); ++t) {
    double n[3];
    hullFacetNormal(local.data(), &tets.tetVerts[4 * t], n);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(n[k], exact[3 * t + k]);
  }
}

TEST(ReconstructRegress, SliverCircumcentreTakesTheExactDenominator) {
  // Four points within 1e-12 of the plane x + y + z = 0: the floating-point
  // triple product cancels to noise, so the filter must fall back.
  const double e = 1e-12;
  std::vector<double> xyz = {0, 0, 0, 1, -1, 0, 1, 0, -1, 0.4 + e, 0.3 + e, -0.7 + e};
  TetMesh tets;
  tets.numPoints = 4;
  tets.tetVerts = {0, 1, 2, 3};
  tets.tetNeighbors = {0, 0, 0, 0};  // not read
  if (orient3dAccurate(&xyz[0], &xyz[3], &xyz[6], &xyz[9]) < 0)
    std::swap(tets.tetVerts[1], tets.tetVerts[2]);
  std::vector<double> exact, filtered;
  tetCircumcenters(xyz.data(), tets, exact);
  finiteCircumcenters(xyz.data(), tets, 1, filtered);
  ASSERT_EQ(filtered.size(), 3u);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(filtered[k], exact[k]);
  EXPECT_TRUE(std::isfinite(filtered[0]) && std::abs(filtered[0]) > 1e3) << "far away, finite";
}

TEST(ReconstructRegress, InnerSphereIsWholeAndOrientedOutwards) {
  // The inner sphere touches no hull facet: its seed is oriented by rank and
  // the component is turned by the sign of its volume.
  testing::SampledSurface outer = testing::sampleSphere(0.09, 8);
  const testing::SampledSurface inner = testing::sampleSphere(0.09 / 0.45, 9);
  const size_t numOuter = outer.numPoints();
  for (size_t i = 0; i < inner.xyz.size(); ++i) outer.xyz.push_back(0.45 * inner.xyz[i]);
  ReconstructResult r;
  ASSERT_TRUE(reconstruct(outer.xyz.data(), outer.numPoints(), ReconstructOptions(), r).ok());
  SurfaceReport rep;
  ASSERT_TRUE(inspectSurface(r.mesh.xyz.data(), r.mesh.numVertices(), r.mesh.tri.data(),
                             r.mesh.numTriangles(), rep)
                  .ok());
  EXPECT_EQ(rep.components, 2u);
  EXPECT_TRUE(rep.closed);
  EXPECT_TRUE(rep.oriented);
  EXPECT_EQ(rep.degenerateFaces, 0u);
  EXPECT_EQ(rep.usedVertices, outer.numPoints());
  // Signed volume of each sphere's triangles: both positive (outward).
  double volume[2] = {0, 0};
  for (size_t f = 0; f < r.mesh.numTriangles(); ++f) {
    const uint32_t* v = &r.mesh.tri[3 * f];
    const double* a = &r.mesh.xyz[3 * size_t(v[0])];
    const double* b = &r.mesh.xyz[3 * size_t(v[1])];
    const double* c = &r.mesh.xyz[3 * size_t(v[2])];
    volume[v[0] >= numOuter] += a[0] * (b[1] * c[2] - b[2] * c[1]) -
                                a[1] * (b[0] * c[2] - b[2] * c[0]) +
                                a[2] * (b[0] * c[1] - b[1] * c[0]);
  }
  EXPECT_GT(volume[0], 0);
  EXPECT_GT(volume[1], 0);
}

// The stages of reconstruct.cpp up to the manifold extraction, in local
// order: what advanceFront starts from.
struct Extracted {
  Renumbered rn;
  std::vector<uint8_t> boundary;
  std::vector<uint32_t> tri;
  std::vector<uint32_t> tet;  // ManifoldSurface::tet
};
bool extracted(const testing::SampledSurface& s, Extracted& e) {
  if (!renumbered(s, e.rn)) return false;
  const double* xyz = e.rn.local.data();
  std::vector<double> centers;
  finiteCircumcenters(xyz, e.rn.tets, e.rn.order.numFinite, centers);
  Poles poles;
  computeVoronoiPoles(xyz, e.rn.tets, e.rn.order.numFinite, centers, 1, poles);
  CoconeCandidates cands;
  if (!selectCoconeTriangles(xyz, e.rn.tets, e.rn.order.numFinite, centers, poles,
                             0.39269908169872414, 1, StageProgress(), cands))
    return false;
  const BoundaryOptions bOptions;
  detectBoundarySamples(xyz, e.rn.tets, poles, cands, bOptions, e.boundary);
  std::vector<double> nearest2;
  dropBoundaryFacets(xyz, e.rn.tets, e.boundary, bOptions.maxEdgeFactor, cands.facets, nearest2);
  ManifoldSurface surface;
  if (!extractManifold(xyz, e.rn.tets, e.rn.order.numFinite, cands.facets, e.boundary,
                       ExtractOptions(), StageProgress(), surface))
    return false;
  e.tri = surface.tri;
  e.tet = surface.tet;
  return true;
}

SurfaceReport inspectLocal(const Extracted& e, const std::vector<uint32_t>& tri) {
  SurfaceReport rep;
  EXPECT_TRUE(
      inspectSurface(e.rn.local.data(), e.rn.order.toInput.size(), tri.data(), tri.size() / 3, rep)
          .ok());
  return rep;
}

// A clean oriented manifold without self-intersections, as every front result.
void expectCleanFront(const Extracted& e, const std::vector<uint32_t>& tri,
                      const SurfaceReport& r) {
  EXPECT_TRUE(r.manifold);
  EXPECT_TRUE(r.oriented);
  EXPECT_EQ(r.degenerateFaces, 0u);
  EXPECT_EQ(r.duplicateFaces, 0u);
  EXPECT_EQ(countSelfIntersections(e.rn.local.data(), e.rn.order.toInput.size(), tri.data(),
                                   tri.size() / 3),
            0u);
}

// Failure: on noisy samples the front closed tunnels of the noise layer into
// handles (sphere_20k.xyz genus 1267, the noisy bench sphere genus 1; the
// true genus is 0). With keepGenus no join merges two border loops of one
// component, so by Euler's formula the genus stays the extraction's.
TEST(ReconstructRegress, NoisySphereFrontKeepsTheGenusWhenAsked) {
  const testing::SampledSurface s = testing::sampleNoisySphere(0.04, 0.03, 31);
  Extracted e;
  ASSERT_TRUE(extracted(s, e));
  const SurfaceReport before = inspectLocal(e, e.tri);
  ASSERT_GE(before.genus, 0);
  ASSERT_GT(before.boundaryLoopSizes.size(), 20u) << "the noise must leave the front work";
  std::vector<uint32_t> greedy = e.tri, keeping = e.tri;
  advanceFront(e.rn.local.data(), e.rn.tets, e.boundary, FrontOptions(), greedy);
  FrontOptions o;
  o.keepGenus = true;
  advanceFront(e.rn.local.data(), e.rn.tets, e.boundary, o, keeping);
  const SurfaceReport g = inspectLocal(e, greedy), k = inspectLocal(e, keeping);
  expectCleanFront(e, greedy, g);
  expectCleanFront(e, keeping, k);
  EXPECT_EQ(k.genus, before.genus);
  EXPECT_GT(g.genus, k.genus) << "the greedy front makes handles here";
  EXPECT_LT(k.boundaryLoopSizes.size(), before.boundaryLoopSizes.size());
  EXPECT_LE(k.components, before.components);
  RecordProperty("loops", std::to_string(before.boundaryLoopSizes.size()) + " " +
                              std::to_string(g.boundaryLoopSizes.size()) + " " +
                              std::to_string(k.boundaryLoopSizes.size()));
  RecordProperty("genus", std::to_string(before.genus) + " " + std::to_string(g.genus));
}

// Every option of the front leaves a clean oriented manifold with fewer
// loops than the extraction: slit fans of up to 6 edges (not Delaunay
// facets: the exact intersection test must hold), pinches neither penalized
// nor banned, and the genus-keeping joins.
TEST(ReconstructRegress, FrontOptionsKeepACleanManifold) {
  const testing::SampledSurface s = testing::sampleNoisySphere(0.04, 0.03, 32);
  Extracted e;
  ASSERT_TRUE(extracted(s, e));
  const SurfaceReport before = inspectLocal(e, e.tri);
  ASSERT_GT(before.boundaryLoopSizes.size(), 20u);
  for (int variant = 0; variant < 4; ++variant) {
    SCOPED_TRACE(variant);
    FrontOptions o;
    if (variant == 0) o.slitLoop = 6;
    if (variant == 1) o.pinchPenalty = 0, o.banPinched = false;
    if (variant == 2) o.keepGenus = true, o.pinchSteps = 4;
    if (variant == 3) o.rounds = 1;
    std::vector<uint32_t> tri = e.tri;
    EXPECT_GT(advanceFront(e.rn.local.data(), e.rn.tets, e.boundary, o, tri), 0u);
    const SurfaceReport r = inspectLocal(e, tri);
    expectCleanFront(e, tri, r);
    EXPECT_LT(r.boundaryLoopSizes.size(), before.boundaryLoopSizes.size());
    EXPECT_LE(r.components, before.components);
    if (o.keepGenus) EXPECT_EQ(r.genus, before.genus);
  }
}

// The front keeps up to 8 outgoing edges of a vertex in a row of its own and
// the rest in a hash table (advancing_front.cpp, VertexEdges). The poles of
// a latitude-longitude sphere have 32 triangles each, so most of their edges
// are in the table: a lookup that missed them would see the pole's edges as
// absent and add triangles over them. A wedge cut from a pole's fan must
// come back smaller or closed, and the result a clean manifold.
TEST(ReconstructRegress, FrontFindsTheEdgesOfVerticesWithManyTriangles) {
  testing::SampledSurface s;
  const int numLon = 32, numLat = 16;
  const double pi = 3.14159265358979323846;
  for (int pole = -1; pole <= 1; pole += 2) s.xyz.insert(s.xyz.end(), {0.0, 0.0, double(pole)});
  for (int i = 1; i < numLat; ++i)
    for (int j = 0; j < numLon; ++j) {
      const double theta = pi * i / numLat, phi = 2 * pi * (j + 0.5 * (i % 2)) / numLon;
      s.xyz.insert(s.xyz.end(),
                   {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                    std::cos(theta)});
    }
  Extracted e;
  ASSERT_TRUE(extracted(s, e));
  const SurfaceReport whole = inspectLocal(e, e.tri);
  ASSERT_EQ(whole.boundaryLoopSizes.size(), 0u);
  // The poles' valence: more than a row holds.
  std::vector<uint32_t> valence(e.rn.order.toInput.size(), 0);
  for (uint32_t v : e.tri) ++valence[v];
  ASSERT_GT(*std::max_element(valence.begin(), valence.end()), 16u);
  // Cut a wedge of the north pole's fan (the triangles there whose centroid
  // has phi in [0, 1.2)): the front closes it with the pole's edges.
  std::vector<uint32_t> cut;
  const double* xyz = e.rn.local.data();
  for (size_t f = 0; f < e.tri.size() / 3; ++f) {
    bool pole = false;
    double c[3] = {0, 0, 0};
    for (int k = 0; k < 3; ++k) {
      const double* p = xyz + 3 * size_t(e.tri[3 * f + k]);
      pole = pole || p[2] == 1.0;
      for (int d = 0; d < 3; ++d) c[d] += p[d];
    }
    const double phi = std::atan2(c[1], c[0]);
    if (!(pole && phi >= 0 && phi < 1.2))
      cut.insert(cut.end(), e.tri.begin() + long(3 * f), e.tri.begin() + long(3 * f + 3));
  }
  ASSERT_LT(cut.size(), e.tri.size() - 9);
  const SurfaceReport open = inspectLocal(e, cut);
  ASSERT_EQ(open.boundaryLoopSizes.size(), 1u);
  std::vector<uint32_t> tri = cut;
  EXPECT_GT(advanceFront(xyz, e.rn.tets, e.boundary, FrontOptions(), tri), 0u);
  const SurfaceReport r = inspectLocal(e, tri);
  expectCleanFront(e, tri, r);
  // Closed, or a shorter loop (the front leaves what it cannot close well).
  size_t border = 0;
  for (size_t n : r.boundaryLoopSizes) border += n;
  EXPECT_LE(r.boundaryLoopSizes.size(), 1u);
  EXPECT_LT(border, open.boundaryLoopSizes[0]);
  EXPECT_EQ(r.components, 1u);
  EXPECT_EQ(r.genus, 0);
  EXPECT_GT(tri.size(), cut.size());
}

// The slits' intersection tests scan the faces while they are few and use
// a face grid beyond (FrontOptions::slitScans): either way the same answers,
// so the same triangles, and the slits really are closed here (the output
// without slit closing differs).
TEST(ReconstructRegress, SlitClosingSameWithFaceScansAndGrid) {
  const testing::SampledSurface s = testing::sampleNoisySphere(0.04, 0.03, 32);
  Extracted e;
  ASSERT_TRUE(extracted(s, e));
  std::vector<uint32_t> reference;
  for (size_t scans : {size_t(0), size_t(8), size_t(1) << 30}) {
    SCOPED_TRACE(scans);
    FrontOptions o;
    o.slitScans = scans;
    std::vector<uint32_t> tri = e.tri;
    advanceFront(e.rn.local.data(), e.rn.tets, e.boundary, o, tri);
    expectCleanFront(e, tri, inspectLocal(e, tri));
    if (reference.empty())
      reference = tri;
    else
      EXPECT_EQ(tri, reference);
  }
  FrontOptions noSlits;
  noSlits.closeSlits = false;
  std::vector<uint32_t> open = e.tri;
  advanceFront(e.rn.local.data(), e.rn.tets, e.boundary, noSlits, open);
  EXPECT_NE(open, reference) << "no slit was closed: the test sees neither path";
}

// Failure: the front's turn around a border edge stopped at the infinite
// vertex (kInfiniteVertex has kNone's value), so on an edge of the convex
// hull it saw only the candidates on one side of the infinite vertex, the
// side of whichever tetrahedron of the face it started from: the result
// depended on the tetrahedra's numbering, and candidates on the other side
// were never proposed. Starting every turn from the face's other
// tetrahedron must give the same triangles.
TEST(ReconstructRegress, FrontTurnSeesTheCandidatesPastTheInfiniteVertex) {
  for (const uint32_t seed : {31u, 32u, 33u}) {
    const testing::SampledSurface s = testing::sampleNoisySphere(0.04, 0.03, seed);
    Extracted e;
    ASSERT_TRUE(extracted(s, e));
    std::vector<uint32_t> one = e.tri, other = e.tri;
    advanceFront(e.rn.local.data(), e.rn.tets, e.boundary, FrontOptions(), one);
    FrontOptions o;
    o.turnFromOtherSide = true;
    advanceFront(e.rn.local.data(), e.rn.tets, e.boundary, o, other);
    EXPECT_EQ(one, other) << "seed " << seed;
    expectCleanFront(e, one, inspectLocal(e, one));
  }
}

// The extraction hands the front a tetrahedron per face (the side it came
// from), so that the front needs no search of a vertex's star per face. Each
// must have its face as a facet, and the front's triangles must be those it
// finds from its own searches (a different tetrahedron of the same face:
// the turns see the whole ring of each edge either way).
TEST(ReconstructRegress, FrontGivenTheExtractionsTetrahedraAddsTheSameTriangles) {
  for (const uint32_t seed : {31u, 32u, 33u}) {
    const testing::SampledSurface s = testing::sampleNoisySphere(0.04, 0.03, seed);
    Extracted e;
    ASSERT_TRUE(extracted(s, e));
    ASSERT_EQ(e.tet.size(), e.tri.size() / 3) << "seed " << seed;
    for (size_t f = 0; f < e.tet.size(); ++f) {
      ASSERT_LT(e.tet[f], e.rn.tets.numTets());
      for (int k = 0; k < 3; ++k)
        ASSERT_LT(localIndex(e.rn.tets, e.tet[f], e.tri[3 * f + k]), 4)
            << "seed " << seed << " face " << f;
    }
    std::vector<uint32_t> searched = e.tri, handed = e.tri;
    const size_t nSearched =
        advanceFront(e.rn.local.data(), e.rn.tets, e.boundary, FrontOptions(), searched);
    std::vector<uint32_t> tet = e.tet;
    const size_t nHanded =
        advanceFront(e.rn.local.data(), e.rn.tets, e.boundary, FrontOptions(), handed,
                     std::vector<uint32_t>(), std::vector<double>(), std::move(tet));
    EXPECT_GT(nSearched, 0u) << "seed " << seed;
    EXPECT_EQ(nSearched, nHanded) << "seed " << seed;
    EXPECT_EQ(searched, handed) << "seed " << seed;
  }
}

}  // namespace
}  // namespace crustfill
