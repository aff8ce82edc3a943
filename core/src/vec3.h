// Small vector helpers shared by the reconstruction stages and the hole
// stages. Values for angles, areas and scores, never sign decisions (those
// are predicates.h's).
#pragma once

#include <cmath>

namespace crustfill {

// n = (b - a) x (c - a); returns |n| (twice the area of abc).
inline double crossAt(const double* a, const double* b, const double* c, double* n) {
  const double e[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double f[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  n[0] = e[1] * f[2] - e[2] * f[1];
  n[1] = e[2] * f[0] - e[0] * f[2];
  n[2] = e[0] * f[1] - e[1] * f[0];
  return std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
}

}  // namespace crustfill
