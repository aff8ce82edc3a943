// Voronoi poles of the samples.
//
// Sources: N. Amenta, M. Bern, M. Kamvysselis, "A new Voronoi-based surface
// reconstruction algorithm", SIGGRAPH 1998 (poles); N. Amenta, S. Choi,
// T. K. Dey, N. Leekha, "A simple algorithm for homeomorphic surface
// reconstruction", SoCG 2000 (the pole vector as the normal estimate);
// T. K. Dey, J. Giesen, N. Leekha, R. Wenger, "Detecting boundaries for
// surface reconstruction using co-cones", 2001 (the height |p- - p|).
//
// The Voronoi cell of a sample p has as vertices the circumcentres of the
// Delaunay tetrahedra incident to p. The positive pole p+ is the farthest of
// them; a sample on the convex hull has an unbounded cell and its pole is at
// infinity, in the direction of the mean outward normal of its hull facets.
// The negative pole p- is the farthest Voronoi vertex v on the other side,
// (v - p).(p+ - p) < 0.
//
// Not supported: weighting the hull normals by facet angle (a plain mean of
// unit normals is used); poles of merged duplicates (they get a zero vector).
#include <algorithm>
#include <cmath>

#include "reconstruct_stages.h"

namespace crustfill {

void buildIncidentTets(const TetMesh& tets, IncidentTets& out) {
  const size_t numPoints = tets.numPoints, numTets = tets.numTets();
  out.offset.assign(numPoints + 1, 0);
  for (size_t k = 0; k < 4 * numTets; ++k) {
    uint32_t v = tets.tetVerts[k];
    if (v != kInfiniteVertex) ++out.offset[v + 1];
  }
  for (size_t p = 0; p < numPoints; ++p) out.offset[p + 1] += out.offset[p];
  out.tets.resize(out.offset[numPoints]);
  std::vector<uint32_t> fill(out.offset.begin(), out.offset.end() - 1);
  for (size_t k = 0; k < 4 * numTets; ++k) {
    uint32_t v = tets.tetVerts[k];
    if (v != kInfiniteVertex) out.tets[fill[v]++] = uint32_t(k / 4);
  }
}

void computeVoronoiPoles(const double* xyz, const TetMesh& tets, const std::vector<double>& centers,
                         const IncidentTets& incident, Poles& out) {
  const size_t numPoints = tets.numPoints;
  out.direction.assign(3 * numPoints, 0.0);
  out.height.assign(numPoints, 0.0);
  out.onHull.assign(numPoints, 0);
  for (size_t p = 0; p < numPoints; ++p) {
    const double* pp = xyz + 3 * p;
    double dir[3] = {0, 0, 0};
    double best = -1;
    bool hull = false;
    for (uint32_t k = incident.offset[p]; k < incident.offset[p + 1]; ++k) {
      uint32_t t = incident.tets[k];
      const double* c = &centers[3 * size_t(t)];
      if (tets.isInfinite(t)) {
        // `c` is the unit outward normal of the hull facet.
        if (!hull) dir[0] = dir[1] = dir[2] = 0;
        hull = true;
        for (int i = 0; i < 3; ++i) dir[i] += c[i];
      } else if (!hull) {
        double d[3] = {c[0] - pp[0], c[1] - pp[1], c[2] - pp[2]};
        double d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        if (d2 > best) {
          best = d2;
          for (int i = 0; i < 3; ++i) dir[i] = d[i];
        }
      }
    }
    double len = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
    if (hull && !(len > 0)) {
      // Hull normals that cancel (a needle-like hull corner): fall back to
      // the farthest finite Voronoi vertex.
      best = -1;
      for (uint32_t k = incident.offset[p]; k < incident.offset[p + 1]; ++k) {
        uint32_t t = incident.tets[k];
        if (tets.isInfinite(t)) continue;
        const double* c = &centers[3 * size_t(t)];
        double d[3] = {c[0] - pp[0], c[1] - pp[1], c[2] - pp[2]};
        double d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        if (d2 > best) {
          best = d2;
          for (int i = 0; i < 3; ++i) dir[i] = d[i];
        }
      }
      len = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
    }
    out.onHull[p] = hull ? 1 : 0;
    if (!(len > 0)) continue;  // in no tetrahedron
    for (int i = 0; i < 3; ++i) dir[i] /= len;
    double far2 = 0;
    for (uint32_t k = incident.offset[p]; k < incident.offset[p + 1]; ++k) {
      uint32_t t = incident.tets[k];
      if (tets.isInfinite(t)) continue;
      const double* c = &centers[3 * size_t(t)];
      double d[3] = {c[0] - pp[0], c[1] - pp[1], c[2] - pp[2]};
      if (d[0] * dir[0] + d[1] * dir[1] + d[2] * dir[2] >= 0) continue;
      far2 = std::max(far2, d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    }
    for (int i = 0; i < 3; ++i) out.direction[3 * p + i] = dir[i];
    out.height[p] = std::sqrt(far2);
  }
}

}  // namespace crustfill
