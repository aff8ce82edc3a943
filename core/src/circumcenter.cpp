// Circumcentres of the tetrahedra of a TetMesh (the Voronoi vertices), and
// the outward unit normals of hull facets for infinite tetrahedra (the
// directions of the Voronoi rays).
//
// Formulation (e.g. J. R. Shewchuk, "Lecture notes on geometric robustness",
// 2013, sec. on circumcentres): relative to vertex a, with b' = b - a,
// c' = c - a, d' = d - a,
//   centre = a + (|b'|^2 (c' x d') + |c'|^2 (d' x b') + |d'|^2 (b' x c'))
//                / (2 b' . (c' x d')).
// Working relative to a keeps the numerator's error relative to the
// tetrahedron's size, not to the coordinates' magnitude. The denominator is
// the orient3d determinant, taken from predicates.cpp evaluated exactly and
// rounded (orient3dAccurate), so it is nonzero for every positively oriented
// tetrahedron and accurate even for flat slivers; their centres are far away
// but finite and correct to the precision of the numerator.
//
// Not supported: meshes that fail validateTetMesh (degenerate finite
// tetrahedra would give non-finite centres).
#include <cmath>
#include <vector>

#include "crustfill/crustfill.h"
#include "parallel.h"
#include "predicates.h"
#include "reconstruct_stages.h"
#include "tet_mesh.h"

namespace crustfill {

void hullFacetNormal(const double* xyz, const uint32_t* v, double* out) {
  const int k = tet::infinitePosition(v);
  const double* a = tet::point(xyz, v[tet::kFaceVertex[k][0]]);
  const double* b = tet::point(xyz, v[tet::kFaceVertex[k][1]]);
  const double* c = tet::point(xyz, v[tet::kFaceVertex[k][2]]);
  double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  double w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
  double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  for (int i = 0; i < 3; ++i) out[i] = len > 0.0 ? n[i] / len : 0.0;
}

namespace {

// `exact`: the denominator is orient3dAccurate (the exact determinant,
// rounded). Otherwise the floating-point triple product is used when
// Shewchuk's forward error bound for it (7.0000000000000062 * 2^-53 times
// the permanent, "Adaptive precision floating-point arithmetic and fast
// robust geometric predicates", 1997) certifies a relative error below
// 2^-30 (about 1e-9; the actual error is a few ulps), which holds for all
// but slivers; those take the exact value. On CGAL's sample scans (the bench data) at
// most 18 tetrahedra in 63,000 need it, so small inputs rarely pay for the
// exact arithmetic's setup. A value, not a sign decision: the exact fallback
// keeps it nonzero and correctly signed.
void finiteCircumcenter(const double* xyz, const uint32_t* v, bool exact, double* out) {
  const double* a = tet::point(xyz, v[0]);
  const double* b = tet::point(xyz, v[1]);
  const double* c = tet::point(xyz, v[2]);
  const double* d = tet::point(xyz, v[3]);
  double bx = b[0] - a[0], by = b[1] - a[1], bz = b[2] - a[2];
  double cx = c[0] - a[0], cy = c[1] - a[1], cz = c[2] - a[2];
  double dx = d[0] - a[0], dy = d[1] - a[1], dz = d[2] - a[2];
  double lb = bx * bx + by * by + bz * bz;
  double lc = cx * cx + cy * cy + cz * cz;
  double ld = dx * dx + dy * dy + dz * dz;
  double cdx = cy * dz - cz * dy, cdy = cz * dx - cx * dz, cdz = cx * dy - cy * dx;
  double dbx = dy * bz - dz * by, dby = dz * bx - dx * bz, dbz = dx * by - dy * bx;
  double bcx = by * cz - bz * cy, bcy = bz * cx - bx * cz, bcz = bx * cy - by * cx;
  double det = 0;
  if (!exact) {
    det = bx * cdx + by * cdy + bz * cdz;
    const double permanent = std::abs(bx) * (std::abs(cy * dz) + std::abs(cz * dy)) +
                             std::abs(by) * (std::abs(cz * dx) + std::abs(cx * dz)) +
                             std::abs(bz) * (std::abs(cx * dy) + std::abs(cy * dx));
    // |error| <= 7.0000000000000062 * 2^-53 * permanent <= 2^-30 |det|.
    if (!(std::abs(det) * 9.3132257461547852e-10 >=
          7.0000000000000062 * 1.1102230246251565e-16 * permanent))
      exact = true;
  }
  if (exact) det = orient3dAccurate(a, b, c, d);
  double scale = 0.5 / det;
  out[0] = a[0] + (lb * cdx + lc * dbx + ld * bcx) * scale;
  out[1] = a[1] + (lb * cdy + lc * dby + ld * bcy) * scale;
  out[2] = a[2] + (lb * cdz + lc * dbz + ld * bcz) * scale;
}

}  // namespace

void tetCircumcenters(const double* xyz, const TetMesh& tets, std::vector<double>& centers) {
  const size_t numTets = tets.numTets();
  centers.assign(3 * numTets, 0.0);
  for (size_t t = 0; t < numTets; ++t) {
    const uint32_t* v = &tets.tetVerts[4 * t];
    if (tet::infinitePosition(v) >= 0)
      hullFacetNormal(xyz, v, &centers[3 * t]);
    else
      finiteCircumcenter(xyz, v, true, &centers[3 * t]);
  }
}

void finiteCircumcenters(const double* xyz, const TetMesh& tets, size_t numFinite,
                         std::vector<double>& centers, unsigned threads) {
  // Keeps the block when `centers` has the capacity (the storage
  // renumberForLocality hands over, spatial_renumber.h): every value is
  // written below.
  centers.resize(3 * numFinite);
  parallelFor(threads, numFinite, [&](size_t, size_t begin, size_t end) {
    forEachBlock(begin, end, [&](size_t b, size_t e) CRUSTFILL_OUT_OF_LINE {
      for (size_t t = b; t < e; ++t)
        finiteCircumcenter(xyz, &tets.tetVerts[4 * t], false, &centers[3 * t]);
    });
  });
}

}  // namespace crustfill
