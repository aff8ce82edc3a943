// Exact geometric predicates: orient2d, orient3d, insphere and the
// symbolically perturbed insphereSoS.
//
// Sources:
//   J. R. Shewchuk, "Adaptive Precision Floating-Point Arithmetic and Fast
//   Robust Geometric Predicates", Discrete Comput. Geom. 18 (1997) 305-363:
//   the expansion arithmetic (two-sum, two-product by Dekker splitting,
//   zero-eliminating expansion sum and scaling) and the stage-A error bounds
//   of the determinant evaluations used below.
//   M. Joldes, J.-M. Muller, V. Popescu, "Tight and rigorous error bounds
//   for basic building blocks of double-word arithmetic", ACM TOMS 44 (2017):
//   the double-word operations of the third insphere stage and their bounds.
//   H. Edelsbrunner, E. P. Muecke, "Simulation of Simplicity", ACM TOG 9
//   (1990); O. Devillers, M. Teillaud, "Perturbations for Delaunay and
//   weighted Delaunay 3D triangulations", CGTA 44 (2011): the perturbation of
//   the lifted coordinate used by insphereSoS.
//
// Every sign is decided in up to five stages, each counted in predicateCounters():
//   1. static filter: the determinant is evaluated in doubles and compared
//      with a bound built from the largest coordinate differences only
//      (K * mx * my * mz, times the largest squared length for insphere;
//      in WebAssembly the maxima are f64x2.pmax, the same selects without
//      V8's branches: maxOf; the x and y extents of orient3d and of
//      insphere's per-call bound in the lanes of one f64x2 per point);
//      first with the same bound of the input's bounding box when the
//      caller has one (insphereBoxBound, orient3dBoxBound since session 16;
//      once per run: no per-call maxima; it decides nearly every call on
//      well-spread points). With an
//      InsphereContext (delaunay3d) the per-call bound is skipped while it
//      keeps failing (sphere samples: predicates.h); the calls it would
//      have decided then go to stage 2, whose bound is the tighter one;
//   2. dynamic filter: the same evaluation compared with Shewchuk's stage-A
//      bound on the permanent (sum of absolute values of the terms), which is
//      tighter when the terms are unbalanced;
//   2b. insphere only: the determinant with the lifts taken relative to a
//      centre (the input's box centre for delaunay3d, else the origin),
//      r_i = |p_i - o|^2 - |e - o|^2 in double words and the minors in
//      doubles, with its own proven bound (insphereCentredT). Points on a
//      sphere about o make every r_i tiny, so this decides nearly all the
//      calls that stages 1 and 2 leave on sphere samples, in about a third of
//      stage 3's instructions; counted as dynamic (and in insphereCentred).
//      With the context's squares (insphereCentredSquares: delaunay3d once
//      the stage has decided more calls than points were inserted) the
//      |p_i - o|^2 are read, the same bits, not formed again;
//   3. insphere only, when the differences to e are exact doubles (nearby
//      points; checked): the same expression in double-word arithmetic,
//      compared with a proven bound of 2^-100 times the permanent (exact
//      products by hardware FMA where the CPU has it, else Dekker). It
//      decides nearly cospherical points that are not centred on the
//      box centre (spheres elsewhere in the box) with plain double
//      operations (no 128-bit products, which WebAssembly lacks and
//      emulates slowly);
//   4. exact. For insphere, first in integer arithmetic: the differences
//      to e (or the coordinates) as integers times a common power of two,
//      the determinant in 384-bit (coordinates below 2^62) or 768-bit
//      (below 2^124) two's complement limbs; this answers nearly every exact
//      call on surface samples and lattices in a few hundred nanoseconds.
//      orient3d likewise in 192 bits (three 64-bit limbs, no branches) and
//      orient2d in 128-bit integers
//      (coplanar faces of CAD models, where the determinant is exactly zero);
//      orient3d first answers 0 without arithmetic when the four points
//      share a coordinate (an axis plane: shareACoordinate, 96% of
//      v-fandisk's exact calls).
//      Otherwise: the determinant of the
//      exact differences (each a two-component expansion) as a
//      zero-eliminated expansion, whose sign is that of its largest
//      component.
// The static constants are Shewchuk's stage-A bounds times the number of
// terms of the permanent (6 for orient3d, 24 for insphere), rounded up with a
// margin (> 1e-3 relative) that covers the rounding of the bound itself.
//
// Tie-breaking rule of insphereSoS. The lifted point of p is
// (p, |p|^2 + eps_p), eps_p > 0 infinitesimal, eps_p >> eps_q whenever p is
// lexicographically larger than q in (x, y, z). The perturbed 5x5 lifted
// determinant equals insphere + sum_r eps_r * C_r, where C_r is the cofactor
// of point r in the lift column: C_r = (-1)^(r+1) orient3d(the four other
// points in argument order), r = 0..4 for (a, b, c, d, e). When insphere is
// 0, the first nonzero C_r in decreasing lexicographic order of the points
// gives the sign. C_4 = -orient3d(a,b,c,d) is nonzero for a proper
// tetrahedron, so the answer is never 0 there. The rule uses only the
// coordinates, so the perturbed Delaunay tetrahedralization (a regular
// triangulation with infinitesimal weights -eps_p, in which every point is a
// vertex) is unique and independent of input order and index.
//
// Not supported: coordinates outside {0} U [1e-30, 1e30] in magnitude
// (intermediate products could underflow or overflow and the error bounds
// would not hold); non-finite values. Callers validate this.
#include "predicates.h"

#include <cmath>
#include <cstddef>
#include <cstring>
#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

#include "debug_assert.h"
#if defined(__wasm_simd128__)
#include <wasm_simd128.h>
#endif

namespace crustfill {
namespace {

// Unit roundoff of IEEE double (half an ulp of 1).
constexpr double kEps = 1.1102230246251565e-16;
constexpr double kSplitter = 134217729.0;  // 2^27 + 1

constexpr double kCcwBoundA = (3.0 + 16.0 * kEps) * kEps;
constexpr double kO3dBoundA = (7.0 + 56.0 * kEps) * kEps;
constexpr double kIspBoundA = (16.0 + 224.0 * kEps) * kEps;
// 6 * kO3dBoundA = 4.66294e-15 and 24 * kIspBoundA = 4.26326e-14, rounded up.
constexpr double kO3dStatic = 4.67e-15;
constexpr double kIspStatic = 4.27e-14;

thread_local PredicateCounters tCounters;

// --- error-free transformations -------------------------------------------

inline void fastTwoSum(double a, double b, double& x, double& y) {
  x = a + b;
  double bv = x - a;
  y = b - bv;
}

// twoSum, diffTail, twoDiff, split and twoProductSplit take doubles or pairs
// of them (GCC vector types, lane-wise IEEE operations: each lane rounds as
// the scalar call would), for squaredDistancePairs.
template <class T>
inline void twoSum(T a, T b, T& x, T& y) {
  x = a + b;
  T bv = x - a;
  T av = x - bv;
  T br = b - bv;
  T ar = a - av;
  y = ar + br;
}

// The rounding error of x = fl(a - b): a - b = x + diffTail(a, b, x) exactly.
template <class T>
inline T diffTail(T a, T b, T x) {
  T bv = a - x;
  T av = x + bv;
  T br = bv - b;
  T ar = a - av;
  return ar + br;
}

template <class T>
inline void twoDiff(T a, T b, T& x, T& y) {
  x = a - b;
  y = diffTail(a, b, x);
}

template <class T>
inline void split(T a, T& hi, T& lo) {
  T c = kSplitter * a;
  T abig = c - a;
  hi = c - abig;
  lo = a - hi;
}

inline void twoProductPresplit(double a, double b, double bhi, double blo, double& x, double& y) {
  x = a * b;
  double ahi, alo;
  split(a, ahi, alo);
  double err1 = x - ahi * bhi;
  double err2 = err1 - alo * bhi;
  double err3 = err2 - ahi * blo;
  y = alo * blo - err3;
}

// a * b = x + y exactly, both factors already split (Dekker).
template <class T>
inline void twoProductSplit(T a, T ahi, T alo, T b, T bhi, T blo, T& x, T& y) {
  x = a * b;
  T err1 = x - ahi * bhi;
  T err2 = err1 - alo * bhi;
  T err3 = err2 - ahi * blo;
  y = alo * blo - err3;
}

// --- double-word numbers (the third insphere stage) -----------------------
// A value hi + lo with |lo| <= ulp(hi) / 2. The three operations are those
// of Joldes, Muller, Popescu (see the header) in their forms without FMA
// (an FMA only forms the exact products, see exactProduct), each with a
// proven relative error (u = 2^-53) when nothing underflows:
// AccurateDWPlusDW <= 3u^2 + 13u^3, DWTimesFP1 <= 1.5u^2 + 4u^3,
// DWTimesDW1 <= 7u^2. Exact products of two doubles (twoProduct) enter as
// double words without error.

struct DW {
  double hi, lo;
};

inline DW dwAdd(DW x, DW y) {
  double sh, sl, th, tl, vh, vl;
  twoSum(x.hi, y.hi, sh, sl);
  twoSum(x.lo, y.lo, th, tl);
  fastTwoSum(sh, sl + th, vh, vl);
  DW z;
  fastTwoSum(vh, tl + vl, z.hi, z.lo);
  return z;
}

inline DW dwSub(DW x, DW y) {
  return dwAdd(x, DW{-y.hi, -y.lo});
}

// A factor of the exact products below: the double and, for Dekker's
// product, its split (computed once per factor).
struct Factor {
  double v, hi, lo;
};

// kFma selects how exact products are formed: Dekker's algorithm from the
// splits, or the error term from one fused multiply-add. Both give the same
// x and y (a * b - fl(a * b) is a double and both compute it exactly), so the
// choice changes the instruction count, never a result.
template <bool kFma>
inline Factor factor(double v) {
  Factor f{v, 0.0, 0.0};
  if constexpr (!kFma) split(v, f.hi, f.lo);
  return f;
}

// a * b = x + y exactly.
template <bool kFma>
inline void exactProduct(const Factor& a, const Factor& b, double& x, double& y) {
  if constexpr (kFma) {
    x = a.v * b.v;
    y = std::fma(a.v, b.v, -x);
  } else {
    twoProductSplit(a.v, a.hi, a.lo, b.v, b.hi, b.lo, x, y);
  }
}

// x * y (DWTimesFP1).
template <bool kFma>
inline DW dwTimes(DW x, const Factor& y) {
  double ch, cl1, th, tl1;
  exactProduct<kFma>(factor<kFma>(x.hi), y, ch, cl1);
  fastTwoSum(ch, x.lo * y.v, th, tl1);
  DW z;
  fastTwoSum(th, tl1 + cl1, z.hi, z.lo);
  return z;
}

// x * y (DWTimesDW1).
template <bool kFma>
inline DW dwTimes(DW x, DW y) {
  double ch, cl1;
  exactProduct<kFma>(factor<kFma>(x.hi), factor<kFma>(y.hi), ch, cl1);
  double cl2 = x.hi * y.lo + x.lo * y.hi;
  DW z;
  fastTwoSum(ch, cl1 + cl2, z.hi, z.lo);
  return z;
}

// --- expansions ------------------------------------------------------------
// An expansion is a sum of nonoverlapping doubles stored by increasing
// magnitude; zero components are eliminated, except that the zero expansion
// is the single component 0.

struct Exp {
  const double* v;
  int n;
};

// Scratch memory for the exact stage: a bump allocator reset per predicate
// call. The largest need (exact insphere) is about 150k doubles.
class Arena {
 public:
  static constexpr size_t kSize = size_t(1) << 18;
  // Uninitialized: zero-filling 2 MB cost page faults on every first use
  // (about 7 ms, noticeable on small inputs); every component is written
  // before it is read.
  Arena() : buf_(new double[kSize]) {}
  double* alloc(size_t n) {
    CRUSTFILL_DEBUG_ASSERT(used_ + n <= kSize);
    double* p = buf_.get() + used_;
    used_ += n;
    return p;
  }
  void reset() { used_ = 0; }

 private:
  std::unique_ptr<double[]> buf_;
  size_t used_ = 0;
};

Arena& arena() {
  thread_local Arena a;
  a.reset();
  return a;
}

// h = e * b. h has room for 2 * e.n components.
int scaleExpansion(Exp e, double b, double* h) {
  double bhi, blo;
  split(b, bhi, blo);
  double q, hh;
  twoProductPresplit(e.v[0], b, bhi, blo, q, hh);
  int k = 0;
  if (hh != 0.0) h[k++] = hh;
  for (int i = 1; i < e.n; ++i) {
    double p1, p0, sum;
    twoProductPresplit(e.v[i], b, bhi, blo, p1, p0);
    twoSum(q, p0, sum, hh);
    if (hh != 0.0) h[k++] = hh;
    fastTwoSum(p1, sum, q, hh);
    if (hh != 0.0) h[k++] = hh;
  }
  if (q != 0.0 || k == 0) h[k++] = q;
  return k;
}

// h = e + f (Shewchuk's fast expansion sum: merge by magnitude, then a chain
// of two-sums). h has room for e.n + f.n components.
int sumExpansions(Exp e, Exp f, double* h) {
  int i = 0, j = 0;
  auto nextSmallest = [&]() {
    if (j >= f.n || (i < e.n && std::fabs(e.v[i]) < std::fabs(f.v[j]))) return e.v[i++];
    return f.v[j++];
  };
  double q = nextSmallest();
  int k = 0;
  while (i < e.n || j < f.n) {
    double g = nextSmallest();
    double qNew, hh;
    twoSum(q, g, qNew, hh);
    q = qNew;
    if (hh != 0.0) h[k++] = hh;
  }
  if (q != 0.0 || k == 0) h[k++] = q;
  return k;
}

Exp add(Arena& ar, Exp e, Exp f) {
  double* h = ar.alloc(size_t(e.n) + size_t(f.n));
  return {h, sumExpansions(e, f, h)};
}

Exp negate(Arena& ar, Exp e) {
  double* h = ar.alloc(size_t(e.n));
  for (int i = 0; i < e.n; ++i) h[i] = -e.v[i];
  return {h, e.n};
}

Exp sub(Arena& ar, Exp e, Exp f) {
  return add(ar, e, negate(ar, f));
}

// e * f: scale the longer one by each component of the shorter and sum.
Exp mul(Arena& ar, Exp e, Exp f) {
  if (e.n < f.n) std::swap(e, f);
  size_t cap = 2 * size_t(e.n) * size_t(f.n);
  double* acc = ar.alloc(cap);
  double* other = ar.alloc(cap);
  double* scaled = ar.alloc(2 * size_t(e.n));
  int n = scaleExpansion(e, f.v[0], acc);
  for (int j = 1; j < f.n; ++j) {
    int m = scaleExpansion(e, f.v[j], scaled);
    n = sumExpansions({acc, n}, {scaled, m}, other);
    std::swap(acc, other);
  }
  return {acc, n};
}

// The exact difference a - b as a two-component expansion.
Exp diff(Arena& ar, double a, double b) {
  double* h = ar.alloc(2);
  double x, y;
  twoDiff(a, b, x, y);
  if (y != 0.0) {
    h[0] = y;
    h[1] = x;
    return {h, 2};
  }
  h[0] = x;
  return {h, 1};
}

int signOf(Exp e) {
  double top = e.v[e.n - 1];
  return top > 0.0 ? 1 : (top < 0.0 ? -1 : 0);
}

double estimate(Exp e) {
  double s = 0.0;
  for (int i = 0; i < e.n; ++i) s += e.v[i];
  return s;
}

// --- exact determinants ----------------------------------------------------

// Shewchuk's orient3d determinant (positive when d is below abc), exactly:
// adz (bdx cdy - cdx bdy) + bdz (cdx ady - adx cdy) + cdz (adx bdy - bdx ady).
Exp orient3dExactShewchuk(Arena& ar, const double* a, const double* b, const double* c,
                          const double* d) {
  Exp adx = diff(ar, a[0], d[0]), ady = diff(ar, a[1], d[1]), adz = diff(ar, a[2], d[2]);
  Exp bdx = diff(ar, b[0], d[0]), bdy = diff(ar, b[1], d[1]), bdz = diff(ar, b[2], d[2]);
  Exp cdx = diff(ar, c[0], d[0]), cdy = diff(ar, c[1], d[1]), cdz = diff(ar, c[2], d[2]);
  Exp bc = sub(ar, mul(ar, bdx, cdy), mul(ar, cdx, bdy));
  Exp ca = sub(ar, mul(ar, cdx, ady), mul(ar, adx, cdy));
  Exp ab = sub(ar, mul(ar, adx, bdy), mul(ar, bdx, ady));
  return add(ar, add(ar, mul(ar, adz, bc), mul(ar, bdz, ca)), mul(ar, cdz, ab));
}

// Shewchuk's insphere determinant (positive when e is inside for a Shewchuk-
// positive abcd), exactly, on the differences to e.
Exp insphereExactShewchuk(Arena& ar, const double* a, const double* b, const double* c,
                          const double* d, const double* e) {
  const double* p[4] = {a, b, c, d};
  Exp x[4], y[4], z[4], lift[4];
  for (int i = 0; i < 4; ++i) {
    x[i] = diff(ar, p[i][0], e[0]);
    y[i] = diff(ar, p[i][1], e[1]);
    z[i] = diff(ar, p[i][2], e[2]);
    lift[i] = add(ar, add(ar, mul(ar, x[i], x[i]), mul(ar, y[i], y[i])), mul(ar, z[i], z[i]));
  }
  // m(i, j) = x_i y_j - x_j y_i
  auto m = [&](int i, int j) { return sub(ar, mul(ar, x[i], y[j]), mul(ar, x[j], y[i])); };
  Exp ab = m(0, 1), bc = m(1, 2), cd = m(2, 3), da = m(3, 0), ac = m(0, 2), bd = m(1, 3);
  // abc = aez bc - bez ac + cez ab, and so on, as in Shewchuk's insphere.
  Exp abc = add(ar, sub(ar, mul(ar, z[0], bc), mul(ar, z[1], ac)), mul(ar, z[2], ab));
  Exp bcd = add(ar, sub(ar, mul(ar, z[1], cd), mul(ar, z[2], bd)), mul(ar, z[3], bc));
  Exp cda = add(ar, add(ar, mul(ar, z[2], da), mul(ar, z[3], ac)), mul(ar, z[0], cd));
  Exp dab = add(ar, add(ar, mul(ar, z[3], ab), mul(ar, z[0], bd)), mul(ar, z[1], da));
  // det = (dlift abc - clift dab) + (blift cda - alift bcd)
  Exp left = sub(ar, mul(ar, lift[3], abc), mul(ar, lift[2], dab));
  Exp right = sub(ar, mul(ar, lift[1], cda), mul(ar, lift[0], bcd));
  return add(ar, left, right);
}

// --- exact insphere on integers ---------------------------------------------
// When the 12 differences to e are integers times a common power of two 2^k
// (see integerDifferences), the determinant is 2^(5k) times an integer
// determinant of at most about 320 bits, computed here with 64-bit limbs.
// This is an exact evaluation like the expansion one, only cheaper: it covers
// lattices and points whose coordinates share a binade range (most surface
// samples); the rest goes to the expansions.

using U128 = unsigned __int128;
using I128 = __int128;

// N-limb two's complement integers (64-bit limbs, least significant first).
template <int N>
struct Int {
  uint64_t w[N];
};
using Wide4 = Int<4>;  // the 3x3 minors of the 384-bit path (below 2^189)
using Wide = Int<6>;   // its determinant (below 2^317)
using Big = Int<12>;   // every quantity of the 768-bit path (below 2^632)

template <int N>
Int<N> intFrom(I128 v) {
  Int<N> r;
  r.w[0] = uint64_t(U128(v));
  r.w[1] = uint64_t(U128(v) >> 64);
  uint64_t ext = v < 0 ? ~uint64_t(0) : 0;
  for (int i = 2; i < N; ++i) r.w[i] = ext;
  return r;
}

// a + b, or a - b (a + ~b + 1).
template <int N>
Int<N> intAdd(const Int<N>& a, const Int<N>& b, bool subtract = false) {
  Int<N> r;
  uint64_t carry = subtract ? 1 : 0;
  for (int i = 0; i < N; ++i) {
    U128 t = U128(a.w[i]) + (subtract ? ~b.w[i] : b.w[i]) + carry;
    r.w[i] = uint64_t(t);
    carry = uint64_t(t >> 64);
  }
  return r;
}

template <int N>
Int<N> intNeg(const Int<N>& a) {
  return intAdd(Int<N>{}, a, true);
}

template <int N>
bool intNegative(const Int<N>& a) {
  return (a.w[N - 1] >> 63) != 0;
}

template <int N>
int usedLimbs(const Int<N>& a) {
  int n = N;
  while (n > 0 && a.w[n - 1] == 0) --n;
  return n;
}

template <int N>
int intSign(const Int<N>& a) {
  if (intNegative(a)) return -1;
  return usedLimbs(a) > 0 ? 1 : 0;
}

// a * b truncated to N limbs; exact while |a b| < 2^(64 N - 1).
template <int N, int M>
Int<N> intMul(const Int<M>& a, const Int<N>& b) {
  bool neg = intNegative(a) != intNegative(b);
  Int<M> x = intNegative(a) ? intNeg(a) : a;
  Int<N> y = intNegative(b) ? intNeg(b) : b;
  int nx = usedLimbs(x), ny = usedLimbs(y);
  Int<N> r{};
  for (int j = 0; j < ny; ++j) {
    uint64_t carry = 0;
    int i = 0;
    for (; i < nx && i + j < N; ++i) {
      U128 t = U128(x.w[i]) * y.w[j] + r.w[i + j] + carry;
      r.w[i + j] = uint64_t(t);
      carry = uint64_t(t >> 64);
    }
    if (i + j < N) r.w[i + j] = carry;
  }
  return neg ? intNeg(r) : r;
}

// z * m for |z| < 2^63, |m| < 2^127 (|z m| < 2^190), by two 64x64 products.
Wide4 mulSmall(int64_t z, I128 m) {
  bool neg = (z < 0) != (m < 0);
  uint64_t uz = z < 0 ? uint64_t(0) - uint64_t(z) : uint64_t(z);
  U128 um = m < 0 ? U128(0) - U128(m) : U128(m);
  U128 lo = U128(uz) * uint64_t(um);
  U128 hi = U128(uz) * uint64_t(um >> 64);
  U128 mid = (lo >> 64) + uint64_t(hi);
  Wide4 r = {{uint64_t(lo), uint64_t(mid), uint64_t(hi >> 64) + uint64_t(mid >> 64), 0}};
  return neg ? intNeg(r) : r;
}

// a * lift for |a| < 2^190, 0 <= lift < 2^127: three limbs by two.
Wide mulLift(const Wide4& a, U128 lift) {
  bool neg = intNegative(a);
  Wide4 m = neg ? intNeg(a) : a;
  uint64_t b[2] = {uint64_t(lift), uint64_t(lift >> 64)};
  Wide r{};
  for (int j = 0; j < 2; ++j) {
    uint64_t c = 0;
    for (int i = 0; i < 3; ++i) {
      U128 t = U128(m.w[i]) * b[j] + r.w[i + j] + c;
      r.w[i + j] = uint64_t(t);
      c = uint64_t(t >> 64);
    }
    r.w[3 + j] = c;
  }
  return neg ? intNeg(r) : r;
}

// d = mant * 2^exp with odd mant (or d = 0). Exact.
void oddMantissa(double d, int64_t& mant, int& exp) {
  uint64_t bits;
  std::memcpy(&bits, &d, sizeof bits);
  int biased = int((bits >> 52) & 0x7ff);
  uint64_t m = bits & ((uint64_t(1) << 52) - 1);
  if (biased == 0 && m == 0) {
    mant = 0;
    exp = 1 << 20;
    return;
  }
  // Normal numbers only in the supported range: the implicit bit is set.
  m |= uint64_t(1) << 52;
  exp = biased - 1075;
  int tz = __builtin_ctzll(m);
  m >>= tz;
  exp += tz;
  mant = (bits >> 63) ? -int64_t(m) : int64_t(m);
}

// The values v[0..count) as integers below 2^bits in units of one power of
// two, when there is one: with 2^E <= max |v_i| < 2^(E+1), when every v_i is
// a multiple of 2^(E+1-bits), i.e. an integer after scaling by 2^(bits-1-E)
// (a power of two, so the scaling is exact). This is the condition "the
// highest bit of any value is within `bits` binades of the lowest set bit of
// all" (the unit 2^(E+1-bits) is at most that lowest set bit exactly when
// the span fits), tested without a branch per value: session 8's form, a
// mantissa and exponent split with a count of trailing zeros per value and
// a branch on each, took 577 instructions per exact orient3d call on
// v-fandisk. False when all are zero (callers handle that before) or the
// largest is below 2^-900 (outside the supported range anyway).
template <int Count>
bool scaledIntegers(const double (&v)[Count], int bits, int64_t (&out)[Count]) {
  double largest = 0.0;
  for (int i = 0; i < Count; ++i) {
    const double size = std::fabs(v[i]);
    largest = size > largest ? size : largest;  // (std::fmax is a libm call)
  }
  uint64_t b;
  std::memcpy(&b, &largest, sizeof b);
  // 2^(bits - 1 - E) with E = biased - 1023, a normal double for these
  // ranges (bits <= 62, largest in [2^-900, 2^1024)).
  const int biased = int(b >> 52);
  if (biased < 1023 - 900) return false;
  const uint64_t scaleBits = uint64_t(1023 + bits - 1 - (biased - 1023)) << 52;
  double scale;
  std::memcpy(&scale, &scaleBits, sizeof scale);
  bool integral = true;
  for (int i = 0; i < Count; ++i) {
    const double x = v[i] * scale;  // |x| < 2^bits
    const int64_t m = int64_t(x);
    integral &= double(m) == x;
    out[i] = m;
  }
  return integral;
}

// The differences p_i - e as integers below 2^62 in units of a common power
// of two, or false. First from the exact differences (when the highest bit of
// any of them is within 62 binades of the lowest set bit of all), else from
// the 15 coordinates themselves (integers below 2^61 in units of their lowest
// set bit; the differences then subtract
// exactly in 64 bits): big tetrahedra whose vertices straddle the origin give
// inexact differences but coordinates of similar binades (v-fandisk: a fifth
// of its exact orient3d calls).
template <int N>
bool integerDifferences(const double* const p[N], const double* e, I128 q[N][3]) {
  double x[3 * N];
  int64_t m[3 * N];
  bool exact = true, zero = true;
  for (int i = 0; i < N; ++i) {
    for (int k = 0; k < 3; ++k) {
      double tail;
      twoDiff(p[i][k], e[k], x[3 * i + k], tail);
      exact &= tail == 0.0;
      zero &= x[3 * i + k] == 0.0;
    }
  }
  if (exact && zero) {
    for (int i = 0; i < N; ++i) q[i][0] = q[i][1] = q[i][2] = 0;
    return true;
  }
  if (exact && scaledIntegers(x, 62, m)) {
    for (int i = 0; i < N; ++i) {
      for (int k = 0; k < 3; ++k) q[i][k] = I128(m[3 * i + k]);
    }
    return true;
  }
  // The coordinates, not all zero (the points differ from e or exact would
  // have held with zero differences).
  double coords[3 * (N + 1)];
  int64_t c[3 * (N + 1)];
  for (int i = 0; i <= N; ++i) {
    for (int k = 0; k < 3; ++k) coords[3 * i + k] = i < N ? p[i][k] : e[k];
  }
  if (!scaledIntegers(coords, 61, c)) return false;
  for (int i = 0; i < N; ++i) {
    for (int k = 0; k < 3; ++k) q[i][k] = I128(c[3 * i + k] - c[3 * N + k]);
  }
  return true;
}

// Sign of orient2d's determinant in integer arithmetic when the four
// differences to c are exact doubles within 62 binades of their common
// lowest set bit (products below 2^124, their difference below 2^125), or
// false. Collinear points of CAD faces and grids end here.
bool orient2dExactInteger(const double* a, const double* b, const double* c, int& sign) {
  const double in[4][2] = {{a[0], c[0]}, {a[1], c[1]}, {b[0], c[0]}, {b[1], c[1]}};
  double x[4];
  bool zero = true;
  for (int i = 0; i < 4; ++i) {
    double tail;
    twoDiff(in[i][0], in[i][1], x[i], tail);
    if (tail != 0.0) return false;
    zero &= x[i] == 0.0;
  }
  if (zero) {
    sign = 0;
    return true;
  }
  int64_t m[4];
  if (!scaledIntegers(x, 62, m)) return false;
  const I128 q[4] = {m[0], m[1], m[2], m[3]};
  I128 det = q[0] * q[3] - q[1] * q[2];
  sign = det > 0 ? 1 : (det < 0 ? -1 : 0);
  return true;
}

// Sign of Shewchuk's orient3d determinant in integer arithmetic, or false
// when the inputs do not fit (the same conditions as the insphere path):
// differences below 2^62, 2x2 minors below 2^125, the determinant below
// 2^189. Coplanar faces of CAD models and lattices end here, where the
// determinant is exactly zero and the filters cannot help.
//
// The determinant q0z m12 + q1z m20 + q2z m01 in 192 bits without a branch:
// each product z m as hi 2^64 + lo, lo its unsigned low limb (with m = mh
// 2^64 + ml: z ml below 2^126 and z mh below 2^123 in __int128), the three low
// limbs summed with their carries into the high part. The 256-bit limbs
// with a negation per sign (mulSmall) took 78 instructions and 1.6
// mispredicted branches per product on v-fandisk.
bool orient3dExactInteger(const double* a, const double* b, const double* c, const double* d,
                          int& sign) {
  const double* p[3] = {a, b, c};
  I128 q[3][3];
  if (!integerDifferences<3>(p, d, q)) return false;
  auto minor2 = [&](int i, int j) {
    return I128(int64_t(q[i][0])) * int64_t(q[j][1]) - I128(int64_t(q[j][0])) * int64_t(q[i][1]);
  };
  const I128 m[3] = {minor2(1, 2), minor2(2, 0), minor2(0, 1)};
  I128 hi = 0;
  U128 lo = 0;
  for (int i = 0; i < 3; ++i) {
    const I128 z = I128(int64_t(q[i][2]));
    const I128 low = z * I128(uint64_t(U128(m[i])));  // z ml
    const I128 high = z * I128(int64_t(m[i] >> 64));  // z mh
    lo += uint64_t(U128(low));
    hi += high + (low >> 64);  // the arithmetic shift: low = (low >> 64) 2^64 + its low limb
  }
  hi += I128(lo >> 64);
  const int highSign = int(hi > 0) - int(hi < 0);
  sign = highSign != 0 ? highSign : int(uint64_t(lo) != 0);
  return true;
}

// Sign of Shewchuk's insphere determinant, or false when the inputs do not
// fit the integer path.
bool insphereExactInteger(const double* a, const double* b, const double* c, const double* d,
                          const double* e, int& sign) {
  const double* p[4] = {a, b, c, d};
  // |q| < 2^62: lifts are below 2^126, 2x2 minors below 2^125, 3x3 minors
  // below 2^189 and the determinant below 2^317, within the 384 bits of Wide.
  I128 q[4][3];
  if (!integerDifferences<4>(p, e, q)) return false;
  I128 lift[4];
  for (int i = 0; i < 4; ++i) {
    lift[i] = q[i][0] * q[i][0] + q[i][1] * q[i][1] + q[i][2] * q[i][2];
  }
  // m(i, j) = x_i y_j - x_j y_i
  auto minor2 = [&](int i, int j) { return q[i][0] * q[j][1] - q[j][0] * q[i][1]; };
  I128 ab = minor2(0, 1), bc = minor2(1, 2), cd = minor2(2, 3), da = minor2(3, 0),
       ac = minor2(0, 2), bd = minor2(1, 3);
  auto z = [&](int i, I128 m) { return mulSmall(int64_t(q[i][2]), m); };
  // The same expansion as Shewchuk's insphere (see insphereExactShewchuk).
  Wide4 abc = intAdd(intAdd(z(0, bc), z(1, ac), true), z(2, ab));
  Wide4 bcd = intAdd(intAdd(z(1, cd), z(2, bd), true), z(3, bc));
  Wide4 cda = intAdd(intAdd(z(2, da), z(3, ac)), z(0, cd));
  Wide4 dab = intAdd(intAdd(z(3, ab), z(0, bd)), z(1, da));
  Wide det = intAdd(intAdd(mulLift(abc, U128(lift[3])), mulLift(dab, U128(lift[2])), true),
                    intAdd(mulLift(cda, U128(lift[1])), mulLift(bcd, U128(lift[0])), true));
  sign = intSign(det);
  return true;
}

// The same determinant for inputs the path above declines (differences not
// exact, or up to 71 binades between the coordinates' lowest bits): the 15
// coordinates become integers below 2^124 in units of their common lowest
// bit, and every product is taken in 768-bit integers (the determinant is
// below 2^632). Slower than the 384-bit path, much faster than expansions.
Big bigMul(const Big& a, const Big& b) {
  return intMul(a, b);
}
Big bigAdd(const Big& a, const Big& b) {
  return intAdd(a, b);
}
Big bigSub(const Big& a, const Big& b) {
  return intAdd(a, b, true);
}

bool insphereExactBig(const double* a, const double* b, const double* c, const double* d,
                      const double* e, int& sign) {
  const double* p[5] = {a, b, c, d, e};
  int64_t mant[5][3];
  int exps[5][3];
  int minExp = 1 << 20;
  for (int i = 0; i < 5; ++i) {
    for (int k = 0; k < 3; ++k) {
      oddMantissa(p[i][k], mant[i][k], exps[i][k]);
      if (mant[i][k] != 0 && exps[i][k] < minExp) minExp = exps[i][k];
    }
  }
  Big coord[5][3];
  for (int i = 0; i < 5; ++i) {
    for (int k = 0; k < 3; ++k) {
      if (mant[i][k] == 0) {
        coord[i][k] = intFrom<12>(0);
        continue;
      }
      int shift = exps[i][k] - minExp;
      if (shift > 71) return false;  // |mant| < 2^53: below 2^124
      coord[i][k] = intFrom<12>(I128(mant[i][k]) * (I128(1) << shift));
    }
  }
  Big q[4][3], lift[4];
  for (int i = 0; i < 4; ++i) {
    for (int k = 0; k < 3; ++k) q[i][k] = bigSub(coord[i][k], coord[4][k]);
    lift[i] = bigAdd(bigAdd(bigMul(q[i][0], q[i][0]), bigMul(q[i][1], q[i][1])),
                     bigMul(q[i][2], q[i][2]));
  }
  auto minor2 = [&](int i, int j) {
    return bigSub(bigMul(q[i][0], q[j][1]), bigMul(q[j][0], q[i][1]));
  };
  Big ab = minor2(0, 1), bc = minor2(1, 2), cd = minor2(2, 3), da = minor2(3, 0), ac = minor2(0, 2),
      bd = minor2(1, 3);
  auto z = [&](int i, const Big& m) { return bigMul(q[i][2], m); };
  Big abc = bigAdd(bigSub(z(0, bc), z(1, ac)), z(2, ab));
  Big bcd = bigAdd(bigSub(z(1, cd), z(2, bd)), z(3, bc));
  Big cda = bigAdd(bigAdd(z(2, da), z(3, ac)), z(0, cd));
  Big dab = bigAdd(bigAdd(z(3, ab), z(0, bd)), z(1, da));
  Big det = bigAdd(bigSub(bigMul(lift[3], abc), bigMul(lift[2], dab)),
                   bigSub(bigMul(lift[1], cda), bigMul(lift[0], bcd)));
  sign = intSign(det);
  return true;
}

// Third stage of insphere, for differences to e that are exact doubles (the
// usual case for the nearby points of a Delaunay test; checked here): the
// same expression as the float evaluation in double-word arithmetic. Every
// operation has relative error eta <= 8u^2 and no path of the expression
// tree has more than 7 of them (lift or 2x2 minor, times z, two sums, times
// the lift, two sums), so |computed - exact| <= ((1 + eta)^7 - 1) * P with P
// the permanent (the same expression on absolute values; Higham, "Accuracy
// and Stability of Numerical Algorithms", 2002, section 3.1). `permanent` is
// P rounded by at most 10 roundings of nonnegative sums and products, so
// 2^-100 P' = 64 u^2 P' > 56.1 u^2 P covers both. Returns Shewchuk's sign
// (as `det` in insphere), or 0 when the stage cannot decide. q holds the
// float evaluation's differences fl(p_i - e).
template <bool kFma>
__attribute__((always_inline)) inline int insphereDoubleWordT(const double* const p[4],
                                                              const double* e,
                                                              const double q[4][3],
                                                              double permanent) {
  Factor f[4][3];
  for (int i = 0; i < 4; ++i) {
    for (int k = 0; k < 3; ++k) {
      if (diffTail(p[i][k], e[k], q[i][k]) != 0.0) return 0;
      f[i][k] = factor<kFma>(q[i][k]);
    }
  }
  // Exact products of two differences.
  auto product = [&](int i, int k, int j, int l) {
    DW r;
    exactProduct<kFma>(f[i][k], f[j][l], r.hi, r.lo);
    return r;
  };
  auto minor2 = [&](int i, int j) { return dwSub(product(i, 0, j, 1), product(j, 0, i, 1)); };
  DW ab = minor2(0, 1), bc = minor2(1, 2), cd = minor2(2, 3), da = minor2(3, 0), ac = minor2(0, 2),
     bd = minor2(1, 3);
  auto z = [&](int i, DW m) { return dwTimes<kFma>(m, f[i][2]); };
  DW abc = dwAdd(dwSub(z(0, bc), z(1, ac)), z(2, ab));
  DW bcd = dwAdd(dwSub(z(1, cd), z(2, bd)), z(3, bc));
  DW cda = dwAdd(dwAdd(z(2, da), z(3, ac)), z(0, cd));
  DW dab = dwAdd(dwAdd(z(3, ab), z(0, bd)), z(1, da));
  DW lift[4];
  for (int i = 0; i < 4; ++i) {
    lift[i] = dwAdd(dwAdd(product(i, 0, i, 0), product(i, 1, i, 1)), product(i, 2, i, 2));
  }
  DW det = dwAdd(dwSub(dwTimes<kFma>(lift[3], abc), dwTimes<kFma>(lift[2], dab)),
                 dwSub(dwTimes<kFma>(lift[1], cda), dwTimes<kFma>(lift[0], bcd)));
  double bound = 0x1p-100 * permanent;
  if (det.hi > bound) return 1;
  if (-det.hi > bound) return -1;
  return 0;
}

// The permanents of the four 3x3 minors of insphere's expression (the same
// expressions on absolute values), from the differences q: mp[i] belongs to
// the minor that multiplies lift i (bcd, cda, dab, abc).
inline void minorPermanents(const double q[4][3], double mp[4]) {
  // |x_i y_j| + |x_j y_i|: the permanent of the 2x2 minor m(i, j).
  auto m2 = [&](int i, int j) {
    return std::fabs(q[i][0] * q[j][1]) + std::fabs(q[j][0] * q[i][1]);
  };
  double ab = m2(0, 1), bc = m2(1, 2), cd = m2(2, 3), da = m2(3, 0), ac = m2(0, 2), bd = m2(1, 3);
  double az = std::fabs(q[0][2]), bz = std::fabs(q[1][2]), cz = std::fabs(q[2][2]),
         dz = std::fabs(q[3][2]);
  mp[0] = cd * bz + bd * cz + bc * dz;
  mp[1] = da * cz + ac * dz + cd * az;
  mp[2] = ab * dz + bd * az + da * bz;
  mp[3] = bc * az + ac * bz + ab * cz;
}

// The permanent of insphere's expression, from the minors' permanents and
// the lifts.
inline double inspherePermanent(const double mp[4], const double lift[4]) {
  return mp[0] * lift[0] + mp[1] * lift[1] + mp[2] * lift[2] + mp[3] * lift[3];
}

// |x - o|^2 as the double word h + l, for stage 2b (insphereCentredT, where
// its error is bounded).
template <bool kFma>
inline void centredSquare(const double* x, const double* o, double& h, double& l) {
  double sh[3], low = 0.0;
  for (int k = 0; k < 3; ++k) {
    double ah, al;
    twoDiff(x[k], o[k], ah, al);
    Factor f = factor<kFma>(ah);
    double sl;
    exactProduct<kFma>(f, f, sh[k], sl);
    low += sl + 2.0 * ah * al;
  }
  double h1, e1, e2;
  twoSum(sh[0], sh[1], h1, e1);
  twoSum(h1, sh[2], h, e2);
  l = low + (e1 + e2);
}

// The double word of x = context.points + 3 i in context.squares: i = (x -
// points) / 3, a division without remainder, so the product by the inverse
// of 3 modulo 2^w (w = the bits of size_t) is exact.
inline const double* squareOf(const InsphereContext& context, const double* x) {
  constexpr size_t kInverse3 = ~size_t(0) / 3 * 2 + 1;
  static_assert(size_t(3 * kInverse3) == 1, "the inverse of 3");
  return context.squares + 2 * (size_t(x - context.points) * kInverse3);
}

// centredSquare without FMA (Dekker's products) for
// p[0..3], two points at a time in the lanes of a vector: the same IEEE
// operations in the same order per lane, so the same bits as four scalar
// calls. WebAssembly has no FMA, and on the sphere inputs this stage decides
// most insphere calls (1M sphere: 64%); in f64x2 its 12 exact squares take
// the operations of 6 (100k sphere: 1.1% fewer instructions in the whole
// Node process). Where FMA is there, two operations per square make pairs
// moot. e's square stays scalar (a third lane pair would be half empty).
typedef double Pair __attribute__((vector_size(16)));

inline void squaredDistancePairs(const double* const p[4], const double* o, double h[4],
                                 double l[4]) {
  for (int pair = 0; pair < 2; ++pair) {
    const double* x0 = p[2 * pair];
    const double* x1 = p[2 * pair + 1];
    Pair sh[3], low = {0.0, 0.0};
    for (int k = 0; k < 3; ++k) {
      const Pair x = {x0[k], x1[k]}, c = {o[k], o[k]};
      Pair ah, al, hi, lo, sl;
      twoDiff(x, c, ah, al);
      split(ah, hi, lo);
      twoProductSplit(ah, hi, lo, ah, hi, lo, sh[k], sl);
      low += sl + 2.0 * ah * al;
    }
    Pair h1, e1, hh, e2;
    twoSum(sh[0], sh[1], h1, e1);
    twoSum(h1, sh[2], hh, e2);
    const Pair ll = low + (e1 + e2);
    for (int j = 0; j < 2; ++j) h[2 * pair + j] = hh[j], l[2 * pair + j] = ll[j];
  }
}

// Stage 2b of insphere: the same determinant with the lift column
// |p_i - e|^2 replaced by r_i = |p_i - o|^2 - |e - o|^2, for a centre o of
// the caller's choice. Subtracting row e from the 5x5 lifted determinant
// gives det[p_i - e, r_i] exactly (the lifts taken relative to o), and r_i
// - |p_i - e|^2 = 2 (p_i - e) . (e - o) is a combination of the other
// columns, so the value is Shewchuk's determinant whatever o is. When the
// five points are nearly cospherical about o (samples of a sphere centred
// at o) every r_i is tiny: here r_i is formed to about u^2 |p_i - o|^2 from
// double-word squares, and the 3x3 minors M_i in doubles, so the error is
// about u |r| d^3 + u^2 d^4 (edge length d, |p - o| ~ 1) where the lifts
// |p_i - e|^2 give u d^5: the stage decides nearly every call on sphere
// samples, large tetrahedra included, and costs about a third of stage 3.
// Error bound (u = 2^-53; |x - fl(x)| <= u |fl(x)| for every rounding):
// for a point X (p_i or e), ah = fl(X - o) and al its exact tail
// (|al| <= u |ah|), |X - o|^2 = sum_k (ah^2 + 2 ah al + al^2). With A =
// sum_k ah^2 <= (1 + 3u) h (h the computed sum of the exact squares), the
// tails of the squares and of the two-sums (each <= u times its part, 5u A
// together), the products 2 ah al (<= 2u A, rounded) and al^2 (<= u^2 A,
// dropped) are summed in doubles with at most 8 roundings, so the computed
// double word h + l is within 60 u^2 A of |X - o|^2 (8 u * 7u A plus the
// dropped and rounding parts, with margin). r~ = fl(dh + fl(dl + fl(l_i -
// l_e))) for the exact difference dh + dl of the h: |r~ - r_i| <= E_r =
// u |r~| + 130 u^2 (h_i + h_e). The minors M~ from q~ = fl(p - e): 5
// roundings of the evaluation, 3 of the entries, so |M~ - M| <= E_M =
// 8.001 u Mp with Mp the minor's permanent of q~ (minorPermanents), and
// |M~| <= Mp (the same operations on absolute values, rounding is
// monotone). The final (r3 M3 - r2 M2) + (r1 M1 - r0 M0) adds 3 roundings:
// |D~ - D| <= gamma_3 sum |r~ M~| + sum (|r~| E_M + E_r |M~| + E_r E_M)
//          <= 12.01 u sum |r~| Mp + 130 u^2 sum (h_i + h_e) (|M~| + 8.01 u Mp).
// The constants below add a margin (> 1e-3 relative) for the roundings of
// the bound itself. Returns Shewchuk's sign, or 0 when the stage cannot
// decide.
//
// With context.squares the five double words are read from there
// (insphereCentredSquares formed them with centredSquare, the same
// operations, so the same bits): no exact square on the call's path.
template <bool kFma>
__attribute__((always_inline)) inline int insphereCentredT(const double* const p[4],
                                                           const double* e, const double q[4][3],
                                                           const double mp[4],
                                                           const InsphereContext& context) {
  double he, le;
  double h[4], l[4];
  if (context.squares != nullptr) {
    const double* se = squareOf(context, e);
    he = se[0], le = se[1];
    for (int i = 0; i < 4; ++i) {
      const double* si = squareOf(context, p[i]);
      h[i] = si[0], l[i] = si[1];
    }
  } else {
    const double* o = context.centre;
    centredSquare<kFma>(e, o, he, le);
    if constexpr (kFma) {
      for (int i = 0; i < 4; ++i) centredSquare<kFma>(p[i], o, h[i], l[i]);
    } else {
      squaredDistancePairs(p, o, h, l);
    }
  }
  double r[4], s[4];
  for (int i = 0; i < 4; ++i) {
    double dh, dl;
    twoDiff(h[i], he, dh, dl);
    r[i] = dh + (dl + (l[i] - le));
    s[i] = h[i] + he;
  }
  auto minor2 = [&](int i, int j) { return q[i][0] * q[j][1] - q[j][0] * q[i][1]; };
  double ab = minor2(0, 1), bc = minor2(1, 2), cd = minor2(2, 3), da = minor2(3, 0),
         ac = minor2(0, 2), bd = minor2(1, 3);
  auto z = [&](int i) { return q[i][2]; };
  // The operations of insphereFloat (the bound counts their roundings).
  double m[4];
  m[0] = z(1) * cd - z(2) * bd + z(3) * bc;  // bcd
  m[1] = z(2) * da + z(3) * ac + z(0) * cd;  // cda
  m[2] = z(3) * ab + z(0) * bd + z(1) * da;  // dab
  m[3] = z(0) * bc - z(1) * ac + z(2) * ab;  // abc
  double det = (r[3] * m[3] - r[2] * m[2]) + (r[1] * m[1] - r[0] * m[0]);
  double sumR = 0.0, sumS = 0.0;
  for (int i = 0; i < 4; ++i) {
    sumR += std::fabs(r[i]) * mp[i];
    sumS += s[i] * (std::fabs(m[i]) + 8.02 * kEps * mp[i]);
  }
  double bound = 12.03 * kEps * sumR + 131.0 * kEps * kEps * sumS;
  if (det > bound) return 1;
  if (-det > bound) return -1;
  return 0;
}

// Stages 2b and 3 (`stages`: bit 0 and bit 1): +-1 when stage 2b decides,
// +-2 when stage 3 does (Shewchuk's sign), 0 when neither.
template <bool kFma>
__attribute__((always_inline)) inline int insphereLaterStagesT(const double* const p[4],
                                                               const double* e,
                                                               const double q[4][3],
                                                               const double mp[4],
                                                               double permanent,
                                                               const InsphereContext& context,
                                                               int stages) {
  if (stages & 1) {
    int s = insphereCentredT<kFma>(p, e, q, mp, context);
    if (s != 0) return s;
  }
  if (stages & 2) return 2 * insphereDoubleWordT<kFma>(p, e, q, permanent);
  return 0;
}

// Hardware FMA where the compiler may assume it; on baseline x86-64 builds a
// clone compiled for FMA, chosen once by cpuid (the build keeps
// -ffp-contract=off, so the only fused operations are the explicit std::fma
// of exactProduct). WebAssembly has no FMA instruction: Dekker's products.
#if defined(__FMA__) || defined(__aarch64__)
int insphereLaterStages(const double* const p[4], const double* e, const double q[4][3],
                        const double mp[4], double permanent, const InsphereContext& context,
                        int stages, bool allowFma = true) {
  if (!allowFma) return insphereLaterStagesT<false>(p, e, q, mp, permanent, context, stages);
  return insphereLaterStagesT<true>(p, e, q, mp, permanent, context, stages);
}
#elif defined(__x86_64__) && defined(__GNUC__)
__attribute__((target("fma"), noinline)) int insphereLaterStagesFma(
    const double* const p[4], const double* e, const double q[4][3], const double mp[4],
    double permanent, const InsphereContext& context, int stages) {
  return insphereLaterStagesT<true>(p, e, q, mp, permanent, context, stages);
}

bool cpuHasFma() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("fma");
}

int insphereLaterStages(const double* const p[4], const double* e, const double q[4][3],
                        const double mp[4], double permanent, const InsphereContext& context,
                        int stages, bool allowFma = true) {
  static const bool hasFma = cpuHasFma();
  if (hasFma && allowFma) return insphereLaterStagesFma(p, e, q, mp, permanent, context, stages);
  return insphereLaterStagesT<false>(p, e, q, mp, permanent, context, stages);
}
#else
int insphereLaterStages(const double* const p[4], const double* e, const double q[4][3],
                        const double mp[4], double permanent, const InsphereContext& context,
                        int stages, bool /*allowFma*/ = true) {
  return insphereLaterStagesT<false>(p, e, q, mp, permanent, context, stages);
}
#endif

// a > b ? a : b. In WebAssembly as f64x2.pmax(b, a) on splats, lane 0:
// pmax(z1, z2) is z1 < z2 ? z2 : z1, the same select (NaN and signed zeros
// included), and V8 compiles it to one maxpd, while it compiled the scalar
// select to a compare and a branch, which mispredicts on values in no order
// (the static filters' extents: orient3d's three per call, two of them
// branches after LLVM paired x and y).
inline double maxOf(double a, double b) {
#if defined(__wasm_simd128__)
  return wasm_f64x2_extract_lane(wasm_f64x2_pmax(wasm_f64x2_splat(b), wasm_f64x2_splat(a)), 0);
#else
  return a > b ? a : b;
#endif
}

#if defined(__wasm_simd128__)
// (|p.x - o.x|, |p.y - o.y|) in the lanes of one f64x2, o's x and y given as
// oxy: the scalar lines' subtraction and abs, so the same bits.
inline v128_t absDiffXY(const double* p, v128_t oxy) {
  return wasm_f64x2_abs(wasm_f64x2_sub(wasm_v128_load(p), oxy));
}
#endif

inline double max3(double a, double b, double c) {
  return maxOf(maxOf(a, b), c);
}

// -1 for x > 0, +1 for x < 0 (the caller has x != 0, not NaN): Shewchuk's
// sign of a determinant turned into ours, from the sign bit, so without a
// branch (g++ turns 1 - 2 * (x > 0) back into one).
inline int signOpposite(double x) {
  uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  return int(bits >> 63) * 2 - 1;
}

inline double max4(double a, double b, double c, double d) {
  return maxOf(maxOf(a, b), maxOf(c, d));
}

// True when a, b, c, d have the same coordinate on one axis: they lie in a
// plane x, y or z = const, so the differences to d have a zero column and
// orient3d's determinant is exactly zero (a - d is 0 exactly when a = d).
// Without a branch per point. The exact stage's common case on CAD parts,
// whose hull facets lie in axis planes: 24,110 of v-fandisk's 25,050 exact
// orient3d calls (session 16), each ~600 instructions in the integer stage.
// (insphere's five points never share a coordinate in delaunay3d, whose
// tetrahedra are proper.)
inline bool shareACoordinate(const double* a, const double* b, const double* c, const double* d) {
  bool same = false;
  for (int k = 0; k < 3; ++k) same |= (a[k] == d[k]) & (b[k] == d[k]) & (c[k] == d[k]);
  return same;
}

}  // namespace

PredicateCounters& predicateCounters() {
  return tCounters;
}

int orient2d(const double* a, const double* b, const double* c) {
  double acx = a[0] - c[0], bcx = b[0] - c[0];
  double acy = a[1] - c[1], bcy = b[1] - c[1];
  double detLeft = acx * bcy;
  double detRight = acy * bcx;
  double det = detLeft - detRight;
  double bound = kCcwBoundA * (std::fabs(detLeft) + std::fabs(detRight));
  if (det > bound) return 1;
  if (-det > bound) return -1;
  int integerSign;
  if (orient2dExactInteger(a, b, c, integerSign)) return integerSign;
  Arena& ar = arena();
  Exp ex = sub(ar, mul(ar, diff(ar, a[0], c[0]), diff(ar, b[1], c[1])),
               mul(ar, diff(ar, a[1], c[1]), diff(ar, b[0], c[0])));
  return signOf(ex);
}

int orient2dProjected(const double* a, const double* b, const double* c, int axis) {
  int i = (axis + 1) % 3, j = (axis + 2) % 3;
  double pa[2] = {a[i], a[j]}, pb[2] = {b[i], b[j]}, pc[2] = {c[i], c[j]};
  return orient2d(pa, pb, pc);
}

namespace {

// The float evaluation shared by the filters of orient3d (Shewchuk's
// expression): differences to d, the six products, det.
struct Orient3dFloat {
  double adx, bdx, cdx, ady, bdy, cdy, adz, bdz, cdz;
  double bdxcdy, cdxbdy, cdxady, adxcdy, adxbdy, bdxady, det;
};

inline Orient3dFloat orient3dFloat(const double* a, const double* b, const double* c,
                                   const double* d) {
  Orient3dFloat t;
  t.adx = a[0] - d[0], t.bdx = b[0] - d[0], t.cdx = c[0] - d[0];
  t.ady = a[1] - d[1], t.bdy = b[1] - d[1], t.cdy = c[1] - d[1];
  t.adz = a[2] - d[2], t.bdz = b[2] - d[2], t.cdz = c[2] - d[2];
  t.bdxcdy = t.bdx * t.cdy, t.cdxbdy = t.cdx * t.bdy;
  t.cdxady = t.cdx * t.ady, t.adxcdy = t.adx * t.cdy;
  t.adxbdy = t.adx * t.bdy, t.bdxady = t.bdx * t.ady;
  // Shewchuk's sign: positive when d is below abc, the opposite of ours.
  t.det =
      t.adz * (t.bdxcdy - t.cdxbdy) + t.bdz * (t.cdxady - t.adxcdy) + t.cdz * (t.adxbdy - t.bdxady);
  return t;
}

// Stages 2 and 3 of orient3d, out of line (see insphereBeyondStatic).
__attribute__((noinline)) int orient3dBeyondStatic(const double* a, const double* b,
                                                   const double* c, const double* d) {
  PredicateCounters& cnt = tCounters;
  // Points in an axis plane: the dynamic filter cannot decide them (the
  // determinant and the permanent are both 0), stage 3 would find the 0.
  if (shareACoordinate(a, b, c, d)) return ++cnt.orientExact, 0;
  const Orient3dFloat t = orient3dFloat(a, b, c, d);
  double permanent = (std::fabs(t.bdxcdy) + std::fabs(t.cdxbdy)) * std::fabs(t.adz) +
                     (std::fabs(t.cdxady) + std::fabs(t.adxcdy)) * std::fabs(t.bdz) +
                     (std::fabs(t.adxbdy) + std::fabs(t.bdxady)) * std::fabs(t.cdz);
  double bound = kO3dBoundA * permanent;
  if (t.det > bound) return ++cnt.orientDynamic, -1;
  if (-t.det > bound) return ++cnt.orientDynamic, 1;
  ++cnt.orientExact;
  int integerSign;
  if (orient3dExactInteger(a, b, c, d, integerSign)) return -integerSign;
  Arena& ar = arena();
  return -signOf(orient3dExactShewchuk(ar, a, b, c, d));
}
}  // namespace

// orient3d with an optional first bound (kBox: boxBound, see
// orient3dBoxBound).
namespace {
template <bool kBox>
inline int orient3dFiltered(const double* a, const double* b, const double* c, const double* d,
                            double boxBound) {
  PredicateCounters& cnt = tCounters;
  ++cnt.orientCalls;
  const Orient3dFloat t = orient3dFloat(a, b, c, d);
  if (kBox && std::fabs(t.det) > boxBound) return ++cnt.orientStatic, signOpposite(t.det);
#if defined(__wasm_simd128__)
  // The x and y extents in the lanes of one f64x2 per point (one load, one
  // subtraction, one abs, the two maxima as maxOf's pmax): the same
  // operations as the scalar lines, so the same bits. LLVM's own code for
  // those lines splatted each magnitude for maxOf (Node: -1.5% instructions
  // on the 100k cube, 1.02-1.08x faster on radar, the torus, v-fandisk and
  // the 100k cube).
  const v128_t dxy = wasm_v128_load(d);
  const v128_t ad = absDiffXY(a, dxy);
  const v128_t bd = absDiffXY(b, dxy);
  const v128_t cd = absDiffXY(c, dxy);
  const v128_t mxy = wasm_f64x2_pmax(cd, wasm_f64x2_pmax(bd, ad));
  double mx = wasm_f64x2_extract_lane(mxy, 0), my = wasm_f64x2_extract_lane(mxy, 1);
#else
  double mx = max3(std::fabs(t.adx), std::fabs(t.bdx), std::fabs(t.cdx));
  double my = max3(std::fabs(t.ady), std::fabs(t.bdy), std::fabs(t.cdy));
#endif
  double mz = max3(std::fabs(t.adz), std::fabs(t.bdz), std::fabs(t.cdz));
  double staticBound = kO3dStatic * (mx * my * mz);
  // The sign as data, as in insphere: callers that branch on it (the walks)
  // pay the misprediction there, the conflict test of an infinite
  // tetrahedron uses it without a branch.
  if (std::fabs(t.det) > staticBound) return ++cnt.orientStatic, signOpposite(t.det);
  return orient3dBeyondStatic(a, b, c, d);
}
}  // namespace

int orient3d(const double* a, const double* b, const double* c, const double* d) {
  return orient3dFiltered<false>(a, b, c, d, 0.0);
}

int orient3d(const double* a, const double* b, const double* c, const double* d,
             double boxBound) {
  return orient3dFiltered<true>(a, b, c, d, boxBound);
}

// As insphereBoxBound: for points in the box, |fl(p_k - d_k)| <=
// fl(hi_k - lo_k), and the static bound is monotone in the extents, so the
// box's is at least every call's. On well-spread points it decides nearly
// every call (the differences of a call are a small part of the box, its
// determinant far above kO3dStatic times the box volume).
double orient3dBoxBound(const double* lo, const double* hi) {
  return kO3dStatic * ((hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]));
}

namespace {

// Pairs of doubles. Lane-wise IEEE operations: each lane rounds like the
// scalar expression it stands for, so both forms below give the same bits.
// SSE2 vectors on x86-64 (plain doubles on targets without vectors). In
// WebAssembly two scalar doubles: V8's code for the simd128 form (a lane
// insert per pair built from two loads, a lane extract per stored
// difference, shuffles for swapLanes) made the whole bench process run
// 10% more instructions on the 100k cube and the 47k torus, where this
// static filter decides nearly every insphere call, and 4% more on the
// 100k sphere (docs/benchmarks.md, "Session 7: the wasm Delaunay against
// native, function by function").
#if defined(__wasm__)
struct V2 {
  double lane[2];
  double operator[](int i) const { return lane[i]; }
};
inline V2 operator+(V2 a, V2 b) {
  return V2{{a.lane[0] + b.lane[0], a.lane[1] + b.lane[1]}};
}
inline V2 operator-(V2 a, V2 b) {
  return V2{{a.lane[0] - b.lane[0], a.lane[1] - b.lane[1]}};
}
inline V2 operator*(V2 a, V2 b) {
  return V2{{a.lane[0] * b.lane[0], a.lane[1] * b.lane[1]}};
}
inline V2 operator-(V2 a, double b) {
  return V2{{a.lane[0] - b, a.lane[1] - b}};
}
#else
typedef double V2 __attribute__((vector_size(16)));
#endif

inline V2 swapLanes(V2 v) {
  return V2{v[1], v[0]};
}

// The float evaluation of insphere's determinant (Shewchuk's expression):
// differences to e, 2x2 minors, 3x3 minors, lifts, det. The filter stages
// bound the error of exactly these operations. The differences and lifts
// stay in their lane pairs, (a, c) and (b, d): the first bound decides
// nearly every call on well-spread points, and with the rows p_i - e and
// the lifts stored as arrays up front every call paid their ~20 shuffles and
// stores (kitten: 23 instructions of the 133 per call).
struct InsphereFloat {
  V2 xe, xo, ye, yo, ze, zo;  // coordinate k of p_i - e, points (a, c) and (b, d)
  V2 liftE, liftO;            // |p_i - e|^2, the same lanes
  double det;
  // The rows p_i - e, i = a, b, c, d.
  void differences(double q[4][3]) const {
    for (int i = 0; i < 2; ++i) {
      q[2 * i][0] = xe[i], q[2 * i][1] = ye[i], q[2 * i][2] = ze[i];
      q[2 * i + 1][0] = xo[i], q[2 * i + 1][1] = yo[i], q[2 * i + 1][2] = zo[i];
    }
  }
  void lifts(double lift[4]) const {
    for (int i = 0; i < 2; ++i) lift[2 * i] = liftE[i], lift[2 * i + 1] = liftO[i];
  }
};

inline InsphereFloat insphereFloat(const double* a, const double* b, const double* c,
                                   const double* d, const double* e) {
  InsphereFloat t;
  // Differences by coordinate, points (a, c) and (b, d) in the lanes.
  V2 xe = V2{a[0], c[0]} - e[0], xo = V2{b[0], d[0]} - e[0];
  V2 ye = V2{a[1], c[1]} - e[1], yo = V2{b[1], d[1]} - e[1];
  V2 ze = V2{a[2], c[2]} - e[2], zo = V2{b[2], d[2]} - e[2];
  // The 2x2 minors m(i, j) = x_i y_j - x_j y_i, two at a time.
  V2 abCd = xe * yo - xo * ye;
  V2 bcDa = xo * swapLanes(ye) - swapLanes(xe) * yo;
  V2 acBd = V2{xe[0], xo[0]} * V2{ye[1], yo[1]} - V2{xe[1], xo[1]} * V2{ye[0], yo[0]};
  const V2 plusMinus = {1.0, -1.0};  // exact: a + b is computed as a - (-b)
  // (abc, cda) = (z0 bc - z1 ac + z2 ab, z2 da + z3 ac + z0 cd), and
  // (bcd, dab) = (z1 cd - z2 bd + z3 bc, z3 ab + z0 bd + z1 da), in
  // Shewchuk's order of operations.
  V2 abcCda = (ze * bcDa - (zo * plusMinus) * V2{acBd[0], acBd[0]}) + swapLanes(ze) * abCd;
  V2 bcdDab = (zo * swapLanes(abCd) - (swapLanes(ze) * plusMinus) * V2{acBd[1], acBd[1]}) +
              swapLanes(zo) * bcDa;
  V2 liftE = xe * xe + ye * ye + ze * ze;  // (lift a, lift c)
  V2 liftO = xo * xo + yo * yo + zo * zo;  // (lift b, lift d)
  // Shewchuk's sign: positive when e is inside for his positive orientation,
  // which is our negative one. (l3 abc - l2 dab) + (l1 cda - l0 bcd).
  V2 half = swapLanes(liftO) * abcCda - swapLanes(liftE) * swapLanes(bcdDab);
  t.det = half[0] + half[1];
  t.xe = xe, t.xo = xo, t.ye = ye, t.yo = yo, t.ze = ze, t.zo = zo;
  t.liftE = liftE, t.liftO = liftO;
  return t;
}

int insphereTie(const double* a, const double* b, const double* c, const double* d,
                const double* e);

// Stages 2 to 4 of insphere, out of line so that the static filter keeps
// its values in registers (it decides nearly every call on well-spread
// points). It takes only the determinant and the lifts (in registers); the
// differences and the minors' products are formed again here (the same
// operations, so the same values): handing over the whole evaluation by
// reference made the static filter store its 39 values on every call.
// kSoS: an exact tie is broken by insphereTie here, so the static filter's
// call is its last act (natively a jump: the filter saves no register).
template <bool kSoS>
__attribute__((noinline)) int insphereBeyondStatic(const double* a, const double* b,
                                                   const double* c, const double* d,
                                                   const double* e, double det, double lift0,
                                                   double lift1, double lift2, double lift3,
                                                   const InsphereContext& context) {
  PredicateCounters& cnt = tCounters;
  const double* p[4] = {a, b, c, d};
  const double lift[4] = {lift0, lift1, lift2, lift3};
  double q[4][3];
  for (int i = 0; i < 4; ++i) {
    for (int k = 0; k < 3; ++k) q[i][k] = p[i][k] - e[k];
  }
  double mp[4];
  minorPermanents(q, mp);
  double permanent = inspherePermanent(mp, lift);
  double bound = kIspBoundA * permanent;
  if (det > bound) return ++cnt.insphereDynamic, -1;
  if (-det > bound) return ++cnt.insphereDynamic, 1;
  int later = insphereLaterStages(p, e, q, mp, permanent, context, 3);
  if (later == 1 || later == -1) return ++cnt.insphereDynamic, ++cnt.insphereCentred, -later;
  if (later != 0) return ++cnt.insphereDoubleWord, -later / 2;
  ++cnt.insphereExact;
  int integerSign;
  if (!insphereExactInteger(a, b, c, d, e, integerSign) &&
      !insphereExactBig(a, b, c, d, e, integerSign)) {
    Arena& ar = arena();
    integerSign = signOf(insphereExactShewchuk(ar, a, b, c, d, e));
  }
  if (kSoS && integerSign == 0) return insphereTie(a, b, c, d, e);
  return -integerSign;
}

// Stage 2b about the origin, no squares: the overloads without a context.
const InsphereContext kOriginContext{};
}  // namespace

namespace {
// Stage 1's per-call bound: kIspStatic times mx my mz and the largest squared
// length, m_k the largest |p_i - e| on axis k in the order max4(a, b, c, d).
inline double insphereStaticBoundOf(const double* a, const double* b, const double* c,
                                    const double* d, const double* e, const InsphereFloat& t) {
#if defined(__wasm_simd128__)
  // The x and y extents in the lanes of one f64x2 per point, as orient3d's
  // (one load, subtraction and abs per point, max4's two levels of pmax):
  // the same operations as the scalar lines below, so the same bits. The
  // scalar form spent a lane splat and an extract on each of max4's maxima.
  const v128_t exy = wasm_v128_load(e);
  const v128_t ae = absDiffXY(a, exy);
  const v128_t be = absDiffXY(b, exy);
  const v128_t ce = absDiffXY(c, exy);
  const v128_t de = absDiffXY(d, exy);
  const v128_t mxy = wasm_f64x2_pmax(wasm_f64x2_pmax(de, ce), wasm_f64x2_pmax(be, ae));
  const double mx = wasm_f64x2_extract_lane(mxy, 0), my = wasm_f64x2_extract_lane(mxy, 1);
  const double mz = max4(std::fabs(t.ze[0]), std::fabs(t.zo[0]), std::fabs(t.ze[1]),
                         std::fabs(t.zo[1]));
#else
  (void)a, (void)b, (void)c, (void)d, (void)e;
  // The largest |p_i - e| per axis, in the order a, b, c, d (lanes 0, then 1).
  auto extent = [](V2 u, V2 v) {
    return max4(std::fabs(u[0]), std::fabs(v[0]), std::fabs(u[1]), std::fabs(v[1]));
  };
  const double mx = extent(t.xe, t.xo), my = extent(t.ye, t.yo), mz = extent(t.ze, t.zo);
#endif
  const double maxLift = mx * mx + my * my + mz * mz;
  return kIspStatic * (mx * my * mz * maxLift);
}

// insphere with an optional first bound, boxBound (see insphereBoxBound;
// +infinity when there is none), and stage 2b's centre and squares in
// `centred`. kAdaptive: the per-call static bound is skipped as `schedule`
// says (InsphereContext).
// kPositive: the answer as the bool answer > 0 (insphereSoSPositive).
template <bool kAdaptive, bool kSoS, bool kPositive = false>
inline std::conditional_t<kPositive, bool, int> insphereFiltered(
    const double* a, const double* b, const double* c, const double* d, const double* e,
    double boxBound, const InsphereContext& centred, InsphereContext* schedule) {
  // A stage's sign s as the answer: s, or whether it is +1.
  auto answer = [](int s) -> std::conditional_t<kPositive, bool, int> {
    if constexpr (kPositive) {
      return s > 0;
    } else {
      return s;
    }
  };
  PredicateCounters& cnt = tCounters;
  ++cnt.insphereCalls;
  const InsphereFloat t = insphereFloat(a, b, c, d, e);
  // Decided: the sign as data, not as a branch. Whether a tetrahedron is in
  // conflict is a coin toss to the branch predictor (kitten: 18 of the 71
  // mispredictions per point were this sign test), while whether this bound
  // decides is nearly always yes; delaunay3d's cavity search then uses the
  // answer without branching on it. (|det| > bound, det not NaN: det is one
  // of det > bound, -det > bound.)
  if (std::fabs(t.det) > boxBound) return ++cnt.insphereStatic, answer(signOpposite(t.det));
  if (kAdaptive && schedule->skip != 0) {
    --schedule->skip;
  } else {
    if (std::fabs(t.det) > insphereStaticBoundOf(a, b, c, d, e, t)) {
      if (kAdaptive) schedule->misses = 0;
      return ++cnt.insphereStatic, answer(signOpposite(t.det));
    }
    if (kAdaptive && ++schedule->misses == kInsphereMissesToSkip) {
      schedule->misses = 0;
      schedule->skip = kInsphereSkipCalls;
    }
  }
  return answer(insphereBeyondStatic<kSoS>(a, b, c, d, e, t.det, t.liftE[0], t.liftO[0],
                                           t.liftE[1], t.liftO[1], centred));
}
}  // namespace

int insphere(const double* a, const double* b, const double* c, const double* d, const double* e) {
  return insphereFiltered<false, false>(a, b, c, d, e, HUGE_VAL, kOriginContext, nullptr);
}

// For five points in the box, |fl(p_k - e_k)| <= fl(hi_k - lo_k) on each
// axis (|p_k - e_k| <= hi_k - lo_k exactly, and rounding is monotone), so mx,
// my, mz of the static filter are at most these extents, and the static
// bound, a rounded expression that is monotone in its nonnegative inputs,
// is at most the same expression of the extents.
double insphereBoxBound(const double* lo, const double* hi) {
  double ex = hi[0] - lo[0], ey = hi[1] - lo[1], ez = hi[2] - lo[2];
  double maxLift = ex * ex + ey * ey + ez * ez;
  return kIspStatic * (ex * ey * ez * maxLift);
}

// The symbolic perturbation for an exact tie (see the rule at the top).
namespace {
__attribute__((noinline)) int insphereTie(const double* a, const double* b, const double* c,
                                          const double* d, const double* e) {
  ++tCounters.insphereSymbolic;
  const double* p[5] = {a, b, c, d, e};
  int order[5] = {0, 1, 2, 3, 4};
  auto lexLess = [](const double* u, const double* v) {
    if (u[0] != v[0]) return u[0] < v[0];
    if (u[1] != v[1]) return u[1] < v[1];
    return u[2] < v[2];
  };
  // Decreasing lexicographic order (insertion sort of 5).
  for (int i = 1; i < 5; ++i) {
    for (int k = i; k > 0 && lexLess(p[order[k - 1]], p[order[k]]); --k) {
      std::swap(order[k - 1], order[k]);
    }
  }
  for (int r : order) {
    const double* q[4];
    int k = 0;
    for (int i = 0; i < 5; ++i) {
      if (i != r) q[k++] = p[i];
    }
    int o = orient3d(q[0], q[1], q[2], q[3]);
    if (o != 0) return (r % 2 == 1) ? o : -o;  // (-1)^(r+1)
  }
  return 0;
}
}  // namespace

// Under WebAssembly (the module and the bench are built with -flto) inlined
// into its caller, delaunay3d's cavity search, where the first bound decides
// nearly every call on well-spread points (the 190k torus: 99.4%): V8's wasm
// calls keep no value in a register for the caller, so the search stored the
// values it keeps live around each call and reloaded them after it (47k
// torus: 3.5% fewer instructions in the whole Node process, 100k sphere
// 1.1%). Natively the call stays (no LTO).
#if defined(__wasm__)
__attribute__((always_inline))
#endif
int insphereSoS(const double* a, const double* b, const double* c, const double* d,
                const double* e, double boxBound, const double* centre) {
  InsphereContext centred;
  for (int k = 0; k < 3; ++k) centred.centre[k] = centre[k];
  return insphereFiltered<false, true>(a, b, c, d, e, boxBound, centred, nullptr);
}

#if defined(__wasm__)
__attribute__((always_inline))
#endif
int insphereSoS(const double* a, const double* b, const double* c, const double* d,
                const double* e, InsphereContext& context) {
  return insphereFiltered<true, true>(a, b, c, d, e, context.boxBound, context, &context);
}

#if defined(__wasm__)
__attribute__((always_inline))
#endif
bool insphereSoSPositive(const double* a, const double* b, const double* c, const double* d,
                         const double* e, InsphereContext& context) {
  return insphereFiltered<true, true, true>(a, b, c, d, e, context.boxBound, context, &context);
}

int insphereSoS(const double* a, const double* b, const double* c, const double* d,
                const double* e) {
  return insphereFiltered<false, true>(a, b, c, d, e, HUGE_VAL, kOriginContext, nullptr);
}

int insphereSoS(const double* a, const double* b, const double* c, const double* d,
                const double* e, double boxBound) {
  return insphereFiltered<false, true>(a, b, c, d, e, boxBound, kOriginContext, nullptr);
}

double orient3dFast(const double* a, const double* b, const double* c, const double* d) {
  double bax = b[0] - a[0], bay = b[1] - a[1], baz = b[2] - a[2];
  double cax = c[0] - a[0], cay = c[1] - a[1], caz = c[2] - a[2];
  double dax = d[0] - a[0], day = d[1] - a[1], daz = d[2] - a[2];
  return (bay * caz - baz * cay) * dax + (baz * cax - bax * caz) * day +
         (bax * cay - bay * cax) * daz;
}

int insphereExactExpansion(const double* a, const double* b, const double* c, const double* d,
                           const double* e) {
  Arena& ar = arena();
  return -signOf(insphereExactShewchuk(ar, a, b, c, d, e));
}

int orient3dExactExpansion(const double* a, const double* b, const double* c, const double* d) {
  Arena& ar = arena();
  return -signOf(orient3dExactShewchuk(ar, a, b, c, d));
}

int orient3dExactInteger(const double* a, const double* b, const double* c, const double* d) {
  int sign;
  if (!orient3dExactInteger(a, b, c, d, sign)) return 2;
  return -sign;
}

int insphereExactInteger(const double* a, const double* b, const double* c, const double* d,
                         const double* e) {
  int sign;
  if (!insphereExactInteger(a, b, c, d, e, sign)) return 2;
  return -sign;
}

int insphereExactWideInteger(const double* a, const double* b, const double* c, const double* d,
                             const double* e) {
  int sign;
  if (!insphereExactBig(a, b, c, d, e, sign)) return 2;
  return -sign;
}

double insphereStaticBound(const double* a, const double* b, const double* c, const double* d,
                           const double* e) {
  return insphereStaticBoundOf(a, b, c, d, e, insphereFloat(a, b, c, d, e));
}

int insphereDoubleWordStage(const double* a, const double* b, const double* c, const double* d,
                            const double* e, bool allowFma) {
  const InsphereFloat t = insphereFloat(a, b, c, d, e);
  const double* p[4] = {a, b, c, d};
  double q[4][3], lift[4], mp[4];
  t.differences(q);
  t.lifts(lift);
  minorPermanents(q, mp);
  return -insphereLaterStages(p, e, q, mp, inspherePermanent(mp, lift), kOriginContext, 2,
                              allowFma) /
         2;
}

int insphereCentredStage(const double* a, const double* b, const double* c, const double* d,
                         const double* e, const InsphereContext& context, bool allowFma) {
  const InsphereFloat t = insphereFloat(a, b, c, d, e);
  const double* p[4] = {a, b, c, d};
  double q[4][3], mp[4];
  t.differences(q);
  minorPermanents(q, mp);
  return -insphereLaterStages(p, e, q, mp, 0.0, context, 1, allowFma);
}

int insphereCentredStage(const double* a, const double* b, const double* c, const double* d,
                         const double* e, const double* centre, bool allowFma) {
  InsphereContext centred;
  for (int k = 0; k < 3; ++k) centred.centre[k] = centre[k];
  return insphereCentredStage(a, b, c, d, e, centred, allowFma);
}

void insphereCentredSquares(InsphereContext& context, const double* xyz, size_t n,
                            double* squares) {
  for (size_t i = 0; i < n; ++i) {
    centredSquare<false>(xyz + 3 * i, context.centre, squares[2 * i], squares[2 * i + 1]);
  }
  context.points = xyz;
  context.squares = squares;
}

double orient3dAccurate(const double* a, const double* b, const double* c, const double* d) {
  Arena& ar = arena();
  return -estimate(orient3dExactShewchuk(ar, a, b, c, d));
}

}  // namespace crustfill
