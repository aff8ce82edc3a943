// inspectSurface / validateSurface on generated meshes. Every expected value
// follows from how the mesh is built (vertex, edge and face counts of the
// construction, Euler's formula), never from a previous run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "crustfill/crustfill.h"
#include "test_meshes.h"

using namespace crustfill;
using namespace crustfill::testing;

namespace {

SurfaceReport inspect(const Mesh& m) {
  SurfaceReport r;
  Result res = inspectSurface(m.xyz.data(), m.numVertices(), m.tri.data(), m.numTriangles(), r);
  EXPECT_TRUE(res.ok()) << res.message;
  return r;
}

Result validate(const Mesh& m, const SurfaceRequirements& req) {
  return validateSurface(m.xyz.data(), m.numVertices(), m.tri.data(), m.numTriangles(), req);
}

bool shareVertex(const Mesh& m, size_t f, size_t g) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (m.tri[3 * f + i] == m.tri[3 * g + j]) return true;
  return false;
}

// A face of m that shares no vertex with face f nor with any face in `avoid`.
size_t farFace(const Mesh& m, size_t f) {
  for (size_t g = m.numTriangles(); g-- > 0;)
    if (!shareVertex(m, f, g)) return g;
  return f;
}

// Closed cone: apex, a ring of n vertices at height h (radius 1), and the
// centre of its base; n side faces and n base faces, outward normals.
// V = n + 2, E = 3n, F = 2n. `apex` is an existing vertex id or appended.
void appendCone(Mesh& m, int n, double h, uint32_t apex) {
  const uint32_t ring = uint32_t(m.numVertices());
  for (int i = 0; i < n; ++i) {
    const double a = 2 * kPi * i / n;
    m.xyz.insert(m.xyz.end(), {std::cos(a), std::sin(a), h});
  }
  const uint32_t centre = uint32_t(m.numVertices());
  m.xyz.insert(m.xyz.end(), {0, 0, h});
  for (int i = 0; i < n; ++i) {
    const uint32_t r0 = ring + uint32_t(i), r1 = ring + uint32_t((i + 1) % n);
    // Seen from outside with the opening upwards (h > 0), the side runs
    // apex, r1, r0 and the base centre, r0, r1; a downward cone is the mirror
    // image, so both orders flip.
    if (h > 0) {
      m.tri.insert(m.tri.end(), {apex, r1, r0, centre, r0, r1});
    } else {
      m.tri.insert(m.tri.end(), {apex, r0, r1, centre, r1, r0});
    }
  }
}

}  // namespace

TEST(Inspect, ClosedIcosphere) {
  // Level 2: V = 10*16 + 2 = 162, F = 20*16 = 320, E = 3F/2 = 480.
  SurfaceReport r = inspect(makeIcosphere(2));
  EXPECT_EQ(r.vertices, 162u);
  EXPECT_EQ(r.usedVertices, 162u);
  EXPECT_EQ(r.faces, 320u);
  EXPECT_EQ(r.edges, 480u);
  EXPECT_EQ(r.components, 1u);
  EXPECT_TRUE(r.boundaryLoopSizes.empty());
  EXPECT_EQ(r.boundaryEdges, 0u);
  EXPECT_EQ(r.nonManifoldEdges, 0u);
  EXPECT_EQ(r.nonManifoldVertices, 0u);
  EXPECT_EQ(r.degenerateFaces, 0u);
  EXPECT_EQ(r.duplicateFaces, 0u);
  EXPECT_TRUE(r.edgeManifold);
  EXPECT_TRUE(r.manifold);
  EXPECT_TRUE(r.oriented);
  EXPECT_TRUE(r.closed);
  EXPECT_EQ(r.eulerCharacteristic, 2);
  EXPECT_EQ(r.genus, 0);
  SurfaceRequirements closed;
  closed.closed = true;
  EXPECT_TRUE(validate(makeIcosphere(2), closed).ok());
}

TEST(Inspect, TorusHasGenusOne) {
  // 48 x 24 grid on both seams: V = 1152, F = 2V, E = 3V.
  SurfaceReport r = inspect(makeTorus(48, 24));
  EXPECT_EQ(r.vertices, 1152u);
  EXPECT_EQ(r.faces, 2304u);
  EXPECT_EQ(r.edges, 3456u);
  EXPECT_EQ(r.components, 1u);
  EXPECT_TRUE(r.closed);
  EXPECT_TRUE(r.oriented);
  EXPECT_EQ(r.eulerCharacteristic, 0);
  EXPECT_EQ(r.genus, 1);
}

TEST(Inspect, TwoHolesInASphere) {
  // Removing two faces that share no vertex leaves every edge (the
  // neighbours still use them) and opens two triangular loops.
  const Mesh sphere = makeIcosphere(2);
  const size_t a = 0, b = farFace(sphere, a);
  ASSERT_NE(a, b);
  Mesh m = removeFaces(sphere, [&](size_t f) { return f == a || f == b; });
  SurfaceReport r = inspect(m);
  EXPECT_EQ(r.faces, 318u);
  EXPECT_EQ(r.edges, 480u);
  EXPECT_EQ(r.boundaryEdges, 6u);
  EXPECT_EQ(r.boundaryLoopSizes, (std::vector<uint32_t>{3, 3}));
  EXPECT_TRUE(r.manifold);
  EXPECT_TRUE(r.oriented);
  EXPECT_FALSE(r.closed);
  EXPECT_EQ(r.eulerCharacteristic, 162 - 480 + 318);  // 0 = 2c - 2g - b with b = 2
  EXPECT_EQ(r.genus, 0);
  SurfaceRequirements closed;
  closed.closed = true;
  Result v = validate(m, closed);
  EXPECT_EQ(v.status, Status::InvalidMesh);
  EXPECT_NE(v.message.find("not closed (6 boundary edges in 2 loops)"), std::string::npos)
      << v.message;
  EXPECT_TRUE(validate(m, SurfaceRequirements()).ok());
}

TEST(Inspect, OpenSaddleHasOneLoop) {
  // n x n grid: V = (n+1)^2, F = 2n^2, one loop of 4n edges, a disk.
  const int n = 24;
  SurfaceReport r = inspect(makeSaddle(n));
  EXPECT_EQ(r.vertices, size_t((n + 1) * (n + 1)));
  EXPECT_EQ(r.faces, size_t(2 * n * n));
  EXPECT_EQ(r.boundaryLoopSizes, (std::vector<uint32_t>{4 * n}));
  EXPECT_EQ(r.eulerCharacteristic, 1);
  EXPECT_EQ(r.genus, 0);
  EXPECT_TRUE(r.manifold);
  EXPECT_FALSE(r.closed);
}

TEST(Inspect, NonManifoldEdge) {
  // A fin: one extra triangle on an edge (u, v) of a closed sphere, with a new
  // vertex p. The edge gets three faces; the fin adds edges (v,p) and (p,u),
  // both on the boundary.
  Mesh m = makeIcosphere(1);  // V 42, E 120, F 80
  const uint32_t u = m.tri[0], v = m.tri[1];
  const uint32_t p = uint32_t(m.numVertices());
  m.xyz.insert(m.xyz.end(), {5, 5, 5});
  m.tri.insert(m.tri.end(), {u, v, p});
  SurfaceReport r = inspect(m);
  EXPECT_EQ(r.nonManifoldEdges, 1u);
  EXPECT_FALSE(r.edgeManifold);
  EXPECT_FALSE(r.manifold);
  EXPECT_FALSE(r.oriented);
  EXPECT_FALSE(r.closed);
  EXPECT_EQ(r.edges, 122u);
  EXPECT_EQ(r.boundaryEdges, 2u);
  EXPECT_EQ(r.components, 1u);
  EXPECT_EQ(r.nonManifoldVertices, 0u);  // the faces at u (and v) still form one fan
  EXPECT_EQ(r.eulerCharacteristic, 43 - 122 + 81);
  EXPECT_EQ(r.genus, -1);
  Result res = validate(m, SurfaceRequirements());
  EXPECT_NE(res.message.find("not manifold (1 non-manifold edges, 0 non-manifold vertices)"),
            std::string::npos)
      << res.message;
}

TEST(Inspect, NonManifoldVertexTwoConesTouchingAtTheTip) {
  // Two closed cones sharing only their apex: each is a sphere (V 8, E 18,
  // F 12 for n = 6); together V = 15, E = 36, F = 24, two components, and
  // the apex has two fans.
  Mesh m;
  m.xyz = {0, 0, 0};  // the shared apex
  appendCone(m, 6, 1.0, 0);
  appendCone(m, 6, -1.0, 0);
  SurfaceReport r = inspect(m);
  EXPECT_EQ(r.vertices, 15u);
  EXPECT_EQ(r.faces, 24u);
  EXPECT_EQ(r.edges, 36u);
  EXPECT_EQ(r.components, 2u);
  EXPECT_EQ(r.nonManifoldVertices, 1u);
  EXPECT_EQ(r.nonManifoldEdges, 0u);
  EXPECT_TRUE(r.edgeManifold);
  EXPECT_FALSE(r.manifold);
  EXPECT_TRUE(r.oriented);
  EXPECT_FALSE(r.closed);
  EXPECT_EQ(r.boundaryEdges, 0u);
  EXPECT_EQ(r.eulerCharacteristic, 3);
  EXPECT_EQ(r.genus, -1);
  // One cone alone is a closed sphere: the construction's orientation holds.
  Mesh one;
  one.xyz = {0, 0, 0};
  appendCone(one, 6, -1.0, 0);
  SurfaceReport c = inspect(one);
  EXPECT_TRUE(c.closed);
  EXPECT_TRUE(c.oriented);
  EXPECT_EQ(c.genus, 0);
}

TEST(Inspect, BowtieHasAPinchedBoundaryVertex) {
  // Two triangles meeting in vertex 0 only.
  Mesh m;
  m.xyz = {0, 0, 0, 1, 0, 0, 1, 1, 0, -1, 0, 0, -1, -1, 0};
  m.tri = {0, 1, 2, 0, 3, 4};
  SurfaceReport r = inspect(m);
  EXPECT_EQ(r.nonManifoldVertices, 1u);
  EXPECT_EQ(r.components, 2u);
  EXPECT_EQ(r.edges, 6u);
  EXPECT_EQ(r.boundaryEdges, 6u);
  EXPECT_EQ(r.boundaryLoopSizes, (std::vector<uint32_t>{3, 3}));
  EXPECT_FALSE(r.manifold);
}

TEST(Inspect, FlippedFace) {
  Mesh m = makeIcosphere(2);
  std::swap(m.tri[1], m.tri[2]);
  SurfaceReport r = inspect(m);
  EXPECT_FALSE(r.oriented);
  EXPECT_TRUE(r.manifold);
  EXPECT_TRUE(r.closed);
  EXPECT_EQ(r.edges, 480u);
  EXPECT_EQ(r.eulerCharacteristic, 2);
  EXPECT_EQ(r.genus, -1);
  Result v = validate(m, SurfaceRequirements());
  EXPECT_EQ(v.status, Status::InvalidMesh);
  EXPECT_NE(v.message.find("not consistently oriented"), std::string::npos) << v.message;
}

TEST(Inspect, DuplicateAndDegenerateFaces) {
  Mesh m = makeIcosphere(1);
  const size_t a = 0, b = farFace(m, a);
  ASSERT_NE(a, b);
  const uint32_t* fa = &m.tri[3 * a];
  const uint32_t* fb = &m.tri[3 * b];
  const std::vector<uint32_t> extra = {fa[0], fa[1], fa[2],   // same face again
                                       fb[0], fb[2], fb[1],   // reversed copy
                                       fa[0], fa[0], fb[1]};  // repeated index
  m.tri.insert(m.tri.end(), extra.begin(), extra.end());
  SurfaceReport r = inspect(m);
  EXPECT_EQ(r.faces, 83u);
  EXPECT_EQ(r.duplicateFaces, 2u);
  EXPECT_EQ(r.degenerateFaces, 1u);
  // Each copy puts a third face on its three edges; faces a and b share none.
  EXPECT_EQ(r.nonManifoldEdges, 6u);
  EXPECT_EQ(r.edges, 120u);  // the degenerate face takes no part in topology
  EXPECT_FALSE(r.manifold);
  EXPECT_FALSE(r.oriented);
  Result v = validate(m, SurfaceRequirements());
  EXPECT_NE(v.message.find("1 degenerate faces"), std::string::npos) << v.message;
  EXPECT_NE(v.message.find("2 duplicate faces"), std::string::npos) << v.message;
}

TEST(Inspect, TwoSpheresAndUnusedVertices) {
  Mesh m = makeIcosphere(1);
  Mesh s = makeIcosphere(1);
  const uint32_t offset = uint32_t(m.numVertices());
  for (size_t i = 0; i < s.xyz.size(); i += 3)
    m.xyz.insert(m.xyz.end(), {s.xyz[i] + 3, s.xyz[i + 1], s.xyz[i + 2]});
  for (uint32_t i : s.tri) m.tri.push_back(i + offset);
  m.xyz.insert(m.xyz.end(), {9, 9, 9});  // unused
  SurfaceReport r = inspect(m);
  EXPECT_EQ(r.vertices, 85u);
  EXPECT_EQ(r.usedVertices, 84u);
  EXPECT_EQ(r.components, 2u);
  EXPECT_EQ(r.eulerCharacteristic, 4);
  EXPECT_EQ(r.genus, 0);
  EXPECT_TRUE(r.closed);
}

TEST(Inspect, RejectsOutOfRangeIndices) {
  Mesh m = makeIcosphere(0);
  m.tri[5] = 12;
  SurfaceReport r;
  Result res = inspectSurface(m.xyz.data(), m.numVertices(), m.tri.data(), m.numTriangles(), r);
  EXPECT_EQ(res.status, Status::InvalidArgument);
  EXPECT_NE(res.message.find("triangle 1 uses vertex 12"), std::string::npos) << res.message;
  EXPECT_EQ(inspectSurface(nullptr, 0, nullptr, 0, r).status, Status::Ok);
  EXPECT_EQ(r.faces, 0u);
  EXPECT_FALSE(r.closed);
}

TEST(Inspect, ZeroAreaFacesAreDegenerateExactly) {
  // (0,0,0), (1,2,3), (2,4,6) are collinear exactly; moving the last point by
  // one ulp in z gives a sliver of positive area, which is not degenerate.
  Mesh m;
  m.xyz = {0, 0, 0, 1, 2, 3, 2, 4, 6, 2, 4, std::nextafter(6.0, 7.0), -3, -6, -9};
  m.tri = {0, 1, 2, 0, 1, 3, 0, 1, 4};
  SurfaceReport r = inspect(m);
  EXPECT_EQ(r.degenerateFaces, 2u);  // faces 0 and 2: (-3, -6, -9) is on the line too
  // Zero-area faces keep their place in the topology: three faces on edge (0,1).
  EXPECT_EQ(r.nonManifoldEdges, 1u);
  EXPECT_EQ(r.edges, 7u);
  Result v = validate(m, SurfaceRequirements());
  EXPECT_NE(v.message.find("2 degenerate faces"), std::string::npos) << v.message;
}

// partsEnclosePositiveVolume decides the page's culling: front faces only
// for a closed mesh whose parts all face outwards.
TEST(Inspect, PartsEnclosePositiveVolume) {
  auto encloses = [](const Mesh& m) {
    return partsEnclosePositiveVolume(m.xyz.data(), m.numVertices(), m.tri.data(),
                                      m.numTriangles());
  };
  auto flipped = [](Mesh m) {
    for (size_t f = 0; f < m.numTriangles(); ++f) std::swap(m.tri[3 * f + 1], m.tri[3 * f + 2]);
    return m;
  };
  auto shifted = [](const Mesh& a, const Mesh& b, double dx) {  // a and b, b moved by dx
    Mesh m = a;
    const uint32_t base = uint32_t(a.numVertices());
    for (size_t v = 0; v < b.numVertices(); ++v)
      m.xyz.insert(m.xyz.end(), {b.xyz[3 * v] + dx, b.xyz[3 * v + 1], b.xyz[3 * v + 2]});
    for (uint32_t i : b.tri) m.tri.push_back(base + i);
    return m;
  };
  const Mesh sphere = makeIcosphere(2), cube = makeCube(4), torus = makeTorus();
  EXPECT_TRUE(encloses(sphere));
  EXPECT_TRUE(encloses(cube));
  EXPECT_TRUE(encloses(torus));
  EXPECT_FALSE(encloses(flipped(sphere)));
  EXPECT_TRUE(encloses(shifted(sphere, cube, 5.0)));
  EXPECT_FALSE(encloses(shifted(sphere, flipped(cube), 5.0))) << "one part inside out";
  // A sphere in a larger one, both outwards: the inner one is a second part
  // with its own positive volume (no nesting is judged).
  Mesh big = makeIcosphere(2, 3.0);
  EXPECT_TRUE(encloses(shifted(big, sphere, 0.0)));
  Mesh extra = sphere;  // a vertex no face uses is no part
  extra.xyz.insert(extra.xyz.end(), {9.0, 9.0, 9.0});
  EXPECT_TRUE(encloses(extra));
  Mesh none;
  EXPECT_FALSE(encloses(none));
  Mesh flat;  // two triangles back to back: zero volume
  flat.xyz = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  flat.tri = {0, 1, 2, 0, 2, 1};
  EXPECT_FALSE(encloses(flat));
}

// vertexNormals: unit length, along the radius on a sphere, zero where no
// face is or where the faces cancel, and the same for a moved copy.
TEST(Inspect, VertexNormals) {
  auto normalsOf = [](const Mesh& m) {
    return vertexNormals(m.xyz.data(), m.numVertices(), m.tri.data(), m.numTriangles());
  };
  Mesh sphere = makeIcosphere(3);
  sphere.xyz.insert(sphere.xyz.end(), {5.0, 5.0, 5.0});  // in no face
  const std::vector<float> n = normalsOf(sphere);
  ASSERT_EQ(n.size(), 3 * sphere.numVertices());
  for (size_t v = 0; v + 1 < sphere.numVertices(); ++v) {
    const double x = n[3 * v], y = n[3 * v + 1], z = n[3 * v + 2];
    EXPECT_NEAR(std::sqrt(x * x + y * y + z * z), 1.0, 1e-6) << v;
    const double* p = &sphere.xyz[3 * v];
    const double r = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    EXPECT_GT((x * p[0] + y * p[1] + z * p[2]) / r, 0.999) << "outward along the radius, " << v;
  }
  const size_t last = sphere.numVertices() - 1;
  EXPECT_EQ(n[3 * last], 0.0f);
  EXPECT_EQ(n[3 * last + 1], 0.0f);
  EXPECT_EQ(n[3 * last + 2], 0.0f);
  // Inside a cube's face every face around a vertex is coplanar: the normal
  // is that face's axis, pointing out.
  const Mesh cube = makeCube(4);
  const std::vector<float> c = normalsOf(cube);
  size_t inside = 0;
  for (size_t v = 0; v < cube.numVertices(); ++v) {
    const double* p = &cube.xyz[3 * v];
    int onSide = -1, sides = 0;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(std::abs(p[k]) - 1.0) < 1e-12) onSide = k, ++sides;
    }
    if (sides != 1) continue;  // an edge or a corner of the cube
    ++inside;
    for (int k = 0; k < 3; ++k) EXPECT_EQ(c[3 * v + k], k == onSide ? float(p[k]) : 0.0f) << v;
  }
  EXPECT_EQ(inside, 6u * 9u);
  Mesh flat;  // two triangles back to back cancel
  flat.xyz = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  flat.tri = {0, 1, 2, 0, 2, 1};
  for (float x : normalsOf(flat)) EXPECT_EQ(x, 0.0f);
  EXPECT_TRUE(vertexNormals(nullptr, 0, nullptr, 0).empty());
}
