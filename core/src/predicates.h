// Geometric predicates: the only place in crustfill that decides the sign of a
// determinant. Every function here is exact (a floating-point filter with a
// proven error bound, then an exact fallback) unless its name ends in Fast.
// Fast variants may only guide a walk or a search, never decide topology.
//
// Sign conventions (docs/data-structures.md):
//   orient3d(a,b,c,d) > 0  iff  ((b-a) x (c-a)) . (d-a) > 0, i.e. d lies on
//                              the side the normal of CCW triangle abc points to.
//   orient2d(a,b,c)   > 0  iff  a,b,c turn counter-clockwise in the xy plane.
//   insphere(a,b,c,d,e) > 0 iff e lies strictly inside the sphere through
//                              a,b,c,d, for orient3d(a,b,c,d) > 0.
// Return values are -1, 0 or +1.
//
// Supported range: exactness holds while no intermediate product underflows
// or overflows, which is guaranteed for finite coordinates that are 0 or of
// magnitude in [kMinCoordinate, kMaxCoordinate]. delaunay3d checks this at
// entry.
//
// Symbolic perturbation (insphereSoS): ties (0) are broken by a simulation of
// simplicity that depends only on the points' coordinates (their
// lexicographic order), never on the order of the arguments or on input
// indices, so the Delaunay tetrahedralization of any point set is unique and
// independent of the input order. The rule is documented in predicates.cpp.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

namespace crustfill {

constexpr double kMinCoordinate = 1e-30;
constexpr double kMaxCoordinate = 1e30;

int orient2d(const double* a, const double* b, const double* c);
int orient3d(const double* a, const double* b, const double* c, const double* d);
// The same with a semi-static first stage, as insphereSoS's below:
// boxBound = orient3dBoxBound(lo, hi) of a box that holds the four points
// (the input's bounding box, once per run) bounds the float evaluation's
// error for any four points in it, so calls whose determinant clears it skip
// the per-call bound (its nine magnitudes and six maxima). The answer is the
// same as without it.
int orient3d(const double* a, const double* b, const double* c, const double* d,
             double boxBound);
double orient3dBoxBound(const double* lo, const double* hi);
int insphere(const double* a, const double* b, const double* c, const double* d, const double* e);

// Orientation in the plane obtained by dropping coordinate `axis` (0, 1 or 2):
// the exact sign of the 2D orientation of the projected points, with the
// remaining coordinates taken in cyclic order (axis+1, axis+2).
int orient2dProjected(const double* a, const double* b, const double* c, int axis);

// Perturbed insphere: the sign of insphere for the lifted points
// (p, |p|^2 + eps_p) with infinitesimal eps_p ordered by the lexicographic
// (x, y, z) order of the points (the lexicographically larger point gets the
// much larger eps). Never 0 unless all five points are coplanar, or two of
// them are equal. Antisymmetric in (a, b, c, d) like insphere.
int insphereSoS(const double* a, const double* b, const double* c, const double* d,
                const double* e);

// The same with a semi-static first stage: boxBound = insphereBoxBound(lo,
// hi) of a box that holds all five points (the bounding box of the input,
// computed once per run) bounds the float evaluation's error for any five
// points in it, so calls whose determinant clears it skip the per-call
// bound. The answer is the same as without it.
int insphereSoS(const double* a, const double* b, const double* c, const double* d,
                const double* e, double boxBound);
double insphereBoxBound(const double* lo, const double* hi);

// The same with the centre of the second dynamic stage (stage 2b, see
// predicates.cpp, insphereCentredT): any point; calls whose five points are nearly
// cospherical about it are decided there in plain doubles. The answer never
// depends on it. The overloads without it use the origin.
int insphereSoS(const double* a, const double* b, const double* c, const double* d,
                const double* e, double boxBound, const double* centre);

// The same for a run of related calls (e.g. one delaunay3d run), with an
// adaptive stage order whose state the context holds (not shared between
// threads): boxBound and centre as above. On samples of a sphere about the
// centre the per-call static bound fails on nearly every call (1M sphere:
// 98.4% of the calls go on to the dynamic stages). So after
// kInsphereMissesToSkip calls in a row that neither the box bound nor the
// per-call bound decided, the next kInsphereSkipCalls calls that the box
// bound does not decide skip the per-call bound and go straight to the
// dynamic stages; then it is tried again. (32 and 4096 moved 11k of radar's
// static decisions, 3% of its calls, to the dynamic stage; 64 and 1024 none,
// and still skip 94% of the 100k sphere's per-call bounds.) Every stage answers only when
// it is certain, so the answer is that of the overloads above; only which
// stage decides (predicateCounters) differs. One reference instead of the
// three arguments keeps every argument in a register (x86-64 SysV: six
// integer ones).
//
// squares (optional, see insphereCentredSquares): stage 2b's |p - centre|^2
// of every point p = points + 3 i as the double word (squares[2 i],
// squares[2 i + 1]), the bits the stage would compute, so that it reads them
// instead of forming five exact squares per call. With squares set, every
// point passed to insphereSoS with this context must be one of those rows.
struct InsphereContext {
  double boxBound = HUGE_VAL;
  double centre[3] = {0.0, 0.0, 0.0};
  uint32_t misses = 0;  // consecutive calls whose per-call static bound failed
  uint32_t skip = 0;    // calls left that skip it
  const double* points = nullptr;
  const double* squares = nullptr;
};
constexpr uint32_t kInsphereMissesToSkip = 64;
constexpr uint32_t kInsphereSkipCalls = 1024;
int insphereSoS(const double* a, const double* b, const double* c, const double* d,
                const double* e, InsphereContext& context);
// insphereSoS(a, b, c, d, e, context) > 0, the same calls and counters. The
// cavity search asks only this; in wasm (inlined there) insphereSoS's +-1
// from the sign bit was rebuilt and compared after the join of its stages'
// returns (V8: 7 instructions per call, against a shift for the bool).
bool insphereSoSPositive(const double* a, const double* b, const double* c, const double* d,
                         const double* e, InsphereContext& context);

// Fills squares[0 .. 2 n) with |p_i - context.centre|^2 of the points
// xyz[3 i .. 3 i + 2], i < n, as stage 2b forms them (a double word each,
// the same bits with or without FMA), and sets context.points = xyz and
// context.squares = squares (the caller keeps both alive while it uses the
// context). On sphere samples stage 2b decides most calls (1M sphere: 64%)
// and each such call formed the squares of its five points again.
void insphereCentredSquares(InsphereContext& context, const double* xyz, size_t n,
                            double* squares);

// Stage 2b alone, for tests: insphere's sign when it decides, else 0
// (allowFma as for insphereDoubleWordStage).
int insphereCentredStage(const double* a, const double* b, const double* c, const double* d,
                         const double* e, const double* centre, bool allowFma);
// The same with the context's centre and, when it has them, its squares.
int insphereCentredStage(const double* a, const double* b, const double* c, const double* d,
                         const double* e, const InsphereContext& context, bool allowFma);

// Non-robust float evaluation of orient3d's determinant (not a sign decision).
double orient3dFast(const double* a, const double* b, const double* c, const double* d);

// ((b-a) x (c-a)) . (d-a) evaluated exactly and rounded to the nearest double
// (up to a relative error of a few ulps). Nonzero whenever orient3d is.
// For circumcentres: a value, not a sign decision for topology.
double orient3dAccurate(const double* a, const double* b, const double* c, const double* d);

// orient3d's exact evaluations, for tests: the expansion arithmetic, and the
// integer one (differences to d as 62-bit integers; returns 2 when the
// inputs do not fit).
int orient3dExactExpansion(const double* a, const double* b, const double* c, const double* d);
int orient3dExactInteger(const double* a, const double* b, const double* c, const double* d);

// The exact evaluations behind insphere, for tests: the expansion arithmetic
// (always applicable), the 384-bit integer one (returns 2 when neither the
// differences to e nor the coordinates fit 62-bit integers) and the
// 768-bit one (returns 2 when the coordinates span more than 71 binades).
int insphereExactExpansion(const double* a, const double* b, const double* c, const double* d,
                           const double* e);
int insphereExactInteger(const double* a, const double* b, const double* c, const double* d,
                         const double* e);
int insphereExactWideInteger(const double* a, const double* b, const double* c, const double* d,
                             const double* e);

// Stage 1's per-call bound of insphere alone, for tests: the static filter
// decides when |det| exceeds it (in wasm with the x and y extents in lanes).
double insphereStaticBound(const double* a, const double* b, const double* c, const double* d,
                           const double* e);

// The double-word stage of insphere alone, for tests: insphere's sign when
// the stage decides, 0 when it cannot (inexact differences, or a determinant
// within its bound). allowFma = false forces Dekker's products; true uses
// hardware FMA where the CPU has it (the results must be the same).
int insphereDoubleWordStage(const double* a, const double* b, const double* c, const double* d,
                            const double* e, bool allowFma);

// How often each filter stage decided, per thread, since the last reset.
// staticFilter: semi-static bound from the coordinate extents.
// dynamicFilter: Shewchuk's permanent-based bound of the same evaluation,
// and for insphere the centred stage (lifts relative to a centre), which is
// also counted alone in insphereCentred.
// doubleWord: insphere decided in double-word arithmetic with a proven bound.
// exact: integer or expansion arithmetic. symbolic: insphereSoS ties
// resolved by SoS.
struct PredicateCounters {
  uint64_t orientCalls = 0, orientStatic = 0, orientDynamic = 0, orientExact = 0;
  uint64_t insphereCalls = 0, insphereStatic = 0, insphereDynamic = 0, insphereExact = 0;
  uint64_t insphereDoubleWord = 0;
  uint64_t insphereCentred = 0;  // the part of insphereDynamic decided by stage 2b
  uint64_t insphereSymbolic = 0;
};
PredicateCounters& predicateCounters();

}  // namespace crustfill
