// Holes in densely sampled surfaces (issue 4, "Boundary filtering and
// undersampling"): a patch cut out of a well-sampled surface, narrower than
// the local feature size, must come out as a boundary loop for fillHoles,
// not spanned by triangles many times the sampling spacing. The failure this
// guards against: the browser bench's torus (bench/web-bench-data.mjs) came
// out closed, its three removed patches spanned by triangles up to 50
// spacings long, because the ratio test of the boundary filtering passes the
// rim samples of such holes (docs/reconstruction.md, Boundary filtering).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "crustfill/crustfill.h"

namespace crustfill {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct HoleTorus {
  std::vector<double> xyz;
  double spacing = 0;  // largest grid step on the surface (outer equator, along the ring)
};

// Torus (R, r) sampled on a jittered nu x nv grid of its parameter domain
// (each sample at a random place in the middle half of its cell), without
// the samples within `holeRadius` (on the surface, approximately) of the
// first k of three hole centres, as in bench/web-bench-data.mjs.
HoleTorus holeTorus(int nu, int nv, int k, double holeRadius, uint32_t seed = 1) {
  const double R = 1, r = 0.4;
  const double centres[3][2] = {{0.5, 0.25}, {2.5, 1.5}, {4.5, 3.5}};  // (u, v)
  uint32_t s = seed;
  auto rnd = [&s] {
    s = s * 1664525u + 1013904223u;
    return s / 4294967296.0;
  };
  HoleTorus t;
  t.spacing = std::max(2 * kPi * (R + r) / nu, 2 * kPi * r / nv);
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = (i + 0.25 + 0.5 * rnd()) / nu * 2 * kPi;
      const double v = (j + 0.25 + 0.5 * rnd()) / nv * 2 * kPi;
      const double c = R + r * std::cos(v);
      bool inHole = false;
      for (int h = 0; h < k; ++h)
        inHole = inHole || std::hypot((u - centres[h][0]) * c, (v - centres[h][1]) * r) < holeRadius;
      if (inHole) continue;
      t.xyz.insert(t.xyz.end(), {c * std::cos(u), c * std::sin(u), r * std::sin(v)});
    }
  return t;
}

SurfaceReport inspect(const Mesh& m) {
  SurfaceReport rep;
  const Result res = inspectSurface(m.xyz.data(), m.numVertices(), m.tri.data(), m.numTriangles(), rep);
  EXPECT_TRUE(res.ok()) << res.message;
  return rep;
}

double longestEdge(const Mesh& m) {
  double longest = 0;
  for (size_t f = 0; f < m.numTriangles(); ++f)
    for (int e = 0; e < 3; ++e) {
      const double* a = &m.xyz[3 * size_t(m.tri[3 * f + e])];
      const double* b = &m.xyz[3 * size_t(m.tri[3 * f + (e + 1) % 3])];
      longest = std::max(longest, std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]));
    }
  return longest;
}

ReconstructResult reconstructed(const HoleTorus& t, const ReconstructOptions& options) {
  ReconstructResult out;
  const Result res = reconstruct(t.xyz.data(), t.xyz.size() / 3, options, out);
  EXPECT_TRUE(res.ok()) << res.message;
  return out;
}

// Holes 0.8 across (about 22 grid steps; the tube's radius is 0.4).
constexpr int kNu = 240, kNv = 80;
constexpr double kHoleRadius = 0.4;

TEST(ReconHoles, DenseTorusPatchesBecomeHoles) {
  for (int k = 1; k <= 3; ++k) {
    SCOPED_TRACE(k);
    const HoleTorus t = holeTorus(kNu, kNv, k, kHoleRadius);
    const ReconstructResult out = reconstructed(t, ReconstructOptions());
    const SurfaceReport rep = inspect(out.mesh);
    EXPECT_TRUE(rep.manifold);
    EXPECT_TRUE(rep.oriented);
    EXPECT_EQ(rep.components, 1u);
    EXPECT_EQ(rep.boundaryLoopSizes.size(), size_t(k));
    EXPECT_EQ(rep.genus, 1);
    // Nothing spans a hole: no edge above a few grid steps (a hole is 18).
    EXPECT_LE(longestEdge(out.mesh), 5 * t.spacing);

    // The loops are holes for the paper's ear cutting: filled, the torus is
    // closed with genus 1 again.
    FillOptions fill;
    fill.maxHoleEdges = 1000;
    FillResult filled;
    const Result res = fillHoles(out.mesh.xyz.data(), out.mesh.numVertices(), out.mesh.tri.data(),
                                 out.mesh.numTriangles(), fill, filled);
    ASSERT_TRUE(res.ok()) << res.message;
    EXPECT_EQ(filled.filled, size_t(k));
    const SurfaceReport closed = inspect(filled.mesh);
    EXPECT_TRUE(closed.closed);
    EXPECT_TRUE(closed.oriented);
    EXPECT_EQ(closed.genus, 1);
  }
}

TEST(ReconHoles, WithoutUndersamplingTestTheHolesAreSpanned) {
  // What the option changes: with it off, the ratio test alone lets the
  // candidates across the holes through (the failure above).
  const HoleTorus t = holeTorus(kNu, kNv, 3, kHoleRadius);
  ReconstructOptions options;
  options.undersampledEdgeFactor = 0;
  const ReconstructResult out = reconstructed(t, options);
  const SurfaceReport rep = inspect(out.mesh);
  EXPECT_TRUE(rep.manifold);
  EXPECT_LT(rep.boundaryLoopSizes.size(), 3u);
  EXPECT_GT(longestEdge(out.mesh), 5 * t.spacing);
}

TEST(ReconHoles, UnholedTorusStaysClosed) {
  const HoleTorus t = holeTorus(kNu, kNv, 0, kHoleRadius);
  const ReconstructResult out = reconstructed(t, ReconstructOptions());
  const SurfaceReport rep = inspect(out.mesh);
  EXPECT_TRUE(rep.closed);
  EXPECT_EQ(rep.genus, 1);
  EXPECT_EQ(out.mesh.numTriangles(), 2 * out.mesh.numVertices());
}

TEST(ReconHoles, UndersampledEdgeFactorIsValidated) {
  const HoleTorus t = holeTorus(40, 16, 0, kHoleRadius);
  for (double bad : {-1.0, 0.5, std::nan(""), HUGE_VAL}) {
    ReconstructOptions options;
    options.undersampledEdgeFactor = bad;
    ReconstructResult out;
    const Result res = reconstruct(t.xyz.data(), t.xyz.size() / 3, options, out);
    EXPECT_EQ(res.status, Status::InvalidArgument) << bad;
  }
}

}  // namespace
}  // namespace crustfill
