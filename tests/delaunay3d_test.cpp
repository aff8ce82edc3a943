// delaunay3d, validateTetMesh and tetCircumcenters: exact validation on
// random, degenerate and adversarial inputs; statuses for inputs with no
// tetrahedralization; uniqueness under input permutation.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <set>
#include <vector>

#include "crustfill/crustfill.h"
#include "predicates.h"
#include "spatial_sort.h"
#include "tet_mesh.h"

using namespace crustfill;

namespace {

using Tet = std::array<uint32_t, 4>;

// Runs the DT and its exact validation; returns the stats.
DelaunayStats triangulateAndValidate(const std::vector<double>& xyz, TetMesh& tets) {
  DelaunayStats stats;
  Result r = delaunay3d(xyz.data(), xyz.size() / 3, DelaunayOptions(), tets, &stats);
  EXPECT_TRUE(r.ok()) << r.message;
  if (!r.ok()) return stats;
  Result v = validateTetMesh(xyz.data(), xyz.size() / 3, tets, true);
  EXPECT_TRUE(v.ok()) << v.message;
  EXPECT_EQ(stats.finiteTets + stats.infiniteTets, tets.numTets());
  return stats;
}

// Finite tets as sorted vertex tuples, in a set: order-independent identity.
std::set<Tet> finiteTetSet(const TetMesh& tets, const std::vector<uint32_t>& relabel) {
  std::set<Tet> out;
  for (size_t t = 0; t < tets.numTets(); ++t) {
    if (tets.isInfinite(t)) continue;
    Tet k;
    for (int i = 0; i < 4; ++i) k[i] = relabel[tets.tetVerts[4 * t + i]];
    std::sort(k.begin(), k.end());
    out.insert(k);
  }
  return out;
}

// The finite part is a triangulated ball whose boundary is a triangulated
// sphere: H = 2 Vh - 4 hull facets, and T = E - V - H/2 + 1 (Euler).
void expectEulerRelations(const TetMesh& tets) {
  std::set<std::pair<uint32_t, uint32_t>> edges;
  std::set<uint32_t> vertices, hullVertices;
  size_t finite = 0, hull = 0;
  for (size_t t = 0; t < tets.numTets(); ++t) {
    const uint32_t* v = &tets.tetVerts[4 * t];
    if (tets.isInfinite(t)) {
      ++hull;
      for (int i = 0; i < 4; ++i)
        if (v[i] != kInfiniteVertex) hullVertices.insert(v[i]);
      continue;
    }
    ++finite;
    for (int i = 0; i < 4; ++i) {
      vertices.insert(v[i]);
      for (int j = i + 1; j < 4; ++j) edges.insert({std::min(v[i], v[j]), std::max(v[i], v[j])});
    }
  }
  EXPECT_EQ(hull, 2 * hullVertices.size() - 4);
  EXPECT_EQ((long long)finite,
            (long long)edges.size() - (long long)vertices.size() - (long long)hull / 2 + 1);
}

std::vector<double> uniformCube(size_t n, uint32_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> xyz(3 * n);
  for (double& v : xyz) v = u(rng);
  return xyz;
}

std::vector<double> onSphere(size_t n, uint32_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> xyz;
  for (size_t i = 0; i < n; ++i) {
    double p[3] = {g(rng), g(rng), g(rng)};
    double len = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    for (double c : p) xyz.push_back(c / len);
  }
  return xyz;
}

std::vector<double> lattice(int n, double spacing = 1.0, double offset = 0.0) {
  std::vector<double> xyz;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        xyz.push_back(offset + i * spacing);
        xyz.push_back(offset + j * spacing);
        xyz.push_back(offset + k * spacing);
      }
  return xyz;
}

// The points of lattice(n) on its bounding cube's faces.
std::vector<double> latticeSurface(int n) {
  std::vector<double> surface;
  const std::vector<double> grid = lattice(n);
  for (size_t i = 0; i < grid.size(); i += 3) {
    const double* p = &grid[i];
    bool onBoundary = false;
    for (int k = 0; k < 3; ++k) onBoundary |= p[k] == 0.0 || p[k] == double(n - 1);
    if (onBoundary) surface.insert(surface.end(), p, p + 3);
  }
  return surface;
}

}  // namespace

TEST(Delaunay3d, UniformCube) {
  TetMesh tets;
  std::vector<double> xyz = uniformCube(20000, 1);
  DelaunayStats s = triangulateAndValidate(xyz, tets);
  EXPECT_EQ(s.duplicatesMerged, 0u);
  // About 6.5 tetrahedra per point for uniform points in a cube.
  EXPECT_GT(s.finiteTets, 6 * xyz.size() / 3);
  EXPECT_LT(s.finiteTets, 7 * xyz.size() / 3);
  EXPECT_EQ(s.orientCalls, s.orientStatic + s.orientDynamic + s.orientExact);
  EXPECT_EQ(s.insphereCalls,
            s.insphereStatic + s.insphereDynamic + s.insphereDoubleWord + s.insphereExact);
  expectEulerRelations(tets);
}

TEST(Delaunay3d, SphereSurface) {
  TetMesh tets;
  std::vector<double> xyz = onSphere(10000, 2);
  triangulateAndValidate(xyz, tets);
  expectEulerRelations(tets);
  // Every point of a sphere is on the hull: 2n - 4 hull facets.
  size_t hull = 0;
  for (size_t t = 0; t < tets.numTets(); ++t) hull += tets.isInfinite(t);
  EXPECT_EQ(hull, 2 * (xyz.size() / 3) - 4);
}

TEST(Delaunay3d, GaussianClusters) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(-100.0, 100.0);
  std::vector<double> xyz;
  for (int c = 0; c < 10; ++c) {
    double center[3] = {u(rng), u(rng), u(rng)};
    double sigma = std::pow(10.0, -double(c % 5));  // from 1 down to 1e-4
    for (int i = 0; i < 1000; ++i)
      for (double m : center) xyz.push_back(m + sigma * g(rng));
  }
  TetMesh tets;
  triangulateAndValidate(xyz, tets);
  expectEulerRelations(tets);
}

// Every unit cube of the lattice has 8 cospherical corners and every face
// 4 coplanar ones: only the perturbation makes the DT unique.
TEST(Delaunay3d, IntegerLattice30) {
  std::vector<double> xyz = lattice(30);
  TetMesh tets;
  DelaunayStats s = triangulateAndValidate(xyz, tets);
  EXPECT_GT(s.insphereSymbolic, 0u);
  expectEulerRelations(tets);
}

TEST(Delaunay3d, FarFromOriginMillimetreSpacing) {
  // A 20^3 grid of 1 mm spacing around (1e6, 1e6, 1e6) plus 2000 points
  // jittered by whole micrometres.
  std::vector<double> xyz = lattice(20, 0.001, 1e6);
  std::mt19937_64 rng(4);
  std::uniform_int_distribution<int> um(0, 19000);
  for (int i = 0; i < 2000; ++i)
    for (int k = 0; k < 3; ++k) xyz.push_back(1e6 + um(rng) * 1e-6);
  TetMesh tets;
  triangulateAndValidate(xyz, tets);
  expectEulerRelations(tets);
}

TEST(Delaunay3d, ExactSpherePoints) {
  // All integer points with x^2 + y^2 + z^2 = 65^2 = 4225: exactly cospherical,
  // with many coplanar circles among them.
  std::vector<double> xyz;
  for (int x = -65; x <= 65; ++x)
    for (int y = -65; y <= 65; ++y)
      for (int z = -65; z <= 65; ++z)
        if (x * x + y * y + z * z == 4225) xyz.insert(xyz.end(), {double(x), double(y), double(z)});
  ASSERT_EQ(xyz.size() / 3, 390u);
  TetMesh tets;
  DelaunayStats s = triangulateAndValidate(xyz, tets);
  EXPECT_GT(s.insphereSymbolic, 0u);
  expectEulerRelations(tets);
}

TEST(Delaunay3d, DuplicatesAreMergedIntoTheFirst) {
  std::vector<double> xyz = uniformCube(3000, 5);
  std::mt19937_64 rng(6);
  std::uniform_int_distribution<size_t> pick(0, 2999);
  std::vector<size_t> copied;
  for (int i = 0; i < 1000; ++i) {
    size_t j = pick(rng);
    copied.push_back(j);
    for (int k = 0; k < 3; ++k) xyz.push_back(xyz[3 * j + k]);
  }
  // -0 and +0 are the same point.
  xyz.insert(xyz.end(), {0.0, 0.0, 0.0, -0.0, 0.0, -0.0});
  TetMesh tets;
  DelaunayStats s = triangulateAndValidate(xyz, tets);
  EXPECT_EQ(s.duplicatesMerged, 1001u);
  for (int i = 0; i < 1000; ++i) EXPECT_EQ(tets.representative[3000 + i], copied[i]);
  EXPECT_EQ(tets.representative[4001], 4000u);
}

TEST(Delaunay3d, TinyInputs) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> c(0, 3);  // small range: many ties
  int valid = 0;
  for (int n = 4; n <= 10; ++n) {
    for (int rep = 0; rep < 200; ++rep) {
      std::vector<double> xyz;
      for (int i = 0; i < 3 * n; ++i) xyz.push_back(c(rng));
      TetMesh tets;
      Result r = delaunay3d(xyz.data(), n, DelaunayOptions(), tets);
      if (!r.ok()) {
        EXPECT_TRUE(r.status == Status::TooFewPoints || r.status == Status::AllCoplanar ||
                    r.status == Status::AllCollinear)
            << r.message;
        EXPECT_TRUE(tets.tetVerts.empty());
        continue;
      }
      ++valid;
      Result v = validateTetMesh(xyz.data(), n, tets, true);
      ASSERT_TRUE(v.ok()) << v.message;
    }
  }
  EXPECT_GT(valid, 1000);
  // One tetrahedron: 1 finite + 4 infinite.
  std::vector<double> one = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  TetMesh tets;
  DelaunayStats s = triangulateAndValidate(one, tets);
  EXPECT_EQ(s.finiteTets, 1u);
  EXPECT_EQ(s.infiniteTets, 4u);
}

TEST(Delaunay3d, AdversarialNearDegenerate) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> ulps(-2, 2);
  std::vector<double> xyz;
  // Points on the plane z = 0.3 x + 0.2 y off by a few ulps.
  for (int i = 0; i < 2000; ++i) {
    double x = u(rng), y = u(rng), z = 0.3 * x + 0.2 * y;
    for (int k = ulps(rng); k != 0; k += k > 0 ? -1 : 1) z = std::nextafter(z, k > 0 ? 2.0 : -2.0);
    xyz.insert(xyz.end(), {x, y, z});
  }
  // Points a few ulps off the unit sphere, and a nearly collinear run.
  std::vector<double> s = onSphere(2000, 9);
  for (double& v : s)
    for (int k = ulps(rng); k != 0; k += k > 0 ? -1 : 1) v = std::nextafter(v, k > 0 ? 2.0 : -2.0);
  xyz.insert(xyz.end(), s.begin(), s.end());
  for (int i = 0; i < 500; ++i) {
    double t = u(rng);
    xyz.insert(xyz.end(), {t, 2 * t, std::nextafter(3 * t, 10.0 * ulps(rng))});
  }
  TetMesh tets;
  triangulateAndValidate(xyz, tets);
  // The plane alone: nearly but not exactly coplanar, so a DT exists.
  std::vector<double> plane(xyz.begin(), xyz.begin() + 6000);
  TetMesh planeTets;
  Result r = delaunay3d(plane.data(), 2000, DelaunayOptions(), planeTets);
  if (r.ok()) {
    EXPECT_TRUE(validateTetMesh(plane.data(), 2000, planeTets).ok());
  } else {
    EXPECT_EQ(r.status, Status::AllCoplanar);
  }
}

TEST(Delaunay3d, StatusesForInputsWithoutTetrahedralization) {
  TetMesh tets;
  std::vector<double> coplanar, collinear;
  for (int i = 0; i < 50; ++i) {
    coplanar.insert(coplanar.end(), {double(i % 7), double(i / 7), 0.0});
    collinear.insert(collinear.end(), {double(i), 2.0 * i, -1.0 * i});
  }
  Result r = delaunay3d(coplanar.data(), 50, DelaunayOptions(), tets);
  EXPECT_EQ(r.status, Status::AllCoplanar);
  EXPECT_NE(r.message.find("plane"), std::string::npos);
  r = delaunay3d(collinear.data(), 50, DelaunayOptions(), tets);
  EXPECT_EQ(r.status, Status::AllCollinear);
  EXPECT_NE(r.message.find("line"), std::string::npos);
  std::vector<double> three = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 0, 0, 0, 0, 0};
  r = delaunay3d(three.data(), 5, DelaunayOptions(), tets);
  EXPECT_EQ(r.status, Status::TooFewPoints);
  EXPECT_NE(r.message.find("3 distinct"), std::string::npos);
  r = delaunay3d(nullptr, 0, DelaunayOptions(), tets);
  EXPECT_EQ(r.status, Status::TooFewPoints);
  r = delaunay3d(nullptr, 10, DelaunayOptions(), tets);
  EXPECT_EQ(r.status, Status::InvalidArgument);
  std::vector<double> bad = uniformCube(10, 10);
  bad[3 * 4 + 1] = std::nan("");
  r = delaunay3d(bad.data(), 10, DelaunayOptions(), tets);
  EXPECT_EQ(r.status, Status::NonFiniteInput);
  EXPECT_NE(r.message.find("point 4"), std::string::npos);
  bad[3 * 4 + 1] = INFINITY;
  EXPECT_EQ(delaunay3d(bad.data(), 10, DelaunayOptions(), tets).status, Status::NonFiniteInput);
  bad[3 * 4 + 1] = 1e200;
  EXPECT_EQ(delaunay3d(bad.data(), 10, DelaunayOptions(), tets).status, Status::InvalidArgument);
  EXPECT_TRUE(tets.tetVerts.empty());
}

namespace {

// Triangulates xyz as given and in `trials` shuffled orders with other BRIO
// seeds: every run validates exactly and gives the same finite tetrahedra.
// Returns the reference run's mesh.
TetMesh expectSameTetsForAnyOrder(const std::vector<double>& xyz, uint64_t shuffleSeed,
                                  int trials) {
  const size_t n = xyz.size() / 3;
  std::vector<uint32_t> identity(n);
  for (size_t i = 0; i < n; ++i) identity[i] = uint32_t(i);
  TetMesh reference;
  triangulateAndValidate(xyz, reference);
  const std::set<Tet> expected = finiteTetSet(reference, identity);
  std::mt19937_64 rng(shuffleSeed);
  for (int trial = 0; trial < trials; ++trial) {
    std::vector<uint32_t> perm = identity;  // permuted index -> original index
    std::shuffle(perm.begin(), perm.end(), rng);
    std::vector<double> permuted(3 * n);
    for (size_t i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) permuted[3 * i + k] = xyz[3 * perm[i] + k];
    }
    DelaunayOptions options;
    options.seed = 1000 + trial;
    TetMesh tets;
    Result r = delaunay3d(permuted.data(), n, options, tets);
    EXPECT_TRUE(r.ok()) << "trial " << trial << ": " << r.message;
    if (!r.ok()) continue;
    Result v = validateTetMesh(permuted.data(), n, tets, true);
    EXPECT_TRUE(v.ok()) << "trial " << trial << ": " << v.message;
    EXPECT_EQ(finiteTetSet(tets, perm), expected) << "trial " << trial;
  }
  return reference;
}

size_t hullFacets(const TetMesh& tets) {
  size_t hull = 0;
  for (size_t t = 0; t < tets.numTets(); ++t) hull += tets.isInfinite(t);
  return hull;
}

}  // namespace

// The perturbed DT is unique: any input order and any BRIO seed give the
// same tetrahedra, also on the fully degenerate lattice.
TEST(Delaunay3d, SameTetrahedraForAnyOrderAndSeed) {
  std::vector<double> base = lattice(9);
  std::vector<double> cloud = uniformCube(2000, 11);
  base.insert(base.end(), cloud.begin(), cloud.end());
  expectSameTetsForAnyOrder(base, 12, 3);
}

// Inputs in convex position (points on a sphere, on a paraboloid cap like a
// scanned half-shell): every point is outside the hull of the points before
// it, so after the first few every walk starts on the hull and walks over
// its facets (Builder::walkHull). Every point ends on the hull (2n - 4 hull
// facets), the mesh validates exactly, and the tetrahedra do not depend on
// the order.
TEST(Delaunay3d, PointsInConvexPositionWalkOverTheHull) {
  std::vector<double> sphere = onSphere(3000, 31);
  TetMesh tets = expectSameTetsForAnyOrder(sphere, 32, 3);
  EXPECT_EQ(hullFacets(tets), 2 * (sphere.size() / 3) - 4);

  std::mt19937_64 rng(33);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> cap;
  for (int i = 0; i < 2000; ++i) {
    const double x = u(rng), y = u(rng);
    cap.insert(cap.end(), {x, y, x * x + y * y});
  }
  tets = expectSameTetsForAnyOrder(cap, 34, 3);
  EXPECT_EQ(hullFacets(tets), 2 * (cap.size() / 3) - 4);
  expectEulerRelations(tets);
}

// On sphere samples stage 2b decides most insphere calls, and the builder
// then forms every point's |p - centre|^2 once (Builder::
// cacheCentredSquares) after the first 4096 insertions. Two spheres in a row
// with different box centres (a square left from the first run's points or
// centre would answer wrongly in the second): each mesh validates exactly,
// does not depend on the order (the squares start at other points), and
// stage 2b decided more calls than there are points (so the squares were
// in use).
TEST(Delaunay3d, SphereSamplesDecidedWithTheirCentredSquares) {
  std::vector<double> first = onSphere(12000, 61);
  std::vector<double> second = first;
  for (size_t i = 0; i < second.size(); ++i) second[i] = 0.25 * second[i] + double(i % 3) + 0.5;
  for (const std::vector<double>* xyz : {&first, &second}) {
    const uint64_t centredBefore = predicateCounters().insphereCentred;
    TetMesh tets = expectSameTetsForAnyOrder(*xyz, 62, 2);
    EXPECT_GT(predicateCounters().insphereCentred - centredBefore, 3 * xyz->size() / 3);
    EXPECT_EQ(hullFacets(tets), 2 * (xyz->size() / 3) - 4);
  }
}

// Walks that start on the hull but end inside: points on a sphere mixed with
// points inside it (a run of points joining the hull, then one inside: the
// hull walk stops on a facet that does not see it and the walk goes on
// inside), and the surface of an integer lattice, whose hull facets are
// coplanar by the hundred (points on a facet's plane: the facet test is
// zero, the conflict is decided by the tetrahedron inside).
TEST(Delaunay3d, WalksFromTheHullToPointsInsideAndOnCoplanarFacets) {
  std::vector<double> mixed = onSphere(2000, 41);
  std::vector<double> inside = uniformCube(2000, 42);
  for (double& c : inside) c *= 0.5;
  mixed.insert(mixed.end(), inside.begin(), inside.end());
  TetMesh tets = expectSameTetsForAnyOrder(mixed, 43, 3);
  EXPECT_EQ(hullFacets(tets), 2 * 2000u - 4);

  tets = expectSameTetsForAnyOrder(latticeSurface(12), 44, 3);
  expectEulerRelations(tets);
}

// The builder links a new star through local numbers of the cavity
// boundary's vertices (at most 62) and falls back to a hash of vertex pairs
// beyond. The centre of points on a sphere is in conflict with every finite
// tetrahedron, so inserted after a few hundred of them its boundary has more
// vertices than that; both paths must give the same, valid tetrahedralization.
TEST(Delaunay3d, CavityWithMoreBoundaryVerticesThanLocalNumbers) {
  std::vector<double> xyz = onSphere(1500, 21);
  xyz.insert(xyz.end(), {0.0, 0.0, 0.0});
  const size_t n = xyz.size() / 3;
  std::vector<uint32_t> identity(n);
  for (size_t i = 0; i < n; ++i) identity[i] = uint32_t(i);
  std::set<Tet> expected;
  size_t largest = 0;
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    DelaunayOptions options;
    options.seed = seed;
    TetMesh tets;
    DelaunayStats stats;
    ASSERT_TRUE(delaunay3d(xyz.data(), n, options, tets, &stats).ok());
    Result v = validateTetMesh(xyz.data(), n, tets, true);
    EXPECT_TRUE(v.ok()) << v.message;
    largest = std::max(largest, stats.maxCavity);
    if (seed == 1) {
      expected = finiteTetSet(tets, identity);
    } else {
      EXPECT_EQ(finiteTetSet(tets, identity), expected) << "seed " << seed;
    }
  }
  // Far more tetrahedra than a boundary of 62 (or 254, the limit before
  // session 7) vertices has faces (2 * 62 - 4).
  EXPECT_GT(largest, 2 * 254u);
}

// The builder's two layouts of its tetrahedra (delaunay3d.cpp: TetArrays,
// natively, and TetRecords, in wasm) must give the same mesh bit for bit:
// the same arrays (so the same tetrahedron order and neighbours), the same
// representatives and statistics. Inputs that exercise every path the
// layouts differ in: growth of the buffers in chunks and by reallocation
// (a torus sampled on rings, ~18 tetrahedra per point against the 7
// reserved, moves its records to a new allocation), the walk over the hull
// (sphere), points inside the hull and on coplanar hull facets, a cavity
// linked by the pair hash (a sphere's centre), duplicates, and the
// compaction's odd and even counts.
TEST(Delaunay3d, TetRecordsAndTetArraysGiveTheSameMesh) {
  std::vector<std::vector<double>> inputs;
  inputs.push_back(uniformCube(20000, 51));
  inputs.push_back(onSphere(5000, 52));
  std::vector<double> torus;
  for (int i = 0; i < 160; ++i) {
    for (int j = 0; j < 120; ++j) {
      const double a = 2 * M_PI * i / 160, b = 2 * M_PI * j / 120;
      const double r = 1.0 + 0.3 * std::cos(b);
      torus.insert(torus.end(), {r * std::cos(a), r * std::sin(a), 0.3 * std::sin(b)});
    }
  }
  inputs.push_back(torus);
  std::vector<double> mixed = onSphere(1500, 53);
  std::vector<double> inside = uniformCube(1500, 54);
  for (double& c : inside) c *= 0.5;
  mixed.insert(mixed.end(), inside.begin(), inside.end());
  mixed.insert(mixed.end(), {0.0, 0.0, 0.0});
  inputs.push_back(mixed);
  inputs.push_back(latticeSurface(10));
  std::vector<double> dup = uniformCube(3001, 55);
  dup.insert(dup.end(), dup.begin(), dup.begin() + 3 * 500);
  inputs.push_back(dup);
  inputs.push_back(uniformCube(5, 56));
  inputs.push_back(uniformCube(6, 57));
  size_t oddCounts = 0, evenCounts = 0;
  for (size_t c = 0; c < inputs.size(); ++c) {
    const std::vector<double>& xyz = inputs[c];
    const size_t n = xyz.size() / 3;
    TetMesh arrays, records;
    DelaunayStats sa, sr;
    ASSERT_TRUE(tet::delaunay3dWithLayout(xyz.data(), n, DelaunayOptions(), arrays, &sa, false).ok());
    ASSERT_TRUE(tet::delaunay3dWithLayout(xyz.data(), n, DelaunayOptions(), records, &sr, true).ok());
    Result v = validateTetMesh(xyz.data(), n, records, true);
    EXPECT_TRUE(v.ok()) << "input " << c << ": " << v.message;
    EXPECT_EQ(records.tetVerts, arrays.tetVerts) << "input " << c;
    EXPECT_EQ(records.tetNeighbors, arrays.tetNeighbors) << "input " << c;
    EXPECT_EQ(records.representative, arrays.representative) << "input " << c;
    EXPECT_EQ(records.numPoints, arrays.numPoints);
    EXPECT_EQ(sr.finiteTets, sa.finiteTets);
    EXPECT_EQ(sr.infiniteTets, sa.infiniteTets);
    EXPECT_EQ(sr.duplicatesMerged, sa.duplicatesMerged);
    EXPECT_EQ(sr.maxCavity, sa.maxCavity);
    EXPECT_EQ(sr.insphereCalls, sa.insphereCalls);
    EXPECT_EQ(sr.orientCalls, sa.orientCalls);
    (arrays.numTets() % 2 ? oddCounts : evenCounts) += 1;
  }
  // Both parities of the final count, for the conversion of the records.
  EXPECT_GT(oddCounts, 0u);
  EXPECT_GT(evenCounts, 0u);
}

TEST(Delaunay3d, ProgressIsReportedAndCanCancel) {
  std::vector<double> xyz = uniformCube(20000, 13);
  int calls = 0;
  DelaunayOptions options;
  options.progress = [&](const char* stage, double f) {
    EXPECT_STREQ(stage, "delaunay");
    EXPECT_GE(f, 0.0);
    EXPECT_LE(f, 1.0);
    ++calls;
    return true;
  };
  TetMesh tets;
  ASSERT_TRUE(delaunay3d(xyz.data(), 20000, options, tets).ok());
  EXPECT_GT(calls, 1);
  EXPECT_LT(calls, 400);
  options.progress = [](const char*, double f) { return f < 0.3; };
  Result r = delaunay3d(xyz.data(), 20000, options, tets);
  EXPECT_EQ(r.status, Status::Cancelled);
  EXPECT_TRUE(tets.tetVerts.empty());
}

// J. Skilling, "Programming the Hilbert curve" (2004): AxesToTranspose for 3
// axes of 21 bits, then the transposed bits interleaved (X[0] most
// significant in each triple). A transcription of the paper's loop, the
// reference for hilbertIndex's state machine.
static uint64_t skillingHilbert(uint32_t x0, uint32_t x1, uint32_t x2) {
  uint32_t x[3] = {x0, x1, x2};
  const uint32_t m = 1u << 20;
  for (uint32_t q = m; q > 1; q >>= 1) {
    const uint32_t p = q - 1;
    for (int i = 0; i < 3; ++i) {
      if (x[i] & q) {
        x[0] ^= p;
      } else {
        const uint32_t t = (x[0] ^ x[i]) & p;
        x[0] ^= t;
        x[i] ^= t;
      }
    }
  }
  x[1] ^= x[0];
  x[2] ^= x[1];
  uint32_t t = 0;
  for (uint32_t q = m; q > 1; q >>= 1) {
    if (x[2] & q) t ^= q - 1;
  }
  for (uint32_t& v : x) v ^= t;
  uint64_t key = 0;
  for (int b = 20; b >= 0; --b) {
    for (int i = 0; i < 3; ++i) key = key << 1 | ((x[i] >> b) & 1);
  }
  return key;
}

TEST(SpatialSort, HilbertIndexIsSkillingsTransform) {
  std::mt19937_64 rng(7);
  auto check = [](uint32_t a, uint32_t b, uint32_t c) {
    const uint32_t cell[3] = {a, b, c};
    ASSERT_EQ(hilbertIndex(cell), skillingHilbert(a, b, c)) << a << " " << b << " " << c;
  };
  for (int i = 0; i < 200000; ++i) {
    check(uint32_t(rng() >> 43), uint32_t(rng() >> 43), uint32_t(rng() >> 43));
  }
  // Corners, edges and single bits of the grid.
  const uint32_t top = (1u << 21) - 1;
  for (uint32_t a : {0u, 1u, top, top - 1, 1u << 20, (1u << 20) - 1}) {
    for (uint32_t b : {0u, 1u, top, 1u << 20}) {
      for (uint32_t c : {0u, top, 1u << 19, 12345u}) check(a, b, c);
    }
  }
}

// The Hilbert property at several scales: the 8^3 cells of an aligned
// block, in key order, make a path of face neighbours (consecutive keys
// within a block of 512 differ by 1 at the finest scale).
TEST(SpatialSort, HilbertIndexVisitsAlignedBlocksAsAPathOfNeighbours) {
  std::mt19937_64 rng(11);
  for (int shift : {0, 5, 18}) {
    for (int block = 0; block < 20; ++block) {
      uint32_t base[3];
      for (uint32_t& b : base) b = uint32_t(rng() >> 43) >> (shift + 3) << (shift + 3);
      std::vector<std::pair<uint64_t, std::array<uint32_t, 3>>> cells;
      for (uint32_t i = 0; i < 8; ++i) {
        for (uint32_t j = 0; j < 8; ++j) {
          for (uint32_t k = 0; k < 8; ++k) {
            const uint32_t c[3] = {base[0] | i << shift, base[1] | j << shift, base[2] | k << shift};
            cells.push_back({hilbertIndex(c), {i, j, k}});
          }
        }
      }
      std::sort(cells.begin(), cells.end());
      for (size_t n = 1; n < cells.size(); ++n) {
        int dist = 0;
        for (int a = 0; a < 3; ++a) {
          dist += std::abs(int(cells[n].second[a]) - int(cells[n - 1].second[a]));
        }
        ASSERT_EQ(dist, 1) << "shift " << shift << " block " << block << " step " << n;
        if (shift == 0) ASSERT_EQ(cells[n].first, cells[n - 1].first + 1);
      }
    }
  }
}

// brioSort's rounds (sizes n - n/2, n/2 - n/4, ... after a first round of
// at most 128) are each in increasing (hilbertKey, id) order, and together a
// permutation of the ids: the order std::sort gave before the radix sort.
// Clusters of points closer than a grid cell (extent / 2^21) share a key,
// so the ties by id are exercised; a separate far point makes the keys
// differ in their top digits only between clusters. Every other cluster is
// spread over 1e-4 instead: its points share brioSort's first, shorter key
// prefixes (cells of extent / 2^10 at this size) but not their whole keys,
// so the re-sort of those runs by the whole keys is exercised too.
TEST(SpatialSort, BrioRoundsAreInKeyThenIdOrder) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> xyz;
  for (int c = 0; c < 700; ++c) {
    const double base[3] = {u(rng), u(rng), u(rng)};
    const int members = 1 + int(rng() % 6);
    const double spacing = c % 2 == 0 ? 1e-9 : 1e-4;
    for (int m = 0; m < members; ++m) {
      for (int k = 0; k < 3; ++k) xyz.push_back(base[k] + spacing * double(m * (k + 1)));
    }
  }
  xyz.insert(xyz.end(), {50.0, 50.0, 50.0});
  const size_t n = xyz.size() / 3;
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) lo[k] = hi[k] = xyz[k];
  for (size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], xyz[3 * i + k]);
      hi[k] = std::max(hi[k], xyz[3 * i + k]);
    }
  }
  const double inv = 1.0 / std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  const double invExtent[3] = {inv, inv, inv};
  for (uint64_t seed : {1u, 2u, 3u}) {
    std::vector<uint32_t> ids(n);
    for (size_t i = 0; i < n; ++i) ids[i] = uint32_t(i);
    brioSort(xyz.data(), ids, seed);
    std::vector<uint32_t> sorted = ids;
    std::sort(sorted.begin(), sorted.end());
    for (size_t i = 0; i < n; ++i) ASSERT_EQ(sorted[i], i);
    std::vector<size_t> ends;
    for (size_t e = n; e > 128; e /= 2) ends.push_back(e);
    ends.push_back(std::min<size_t>(n, 128));
    std::reverse(ends.begin(), ends.end());
    size_t begin = 0, ties = 0, near = 0;
    for (size_t e : ends) {
      for (size_t i = begin + 1; i < e; ++i) {
        const uint64_t a = hilbertKey(&xyz[3 * size_t(ids[i - 1])], lo, invExtent);
        const uint64_t b = hilbertKey(&xyz[3 * size_t(ids[i])], lo, invExtent);
        ASSERT_TRUE(a < b || (a == b && ids[i - 1] < ids[i])) << "seed " << seed << " at " << i;
        ties += a == b;
        near += a != b && (a >> 33) == (b >> 33);  // a shared 10-level prefix
      }
      begin = e;
    }
    EXPECT_GT(ties, 100u);  // the clusters' shared keys did meet inside rounds
    EXPECT_GT(near, 100u);  // and so did keys with a shared prefix
  }
}

TEST(ValidateTetMesh, DetectsBrokenMeshes) {
  std::vector<double> xyz = uniformCube(500, 14);
  TetMesh good;
  triangulateAndValidate(xyz, good);
  size_t finite = 0;
  while (good.isInfinite(finite)) ++finite;

  TetMesh flipped = good;  // swap two vertices: negative orientation
  std::swap(flipped.tetVerts[4 * finite], flipped.tetVerts[4 * finite + 1]);
  EXPECT_EQ(validateTetMesh(xyz.data(), 500, flipped).status, Status::InvalidMesh);

  TetMesh asym = good;  // a neighbour that does not point back
  asym.tetNeighbors[4 * finite] = asym.tetNeighbors[4 * finite + 1];
  EXPECT_EQ(validateTetMesh(xyz.data(), 500, asym).status, Status::InvalidMesh);

  TetMesh lost = good;  // a point claimed merged that is not a duplicate
  lost.representative[7] = 3;
  EXPECT_EQ(validateTetMesh(xyz.data(), 500, lost).status, Status::InvalidMesh);

  // Moving one vertex breaks the empty-sphere property but keeps the
  // combinatorics: only the Delaunay check fails.
  std::vector<double> moved = xyz;
  uint32_t v = good.tetVerts[4 * finite];
  const uint32_t* w = &good.tetVerts[4 * finite];
  for (int k = 0; k < 3; ++k) {
    moved[3 * v + k] = 0.9 * xyz[3 * v + k] +
                       0.1 * (xyz[3 * w[1] + k] + xyz[3 * w[2] + k] + xyz[3 * w[3] + k]) / 3.0;
  }
  Result r = validateTetMesh(moved.data(), 500, good, true);
  if (r.ok()) {
    ADD_FAILURE() << "moving a vertex should break the Delaunay property somewhere";
  } else {
    EXPECT_EQ(r.status, Status::InvalidMesh);
  }
}

TEST(TetCircumcenters, EquidistantAndEmptyAndHullNormalsPointOut) {
  std::vector<double> xyz = uniformCube(300, 15);
  TetMesh tets;
  triangulateAndValidate(xyz, tets);
  std::vector<double> centers;
  tetCircumcenters(xyz.data(), tets, centers);
  ASSERT_EQ(centers.size(), 3 * tets.numTets());
  for (size_t t = 0; t < tets.numTets(); ++t) {
    const double* c = &centers[3 * t];
    const uint32_t* v = &tets.tetVerts[4 * t];
    if (tets.isInfinite(t)) {
      EXPECT_NEAR(std::hypot(c[0], c[1], c[2]), 1.0, 1e-12);
      int k = 0;
      while (v[k] != kInfiniteVertex) ++k;
      const double* a = &xyz[3 * v[(k + 1) % 4]];
      for (size_t p = 0; p < 300; ++p) {
        double d = (xyz[3 * p] - a[0]) * c[0] + (xyz[3 * p + 1] - a[1]) * c[1] +
                   (xyz[3 * p + 2] - a[2]) * c[2];
        EXPECT_LE(d, 1e-12);
      }
      continue;
    }
    double r[4];
    for (int i = 0; i < 4; ++i) {
      const double* p = &xyz[3 * v[i]];
      r[i] = std::hypot(p[0] - c[0], p[1] - c[1], p[2] - c[2]);
    }
    for (int i = 1; i < 4; ++i) EXPECT_NEAR(r[i], r[0], 1e-9 * (1 + r[0]));
    for (size_t p = 0; p < 300; ++p) {
      double d = std::hypot(xyz[3 * p] - c[0], xyz[3 * p + 1] - c[1], xyz[3 * p + 2] - c[2]);
      EXPECT_GE(d, r[0] * (1 - 1e-9));
    }
  }
}

// Four points on the unit circle in z = 0, one lifted by h: the
// circumcentre is (0, 0, h/2). The denominator (6 volume, about 2h) comes
// from the exact determinant, so the centre is finite; its error is the
// float numerator's, about u L^4 / (6 V) with L the longest edge.
TEST(TetCircumcenters, FlatSliverHasAFiniteCentreWithinItsErrorBound) {
  for (double h : {1e-3, 1e-6, 1e-9, 1e-12}) {
    std::vector<double> xyz = {1, 0, 0, 0, 1, 0, -1, 0, 0, 0.6, -0.8, h};
    ASSERT_EQ(orient3d(&xyz[0], &xyz[3], &xyz[6], &xyz[9]), 1);
    TetMesh tets;
    tets.tetVerts = {0, 1, 2, 3};
    tets.tetNeighbors = {0, 0, 0, 0};
    std::vector<double> centers;
    tetCircumcenters(xyz.data(), tets, centers);
    double bound = 8 * 1.1e-16 * 16 / (2 * h);
    EXPECT_NEAR(centers[0], 0.0, bound) << h;
    EXPECT_NEAR(centers[1], 0.0, bound) << h;
    EXPECT_NEAR(centers[2], h / 2, bound) << h;
  }
}
