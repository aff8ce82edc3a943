// Cocone candidate triangles.
//
// Sources: N. Amenta, S. Choi, T. K. Dey, N. Leekha, "A simple algorithm for
// homeomorphic surface reconstruction", SoCG 2000 (the cocone test); T. K.
// Dey, J. Giesen, N. Leekha, R. Wenger, "Detecting boundaries for surface
// reconstruction using co-cones", 2001 (the cocone radius).
//
// The cocone of a sample p is the set of points x with
//   |angle(x - p, v_p) - pi/2| <= theta,
// v_p its pole vector. A Delaunay facet is a candidate when its dual Voronoi
// edge (the segment between the circumcentres of its two tetrahedra, or for a
// hull facet the ray from the finite circumcentre along the outward normal)
// meets the cocone of each of its three vertices. The cocone radius of p is
// the largest distance from p of a point where a dual edge of one of its
// facets lies in its cocone.
//
// The test is a threshold on floating-point angles, not a sign decision:
// nothing topological follows from it except which facets are offered to the
// manifold extraction, which itself uses only the tetrahedral topology.
//
// Not supported: the tight-cocone (watertight) variant; facets with a vertex
// that is a merged duplicate (they do not exist in the TetMesh).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>

#if defined(__SSE2__) && !defined(__EMSCRIPTEN__)
#include <emmintrin.h>
#endif

#include "debug_assert.h"
#include "parallel.h"
#include "reconstruct_stages.h"

namespace crustfill {

namespace {
inline double dot(const double* a, const double* b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// segmentMeetsCocone with dd = |d|^2 given: the three vertices of a facet
// share the dual edge, so the facet loop computes it once.
// The coefficients of the band test of one vertex and one dual edge, and
// whether one of the quick exits below decides it (a miss, far2 = 0).
struct BandTest {
  double a, b, cc, uu, ud;
  bool exits;
};

inline BandTest bandTest(const double* p, const double* n, double sin2, const double* c,
                         const double* d, double dd, bool isRay) {
  // With u = c - p, the point c + t d is in the band iff
  //   f(t) = ((u + t d).n)^2 - sin2 |u + t d|^2 <= 0,
  // f(t) = A t^2 + 2 B t + C. The squared distance to p is convex in t, so its
  // maximum over {f <= 0} within the domain is at an end of an interval: a
  // domain end inside the band or a root of f.
  const double u[3] = {c[0] - p[0], c[1] - p[1], c[2] - p[2]};
  const double un = dot(u, n), dn = dot(d, n), uu = dot(u, u), ud = dot(u, d);
  const double a = dn * dn - sin2 * dd, b = un * dn - sin2 * ud, cc = un * un - sin2 * uu;
  // f convex or linear (a >= 0), positive at t = 0 and not decreasing there
  // (b >= 0): f > 0 for every t >= 0, no point of the edge is in the band.
  // The branches below reach the same answer from these signs alone: t = 0
  // and t = 1 are not taken (cc > 0, a + 2b + cc > 0), the ray's unbounded
  // part needs a < 0 or b < 0, the linear root -cc / 2b and the quadratic
  // roots q / a, cc / q (q = -(b + s) < 0) are negative, and b == 0 gives no
  // linear root and disc = -a cc < 0. The magnitude bounds keep every one of
  // those quotients and products clear of overflow and of underflow to -0
  // (which `t >= 0` would take), so this exit returns the same bits; it only
  // skips the square root and the divisions. Most dual edges of the
  // tetrahedra inside a closed surface leave here.
  // (The conditions of both exits are combined with & and |, all of them
  // evaluated: one branch on the answer, not a chain of branches on data.)
  const bool ccOk = (cc > 1e-140) & (cc < 1e140);
  const bool firstExit = ccOk & (b >= 0) & (b < 1e140) & (a >= 0) & (a < 1e140);
  // The same for a segment where f is positive at both ends (cc > 0,
  // f(1) = a + 2b + cc > 0) and has no minimum inside (0, 1): concave or
  // linear (a <= 0), or falling all along it (vertex -b/a >= 1: b <= -a).
  // Then f > 0 on [0, 1] for these coefficients, and the margin on f(1)
  // keeps every root the code below computes out of [0, 1] despite its
  // rounding: f(1) = (1 - r)(a (1 + r) + 2b) for a root r, so a root
  // within 1 + delta of 1 has |f(1)| <= 3 delta scale; f(1) > 1e-6 scale
  // puts the roots beyond 1 + 3e-7, far beyond the relative error of the
  // computed roots (a few ulps without cancellation; below 5e-8 where
  // b^2 - a cc cancels, which needs a > 0); a near-double root with
  // b^2 < a cc computed the other way lies at the vertex, beyond 1.001.
  // A linear f (|a| tiny) has its root cc / 2|b| > 1 by the same margin.
  // The magnitude bounds exclude overflow and underflow to -0 as above.
  // So this exit returns the same bits; 38% of the vertex tests of
  // blobby.xyz and 57% of v-fandisk.xyz's leave here instead of computing
  // roots (the first exit takes 16% and 22%).
  const bool secondExit = !isRay & ccOk & (std::abs(a) < 1e140) & (std::abs(b) < 1e140) &
                          ((a <= 0) | (b <= -a)) &
                          (a + 2 * b + cc > 1e-6 * (std::abs(a) + std::abs(b) + cc));
  return {a, b, cc, uu, ud, bool(firstExit | secondExit)};
}

#if defined(__SSE2__) && !defined(__EMSCRIPTEN__)
// bandTest for two segments (isRay false) in the lanes of __m128d, lane 0
// the first: vertex p, pole n, centre c and e = (d, dd) of each, sin2 of
// each. The scalar expressions in their order in each lane (see
// rootsBySelects), so the same coefficients and exits: bit 0 of `exits` the
// first's, bit 1 the second's. About half of blobby.xyz's band tests'
// instructions (~11.5 M in scalar form, the roots' as many).
struct BandPair {
  __m128d a, b, cc, uu, ud;
  int exits;
};
inline BandPair bandTest2(const double* p0, const double* p1, const double* n0, const double* n1,
                          const double* c0, const double* c1, const double* e0, const double* e1,
                          __m128d sin2) {
  auto lanes = [](const double* x0, const double* x1, int k) { return _mm_set_pd(x1[k], x0[k]); };
  __m128d u[3], n[3], d[3];
  for (int k = 0; k < 3; ++k) {
    u[k] = _mm_sub_pd(lanes(c0, c1, k), lanes(p0, p1, k));
    n[k] = lanes(n0, n1, k);
    d[k] = lanes(e0, e1, k);
  }
  const __m128d dd = lanes(e0, e1, 3);
  auto dot3 = [](const __m128d* x, const __m128d* y) {
    return _mm_add_pd(_mm_add_pd(_mm_mul_pd(x[0], y[0]), _mm_mul_pd(x[1], y[1])),
                      _mm_mul_pd(x[2], y[2]));
  };
  const __m128d un = dot3(u, n), dn = dot3(d, n), uu = dot3(u, u), ud = dot3(u, d);
  const __m128d a = _mm_sub_pd(_mm_mul_pd(dn, dn), _mm_mul_pd(sin2, dd));
  const __m128d b = _mm_sub_pd(_mm_mul_pd(un, dn), _mm_mul_pd(sin2, ud));
  const __m128d cc = _mm_sub_pd(_mm_mul_pd(un, un), _mm_mul_pd(sin2, uu));
  const __m128d zero = _mm_setzero_pd(), sign = _mm_set1_pd(-0.0);
  const __m128d big = _mm_set1_pd(1e140), small = _mm_set1_pd(1e-140);
  auto both = [](__m128d x, __m128d y) { return _mm_and_pd(x, y); };
  const __m128d absA = _mm_andnot_pd(sign, a), absB = _mm_andnot_pd(sign, b);
  const __m128d ccOk = both(_mm_cmpgt_pd(cc, small), _mm_cmplt_pd(cc, big));
  const __m128d first =
      both(both(ccOk, both(_mm_cmpge_pd(b, zero), _mm_cmplt_pd(b, big))),
           both(_mm_cmpge_pd(a, zero), _mm_cmplt_pd(a, big)));
  const __m128d f1 = _mm_add_pd(_mm_add_pd(a, _mm_mul_pd(_mm_set1_pd(2.0), b)), cc);
  const __m128d margin = _mm_mul_pd(_mm_set1_pd(1e-6), _mm_add_pd(_mm_add_pd(absA, absB), cc));
  const __m128d second =
      both(both(ccOk, both(_mm_cmplt_pd(absA, big), _mm_cmplt_pd(absB, big))),
           both(_mm_or_pd(_mm_cmple_pd(a, zero), _mm_cmple_pd(b, _mm_xor_pd(a, sign))),
                _mm_cmpgt_pd(f1, margin)));
  return {a, b, cc, uu, ud, _mm_movemask_pd(_mm_or_pd(first, second))};
}
#endif

// The reference form of the roots' part (rays and the public
// segmentMeetsCocone): a chain of branches on the coefficients.
inline bool meetsCocone(const double* p, const double* n, double sin2, const double* c,
                        const double* d, double dd, bool isRay, double& farthest2) {
  const BandTest bt = bandTest(p, n, sin2, c, d, dd, isRay);
  if (bt.exits) {
    farthest2 = 0;
    return false;
  }
  const double a = bt.a, b = bt.b, cc = bt.cc, uu = bt.uu, ud = bt.ud;
  const double tMax = isRay ? std::numeric_limits<double>::infinity() : 1.0;
  auto dist2 = [&](double t) { return uu + 2 * t * ud + t * t * dd; };
  bool hit = false;
  farthest2 = 0;
  auto take = [&](double t) {
    hit = true;
    farthest2 = std::max(farthest2, dist2(t));
  };
  if (cc <= 0) take(0.0);
  if (isRay) {
    // Unbounded part: the direction d itself lies in the band (a < 0), or
    // on its border with f decreasing.
    if (a < 0 || (a == 0 && (b < 0 || (b == 0 && cc <= 0)))) {
      farthest2 = std::numeric_limits<double>::infinity();
      return true;
    }
  } else if (a + 2 * b + cc <= 0) {
    take(1.0);
  }
  const double scale = std::abs(a) + std::abs(b) + std::abs(cc);
  if (!(scale > 0)) return hit;
  if (std::abs(a) <= 1e-14 * scale) {
    if (b != 0) {
      double t = -cc / (2 * b);
      if (t >= 0 && t <= tMax) take(t);
    }
    return hit;
  }
  const double disc = b * b - a * cc;
  if (disc < 0) return hit;
  const double s = std::sqrt(disc);
  const double q = -(b + (b >= 0 ? s : -s));
  if (q != 0) {
    double t1 = q / a, t2 = cc / q;
    if (t1 >= 0 && t1 <= tMax) take(t1);
    if (t2 >= 0 && t2 <= tMax) take(t2);
  } else {
    // b == 0 and disc == 0: a double root at t = 0.
    if (0 <= tMax) take(0.0);
  }
  return hit;
}

// x where m holds, else +0, without a branch.
inline double keepIf(bool m, double x) {
  uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  bits &= uint64_t(0) - uint64_t(m);
  std::memcpy(&x, &bits, sizeof x);
  return x;
}

// -x where m holds, else x, without a branch (negation flips the sign bit,
// for every x).
inline double flipSignIf(bool m, double x) {
  uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  bits ^= uint64_t(m) << 63;
  std::memcpy(&x, &bits, sizeof x);
  return x;
}

// meetsCocone's roots' part for a segment (t in [0, 1]) whose band test did
// not exit, as selects: every candidate t is computed (the square root and
// the three quotients; the ones the chain would not reach may be inf or NaN
// and are masked), each taken where the chain takes it. The same
// expressions, so the same bits: farthest2 is the max of the same squared
// distances (max is exact and its order does not matter here: it starts at
// +0, so a -0 is absorbed, and a NaN operand never replaces it, as in
// `take`). In the chain these tests were coin flips (about 150k of blobby's
// 213k cocone mispredictions after the exit).
inline bool segmentRoots(const BandTest& bt, double dd, double& farthest2) {
  const double a = bt.a, b = bt.b, cc = bt.cc, uu = bt.uu, ud = bt.ud;
  auto dist2 = [&](double t) { return uu + 2 * t * ud + t * t * dd; };
  const bool at0 = cc <= 0, at1 = a + 2 * b + cc <= 0;
  const double scale = std::abs(a) + std::abs(b) + std::abs(cc);
  const bool roots = scale > 0;
  const bool linear = std::abs(a) <= 1e-14 * scale;
  const double tl = -cc / (2 * b);
  const bool takeL = roots & linear & (b != 0) & (tl >= 0) & (tl <= 1.0);
  const double disc = b * b - a * cc;
  // The chain goes on when !(disc < 0), but a NaN disc gives NaN roots,
  // which it never takes: the same as stopping. The square root of +0 in
  // place of a negative or NaN disc keeps std::sqrt off its errno call.
  const bool quad = roots & !linear & (disc >= 0);
  const double s = std::sqrt(keepIf(disc >= 0, disc));
  // b >= 0 ? s : -s, as a flip of the sign bit.
  const double q = -(b + flipSignIf(!(b >= 0), s));
  const double t1 = q / a, t2 = cc / q;
  const bool q0 = q == 0;
  const bool take1 = quad & !q0 & (t1 >= 0) & (t1 <= 1.0);
  const bool take2 = quad & !q0 & (t2 >= 0) & (t2 <= 1.0);
  const bool takeD = quad & q0;  // the double root at t = 0
  double f = 0;
  f = std::max(f, keepIf(at0 | takeD, dist2(0.0)));
  f = std::max(f, keepIf(at1, dist2(1.0)));
  f = std::max(f, keepIf(takeL, dist2(tl)));
  f = std::max(f, keepIf(take1, dist2(t1)));
  f = std::max(f, keepIf(take2, dist2(t2)));
  farthest2 = f;
  return at0 | at1 | takeL | take1 | take2 | takeD;
}

// The band tests that did not exit, as columns (structure of arrays), for
// rootsBySelects.
struct PendingRoots {
  double *a, *b, *cc, *uu, *ud, *dd;
  // Entry `at` from a scalar band test.
  void put(size_t at, const BandTest& bt, double d2) const {
    a[at] = bt.a, b[at] = bt.b, cc[at] = bt.cc, uu[at] = bt.uu, ud[at] = bt.ud, dd[at] = d2;
  }
#if defined(__SSE2__) && !defined(__EMSCRIPTEN__)
  // Entries at0 and at1 from the lanes of a pair (at1 == at0 when the first
  // exits: the second's stores come after and replace it).
  void put(size_t at0, size_t at1, const BandPair& bp, double dd0, double dd1) const {
    const __m128d* x[5] = {&bp.a, &bp.b, &bp.cc, &bp.uu, &bp.ud};
    double* col[5] = {a, b, cc, uu, ud};
    for (int k = 0; k < 5; ++k) {
      _mm_storel_pd(col[k] + at0, *x[k]);
      _mm_storeh_pd(col[k] + at1, *x[k]);
    }
    dd[at0] = dd0;
    dd[at1] = dd1;
  }
#endif
};

// segmentRoots for entries [0, n) of `in`: far2[i], and hit[i] 1 or 0. With
// SSE2, two entries at a time in the lanes of __m128d: each operation is the
// scalar one in each lane (IEEE add, mul, div and sqrt round per lane as
// their scalar forms; compares give the same answers, NaN included; the
// build has no FMA contraction), in the scalar code's order, so the bits
// are segmentRoots'. The max is _mm_max_pd(y, f), (y > f) ? y : f, which is
// std::max(f, y), (f < y) ? y : f. In blobby.xyz's scan the roots took ~9 M
// of the stage's 30.8 M instructions, the square root and the three
// divisions each a long-latency operation per entry. The scalar form (wasm,
// and an odd last entry) is segmentRoots.
void rootsBySelects(const PendingRoots& in, size_t n, double* far2, uint8_t* hit) {
  size_t i = 0;
#if defined(__SSE2__) && !defined(__EMSCRIPTEN__)
  const __m128d zero = _mm_setzero_pd(), one = _mm_set1_pd(1.0), two = _mm_set1_pd(2.0);
  const __m128d sign = _mm_set1_pd(-0.0), tiny = _mm_set1_pd(1e-14);
  auto abs = [&](__m128d x) { return _mm_andnot_pd(sign, x); };
  auto both = [](__m128d x, __m128d y) { return _mm_and_pd(x, y); };
  for (; i + 2 <= n; i += 2) {
    const __m128d a = _mm_loadu_pd(in.a + i), b = _mm_loadu_pd(in.b + i);
    const __m128d cc = _mm_loadu_pd(in.cc + i), uu = _mm_loadu_pd(in.uu + i);
    const __m128d ud = _mm_loadu_pd(in.ud + i), dd = _mm_loadu_pd(in.dd + i);
    auto dist2 = [&](__m128d t) {
      return _mm_add_pd(_mm_add_pd(uu, _mm_mul_pd(_mm_mul_pd(two, t), ud)),
                        _mm_mul_pd(_mm_mul_pd(t, t), dd));
    };
    auto within = [&](__m128d t) { return both(_mm_cmpge_pd(t, zero), _mm_cmple_pd(t, one)); };
    const __m128d at0 = _mm_cmple_pd(cc, zero);
    const __m128d at1 = _mm_cmple_pd(_mm_add_pd(_mm_add_pd(a, _mm_mul_pd(two, b)), cc), zero);
    const __m128d scale = _mm_add_pd(_mm_add_pd(abs(a), abs(b)), abs(cc));
    const __m128d roots = _mm_cmpgt_pd(scale, zero);
    const __m128d linear = _mm_cmple_pd(abs(a), _mm_mul_pd(tiny, scale));
    const __m128d tl = _mm_div_pd(_mm_xor_pd(cc, sign), _mm_mul_pd(two, b));
    const __m128d takeL = both(both(both(roots, linear), _mm_cmpneq_pd(b, zero)), within(tl));
    const __m128d disc = _mm_sub_pd(_mm_mul_pd(b, b), _mm_mul_pd(a, cc));
    const __m128d discOk = _mm_cmpge_pd(disc, zero);
    const __m128d quad = both(_mm_andnot_pd(linear, roots), discOk);
    const __m128d s = _mm_sqrt_pd(both(discOk, disc));
    const __m128d flip = both(_mm_cmpnge_pd(b, zero), sign);  // !(b >= 0)
    const __m128d q = _mm_xor_pd(_mm_add_pd(b, _mm_xor_pd(s, flip)), sign);
    const __m128d t1 = _mm_div_pd(q, a), t2 = _mm_div_pd(cc, q);
    const __m128d q0 = _mm_cmpeq_pd(q, zero);
    const __m128d take1 = both(_mm_andnot_pd(q0, quad), within(t1));
    const __m128d take2 = both(_mm_andnot_pd(q0, quad), within(t2));
    const __m128d takeD = both(quad, q0);
    __m128d f = zero;
    f = _mm_max_pd(both(_mm_or_pd(at0, takeD), dist2(zero)), f);
    f = _mm_max_pd(both(at1, dist2(one)), f);
    f = _mm_max_pd(both(takeL, dist2(tl)), f);
    f = _mm_max_pd(both(take1, dist2(t1)), f);
    f = _mm_max_pd(both(take2, dist2(t2)), f);
    _mm_storeu_pd(far2 + i, f);
    const __m128d any = _mm_or_pd(_mm_or_pd(_mm_or_pd(at0, at1), _mm_or_pd(takeL, take1)),
                                  _mm_or_pd(take2, takeD));
    const int m = _mm_movemask_pd(any);
    hit[i] = uint8_t(m & 1);
    hit[i + 1] = uint8_t(m >> 1);
  }
#endif
  for (; i < n; ++i) {
    const BandTest bt{in.a[i], in.b[i], in.cc[i], in.uu[i], in.ud[i], false};
    hit[i] = uint8_t(segmentRoots(bt, in.dd[i], far2[i]));
  }
}

}  // namespace

bool segmentMeetsCocone(const double* p, const double* n, double sin2, const double* c,
                        const double* d, bool isRay, double& farthest2) {
  return meetsCocone(p, n, sin2, c, d, dot(d, d), isRay, farthest2);
}

bool segmentMeetsCoconeBySelects(const double* p, const double* n, double sin2, const double* c,
                                 const double* d, double& farthest2) {
  uint8_t hit = 0;
  segmentsMeetCoconeBySelects(1, p, n, &sin2, c, d, &farthest2, &hit);
  return hit != 0;
}

void segmentsMeetCoconeBySelects(size_t count, const double* p, const double* n,
                                 const double* sin2, const double* c, const double* d,
                                 double* farthest2, uint8_t* hit) {
  // As the scan: the band tests in pairs (an odd last one alone), those
  // that do not exit appended to columns, their roots in one batch.
  std::vector<double> col(6 * (count + 1)), far2(count + 1), edge(4 * count);
  std::vector<uint8_t> rootHit(count + 1);
  std::vector<size_t> at(count + 1);
  const PendingRoots in{&col[0],         &col[count + 1],     &col[2 * (count + 1)],
                        &col[3 * (count + 1)], &col[4 * (count + 1)], &col[5 * (count + 1)]};
  for (size_t k = 0; k < count; ++k) {
    for (int j = 0; j < 3; ++j) edge[4 * k + j] = d[3 * k + j];
    edge[4 * k + 3] = dot(d + 3 * k, d + 3 * k);
    farthest2[k] = 0;
    hit[k] = 0;
  }
  size_t numPending = 0, k = 0;
#if defined(__SSE2__) && !defined(__EMSCRIPTEN__)
  for (; k + 2 <= count; k += 2) {
    const BandPair bp =
        bandTest2(p + 3 * k, p + 3 * k + 3, n + 3 * k, n + 3 * k + 3, c + 3 * k, c + 3 * k + 3,
                  &edge[4 * k], &edge[4 * k + 4], _mm_set_pd(sin2[k + 1], sin2[k]));
    const size_t at0 = numPending, at1 = at0 + size_t(!(bp.exits & 1));
    in.put(at0, at1, bp, edge[4 * k + 3], edge[4 * k + 7]);
    at[at0] = k;
    at[at1] = k + 1;
    numPending = at1 + size_t(!(bp.exits >> 1));
  }
#endif
  for (; k < count; ++k) {
    const BandTest bt =
        bandTest(p + 3 * k, n + 3 * k, sin2[k], c + 3 * k, d + 3 * k, edge[4 * k + 3], false);
    in.put(numPending, bt, edge[4 * k + 3]);
    at[numPending] = k;
    numPending += !bt.exits;
  }
  rootsBySelects(in, numPending, far2.data(), rootHit.data());
  for (size_t i = 0; i < numPending; ++i) {
    farthest2[at[i]] = far2[i];
    hit[at[i]] = rootHit[i];
  }
}

namespace {

// Local indices of the facet opposite local vertex lv, increasing.
constexpr uint8_t kFacetLocal[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};

// The facet scan over a range of tetrahedra, one out-of-line call per block
// of at most kTierBlock (forEachBlock in reconstruct_stages.h says why: in
// one call, the whole scan ran as Liftoff code in wasm). Same facets in the
// same order, same radii: the blocks only cut the loop.
struct CoconeScan {
  const double* xyz;
  const TetMesh& tets;
  size_t numFinite;
  const std::vector<double>& centers;
  const Poles& poles;
  double sin2;

  // Tets [begin, end) of a chunk that ends at chunkEnd (the prefetch stays
  // inside the chunk); candidates appended to `facets`, squared radii
  // maximised into r2.
  CRUSTFILL_OUT_OF_LINE void run(size_t begin, size_t end, size_t chunkEnd,
                                 std::vector<uint32_t>& facets, double* r2) const {
    for (size_t t = begin; t < end; t += kGroup)
      runGroup(t, std::min(end, t + kGroup), chunkEnd, facets, r2);
  }

  // The scan in passes over a group of tets, so that no branch
  // depends on the data (each was a coin flip in one loop: the facets of a
  // tet, whether a facet is on the hull, a vertex test's exit, the roots'
  // tests, the candidate's push): the group's facets as a list of keys,
  // with the places of the inner ones and of the hull ones; each inner
  // facet's three band tests, the ones that do not exit appended to a list;
  // that list's roots as selects (rootsBySelects: two at a time in SSE2
  // lanes, from the list's columns); then the hull facets by the reference
  // test (a ray's test that does not exit is often decided by its
  // unbounded part, which the chain finds before any root: as selects the
  // rays cost more than their branches, 1.05 -> 1.32 M instructions on
  // half.xyz). Same facets in the same order, same radii (max is exact).
  static constexpr size_t kGroup = 32;
  static constexpr size_t kMaxPending = 3 * 4 * kGroup;

  // Facet key 4 t + lv: the tet, the local index, the tet's vertices, the
  // neighbour across the facet.
  struct FacetRef {
    size_t t;
    uint32_t lv;
    const uint32_t* tv;
    uint32_t nb;
  };
  FacetRef facetOf(uint32_t key) const {
    const size_t t = key >> 2;
    const uint32_t lv = key & 3;
    return {t, lv, &tets.tetVerts[4 * t], tets.tetNeighbors[4 * t + lv]};
  }

  void runGroup(size_t begin, size_t end, size_t chunkEnd, std::vector<uint32_t>& facets,
                double* r2) const {
    // Each finite facet once: from its finite side when it is a hull
    // facet, else from the tet with the smaller index (the smaller key).
    uint32_t keys[4 * kGroup], inner[4 * kGroup], hull[4 * kGroup];
    size_t numKeys = 0, numInner = 0, numHull = 0;
    for (size_t t = begin; t < end; ++t) {
      // The neighbours' centres and the vertices' poles are scattered loads
      // (cache misses at 1M points); request them a few tets ahead (for an
      // infinite neighbour, a finite centre: no branch on which).
      constexpr size_t kAhead = 16;
      if (t + kAhead < chunkEnd) {
        const uint32_t* an = &tets.tetNeighbors[4 * (t + kAhead)];
        const uint32_t* av = &tets.tetVerts[4 * (t + kAhead)];
        for (int i = 0; i < 4; ++i) {
          __builtin_prefetch(&centers[3 * std::min<size_t>(an[i], numFinite - 1)]);
          __builtin_prefetch(&poles.direction[3 * size_t(av[i])]);
        }
      }
      const uint32_t* tn = &tets.tetNeighbors[4 * t];
      for (uint32_t lv = 0; lv < 4; ++lv) {
        const bool ray = tn[lv] >= numFinite;
        const bool listed = ray | (tn[lv] > t);
        keys[numKeys] = uint32_t(4 * t + lv);
        inner[numInner] = hull[numHull] = uint32_t(numKeys);
        numInner += listed & !ray;
        numHull += ray;
        numKeys += listed;
      }
    }
    // A facet is a candidate when none of its three tests exits and the
    // roots of the others all hit. A test that exits is a miss with far2 =
    // 0, which leaves r2 as it is.
    bool candidate[4 * kGroup];
    // The tests that do not exit: their coefficients as columns (one slot
    // past the count is written by every test, a test that exits left
    // there to be overwritten), their vertex and facet.
    alignas(16) double col[6][kMaxPending];
    const PendingRoots pend{col[0], col[1], col[2], col[3], col[4], col[5]};
    uint32_t pendV[kMaxPending], pendFacet[kMaxPending];
    size_t numPending = 0;
    // The inner facets' dual edges (c + s d, s in [0, 1]: e = (d, dd), c),
    // then their vertex tests in order (inner facet i's three vertices in
    // increasing local index are tests 3i to 3i + 2), two at a time.
    double edge[4 * kGroup][4];
    const double* edgeC[4 * kGroup];
    uint32_t testV[3 * 4 * kGroup];
    for (size_t i = 0; i < numInner; ++i) {
      const uint32_t k = inner[i];
      const auto [t, lv, tv, nb] = facetOf(keys[k]);
      const double* c = &centers[3 * t];
      for (int j = 0; j < 3; ++j) edge[i][j] = centers[3 * size_t(nb) + j] - c[j];
      edge[i][3] = dot(edge[i], edge[i]);
      edgeC[i] = c;
      for (int j = 0; j < 3; ++j) testV[3 * i + j] = tv[kFacetLocal[lv][j]];
      candidate[k] = true;
    }
    const size_t numTests = 3 * numInner;
    size_t m = 0;
#if defined(__SSE2__) && !defined(__EMSCRIPTEN__)
    const __m128d sin2s = _mm_set1_pd(sin2);
    for (; m + 2 <= numTests; m += 2) {
      const size_t i0 = m / 3, i1 = (m + 1) / 3;
      const size_t v0 = testV[m], v1 = testV[m + 1];
      const BandPair bp = bandTest2(xyz + 3 * v0, xyz + 3 * v1, &poles.direction[3 * v0],
                                    &poles.direction[3 * v1], edgeC[i0], edgeC[i1], edge[i0],
                                    edge[i1], sin2s);
      const bool keep0 = !(bp.exits & 1), keep1 = !(bp.exits >> 1);
      const size_t at0 = numPending, at1 = at0 + keep0;
      pend.put(at0, at1, bp, edge[i0][3], edge[i1][3]);
      pendV[at0] = uint32_t(v0);
      pendV[at1] = uint32_t(v1);
      pendFacet[at0] = inner[i0];
      pendFacet[at1] = inner[i1];
      numPending = at1 + keep1;
      candidate[inner[i0]] &= keep0;
      candidate[inner[i1]] &= keep1;
    }
#endif
    for (; m < numTests; ++m) {
      const size_t i = m / 3, v = testV[m];
      const BandTest bt = bandTest(xyz + 3 * v, &poles.direction[3 * v], sin2, edgeC[i], edge[i],
                                   edge[i][3], false);
      pend.put(numPending, bt, edge[i][3]);
      pendV[numPending] = uint32_t(v);
      pendFacet[numPending] = inner[i];
      numPending += !bt.exits;
      candidate[inner[i]] &= !bt.exits;
    }
    alignas(16) double far2[kMaxPending];
    uint8_t hit[kMaxPending];
    rootsBySelects(pend, numPending, far2, hit);
    for (size_t i = 0; i < numPending; ++i) {
      r2[pendV[i]] = std::max(r2[pendV[i]], far2[i]);
      candidate[pendFacet[i]] &= hit[i] != 0;
    }
    // Hull facets: the ray from the finite circumcentre along the outward
    // normal, the reference test in place.
    for (size_t i = 0; i < numHull; ++i) {
      const uint32_t k = hull[i];
      const auto [t, lv, tv, nb] = facetOf(keys[k]);
      double d[3];
      hullFacetNormal(xyz, &tets.tetVerts[4 * size_t(nb)], d);
      const double dd = dot(d, d);
      bool all = true;
      for (int j = 0; j < 3; ++j) {
        const uint32_t v = tv[kFacetLocal[lv][j]];
        double far2;
        const bool hit = meetsCocone(xyz + 3 * size_t(v), &poles.direction[3 * size_t(v)], sin2,
                                     &centers[3 * t], d, dd, true, far2);
        r2[v] = std::max(r2[v], far2);
        all &= hit;
      }
      candidate[k] = all;
    }
    // The keys ascend (t ascends, then lv): appended in order. The
    // candidates are written over a list as long as the group's facets
    // and the list cut back to them.
    const size_t old = facets.size();
    facets.resize(old + numKeys);
    uint32_t* out = facets.data() + old;
    size_t n = 0;
    for (size_t k = 0; k < numKeys; ++k) {
      out[n] = keys[k];
      n += candidate[k];
    }
    facets.resize(old + n);
  }
};

}  // namespace

bool selectCoconeTriangles(const double* xyz, const TetMesh& tets, size_t numFinite,
                           const std::vector<double>& centers, const Poles& poles,
                           double coconeAngle, unsigned threads, const StageProgress& progress,
                           CoconeCandidates& out) {
  const double sin2 = std::sin(coconeAngle) * std::sin(coconeAngle);
  // Squared radii while scanning (the square root is monotone). Chunk c > 0
  // keeps its own (8 B per point), merged by max after the scan: max is
  // exact, so the result does not depend on the split. (An atomic max on
  // the shared array cost 1.5x the CPU per tet: locked instructions stall
  // the prefetched loads.)
  std::vector<double>& radius2 = out.radius;
  radius2.assign(tets.numPoints, 0.0);
  const size_t chunks = chunksFor(threads, numFinite);
  std::vector<std::vector<double>> radiusOf(chunks - 1);
  for (auto& r : radiusOf) r.assign(tets.numPoints, 0.0);
  // Chunk c's candidates; chunk 0 writes into out.facets. The chunks are
  // ranges of increasing tets, so their concatenation is sorted.
  std::vector<std::vector<uint32_t>> more(chunks - 1);
  out.facets.clear();
  // At most one candidate per finite facet; reserved pages stay unmapped
  // until used, so over-reserving costs address space only.
  const size_t perChunk = (4 * numFinite + (tets.numTets() - numFinite)) / 2 / chunks + 1;
  out.facets.reserve((4 * numFinite + (tets.numTets() - numFinite)) / 2 + 1);
  for (auto& m : more) m.reserve(perChunk + perChunk / 4);
  std::atomic<bool> stop(false);
  const CoconeScan scanner{xyz, tets, numFinite, centers, poles, sin2};
  auto scan = [&](size_t chunk, size_t begin, size_t end) {
    std::vector<uint32_t>& facets = chunk == 0 ? out.facets : more[chunk - 1];
    double* r2 = chunk == 0 ? radius2.data() : radiusOf[chunk - 1].data();
    const size_t tick = std::max<size_t>((end - begin) / 100, 4096);
    for (size_t t = begin, nextTick = begin; t < end;) {
      if (t == nextTick) {
        // Only the calling thread reports (the callback need not be thread-safe).
        if (chunk == 0 && progress && !progress(double(t - begin) / double(end - begin)))
          stop = true;
        if (stop.load(std::memory_order_relaxed)) return;
        nextTick += tick;
      }
      const size_t blockEnd = std::min({end, nextTick, t + kTierBlock});
      scanner.run(t, blockEnd, end, facets, r2);
      t = blockEnd;
    }
  };
  parallelChunks(threads, numFinite, chunks, scan);
  if (stop) return false;
  for (const auto& m : more) out.facets.insert(out.facets.end(), m.begin(), m.end());
  std::vector<std::vector<uint32_t>>().swap(more);
  mergeMaxInto(threads, radius2, radiusOf);
  parallelFor(threads, radius2.size(), [&](size_t, size_t b, size_t e) {
    for (size_t i = b; i < e; ++i) radius2[i] = std::sqrt(radius2[i]);
  });
  // Keys were pushed in increasing order (t ascends).
  CRUSTFILL_DEBUG_ASSERT(std::is_sorted(out.facets.begin(), out.facets.end()));
  if (progress && !progress(1.0)) return false;
  return true;
}

}  // namespace crustfill
