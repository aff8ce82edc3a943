// Boundary and undersampling detection with co-cones.
//
// Source: T. K. Dey, J. Giesen, N. Leekha, R. Wenger, "Detecting boundaries
// for surface reconstruction using co-cones", Int. J. Computer Graphics and
// CAD/CAM 16 (2001); T. K. Dey, J. Giesen, "Detecting undersampling in
// surface reconstruction", SoCG 2001.
//
// A sample of a densely sampled smooth surface has a long and thin Voronoi
// cell along its normal: the cocone radius r (how far the cell reaches
// sideways) is small against the height h (how far it reaches along the
// normal). Where the surface ends or is undersampled the cell is fat. A sample
// is flagged when
//   ratio test:  r > ratio * h  (or the cell is unbounded sideways), or
//   normal test: its pole line makes an angle above `normalAngle` with the
//                pole lines of most of its ratio-passing neighbours along
//                candidate facets (a majority vote, so that samples next to a
//                sharp edge, with neighbours on both sides, are not flagged).
// Candidate facets whose three vertices are all flagged are removed, and so
// are those with a flagged vertex whose longest edge exceeds maxEdgeFactor
// times the largest nearest-neighbour distance of their vertices: those are
// the large triangles that would span an opening or an undersampled region.
// What remains there becomes a hole or boundary of the surface.
//
// Not supported: growing the interior region iteratively from seeds as in
// DGLW's full algorithm (one pass of the two tests is used); noise beyond
// what the ratio test tolerates (such samples are flagged and left out).
#include <algorithm>
#include <cmath>
#include <limits>

#include "reconstruct_stages.h"

namespace crustfill {

void detectBoundarySamples(const double* /*xyz*/, const TetMesh& tets, const Poles& poles,
                           const CoconeCandidates& candidates, const BoundaryOptions& options,
                           std::vector<uint8_t>& boundary) {
  const size_t numPoints = tets.numPoints;
  std::vector<uint8_t> ratioOk(numPoints, 0);
  for (size_t p = 0; p < numPoints; ++p) {
    const double h = poles.height[p], r = candidates.radius[p];
    ratioOk[p] = (h > 0 && std::isfinite(r) && r <= options.ratio * h) ? 1 : 0;
  }
  std::vector<uint32_t> agree(numPoints, 0), disagree(numPoints, 0);
  const double cosLimit = std::cos(options.normalAngle);
  for (uint32_t key : candidates.facets) {
    const uint32_t t = key / 4, lv = key % 4;
    uint32_t v[3], k = 0;
    for (uint32_t i = 0; i < 4; ++i)
      if (i != lv) v[k++] = tets.tetVerts[4 * size_t(t) + i];
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = v[e], b = v[(e + 1) % 3];
      if (!ratioOk[a] || !ratioOk[b]) continue;
      const double* na = &poles.direction[3 * size_t(a)];
      const double* nb = &poles.direction[3 * size_t(b)];
      const double c = std::abs(na[0] * nb[0] + na[1] * nb[1] + na[2] * nb[2]);
      if (c >= cosLimit) {
        ++agree[a];
        ++agree[b];
      } else {
        ++disagree[a];
        ++disagree[b];
      }
    }
  }
  boundary.assign(numPoints, 0);
  for (size_t p = 0; p < numPoints; ++p) {
    const bool inTets = poles.direction[3 * p] != 0 || poles.direction[3 * p + 1] != 0 ||
                        poles.direction[3 * p + 2] != 0;
    if (!inTets) continue;
    boundary[p] = (!ratioOk[p] || disagree[p] > agree[p]) ? 1 : 0;
  }
}

size_t dropBoundaryFacets(const double* xyz, const TetMesh& tets,
                          const std::vector<uint8_t>& boundary, double maxEdgeFactor,
                          std::vector<uint32_t>& facets) {
  // Nearest-neighbour distance of every sample along Delaunay edges: the
  // local sampling density.
  const size_t numPoints = tets.numPoints;
  std::vector<double> nearest2(numPoints, std::numeric_limits<double>::infinity());
  auto dist2 = [&](uint32_t a, uint32_t b) {
    const double* p = xyz + 3 * size_t(a);
    const double* q = xyz + 3 * size_t(b);
    return (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
           (p[2] - q[2]) * (p[2] - q[2]);
  };
  for (size_t t = 0; t < tets.numTets(); ++t) {
    if (tets.isInfinite(t)) continue;
    const uint32_t* v = &tets.tetVerts[4 * t];
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) {
        const double d2 = dist2(v[i], v[j]);
        nearest2[v[i]] = std::min(nearest2[v[i]], d2);
        nearest2[v[j]] = std::min(nearest2[v[j]], d2);
      }
  }
  const double factor2 = maxEdgeFactor * maxEdgeFactor;
  size_t kept = 0;
  for (uint32_t key : facets) {
    const uint32_t t = key / 4, lv = key % 4;
    uint32_t v[3], k = 0;
    for (uint32_t i = 0; i < 4; ++i)
      if (i != lv) v[k++] = tets.tetVerts[4 * size_t(t) + i];
    const int numBoundary = boundary[v[0]] + boundary[v[1]] + boundary[v[2]];
    bool drop = numBoundary == 3;
    if (!drop && numBoundary > 0) {
      // Large against the local spacing: spans an opening.
      const double scale2 = std::max({nearest2[v[0]], nearest2[v[1]], nearest2[v[2]]});
      const double longest2 = std::max({dist2(v[0], v[1]), dist2(v[1], v[2]), dist2(v[2], v[0])});
      drop = longest2 > factor2 * scale2;
    }
    if (!drop) facets[kept++] = key;
  }
  const size_t removed = facets.size() - kept;
  facets.resize(kept);
  return removed;
}

}  // namespace crustfill
