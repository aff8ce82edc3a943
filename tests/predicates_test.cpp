// Exact predicates against an independent exact evaluation (__int128 on
// integer-valued or dyadic inputs), with inputs where plain double arithmetic
// gets the sign wrong, ties, permutation antisymmetry and the perturbation.
#include "predicates.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <type_traits>
#include <vector>

using namespace crustfill;

namespace {

using I128 = __int128;

int sign128(I128 v) {
  return v > 0 ? 1 : (v < 0 ? -1 : 0);
}
int signD(double v) {
  return v > 0 ? 1 : (v < 0 ? -1 : 0);
}

// ((b-a) x (c-a)) . (d-a) on integer coordinates (|coord| < 2^40).
I128 orient3dInt(const double* a, const double* b, const double* c, const double* d) {
  I128 ba[3], ca[3], da[3];
  for (int k = 0; k < 3; ++k) {
    ba[k] = I128(int64_t(b[k]) - int64_t(a[k]));
    ca[k] = I128(int64_t(c[k]) - int64_t(a[k]));
    da[k] = I128(int64_t(d[k]) - int64_t(a[k]));
  }
  return (ba[1] * ca[2] - ba[2] * ca[1]) * da[0] + (ba[2] * ca[0] - ba[0] * ca[2]) * da[1] +
         (ba[0] * ca[1] - ba[1] * ca[0]) * da[2];
}

// det [[|q|^2, qx, qy, qz]] over q = p - e, p in (a, b, c, d): positive when e
// is inside the sphere of a positively oriented abcd. With T = __int128 on
// integer coordinates (|diff| < 2^22) it is exact; with T = double it is what
// a non-robust code computes.
template <typename T>
T insphereDet(const double* a, const double* b, const double* c, const double* d, const double* e) {
  const double* p[4] = {a, b, c, d};
  T m[4][4];
  for (int i = 0; i < 4; ++i) {
    T q[3];
    for (int k = 0; k < 3; ++k) {
      if constexpr (std::is_same_v<T, double>) {
        q[k] = p[i][k] - e[k];
      } else {
        q[k] = T(int64_t(p[i][k]) - int64_t(e[k]));
      }
    }
    m[i][0] = q[0] * q[0] + q[1] * q[1] + q[2] * q[2];
    m[i][1] = q[0];
    m[i][2] = q[1];
    m[i][3] = q[2];
  }
  auto det3 = [&](int r0, int r1, int r2) {
    return m[r0][1] * (m[r1][2] * m[r2][3] - m[r1][3] * m[r2][2]) -
           m[r0][2] * (m[r1][1] * m[r2][3] - m[r1][3] * m[r2][1]) +
           m[r0][3] * (m[r1][1] * m[r2][2] - m[r1][2] * m[r2][1]);
  };
  return m[0][0] * det3(1, 2, 3) - m[1][0] * det3(0, 2, 3) + m[2][0] * det3(0, 1, 3) -
         m[3][0] * det3(0, 1, 2);
}

I128 insphereInt(const double* a, const double* b, const double* c, const double* d,
                 const double* e) {
  return insphereDet<I128>(a, b, c, d, e);
}

double insphereNaive(const double* a, const double* b, const double* c, const double* d,
                     const double* e) {
  return insphereDet<double>(a, b, c, d, e);
}

using P3 = std::array<double, 3>;

}  // namespace

TEST(Predicates, BasicSigns) {
  double a[3] = {0, 0, 0}, b[3] = {1, 0, 0}, c[3] = {0, 1, 0}, d[3] = {0, 0, 1};
  double below[3] = {0.2, 0.2, -1};
  EXPECT_EQ(orient3d(a, b, c, d), 1);
  EXPECT_EQ(orient3d(a, b, c, below), -1);
  EXPECT_EQ(orient2d(a, b, c), 1);
  EXPECT_EQ(orient2d(a, c, b), -1);
  double inside[3] = {0.5, 0.5, 0.5}, outside[3] = {2, 2, 2}, on[3] = {1, 1, 1};
  EXPECT_EQ(insphere(a, b, c, d, inside), 1);
  EXPECT_EQ(insphere(a, b, c, d, outside), -1);
  EXPECT_EQ(insphere(a, b, c, d, on), 0);  // the unit cube's corners are cospherical
  EXPECT_EQ(insphere(b, a, c, d, inside), -1);
}

TEST(Predicates, Orient2dProjectedDropsOneAxis) {
  // The triangle (0,0,0), (0,1,0), (0,0,1) lies in the plane x = 0.
  double a[3] = {0, 0, 0}, b[3] = {0, 1, 0}, c[3] = {0, 0, 1};
  EXPECT_EQ(orient2dProjected(a, b, c, 0), 1);  // (y, z): CCW
  EXPECT_EQ(orient2dProjected(a, c, b, 0), -1);
  EXPECT_EQ(orient2dProjected(a, b, c, 1), 0);  // (z, x): collinear projection
  EXPECT_EQ(orient2dProjected(a, b, c, 2), 0);  // (x, y): collinear projection
  double d[3] = {1, 0, 0}, e[3] = {0, 1, 0}, f[3] = {0, 0, 0};
  EXPECT_EQ(orient2dProjected(f, d, e, 2), 1);  // xy plane
  EXPECT_EQ(orient2dProjected(e, f, d, 1), orient2d(std::array<double, 2>{e[2], e[0]}.data(),
                                                    std::array<double, 2>{f[2], f[0]}.data(),
                                                    std::array<double, 2>{d[2], d[0]}.data()));
}

// Shewchuk's classic grid: a = (0.5 + i ulp, 0.5 + j ulp), b = (12, 12),
// c = (24, 24). Naive double evaluation gives a wrong, noisy sign on many of
// these; the exact value comes from the integers 2^53 * coordinates.
TEST(Predicates, Orient2dNearDegenerateGridMatchesExact) {
  const double ulp = std::ldexp(1.0, -53);
  int naiveWrong = 0;
  for (int i = 0; i < 64; ++i) {
    for (int j = 0; j < 64; ++j) {
      double a[2] = {0.5 + i * ulp, 0.5 + j * ulp}, b[2] = {12, 12}, c[2] = {24, 24};
      I128 s = I128(1) << 53;
      I128 ax = I128(int64_t(std::ldexp(a[0], 53))), ay = I128(int64_t(std::ldexp(a[1], 53)));
      I128 bx = 12 * s, by = 12 * s, cx = 24 * s, cy = 24 * s;
      int exact = sign128((ax - cx) * (by - cy) - (ay - cy) * (bx - cx));
      ASSERT_EQ(orient2d(a, b, c), exact) << i << " " << j;
      double naive = (a[0] - c[0]) * (b[1] - c[1]) - (a[1] - c[1]) * (b[0] - c[0]);
      naiveWrong += signD(naive) != exact;
    }
  }
  EXPECT_GT(naiveWrong, 0) << "the grid should defeat plain double arithmetic";
}

// Points on, or one unit off, the plane through three large integer points
// (d = a + s (b - a) + t (c - a) with small integers s, t): products reach
// 2^78, so plain doubles round and report nonzero signs for exactly coplanar
// points, while the exact value comes from __int128.
// Collinear and nearly collinear points with exact differences (the
// integer path of orient2d): signs against a 128-bit evaluation.
TEST(Predicates, Orient2dCollinearGridPointsMatchExact) {
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int64_t> coord(-(int64_t(1) << 40), int64_t(1) << 40);
  for (int iter = 0; iter < 3000; ++iter) {
    int64_t x0 = coord(rng), y0 = coord(rng), dx = coord(rng) >> 20, dy = coord(rng) >> 20;
    int64_t k1 = coord(rng) >> 30, k2 = coord(rng) >> 30;
    int64_t wobble = iter % 3 - 1;  // -1, 0, +1: off the line, on it
    int64_t p[3][2] = {
        {x0, y0}, {x0 + k1 * dx, y0 + k1 * dy}, {x0 + k2 * dx, y0 + k2 * dy + wobble}};
    double scale = std::ldexp(1.0, -(iter % 50));
    double a[2] = {double(p[0][0]) * scale, double(p[0][1]) * scale};
    double b[2] = {double(p[1][0]) * scale, double(p[1][1]) * scale};
    double c[2] = {double(p[2][0]) * scale, double(p[2][1]) * scale};
    I128 det = I128(p[0][0] - p[2][0]) * (p[1][1] - p[2][1]) -
               I128(p[0][1] - p[2][1]) * (p[1][0] - p[2][0]);
    ASSERT_EQ(orient2d(a, b, c), sign128(det)) << "iteration " << iter;
  }
}

TEST(Predicates, Orient3dNearCoplanarMatchesExact) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int64_t> big(-(int64_t(1) << 25), int64_t(1) << 25);
  std::uniform_int_distribution<int> small(-3, 3);
  int naiveWrong = 0, zeros = 0;
  for (int iter = 0; iter < 20000; ++iter) {
    double a[3], b[3], c[3], d[3];
    for (int k = 0; k < 3; ++k) {
      a[k] = double(big(rng));
      b[k] = double(big(rng));
      c[k] = double(big(rng));
    }
    double s = small(rng), t = small(rng);
    for (int k = 0; k < 3; ++k) d[k] = a[k] + s * (b[k] - a[k]) + t * (c[k] - a[k]);
    if (iter % 2) d[iter % 3] += double(small(rng));
    int exact = sign128(orient3dInt(a, b, c, d));
    ASSERT_EQ(orient3d(a, b, c, d), exact) << iter;
    ASSERT_EQ(orient3d(d, a, b, c), -exact) << iter;
    zeros += exact == 0;
    naiveWrong += signD(orient3dFast(a, b, c, d)) != exact;
  }
  EXPECT_GT(naiveWrong, 100);
  EXPECT_GT(zeros, 1000);
}

// orient3d's static bound takes the largest |p_i - d| of each axis
// (predicates.cpp, max3; in wasm f64x2.pmax). Here a is large on one axis and
// b on another, c is on the plane through d, a and b up to the rounding of
// its coordinates, so the determinant is rounding noise of the size the
// bound covers, and on each axis the largest difference comes from a, b or c
// as s and t fall (and from each argument position, by the rotations): a
// bound from any smaller extent would decide the noise as a sign.
TEST(Predicates, Orient3dStaticBoundTakesTheLargestExtentOfEachAxis) {
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const uint64_t staticBefore = predicateCounters().orientStatic;
  int calls = 0;
  for (int iter = 0; iter < 20000; ++iter) {
    const int x = iter % 3, y = (iter + 1) % 3;  // a's and b's large axes
    double a[3], b[3], c[3], d[3];
    for (int k = 0; k < 3; ++k) {
      d[k] = unit(rng);
      a[k] = unit(rng) * (k == x ? 1e6 : 1.0);
      b[k] = unit(rng) * (k == y ? 1e6 : 1.0);
    }
    const double s = unit(rng), t = unit(rng);
    for (int k = 0; k < 3; ++k) c[k] = d[k] + s * (a[k] - d[k]) + t * (b[k] - d[k]);
    const double* q[3] = {a, b, c};
    for (int r = 0; r < 3; ++r) {
      const double *u = q[r], *v = q[(r + 1) % 3], *w = q[(r + 2) % 3];
      ASSERT_EQ(orient3d(u, v, w, d), orient3dExactExpansion(u, v, w, d)) << iter << " " << r;
      ++calls;
    }
  }
  // The noise is below the bound, so the static stage leaves nearly every
  // call to the later ones: it is the bound's size that these calls test.
  EXPECT_LT(predicateCounters().orientStatic - staticBefore, uint64_t(calls) / 100);
}

// insphere's per-call static bound is built from the largest |p_i - e| of
// each axis over all four points (predicates.cpp, insphereStaticBoundOf; in
// wasm the x and y extents in f64x2 lanes). Each (point, axis) pair holds the
// largest difference in turn, so a dropped point, lane or axis, or a minimum
// for a maximum, changes the bound. The expected value is insphereBoxBound of
// the box [0, m]: the same expression of the extents (m_k - 0 is exact).
TEST(Predicates, InsphereStaticBoundTakesTheLargestExtentOfEachAxisBitForBit) {
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int iter = 0; iter < 24000; ++iter) {
    const int big = iter % 12;  // point big / 3 is far on axis big % 3
    double p[5][3];
    for (int i = 0; i < 5; ++i) {
      for (int k = 0; k < 3; ++k) {
        p[i][k] = unit(rng) * (i < 4 && i * 3 + k == big ? 1e3 : 1.0) + (iter & 1 ? 7.0 : 0.0);
      }
    }
    const double lo[3] = {0.0, 0.0, 0.0};
    double m[3] = {0.0, 0.0, 0.0};
    for (int i = 0; i < 4; ++i) {
      for (int k = 0; k < 3; ++k) m[k] = std::max(m[k], std::fabs(p[i][k] - p[4][k]));
    }
    const double expected = insphereBoxBound(lo, m);
    const double got = insphereStaticBound(p[0], p[1], p[2], p[3], p[4]);
    uint64_t expectedBits, gotBits;
    std::memcpy(&expectedBits, &expected, sizeof expected);
    std::memcpy(&gotBits, &got, sizeof got);
    ASSERT_EQ(gotBits, expectedBits) << iter << " " << got << " " << expected;
  }
}

// Flat, nearly cocircular slivers: four integer points on a circle of radius
// 5k in the plane z = 0 (Pythagorean triples), one lifted by 1, and a fifth
// point on or next to the circle.
TEST(Predicates, InsphereNearCosphericalSliversMatchExact) {
  std::mt19937_64 rng(11);
  const int kCircle[12][2] = {{5, 0},  {4, 3},   {3, 4},   {0, 5},  {-3, 4}, {-4, 3},
                              {-5, 0}, {-4, -3}, {-3, -4}, {0, -5}, {3, -4}, {4, -3}};
  std::uniform_int_distribution<int> pick(0, 11), off(-1, 1);
  std::uniform_int_distribution<int64_t> scale(1000, 30000), shift(-100000, 100000);
  int naiveWrong = 0, zeros = 0;
  for (int iter = 0; iter < 20000; ++iter) {
    int64_t k = scale(rng);
    double o[3] = {double(shift(rng)), double(shift(rng)), double(shift(rng))};
    double p[5][3];
    for (int i = 0; i < 5; ++i) {
      int w = pick(rng);
      p[i][0] = o[0] + double(kCircle[w][0] * k) + (i == 4 ? off(rng) : 0);
      p[i][1] = o[1] + double(kCircle[w][1] * k);
      p[i][2] = o[2] + (i == 3 ? off(rng) : 0) + (i == 4 ? off(rng) : 0);
    }
    int exact = sign128(insphereInt(p[0], p[1], p[2], p[3], p[4]));
    ASSERT_EQ(insphere(p[0], p[1], p[2], p[3], p[4]), exact) << iter;
    zeros += exact == 0;
    naiveWrong += signD(insphereNaive(p[0], p[1], p[2], p[3], p[4])) != exact;
  }
  EXPECT_GT(naiveWrong, 0);
  EXPECT_GT(zeros, 0);
}

TEST(Predicates, RandomIntegerInputsMatchExact) {
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int64_t> coord(-(1 << 19), 1 << 19);
  for (int iter = 0; iter < 20000; ++iter) {
    double p[5][3];
    for (auto& q : p)
      for (double& v : q) v = double(coord(rng) >> (iter % 17));  // small ranges force ties
    ASSERT_EQ(orient3d(p[0], p[1], p[2], p[3]), sign128(orient3dInt(p[0], p[1], p[2], p[3])));
    ASSERT_EQ(insphere(p[0], p[1], p[2], p[3], p[4]),
              sign128(insphereInt(p[0], p[1], p[2], p[3], p[4])));
  }
}

// Both exact evaluations behind insphere, each against __int128; dyadic
// scalings (exact) must not change the sign, and wide binade spans must fall
// back from the integer path to the expansions.
TEST(Predicates, BothExactInsphereEvaluationsMatchExact) {
  std::mt19937_64 rng(4);
  std::uniform_int_distribution<int64_t> coord(-(1 << 19), 1 << 19);
  int integerUsed = 0;
  for (int iter = 0; iter < 5000; ++iter) {
    double p[5][3];
    for (auto& q : p)
      for (double& v : q) v = double(coord(rng) >> (iter % 13));
    int exact = sign128(insphereInt(p[0], p[1], p[2], p[3], p[4]));
    ASSERT_EQ(insphereExactExpansion(p[0], p[1], p[2], p[3], p[4]), exact);
    int viaInteger = insphereExactInteger(p[0], p[1], p[2], p[3], p[4]);
    if (viaInteger != 2) {
      ++integerUsed;
      ASSERT_EQ(viaInteger, exact);
    }
    ASSERT_EQ(insphereExactWideInteger(p[0], p[1], p[2], p[3], p[4]), exact);
    double s[5][3];
    for (int i = 0; i < 5; ++i)
      for (int k = 0; k < 3; ++k) s[i][k] = std::ldexp(p[i][k], -70);
    ASSERT_EQ(insphere(s[0], s[1], s[2], s[3], s[4]), exact);
    ASSERT_EQ(insphereExactExpansion(s[0], s[1], s[2], s[3], s[4]), exact);
    ASSERT_EQ(insphereExactWideInteger(s[0], s[1], s[2], s[3], s[4]), exact);
    // Offsets by 1 + 2^-30 make most differences inexact for the 384-bit
    // path; all three exact evaluations must still agree.
    double t[5][3];
    for (int i = 0; i < 5; ++i)
      for (int k = 0; k < 3; ++k) t[i][k] = s[i][k] + (1.0 + std::ldexp(1.0, -30));
    int expansion = insphereExactExpansion(t[0], t[1], t[2], t[3], t[4]);
    int wide = insphereExactWideInteger(t[0], t[1], t[2], t[3], t[4]);
    if (wide != 2) ASSERT_EQ(wide, expansion);
    int small = insphereExactInteger(t[0], t[1], t[2], t[3], t[4]);
    if (small != 2) ASSERT_EQ(small, expansion);
    ASSERT_EQ(insphere(t[0], t[1], t[2], t[3], t[4]), expansion);
  }
  EXPECT_GT(integerUsed, 1000);
  double a[3] = {1, 0, 0}, b[3] = {0, 1, 0}, c[3] = {0, 0, 1}, d[3] = {-1, 0, 0};
  // 40 binades below the rest: the differences (1 - 2^-40, ...) are exact
  // and span 41 bits, within the 384-bit path since the fix of its fit test
  // (it used to decline whenever the odd mantissas' exponents spanned more
  // than 9 binades, sending most sphere samples to the 768-bit path).
  double tiny[3] = {std::ldexp(1.0, -40), 0, 0};
  EXPECT_EQ(insphereExactInteger(a, b, c, d, tiny), insphere(a, b, c, d, tiny));
  EXPECT_EQ(insphereExactInteger(a, b, c, d, tiny), insphereExactExpansion(a, b, c, d, tiny));
  // 66 binades: the differences no longer fit 62-bit integers.
  double far[3] = {std::ldexp(1.0, -66), 0, 0};
  EXPECT_EQ(insphereExactInteger(a, b, c, d, far), 2);
  EXPECT_EQ(insphereExactWideInteger(a, b, c, d, far), insphereExactExpansion(a, b, c, d, far));
  EXPECT_EQ(insphereExactWideInteger(a, b, c, d, tiny), insphere(a, b, c, d, tiny));
  EXPECT_EQ(insphereExactExpansion(a, b, c, d, tiny), insphere(a, b, c, d, tiny));
  double tinier[3] = {std::ldexp(1.0, -80), 0, 0};  // beyond the 768-bit path
  EXPECT_EQ(insphereExactWideInteger(a, b, c, d, tinier), 2);
  EXPECT_EQ(insphereExactExpansion(a, b, c, d, tinier), insphere(a, b, c, d, tinier));
}

// Five nearby samples of the unit sphere are cospherical up to rounding: the
// filters cannot decide and the exact stage runs for most Delaunay tests on
// surface samples. The 384-bit integer path must take nearly all of them
// (regression: its fit test declined most of them, which made the sphere
// benchmark spend its time in the 768-bit path) and agree with the
// expansion arithmetic on every one.
TEST(Predicates, NearbySphereSamplesTakeTheIntegerPathAndMatchExpansion) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> jitter(-0.01, 0.01);
  auto onSphere = [](double x, double y, double z, double* out) {
    double r = std::sqrt(x * x + y * y + z * z);
    out[0] = x / r, out[1] = y / r, out[2] = z / r;
  };
  int accepted = 0, calls = 0;
  PredicateCounters before = predicateCounters();
  for (int iter = 0; iter < 4000; ++iter) {
    double c[3] = {normal(rng), normal(rng), normal(rng)};
    double p[5][3];
    for (auto& q : p) onSphere(c[0] + jitter(rng), c[1] + jitter(rng), c[2] + jitter(rng), q);
    int expansion = insphereExactExpansion(p[0], p[1], p[2], p[3], p[4]);
    ASSERT_EQ(insphere(p[0], p[1], p[2], p[3], p[4]), expansion);
    int viaInteger = insphereExactInteger(p[0], p[1], p[2], p[3], p[4]);
    ++calls;
    if (viaInteger != 2) {
      ++accepted;
      ASSERT_EQ(viaInteger, expansion) << "iteration " << iter;
    }
  }
  EXPECT_GT(accepted, calls * 9 / 10);
  // The filters of insphere on the same inputs: most are decided by the
  // double-word stage (exact differences), and every answer above matched
  // the expansion arithmetic.
  const PredicateCounters& after = predicateCounters();
  uint64_t doubleWord = after.insphereDoubleWord - before.insphereDoubleWord;
  uint64_t exact = after.insphereExact - before.insphereExact;
  // Unit-sphere samples: insphere's centred stage (about the origin) takes
  // most of them, the double-word stage most of the rest.
  uint64_t centred = after.insphereCentred - before.insphereCentred;
  EXPECT_GT(centred + doubleWord, 10 * exact);
  EXPECT_EQ(after.insphereCalls - before.insphereCalls,
            (after.insphereStatic - before.insphereStatic) +
                (after.insphereDynamic - before.insphereDynamic) + doubleWord + exact);
}

// The double-word stage must not decide when the determinant is below its
// error bound: exactly cospherical points with exact differences (a lattice
// sphere) and perturbations of them by one unit in the last place, where
// the answer depends on bits far below the double-word precision of the
// leading terms only through the exact stage.
TEST(Predicates, DoubleWordStageLeavesTiesAndTinyDeterminantsToTheExactStage) {
  // Integer points on the sphere x^2 + y^2 + z^2 = 25^2 = 625 (all exact).
  double s[5][3] = {{25, 0, 0}, {0, 25, 0}, {0, 0, 25}, {15, 20, 0}, {0, 15, 20}};
  EXPECT_EQ(insphere(s[0], s[1], s[2], s[3], s[4]), 0);
  EXPECT_EQ(insphereExactExpansion(s[0], s[1], s[2], s[3], s[4]), 0);
  for (int k = 0; k < 3; ++k) {
    for (int dir : {-1, 1}) {
      double t[3] = {s[4][0], s[4][1], s[4][2]};
      t[k] = std::nextafter(t[k], dir * 1e300);
      ASSERT_EQ(insphere(s[0], s[1], s[2], s[3], t),
                insphereExactExpansion(s[0], s[1], s[2], s[3], t))
          << "axis " << k << " direction " << dir;
    }
  }
  // Scaled far down and far up: the stage's bound is relative, so the same
  // answers must come out.
  for (double scale : {0x1p-90, 0x1p90}) {
    double u[5][3];
    for (int i = 0; i < 5; ++i)
      for (int k = 0; k < 3; ++k) u[i][k] = s[i][k] * scale;
    EXPECT_EQ(insphere(u[0], u[1], u[2], u[3], u[4]), 0);
    u[4][2] = std::nextafter(u[4][2], 1e300);
    EXPECT_EQ(insphere(u[0], u[1], u[2], u[3], u[4]),
              insphereExactExpansion(u[0], u[1], u[2], u[3], u[4]));
  }
}

// Stage 2b (insphere's lifts relative to a centre) may decide only with the
// exact sign. Near-cospherical inputs about random centres and radii, at
// every cluster size, compared with the exact evaluation; exact ties
// (integer points of a sphere, shifted and scaled exactly), where it must
// hand over (the computed value is rounding noise when the centre passed
// is not the sphere's); and their one-ulp perturbations. Dekker's and the
// FMA products must give the same answers.
TEST(Predicates, CentredStageDecidesOnlyWithTheExactSign) {
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  auto exactSign = [](const double (*p)[3]) {
    int s = insphereExactWideInteger(p[0], p[1], p[2], p[3], p[4]);
    return s != 2 ? s : insphereExactExpansion(p[0], p[1], p[2], p[3], p[4]);
  };
  auto stage = [](const double (*p)[3], const double* o) {
    int fma = insphereCentredStage(p[0], p[1], p[2], p[3], p[4], o, true);
    int dekker = insphereCentredStage(p[0], p[1], p[2], p[3], p[4], o, false);
    EXPECT_EQ(fma, dekker);
    return fma;
  };
  int decided = 0, calls = 0, naiveWrong = 0;
  for (int iter = 0; iter < 1000000; ++iter) {
    double c[3], radius = std::ldexp(0.5 + unit(rng), int(unit(rng) * 20) - 10);
    for (double& ck : c) ck = iter % 4 == 0 ? 0.0 : radius * 4.0 * (unit(rng) - 0.5);
    double spread = std::pow(10.0, -4.0 * unit(rng));
    double dir[3] = {normal(rng), normal(rng), normal(rng)};
    double p[5][3];
    for (auto& q : p) {
      double g[3], n2 = 0.0;
      for (int k = 0; k < 3; ++k) g[k] = dir[k] + spread * normal(rng), n2 += g[k] * g[k];
      double n = std::sqrt(n2);
      for (int k = 0; k < 3; ++k) q[k] = c[k] + radius * g[k] / n;
    }
    // The sphere's centre, or one off by a relative 1e-9 (less effective,
    // never wrong).
    double o[3] = {c[0], c[1], c[2]};
    if (iter % 8 == 1) o[0] += radius * 1e-9;
    int s = stage(p, o);
    ++calls;
    if (s == 0) continue;
    ++decided;
    int exact = exactSign(p);
    ASSERT_EQ(s, exact) << "iteration " << iter;
    naiveWrong += signD(insphereNaive(p[0], p[1], p[2], p[3], p[4])) != exact;
  }
  EXPECT_GT(decided, calls * 9 / 10);
  EXPECT_GT(naiveWrong, 1000) << naiveWrong;  // inputs where plain doubles fail

  // Integer points of x^2 + y^2 + z^2 = 2125 (many representations).
  std::vector<P3> lattice;
  for (int x = -46; x <= 46; ++x)
    for (int y = -46; y <= 46; ++y)
      for (int z = -46; z <= 46; ++z)
        if (x * x + y * y + z * z == 2125) lattice.push_back({double(x), double(y), double(z)});
  ASSERT_GT(lattice.size(), 100u);
  int ties = 0, handedOver = 0, perturbedDecided = 0;
  for (int iter = 0; iter < 100000; ++iter) {
    double scale = std::ldexp(1.0, int(unit(rng) * 80) - 40);
    double shift[3];
    for (double& sk : shift) sk = std::ldexp(std::round(unit(rng) * 64.0) - 32.0, 3) * scale;
    double p[5][3];
    for (auto& q : p) {
      const P3& l = lattice[size_t(unit(rng) * double(lattice.size())) % lattice.size()];
      for (int k = 0; k < 3; ++k) q[k] = l[k] * scale + shift[k];  // exact
    }
    double o[3] = {shift[0], shift[1], shift[2]};
    if (iter % 2 == 1) {
      for (double& ok : o) ok += scale * (unit(rng) - 0.5);
    }
    int exact = exactSign(p);
    ASSERT_EQ(exact, 0);
    ++ties;
    int s = stage(p, o);
    ASSERT_EQ(s, 0) << "tie " << iter;
    ++handedOver;
    // One ulp off the sphere: tiny but nonzero determinants.
    int k = iter % 3;
    p[4][k] = std::nextafter(p[4][k], iter % 6 < 3 ? 1e300 : -1e300);
    int sp = stage(p, o);
    if (sp != 0) {
      ++perturbedDecided;
      ASSERT_EQ(sp, exactSign(p)) << "perturbed " << iter;
    }
  }
  EXPECT_EQ(handedOver, ties);
  EXPECT_GT(perturbedDecided, 1000);
}

// Stage 2b with the squares read from the context (insphereCentredSquares)
// must decide exactly the calls it decides when it forms them, with the same
// signs: a square rounded to one double (its low word dropped), one of
// another point (a wrong row), or rows about two centres (some left from an
// earlier one; all five about any one centre would give the same
// determinant) moves the lifts r_i of near-cospherical points by about their
// own size, so some decisions change; this fails on each of the three. The
// points: samples of a sphere about the context's centre in clusters of
// five (the cospherical calls the stage exists for), and integer points of
// a sphere (exact ties the stage must hand over).
TEST(Predicates, CentredStageWithTheContextsSquaresDecidesAsWithout) {
  std::mt19937_64 rng(53);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  InsphereContext context;
  const double centre[3] = {0.375, -1.25, 2.5};
  for (int k = 0; k < 3; ++k) context.centre[k] = centre[k];
  const int clusters = 4000;
  std::vector<double> xyz;
  for (int c = 0; c < clusters; ++c) {
    double dir[3] = {normal(rng), normal(rng), normal(rng)};
    const double spread = std::pow(10.0, -3.0 * unit(rng));
    for (int i = 0; i < 5; ++i) {
      double g[3], n2 = 0.0;
      for (int k = 0; k < 3; ++k) g[k] = dir[k] + spread * normal(rng), n2 += g[k] * g[k];
      const double n = std::sqrt(n2);
      for (int k = 0; k < 3; ++k) xyz.push_back(centre[k] + 0.75 * g[k] / n);
    }
  }
  const size_t lattice = xyz.size() / 3;
  for (int x = -46; x <= 46; ++x)
    for (int y = -46; y <= 46; ++y)
      for (int z = -46; z <= 46; ++z)
        if (x * x + y * y + z * z == 2125) {
          const int l[3] = {x, y, z};
          for (int k = 0; k < 3; ++k) xyz.push_back(centre[k] + std::ldexp(double(l[k]), -6));
        }
  const size_t n = xyz.size() / 3;
  ASSERT_GT(n - lattice, 100u);
  std::vector<double> squares(2 * n, std::nan(""));
  insphereCentredSquares(context, xyz.data(), n, squares.data());
  ASSERT_EQ(context.points, xyz.data());
  ASSERT_EQ(context.squares, squares.data());
  for (double v : squares) ASSERT_FALSE(std::isnan(v));
  auto exactSign = [](const double* const* p) {
    int s = insphereExactWideInteger(p[0], p[1], p[2], p[3], p[4]);
    return s != 2 ? s : insphereExactExpansion(p[0], p[1], p[2], p[3], p[4]);
  };
  int decided = 0, ties = 0, lowWordsUsed = 0;
  for (int iter = 0; iter < 200000; ++iter) {
    const double* p[5];
    if (iter % 10 == 9) {
      for (auto& q : p) q = &xyz[3 * (lattice + rng() % (n - lattice))];
    } else {
      const size_t c = rng() % clusters;
      for (int i = 0; i < 5; ++i) p[i] = &xyz[3 * (5 * c + i)];
      std::swap(p[rng() % 5], p[4]);
    }
    for (bool fma : {true, false}) {
      const int cached = insphereCentredStage(p[0], p[1], p[2], p[3], p[4], context, fma);
      const int formed = insphereCentredStage(p[0], p[1], p[2], p[3], p[4], centre, fma);
      ASSERT_EQ(cached, formed) << "iteration " << iter << " fma " << fma;
      if (!fma || cached == 0) continue;
      ++decided;
      ASSERT_EQ(cached, exactSign(p)) << "iteration " << iter;
    }
    if (iter % 10 == 9 && exactSign(p) == 0) ++ties;
  }
  // The low words matter here: without them most decisions would move.
  for (size_t i = 0; i < n; ++i) lowWordsUsed += int(squares[2 * i + 1] != 0.0);
  EXPECT_GT(decided, 150000);
  EXPECT_GT(ties, 1000);
  EXPECT_GT(lowWordsUsed, int(n / 2));

  // The same calls through insphereSoS: the context's squares change no
  // answer of the overload without them.
  context.boxBound = HUGE_VAL;
  for (int iter = 0; iter < 20000; ++iter) {
    const size_t c = rng() % clusters;
    const double* p[5];
    for (int i = 0; i < 5; ++i) p[i] = &xyz[3 * (5 * c + i)];
    ASSERT_EQ(insphereSoS(p[0], p[1], p[2], p[3], p[4], context),
              insphereSoS(p[0], p[1], p[2], p[3], p[4], HUGE_VAL, centre))
        << "iteration " << iter;
  }
}

// The double-word stage forms its exact products by hardware FMA where the
// CPU has it and by Dekker's splitting otherwise; both give the same
// product terms, so the stage must decide the same calls with the same
// signs, and each decided sign must be the exact one.
TEST(Predicates, DoubleWordStageGivesTheSameSignsWithAndWithoutFma) {
  std::mt19937_64 rng(23);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> jitter(-0.003, 0.003);
  int decided = 0;
  for (int iter = 0; iter < 3000; ++iter) {
    double c[3] = {normal(rng), normal(rng), normal(rng)};
    double r = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    double p[5][3];
    for (auto& q : p) {
      double x = c[0] / r + jitter(rng), y = c[1] / r + jitter(rng), z = c[2] / r + jitter(rng);
      double n = std::sqrt(x * x + y * y + z * z);
      q[0] = x / n, q[1] = y / n, q[2] = z / n;
    }
    int dekker = insphereDoubleWordStage(p[0], p[1], p[2], p[3], p[4], false);
    int fma = insphereDoubleWordStage(p[0], p[1], p[2], p[3], p[4], true);
    ASSERT_EQ(dekker, fma) << "iteration " << iter;
    if (dekker != 0) {
      ++decided;
      ASSERT_EQ(dekker, insphereExactExpansion(p[0], p[1], p[2], p[3], p[4])) << "iteration " << iter;
    }
  }
  EXPECT_GT(decided, 1000);
}

// The semi-static bound of a bounding box must never change an answer: for
// points in the box the box bound holds for every call, well-spread and
// near-cospherical alike. A bound that is too small for the box shows up
// here as a wrong sign on the near-cospherical inputs.
TEST(Predicates, BoxBoundGivesTheSameAnswersInsideTheBox) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double lo[3] = {-1.0, -0.5, -1.0}, hi[3] = {1.5, 1.0, 1.0};
  const double box = insphereBoxBound(lo, hi);
  int decidedByBox = 0, nearTies = 0;
  for (int iter = 0; iter < 20000; ++iter) {
    double p[5][3];
    for (auto& q : p) {
      if (iter % 2 == 0) {
        for (int k = 0; k < 3; ++k) q[k] = lo[k] + (hi[k] - lo[k]) * unit(rng);
      } else {
        // On the sphere of radius 0.5 about (0.1, 0.2, 0.3), up to rounding:
        // the float determinant is noise there.
        double g[3] = {normal(rng), normal(rng), normal(rng)};
        double n = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
        q[0] = 0.1 + 0.5 * g[0] / n, q[1] = 0.2 + 0.5 * g[1] / n, q[2] = 0.3 + 0.5 * g[2] / n;
      }
    }
    PredicateCounters before = predicateCounters();
    int withBox = insphereSoS(p[0], p[1], p[2], p[3], p[4], box);
    if (predicateCounters().insphereStatic > before.insphereStatic) ++decidedByBox;
    ASSERT_EQ(withBox, insphereSoS(p[0], p[1], p[2], p[3], p[4])) << "iteration " << iter;
    int exact = insphereExactExpansion(p[0], p[1], p[2], p[3], p[4]);
    if (exact != 0) ASSERT_EQ(withBox, exact) << "iteration " << iter;
    if (iter % 2 == 1 && signD(insphereNaive(p[0], p[1], p[2], p[3], p[4])) != exact) ++nearTies;
  }
  EXPECT_GT(decidedByBox, 5000);
  EXPECT_GT(nearTies, 100) << nearTies;  // inputs where the float sign is wrong were tested
}

// The same for orient3d's box bound: points of the box, and points nearly on
// the plane of three others (an affine combination of them, rounded), where
// the float determinant is noise. A bound too small for the box shows up as
// a wrong sign on the near-coplanar inputs; the box must decide most of the
// well-spread calls.
TEST(Predicates, Orient3dBoxBoundGivesTheSameAnswersInsideTheBox) {
  std::mt19937_64 rng(37);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double lo[3] = {-1.0, -0.5, 2.0}, hi[3] = {1.5, 1.0, 3.0};
  const double box = orient3dBoxBound(lo, hi);
  int decidedByBox = 0, spread = 0, nearTies = 0;
  for (int iter = 0; iter < 20000; ++iter) {
    double p[4][3];
    for (int i = 0; i < 3; ++i) {
      for (int k = 0; k < 3; ++k) p[i][k] = lo[k] + (hi[k] - lo[k]) * unit(rng);
    }
    if (iter % 2 == 0) {
      for (int k = 0; k < 3; ++k) p[3][k] = lo[k] + (hi[k] - lo[k]) * unit(rng);
      ++spread;
    } else {
      // u a + v b + (1 - u - v) c with u, v in [0, 1/2]: inside the box.
      const double u = 0.5 * unit(rng), v = 0.5 * unit(rng);
      for (int k = 0; k < 3; ++k) p[3][k] = u * p[0][k] + v * p[1][k] + (1 - u - v) * p[2][k];
    }
    const PredicateCounters before = predicateCounters();
    const int withBox = orient3d(p[0], p[1], p[2], p[3], box);
    const bool byBox = predicateCounters().orientStatic > before.orientStatic;
    decidedByBox += iter % 2 == 0 && byBox;
    ASSERT_EQ(withBox, orient3d(p[0], p[1], p[2], p[3])) << iter;
    const int exact = orient3dExactExpansion(p[0], p[1], p[2], p[3]);
    ASSERT_EQ(withBox, exact) << iter;
    if (iter % 2 == 1 && signD(orient3dFast(p[0], p[1], p[2], p[3])) != exact) ++nearTies;
  }
  EXPECT_GT(decidedByBox, spread * 9 / 10);
  EXPECT_GT(nearTies, 500) << nearTies;  // inputs where the float sign is wrong were tested
}

// The adaptive stage order (InsphereContext) must never change an answer:
// with the per-call static bound skipped, the calls it would have decided go
// to the dynamic stages, which must give the same sign; near-cospherical
// calls and exact ties (lattice points on a sphere) go on to the later
// stages and SoS as before. The schedule must switch to skipping after a run
// of misses on sphere samples, and back when the skip calls are spent.
// insphereSoSPositive, on a second context in step with the first, must be
// insphereSoS > 0 on every call and take the same stages.
TEST(Predicates, AdaptiveStageOrderGivesTheSameAnswers) {
  std::mt19937_64 rng(47);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double lo[3] = {-1.0, -1.0, -1.0}, hi[3] = {1.0, 1.0, 1.0};
  InsphereContext context;
  context.boxBound = insphereBoxBound(lo, hi);
  context.centre[0] = context.centre[1] = context.centre[2] = 0.0;
  InsphereContext positiveContext = context;
  int positive = 0;
  // A point of the sphere of radius 0.9 about the centre (up to rounding),
  // a point of the box, or a lattice point of the sphere x^2+y^2+z^2 = 9
  // scaled by 1/4 (exact ties among five of them).
  const double lattice[][3] = {{3, 0, 0}, {0, 3, 0}, {0, 0, 3}, {-3, 0, 0}, {0, -3, 0},
                               {0, 0, -3}, {2, 2, 1}, {2, 1, 2}, {1, 2, 2}, {-2, 2, 1},
                               {2, -2, 1}, {2, 2, -1}, {-1, -2, 2}, {-2, -1, -2}};
  auto draw = [&](int kind, double* q) {
    if (kind == 0) {
      double g[3] = {normal(rng), normal(rng), normal(rng)};
      double n = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
      for (int k = 0; k < 3; ++k) q[k] = 0.9 * g[k] / n;
    } else if (kind == 1) {
      for (int k = 0; k < 3; ++k) q[k] = lo[k] + (hi[k] - lo[k]) * unit(rng);
    } else {
      const double* l = lattice[rng() % 14];
      for (int k = 0; k < 3; ++k) q[k] = 0.25 * l[k];
    }
  };
  int skipped = 0, dynamicWhileSkipping = 0, ties = 0, phases = 0;
  bool wasSkipping = false;
  for (int iter = 0; iter < 60000; ++iter) {
    // Phases of 3000 calls: sphere samples (the schedule starts skipping),
    // box points, lattice ties, mixed.
    const int phase = (iter / 3000) % 4;
    double p[5][3];
    for (auto& q : p) draw(phase == 3 ? int(rng() % 3) : phase, q);
    const bool skipping = context.skip != 0;
    if (skipping && !wasSkipping) ++phases;
    wasSkipping = skipping;
    PredicateCounters before = predicateCounters();
    const int adaptive = insphereSoS(p[0], p[1], p[2], p[3], p[4], context);
    const PredicateCounters& after = predicateCounters();
    if (skipping) {
      ++skipped;
      dynamicWhileSkipping += int(after.insphereDynamic > before.insphereDynamic);
    }
    ties += int(after.insphereSymbolic > before.insphereSymbolic);
    const PredicateCounters counted = after;
    const bool isPositive = insphereSoSPositive(p[0], p[1], p[2], p[3], p[4], positiveContext);
    ASSERT_EQ(isPositive, adaptive > 0) << "iteration " << iter;
    positive += int(isPositive);
    const PredicateCounters& again = predicateCounters();
    ASSERT_EQ(again.insphereStatic - counted.insphereStatic,
              counted.insphereStatic - before.insphereStatic) << "iteration " << iter;
    ASSERT_EQ(again.insphereSymbolic - counted.insphereSymbolic,
              counted.insphereSymbolic - before.insphereSymbolic) << "iteration " << iter;
    ASSERT_EQ(positiveContext.skip, context.skip) << "iteration " << iter;
    ASSERT_EQ(adaptive, insphereSoS(p[0], p[1], p[2], p[3], p[4], context.boxBound,
                                    context.centre))
        << "iteration " << iter;
    const int exact = insphereExactExpansion(p[0], p[1], p[2], p[3], p[4]);
    if (exact != 0) ASSERT_EQ(adaptive, exact) << "iteration " << iter;
  }
  EXPECT_GT(skipped, 10000);
  EXPECT_GT(dynamicWhileSkipping, 5000);
  EXPECT_GT(phases, 3);  // it left the skipping and came back to it
  EXPECT_GT(ties, 100);
  EXPECT_GT(positive, 10000);  // both answers
  EXPECT_LT(positive, 50000);
}

// Coplanar faces of CAD models make orient3d exactly zero, where only the
// exact stage can answer; the integer evaluation must take them (and give
// the same signs as the expansion arithmetic next to them).
TEST(Predicates, Orient3dIntegerPathDecidesCoplanarAndNearCoplanarPoints) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  int integerUsed = 0;
  for (int iter = 0; iter < 4000; ++iter) {
    // Four points of the plane z = 0.5 x + 0.25 y + 0.125 (exact in binary
    // for coordinates that are multiples of 2^-20).
    double p[4][3];
    for (auto& q : p) {
      q[0] = std::ldexp(std::round(std::ldexp(uni(rng), 20)), -20);
      q[1] = std::ldexp(std::round(std::ldexp(uni(rng), 20)), -20);
      q[2] = 0.5 * q[0] + 0.25 * q[1] + 0.125;
    }
    ASSERT_EQ(orient3d(p[0], p[1], p[2], p[3]), 0);
    ASSERT_EQ(orient3dExactExpansion(p[0], p[1], p[2], p[3]), 0);
    int viaInteger = orient3dExactInteger(p[0], p[1], p[2], p[3]);
    if (viaInteger != 2) {
      ++integerUsed;
      ASSERT_EQ(viaInteger, 0);
    }
    // One unit in the last place off the plane: a sign both exact stages
    // agree on.
    p[3][2] = std::nextafter(p[3][2], iter % 2 ? 2.0 : -2.0);
    int o = orient3dExactExpansion(p[0], p[1], p[2], p[3]);
    ASSERT_NE(o, 0);
    ASSERT_EQ(orient3d(p[0], p[1], p[2], p[3]), o);
    int i2 = orient3dExactInteger(p[0], p[1], p[2], p[3]);
    if (i2 != 2) ASSERT_EQ(i2, o);
    // The same points swapped: the sign flips.
    ASSERT_EQ(orient3d(p[1], p[0], p[2], p[3]), -o);
  }
  EXPECT_GT(integerUsed, 3900);
}

// Points with 60-bit integer spans: small x and y (units of 1), z near
// +-2^60 (multiples of 2^8), d = b + c - a exactly on the plane of a, b, c,
// then moved by one unit in the last place of z (2^8) or not at all. orient3d
// is linear in d, so the exact sign is that of the step times the z
// component of (b - a) x (c - a), which is small and computed exactly here.
// The differences to d span 60 bits, so the integer stage takes them with
// the full 192-bit determinant (products of 62-bit differences and 125-bit
// minors, both signs, carries between the limbs); doubles get many signs
// wrong.
TEST(Predicates, Orient3dIntegerPathOnSixtyBitSpansMatchesConstructedSigns) {
  std::mt19937_64 rng(31);
  std::uniform_int_distribution<int64_t> xy(-(1 << 20), 1 << 20), zStep(0, int64_t(1) << 50);
  std::uniform_int_distribution<int> step(-1, 1);
  const PredicateCounters before = predicateCounters();
  int naiveWrong = 0, zeros = 0;
  const int kIters = 20000;
  for (int iter = 0; iter < kIters; ++iter) {
    const double zSign = iter % 2 ? 1.0 : -1.0;
    int64_t k[4][3];  // z in units of 2^8
    for (int i = 0; i < 3; ++i) {
      k[i][0] = xy(rng), k[i][1] = xy(rng);
      k[i][2] = (int64_t(1) << 52) + zStep(rng);  // 2^60 + m 2^8, m < 2^50
    }
    const int s = step(rng);
    for (int c = 0; c < 3; ++c) k[3][c] = k[1][c] + k[2][c] - k[0][c];
    k[3][2] += s;  // below 2^53 units: a double
    double p[4][3];
    for (int i = 0; i < 4; ++i) {
      p[i][0] = double(k[i][0]);
      p[i][1] = double(k[i][1]);
      p[i][2] = zSign * std::ldexp(double(k[i][2]), 8);
    }
    const I128 crossZ = I128(k[1][0] - k[0][0]) * (k[2][1] - k[0][1]) -
                        I128(k[1][1] - k[0][1]) * (k[2][0] - k[0][0]);
    const int expected = int(zSign) * s * sign128(crossZ);
    ASSERT_EQ(orient3dExactInteger(p[0], p[1], p[2], p[3]), expected) << iter;
    ASSERT_EQ(orient3dExactExpansion(p[0], p[1], p[2], p[3]), expected) << iter;
    ASSERT_EQ(orient3d(p[0], p[1], p[2], p[3]), expected) << iter;
    ASSERT_EQ(orient3d(p[1], p[0], p[2], p[3]), -expected) << iter;
    zeros += expected == 0;
    naiveWrong += signD(orient3dFast(p[0], p[1], p[2], p[3])) != expected;
  }
  const uint64_t exactCalls = predicateCounters().orientExact - before.orientExact;
  EXPECT_GT(exactCalls, uint64_t(kIters));  // of the 2 * kIters orient3d calls
  EXPECT_GT(zeros, kIters / 4);
  EXPECT_GT(naiveWrong, kIters / 10);
}

// Vertices on both sides of the origin whose differences are not doubles:
// x and y of about 2^9 to 2^10 in units of 2^-43 (53-bit coordinates whose
// differences need 54 bits), z below 2^8 in the same unit, d = b + c - a
// (exact by construction in integers), moved by one unit in z or not. The
// integer stage then works from the coordinates (62-bit spans of
// differences of 61-bit integers), and its signs must be the constructed ones.
TEST(Predicates, Orient3dIntegerPathFromCoordinatesWhenDifferencesAreInexact) {
  std::mt19937_64 rng(32);
  std::uniform_int_distribution<int64_t> mag(int64_t(1) << 52, (int64_t(1) << 53) - 1),
      zUnits(-(int64_t(1) << 50), int64_t(1) << 50);
  std::uniform_int_distribution<int> step(-1, 1);
  const double unit = std::ldexp(1.0, -43);
  int inexact = 0, naiveWrong = 0, checked = 0;
  for (int iter = 0; iter < 20000; ++iter) {
    int64_t k[4][3];
    for (int i = 0; i < 3; ++i) {
      for (int c = 0; c < 2; ++c) k[i][c] = (rng() & 1 ? 1 : -1) * mag(rng);
      k[i][2] = zUnits(rng);
    }
    for (int c = 0; c < 3; ++c) k[3][c] = k[1][c] + k[2][c] - k[0][c];
    const int s = step(rng);
    k[3][2] += s;
    // d must be a double in the same unit: at most 53 bits.
    if (std::llabs(k[3][0]) >= (int64_t(1) << 53) || std::llabs(k[3][1]) >= (int64_t(1) << 53)) {
      continue;
    }
    double p[4][3];
    for (int i = 0; i < 4; ++i)
      for (int c = 0; c < 3; ++c) p[i][c] = double(k[i][c]) * unit;  // exact
    for (int i = 0; i < 3; ++i) {
      for (int c = 0; c < 3; ++c) {
        const int64_t diff = k[i][c] - k[3][c];
        const int64_t odd = diff == 0 ? 0 : diff >> __builtin_ctzll(uint64_t(diff));
        if (std::llabs(odd) >= (int64_t(1) << 53)) {
          ++inexact;
          i = 3;
          break;
        }
      }
    }
    const I128 crossZ = I128(k[1][0] - k[0][0]) * (k[2][1] - k[0][1]) -
                        I128(k[1][1] - k[0][1]) * (k[2][0] - k[0][0]);
    const int expected = s * sign128(crossZ);
    ASSERT_EQ(orient3dExactInteger(p[0], p[1], p[2], p[3]), expected) << iter;
    ASSERT_EQ(orient3dExactExpansion(p[0], p[1], p[2], p[3]), expected) << iter;
    ASSERT_EQ(orient3d(p[0], p[1], p[2], p[3]), expected) << iter;
    naiveWrong += signD(orient3dFast(p[0], p[1], p[2], p[3])) != expected;
    ++checked;
  }
  EXPECT_GT(checked, 5000);
  EXPECT_GT(inexact, checked / 2);
  EXPECT_GT(naiveWrong, checked / 4);
}

// Points in an axis plane (x, y or z = const, as the hull facets of CAD
// parts: v-fandisk), the stage of orient3d that answers 0 when all four share
// a coordinate: a, b, c nearly collinear in the plane, d far from them, then
// d moved off the plane by one ulp or not (c on the line ab up to its
// rounding, so off the plane the sign is that of a minor of a few ulps, or
// 0 when c lands on the line). In the plane the answer must be 0
// and counted exact; one ulp off must not be taken for it, and its sign must
// be that of the expansion arithmetic, which the plain double determinant
// often misses (the cancellation of the near-collinear minor).
TEST(Predicates, PointsInAnAxisPlaneAreCoplanarAndOneUlpOffIsNot) {
  std::mt19937_64 rng(33);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> step(-1, 1), axisOf(0, 2);
  int naiveWrong = 0, offPlane = 0, inPlane = 0;
  const PredicateCounters before = predicateCounters();
  const int kIters = 20000;
  for (int iter = 0; iter < kIters; ++iter) {
    const int axis = axisOf(rng), u = (axis + 1) % 3, v = (axis + 2) % 3;
    const double level = std::round(unit(rng) * 1e4) / 1e4;  // a decimal, as in CAD files
    double p[4][3];
    for (auto& q : p) q[axis] = level;
    p[0][u] = unit(rng), p[0][v] = unit(rng);
    p[1][u] = unit(rng), p[1][v] = unit(rng);
    const double t = unit(rng);
    // On the line through a and b up to the rounding of its coordinates.
    for (int k : {u, v}) p[2][k] = p[0][k] + t * (p[1][k] - p[0][k]);
    p[3][u] = 10 + unit(rng), p[3][v] = -10 - unit(rng);
    const int s = step(rng);
    if (s != 0) p[3][axis] = std::nextafter(level, s > 0 ? 2.0 : -1.0);
    const int expected = orient3dExactExpansion(p[0], p[1], p[2], p[3]);
    ASSERT_EQ(orient3d(p[0], p[1], p[2], p[3]), expected) << iter;
    ASSERT_EQ(orient3d(p[1], p[0], p[2], p[3]), -expected) << iter;
    ASSERT_EQ(orient3d(p[3], p[1], p[2], p[0]), -expected) << iter;
    if (s == 0) {
      ASSERT_EQ(expected, 0) << iter;
      ++inPlane;
    } else {
      ++offPlane;
      naiveWrong += signD(orient3dFast(p[0], p[1], p[2], p[3])) != expected;
    }
  }
  // Each in-plane call (three per iteration) is decided by an exact stage.
  EXPECT_GT(inPlane, kIters / 4);
  EXPECT_GE(predicateCounters().orientExact - before.orientExact, uint64_t(3 * inPlane));
  EXPECT_GT(offPlane, kIters / 2);
  EXPECT_GT(naiveWrong, offPlane / 10);
}

TEST(Predicates, SwapsFlipTheSign) {
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int> coord(-3, 3);  // many exact ties
  for (int iter = 0; iter < 5000; ++iter) {
    double p[5][3];
    for (auto& q : p)
      for (double& v : q) v = coord(rng) * 0.375;
    int o = orient3d(p[0], p[1], p[2], p[3]);
    EXPECT_EQ(orient3d(p[1], p[0], p[2], p[3]), -o);
    EXPECT_EQ(orient3d(p[0], p[2], p[1], p[3]), -o);
    EXPECT_EQ(orient3d(p[3], p[1], p[2], p[0]), -o);
    EXPECT_EQ(orient3d(p[1], p[2], p[0], p[3]), o);  // even permutation
    int s = insphere(p[0], p[1], p[2], p[3], p[4]);
    EXPECT_EQ(insphere(p[1], p[0], p[2], p[3], p[4]), -s);
    EXPECT_EQ(insphere(p[0], p[1], p[3], p[2], p[4]), -s);
    EXPECT_EQ(insphere(p[0], p[1], p[2], p[4], p[3]), -s);  // e swapped with d
  }
}

// The perturbed lifted determinant is one 5x5 determinant of fixed lifted
// points, so every permutation of the five arguments multiplies it by the
// permutation's sign, and it is never 0 for a proper tetrahedron.
TEST(Predicates, InsphereSoSIsAConsistentDeterminantOnTies) {
  // Corners of a cube: every 5 of them are cospherical.
  std::vector<P3> cube;
  for (int i = 0; i < 8; ++i) cube.push_back({double(i & 1), double((i >> 1) & 1), double(i >> 2)});
  std::vector<std::array<int, 5>> sets;
  for (int a = 0; a < 8; ++a)
    for (int b = a + 1; b < 8; ++b)
      for (int c = b + 1; c < 8; ++c)
        for (int d = c + 1; d < 8; ++d)
          for (int e = d + 1; e < 8; ++e) sets.push_back({a, b, c, d, e});
  int checkedNonzero = 0;
  for (const auto& s : sets) {
    std::array<int, 5> perm = {0, 1, 2, 3, 4};
    int reference = 0;
    bool coplanarAll = true;
    do {
      const double* q[5];
      for (int i = 0; i < 5; ++i) q[i] = cube[s[perm[i]]].data();
      ASSERT_EQ(insphere(q[0], q[1], q[2], q[3], q[4]), 0);
      int parity = 1;
      for (int i = 0; i < 5; ++i)
        for (int j = i + 1; j < 5; ++j)
          if (perm[i] > perm[j]) parity = -parity;
      int v = insphereSoS(q[0], q[1], q[2], q[3], q[4]) * parity;
      if (orient3d(q[0], q[1], q[2], q[3]) != 0) {
        coplanarAll = false;
        EXPECT_NE(v, 0);
      }
      if (reference == 0) reference = v;
      EXPECT_EQ(v, reference);
    } while (std::next_permutation(perm.begin(), perm.end()));
    if (!coplanarAll) ++checkedNonzero;
  }
  EXPECT_GT(checkedNonzero, 0);
}

// The perturbation depends on coordinates only: a translation by an exact
// amount or a relabelling of points cannot change the answer, and it agrees
// with the exact sign whenever that is nonzero.
TEST(Predicates, InsphereSoSAgreesWithExactAndIsTranslationInvariant) {
  std::mt19937_64 rng(9);
  std::uniform_int_distribution<int> coord(-2, 2);
  for (int iter = 0; iter < 5000; ++iter) {
    double p[5][3], t[5][3];
    for (int i = 0; i < 5; ++i)
      for (int k = 0; k < 3; ++k) {
        p[i][k] = coord(rng);
        t[i][k] = p[i][k] + 1024.0;
      }
    if (orient3d(p[0], p[1], p[2], p[3]) == 0) continue;
    int s = insphere(p[0], p[1], p[2], p[3], p[4]);
    int sos = insphereSoS(p[0], p[1], p[2], p[3], p[4]);
    ASSERT_NE(sos, 0);
    if (s != 0) EXPECT_EQ(sos, s);
    EXPECT_EQ(insphereSoS(t[0], t[1], t[2], t[3], t[4]), sos);
  }
}

TEST(Predicates, Orient3dAccurateIsExactOnSmallIntegers) {
  std::mt19937_64 rng(13);
  std::uniform_int_distribution<int64_t> coord(-(1 << 16), 1 << 16);
  for (int iter = 0; iter < 2000; ++iter) {
    double p[4][3];
    for (auto& q : p)
      for (double& v : q) v = double(coord(rng));
    I128 exact = orient3dInt(p[0], p[1], p[2], p[3]);
    double value = orient3dAccurate(p[0], p[1], p[2], p[3]);
    EXPECT_EQ(signD(value), orient3d(p[0], p[1], p[2], p[3]));
    EXPECT_NEAR(value, double(exact), std::fabs(double(exact)) * 1e-15);
  }
  // A sliver whose plain evaluation cancels to nothing.
  double a[3] = {0, 0, 0}, b[3] = {1e8, 1, 0}, c[3] = {2e8, 2, 1e-9}, d[3] = {3e8, 3.0000000001, 0};
  EXPECT_NE(orient3dAccurate(a, b, c, d), 0.0);
  EXPECT_EQ(signD(orient3dAccurate(a, b, c, d)), orient3d(a, b, c, d));
}

TEST(Predicates, CountersRecordTheDecidingStage) {
  PredicateCounters before = predicateCounters();
  double a[3] = {0, 0, 0}, b[3] = {1, 0, 0}, c[3] = {0, 1, 0}, d[3] = {0, 0, 1};
  double coplanar[3] = {0.25, 0.25, 0};
  double on[3] = {1, 1, 1};
  orient3d(a, b, c, d);
  orient3d(a, b, c, coplanar);
  insphere(a, b, c, d, on);
  insphereSoS(a, b, c, d, on);
  const PredicateCounters& after = predicateCounters();
  EXPECT_GE(after.orientStatic - before.orientStatic, 1u);
  EXPECT_GE(after.orientExact - before.orientExact, 1u);
  EXPECT_GE(after.insphereExact - before.insphereExact, 2u);
  EXPECT_EQ(after.insphereSymbolic - before.insphereSymbolic, 1u);
  EXPECT_EQ(after.orientCalls - before.orientCalls,
            (after.orientStatic - before.orientStatic) +
                (after.orientDynamic - before.orientDynamic) +
                (after.orientExact - before.orientExact));
}
