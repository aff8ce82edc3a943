// Exact triangle-triangle tests (core/src/intersect.cpp) and
// countSelfIntersections, checked on configurations whose answer is known by
// construction and against a brute-force count.
#include "intersect.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "crustfill/crustfill.h"
#include "test_meshes.h"

using namespace crustfill;
using namespace crustfill::testing;

namespace {

struct Tri {
  double p[3][3];
};

bool intersects(const Tri& s, const Tri& t) {
  return trianglesIntersect(s.p[0], s.p[1], s.p[2], t.p[0], t.p[1], t.p[2]);
}

// Both argument orders and vertex rotations must agree.
void expectSymmetric(const Tri& s, const Tri& t, bool expected) {
  EXPECT_EQ(intersects(s, t), expected);
  EXPECT_EQ(intersects(t, s), expected);
  Tri r = {{{s.p[1][0], s.p[1][1], s.p[1][2]},
            {s.p[2][0], s.p[2][1], s.p[2][2]},
            {s.p[0][0], s.p[0][1], s.p[0][2]}}};
  EXPECT_EQ(intersects(r, t), expected);
}

}  // namespace

TEST(TriangleIntersection, CrossingAndSeparated) {
  Tri a = {{{0, 0, 0}, {2, 0, 0}, {0, 2, 0}}};
  Tri crossing = {{{0.5, 0.5, -1}, {0.5, 0.5, 1}, {3, 3, 0.5}}};
  Tri above = {{{0, 0, 0.1}, {2, 0, 0.1}, {0, 2, 0.2}}};
  Tri beside = {{{1.5, 1.5, -1}, {1.5, 1.5, 1}, {3, 3, 0}}};  // passes x+y=3 > 2
  expectSymmetric(a, crossing, true);
  expectSymmetric(a, above, false);
  expectSymmetric(a, beside, false);
}

TEST(TriangleIntersection, CoplanarCases) {
  Tri a = {{{0, 0, 0}, {2, 0, 0}, {0, 2, 0}}};
  Tri overlap = {{{0.5, 0.5, 0}, {3, 0.5, 0}, {0.5, 3, 0}}};
  Tri inside = {{{0.2, 0.2, 0}, {0.4, 0.2, 0}, {0.2, 0.4, 0}}};
  Tri apart = {{{2, 2, 0}, {3, 2, 0}, {2, 3, 0}}};     // beyond the hypotenuse
  Tri touching = {{{1, 1, 0}, {3, 1, 0}, {1, 3, 0}}};  // vertex on the hypotenuse
  expectSymmetric(a, overlap, true);
  expectSymmetric(a, inside, true);
  expectSymmetric(a, apart, false);
  expectSymmetric(a, touching, true);
}

TEST(TriangleIntersection, DegenerateTriangles) {
  Tri a = {{{0, 0, 0}, {2, 0, 0}, {0, 2, 0}}};
  Tri needle = {{{0.5, 0.5, -1}, {0.5, 0.5, 0}, {0.5, 0.5, 1}}};  // collinear
  Tri point = {{{0.5, 0.5, 0}, {0.5, 0.5, 0}, {0.5, 0.5, 0}}};
  Tri away = {{{5, 5, -1}, {5, 5, 0}, {5, 5, 1}}};
  expectSymmetric(a, needle, true);
  expectSymmetric(a, point, true);
  expectSymmetric(a, away, false);
}

// A vertex placed exactly on another triangle's edge (an exact dyadic
// midpoint, in a tilted plane where rounded arithmetic cannot tell) touches
// it; one ulp above the plane it does not.
TEST(TriangleIntersection, ExactTouchingAtOneUlp) {
  const double a[3] = {0.125, 0.375, 0.8125}, b[3] = {1.625, 0.25, 0.0625},
               c[3] = {0.5, 1.75, 1.1875};
  double m[3];
  for (int k = 0; k < 3; ++k) m[k] = 0.5 * (a[k] + b[k]);  // exact
  // The normal of abc has a positive z component; lift the other vertices.
  const double e[3] = {m[0] + 1, m[1] + 1, m[2] + 4}, f[3] = {m[0] - 1, m[1] + 1, m[2] + 4};
  EXPECT_TRUE(trianglesIntersect(a, b, c, m, e, f));
  double up[3] = {m[0], m[1], std::nextafter(m[2], 10.0)};
  double en[3], fn[3];
  for (int k = 0; k < 3; ++k) {
    en[k] = e[k];
    fn[k] = f[k];
  }
  en[2] = fn[2] = up[2] + 4;
  EXPECT_FALSE(trianglesIntersect(a, b, c, up, en, fn));
}

TEST(FacesIntersect, SharedEdgeOnlyWhenFolded) {
  const double xyz[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0.2, 0.3, 0, 0, -1, 0, 0.5, 0.5, 1};
  const uint32_t base[3] = {0, 1, 2};
  const uint32_t folded[3] = {1, 0, 3};    // apex on the same side of edge 01, coplanar
  const uint32_t opposite[3] = {1, 0, 4};  // coplanar, other side: a flat pair
  const uint32_t bent[3] = {1, 0, 5};      // not coplanar
  EXPECT_TRUE(facesIntersect(xyz, base, folded));
  EXPECT_FALSE(facesIntersect(xyz, base, opposite));
  EXPECT_FALSE(facesIntersect(xyz, base, bent));
  EXPECT_TRUE(facesIntersect(xyz, base, base));  // a duplicate face
}

TEST(FacesIntersect, SharedVertexOnlyWhenOverlappingBeyondIt) {
  // Face 0 1 2 in z = 0; faces sharing vertex 0.
  const double xyz[] = {0,  0,   0,  2,   0,  0, 0, 2, 0,  // 0 1 2
                        1,  1,   -1, 1,   1,  1,           // 3 4: a face 0 3 4 piercing 012
                        -1, 0,   0,  0,   -1, 0,           // 5 6: coplanar, outside the sector
                        1,  0.5, 0,  0.5, 1,  0,           // 7 8: coplanar, inside the sector
                        -1, -1,  1,  -1,  1,  1};          // 9 10: above the plane
  const uint32_t base[3] = {0, 1, 2};
  const uint32_t pierce[3] = {0, 3, 4}, outside[3] = {0, 6, 5}, inside[3] = {0, 7, 8},
                 above[3] = {0, 9, 10};
  EXPECT_TRUE(facesIntersect(xyz, base, pierce));
  EXPECT_FALSE(facesIntersect(xyz, base, outside));
  EXPECT_TRUE(facesIntersect(xyz, base, inside));
  EXPECT_FALSE(facesIntersect(xyz, base, above));
}

TEST(CountSelfIntersections, ClosedMeshesHaveNone) {
  for (const Mesh& m : {makeIcosphere(3), makeTorus(), makeCube(6), makeSaddle(12)})
    EXPECT_EQ(countSelfIntersections(m.xyz.data(), m.numVertices(), m.tri.data(), m.numTriangles()),
              0u);
}

TEST(CountSelfIntersections, OverlappingCopyAndDuplicateFace) {
  Mesh a = makeIcosphere(2);
  Mesh two = a;
  const uint32_t offset = uint32_t(a.numVertices());
  for (size_t v = 0; v < a.numVertices(); ++v) {
    two.xyz.push_back(a.xyz[3 * v] + 0.5);  // overlaps the first sphere
    two.xyz.push_back(a.xyz[3 * v + 1]);
    two.xyz.push_back(a.xyz[3 * v + 2]);
  }
  for (uint32_t i : a.tri) two.tri.push_back(i + offset);
  std::vector<uint32_t> pairs;
  const size_t n = countSelfIntersections(two.xyz.data(), two.numVertices(), two.tri.data(),
                                          two.numTriangles(), &pairs);
  EXPECT_GT(n, 0u);
  ASSERT_EQ(pairs.size(), 2 * n);
  for (size_t i = 0; i < n; ++i) {
    // Every pair is one face of each sphere.
    EXPECT_LT(pairs[2 * i], a.numTriangles());
    EXPECT_GE(pairs[2 * i + 1], a.numTriangles());
  }
  Mesh dup = a;
  dup.tri.insert(dup.tri.end(), {a.tri[0], a.tri[1], a.tri[2]});
  EXPECT_EQ(
      countSelfIntersections(dup.xyz.data(), dup.numVertices(), dup.tri.data(), dup.numTriangles()),
      1u);
}

// The grid must not lose a pair: compare with all pairs on a random soup
// with shared vertices, large and tiny faces.
TEST(CountSelfIntersections, MatchesBruteForce) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  Mesh m;
  for (int i = 0; i < 150; ++i)
    for (int k = 0; k < 3; ++k) m.xyz.push_back(u(rng));
  for (int f = 0; f < 120; ++f) {
    uint32_t a = rng() % 150, b = rng() % 150, c = rng() % 150;
    if (a == b || b == c || a == c) continue;
    m.tri.insert(m.tri.end(), {a, b, c});
  }
  size_t brute = 0;
  for (size_t i = 0; i < m.numTriangles(); ++i)
    for (size_t j = i + 1; j < m.numTriangles(); ++j)
      brute += facesIntersect(m.xyz.data(), &m.tri[3 * i], &m.tri[3 * j]);
  EXPECT_GT(brute, 0u);
  EXPECT_EQ(countSelfIntersections(m.xyz.data(), m.numVertices(), m.tri.data(), m.numTriangles()),
            brute);
}

TEST(FaceGrid, InsertAndRemoveRestoreQueries) {
  Mesh m = makeIcosphere(2);
  FaceGrid grid;
  grid.build(m.xyz.data(), m.tri.data(), m.numTriangles());
  auto countNear = [&](const Box3& box) {
    size_t n = 0;
    grid.query(box,
               [&](uint32_t f) { n += boxesOverlap(box, faceBox(m.xyz.data(), &m.tri[3 * f])); });
    return n;
  };
  const Box3 box = faceBox(m.xyz.data(), &m.tri[0]);
  const size_t before = countNear(box);
  size_t brute = 0;
  for (size_t f = 0; f < m.numTriangles(); ++f)
    brute += boxesOverlap(box, faceBox(m.xyz.data(), &m.tri[3 * f]));
  EXPECT_EQ(before, brute);
  m.tri.insert(m.tri.end(), {m.tri[0], m.tri[1], m.tri[2]});
  grid.insert(m.xyz.data(), m.tri.data(), uint32_t(m.numTriangles() - 1));
  EXPECT_EQ(countNear(box), before + 1);
  grid.removeLast(m.xyz.data(), m.tri.data(), uint32_t(m.numTriangles() - 1));
  EXPECT_EQ(countNear(box), before);
}

// A query box much larger than the cells (a coarse grid, or the "visit every
// bucket" path) must find exactly the faces a brute-force scan finds.
TEST(FaceGrid, LargeQueriesMatchBruteForce) {
  Mesh m = makeTorus(64, 32);
  for (double cell : {0.0, 0.5, 0.01}) {
    FaceGrid grid;
    grid.build(m.xyz.data(), m.tri.data(), m.numTriangles(), cell);
    for (double half : {0.05, 0.4, 3.0}) {
      Box3 box;
      for (int k = 0; k < 3; ++k) box.lo[k] = 0.3 - half, box.hi[k] = 0.3 + half;
      size_t found = 0, brute = 0;
      grid.query(box, [&](uint32_t f) {
        found += boxesOverlap(box, faceBox(m.xyz.data(), &m.tri[3 * size_t(f)]));
      });
      for (size_t f = 0; f < m.numTriangles(); ++f)
        brute += boxesOverlap(box, faceBox(m.xyz.data(), &m.tri[3 * f]));
      EXPECT_EQ(found, brute) << "cell " << cell << " half " << half;
    }
  }
}
