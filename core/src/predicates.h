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
// Symbolic perturbation (the *SoS variants): ties (0) are broken by a
// simulation of simplicity that depends only on the points' indices, never on
// the order of the arguments' evaluation, so the Delaunay tetrahedralization
// of any point set is unique. The rule is documented in predicates.cpp.
#pragma once

#include <cstdint>

namespace crustfill {

int orient2d(const double* a, const double* b, const double* c);
int orient3d(const double* a, const double* b, const double* c, const double* d);
int insphere(const double* a, const double* b, const double* c, const double* d,
             const double* e);

// Orientation in the plane obtained by dropping coordinate `axis` (0, 1 or 2):
// the exact sign of the 2D orientation of the projected points, with the
// remaining coordinates taken in cyclic order (axis+1, axis+2).
int orient2dProjected(const double* a, const double* b, const double* c, int axis);

// Perturbed insphere: never 0 for five distinct points in general or
// degenerate position. ia..ie are the points' global indices.
int insphereSoS(const double* a, const double* b, const double* c, const double* d,
                const double* e, uint32_t ia, uint32_t ib, uint32_t ic, uint32_t id,
                uint32_t ie);

// Non-robust float evaluation of orient3d's determinant (not a sign decision).
double orient3dFast(const double* a, const double* b, const double* c, const double* d);

}  // namespace crustfill
