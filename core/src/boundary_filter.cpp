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
//                sharp edge, with neighbours on both sides, are not flagged),
//                or
//   uniformity:  it is a vertex of a candidate whose longest edge exceeds
//                `undersampledEdgeFactor` times the spacing of each of its
//                three vertices (flagUndersampledRims).
// The ratio test only sees openings that are wide against the local feature
// size: the rim samples of a hole narrower than the distance to the medial
// axis (a 0.6-wide patch cut out of a torus tube of radius 0.4) have cells
// that reach about as far into the hole as along the normal, and the facets
// across the hole pass the cocone test (bench/web-bench-data.mjs: all three
// holes were spanned, one sample flagged). Dey and Giesen's undersampling
// detection assumes a locally uniform sampling; under that assumption a
// candidate many times longer than the spacing at all its vertices spans
// an undersampled region, so its vertices are rim samples.
// Candidate facets whose three vertices are all flagged are removed, and so
// are those with a flagged vertex whose longest edge exceeds maxEdgeFactor
// times the largest nearest-neighbour distance of their vertices: those are
// the large triangles that would span an opening or an undersampled region.
// What remains there becomes a hole or boundary of the surface; the later
// stages do not cross border edges between two flagged samples with large
// triangles (gap closing, advancing front).
//
// Not supported: growing the interior region iteratively from seeds as in
// DGLW's full algorithm (one pass of the tests is used); noise beyond what
// the ratio test tolerates (such samples are flagged and left out); sampling
// that is not locally uniform: where the density changes by more than
// `undersampledEdgeFactor` within one triangle, the rule takes the change
// for a hole (on hippo2.ply it opens two such places, docs/benchmarks.md:
// there a single-view scan's patches are separated by depth jumps 16-21
// mean edges wide with no sample in them, which AFSR spans by walls seen
// edge-on; docs/reconstruction.md).
#include <algorithm>
#include <cmath>
#include <limits>

#include "reconstruct_stages.h"

namespace crustfill {

namespace {

double dist2(const double* xyz, uint32_t a, uint32_t b) {
  const double* p = xyz + 3 * size_t(a);
  const double* q = xyz + 3 * size_t(b);
  return (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
         (p[2] - q[2]) * (p[2] - q[2]);
}

double longestEdge2(const double* xyz, const uint32_t* v) {
  return std::max({dist2(xyz, v[0], v[1]), dist2(xyz, v[1], v[2]), dist2(xyz, v[2], v[0])});
}

// Is the candidate with vertices v longer than `factor` times the largest
// spacing of its vertices (`spacing2`, squared, per sample)? Both rules of
// this file: the uniformity test with the candidate spacing, and
// dropBoundaryFacets' second rule with the nearest-neighbour distance.
bool spansOpening(const double* xyz, const std::vector<double>& spacing2, double factor,
                  const uint32_t* v) {
  const double scale2 = std::max({spacing2[v[0]], spacing2[v[1]], spacing2[v[2]]});
  return longestEdge2(xyz, v) > factor * factor * scale2;
}

// Local-uniformity rule (see the file comment): flags the three vertices of
// every candidate whose longest edge exceeds `factor` times the spacing of
// each of them. The spacing of a sample is the longest edge of its second
// smallest candidate: a sample whose smallest candidate is a sliver among
// near-duplicate points (radar.xyz has pairs 0.01 mean edges apart) keeps
// the spacing of its other neighbours (measured at factor 6 without the
// growth below, docs/reconstruction.md: radar.xyz got 20 loops with the
// smallest candidate, 5 with the second smallest). The flags are the
// closure of the two rules, so the order of the candidates does not matter.
void flagUndersampledRims(const double* xyz, const TetMesh& tets,
                          const std::vector<uint32_t>& facets, double factor, double maxEdgeFactor,
                          std::vector<uint8_t>& boundary) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> smallest2(tets.numPoints, inf), spacing2(tets.numPoints, inf);
  for (uint32_t key : facets) {
    uint32_t v[3];
    facetVertices(tets, key, v);
    const double l2 = longestEdge2(xyz, v);
    // The two smallest so far by min and max, not branches on the
    // comparisons (data: 15k mispredictions on blobby.xyz); the same values
    // for lengths that are not NaN (finite points).
    for (uint32_t u : v) {
      spacing2[u] = std::min(spacing2[u], std::max(smallest2[u], l2));
      smallest2[u] = std::min(smallest2[u], l2);
    }
  }
  std::vector<uint32_t> work;  // flagged samples whose candidates are still to be seen
  auto flag = [&](const uint32_t* v) {
    for (int i = 0; i < 3; ++i)
      if (!boundary[v[i]]) {
        boundary[v[i]] = 1;
        work.push_back(v[i]);
      }
  };
  for (uint32_t key : facets) {
    uint32_t v[3];
    facetVertices(tets, key, v);
    if (spansOpening(xyz, spacing2, factor, v)) flag(v);
  }
  if (work.empty()) return;
  // The candidates dropBoundaryFacets will remove next to these samples
  // (spansOpening) open the hole further; their vertices are on its rim
  // too. Without them the rim keeps unflagged samples, across which the gap
  // closing grows the surface back over the hole by 2x steps (measured on
  // the 8k-point torus of bench/web-bench-data.mjs: no loop left). The
  // growth measures with the candidate spacing, not the nearest neighbour
  // dropBoundaryFacets uses: with that it flagged 2,054 samples of radar.xyz
  // and cut it into 16 components.
  std::vector<uint32_t> first(tets.numPoints + 1, 0), cands(3 * facets.size());
  for (uint32_t key : facets) {
    uint32_t v[3];
    facetVertices(tets, key, v);
    for (uint32_t u : v) ++first[u + 1];
  }
  for (size_t p = 0; p < tets.numPoints; ++p) first[p + 1] += first[p];
  std::vector<uint32_t> fill(first.begin(), first.end() - 1);
  for (uint32_t i = 0; i < facets.size(); ++i) {
    uint32_t v[3];
    facetVertices(tets, facets[i], v);
    for (uint32_t u : v) cands[fill[u]++] = i;
  }
  while (!work.empty()) {
    const uint32_t p = work.back();
    work.pop_back();
    for (uint32_t j = first[p]; j < first[p + 1]; ++j) {
      uint32_t v[3];
      facetVertices(tets, facets[cands[j]], v);
      if (spansOpening(xyz, spacing2, maxEdgeFactor, v)) flag(v);
    }
  }
}

}  // namespace

void detectBoundarySamples(const double* xyz, const TetMesh& tets, const Poles& poles,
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
    uint32_t v[3];
    facetVertices(tets, key, v);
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
  if (options.undersampledEdgeFactor > 0)
    flagUndersampledRims(xyz, tets, candidates.facets, options.undersampledEdgeFactor,
                         options.maxEdgeFactor, boundary);
}

void nearestNeighbour2(const double* xyz, const TetMesh& tets, std::vector<double>& nearest2) {
  nearest2.assign(tets.numPoints, std::numeric_limits<double>::infinity());
  // Minima are exact, so taking each vertex's minimum over its three edges
  // of a finite tetrahedron first gives the same values as edge by edge
  // (with 4 stores per tetrahedron instead of 12). The infinite tetrahedra
  // add nothing: their finite edges are hull edges, each also an edge of the
  // finite tetrahedron across its hull facet.
  for (size_t t = 0; t < tets.numTets(); ++t) {
    if (isInfiniteTet(tets, t)) continue;
    const uint32_t* v = &tets.tetVerts[4 * t];
    const double d01 = dist2(xyz, v[0], v[1]), d02 = dist2(xyz, v[0], v[2]),
                 d03 = dist2(xyz, v[0], v[3]);
    const double d12 = dist2(xyz, v[1], v[2]), d13 = dist2(xyz, v[1], v[3]),
                 d23 = dist2(xyz, v[2], v[3]);
    const double m[4] = {std::min(d01, std::min(d02, d03)), std::min(d01, std::min(d12, d13)),
                         std::min(d02, std::min(d12, d23)), std::min(d03, std::min(d13, d23))};
    for (int i = 0; i < 4; ++i) nearest2[v[i]] = std::min(nearest2[v[i]], m[i]);
  }
}

double nearestNeighbourAt2(const double* xyz, const TetMesh& tets, uint32_t p, uint32_t tet,
                           std::vector<uint8_t>& seen, std::vector<uint32_t>& stack,
                           std::vector<uint32_t>& star) {
  double best = std::numeric_limits<double>::infinity();
  star.assign(1, tet);
  stack.assign(1, tet);
  seen[tet] = 1;
  while (!stack.empty()) {
    const uint32_t t = stack.back();
    stack.pop_back();
    const uint32_t* v = &tets.tetVerts[4 * size_t(t)];
    for (int i = 0; i < 4; ++i) {
      if (v[i] == p) continue;
      if (v[i] != kInfiniteVertex) best = std::min(best, dist2(xyz, p, v[i]));
      // The facet opposite v[i] contains p: across it the star goes on.
      const uint32_t n = tets.tetNeighbors[4 * size_t(t) + i];
      if (!seen[n]) {
        seen[n] = 1;
        star.push_back(n);
        stack.push_back(n);
      }
    }
  }
  for (uint32_t t : star) seen[t] = 0;
  return best;
}

size_t dropBoundaryFacets(const double* xyz, const TetMesh& tets,
                          const std::vector<uint8_t>& boundary, double maxEdgeFactor,
                          std::vector<uint32_t>& facets, std::vector<double>& nearest2) {
  // The spacing only when a candidate has one or two flagged vertices (none
  // on a closed, well-sampled surface: 36 M instructions of the 20k
  // torus's 627 M after the Delaunay). With few flagged samples (at most
  // 1/64 of them: kitten.xyz 14 of 5,210) it is computed per sample from
  // the tetrahedra around it, when first needed (~1,300 instructions a
  // sample; the whole pass is ~800 per sample); otherwise the whole pass,
  // which the front takes over. The front makes its own pass when it runs
  // after a per-sample filter (radar.xyz, 54 flagged: +1 M; kitten's
  // extraction is closed, no front: -3.5 M; callgrind).
  nearest2.clear();
  size_t flagged = 0;
  for (uint8_t b : boundary) flagged += b;
  const bool perSample = flagged <= tets.numPoints / 64;
  std::vector<double> own;  // per sample: squared spacing, -1 until computed
  std::vector<uint8_t> seen;
  std::vector<uint32_t> stack, star;
  size_t kept = 0;
  for (uint32_t key : facets) {
    uint32_t v[3];
    facetVertices(tets, key, v);
    const int numBoundary = boundary[v[0]] + boundary[v[1]] + boundary[v[2]];
    // Three flagged vertices, or large against the local spacing: spans an opening.
    bool drop = numBoundary == 3;
    if (numBoundary == 1 || numBoundary == 2) {
      if (!perSample) {
        if (nearest2.empty()) nearestNeighbour2(xyz, tets, nearest2);
        drop = spansOpening(xyz, nearest2, maxEdgeFactor, v);
      } else {
        if (own.empty()) own.assign(tets.numPoints, -1.0), seen.assign(tets.numTets(), 0);
        for (uint32_t u : v)
          if (own[u] < 0) own[u] = nearestNeighbourAt2(xyz, tets, u, key / 4, seen, stack, star);
        drop = spansOpening(xyz, own, maxEdgeFactor, v);
      }
    }
    if (!drop) facets[kept++] = key;
  }
  const size_t removed = facets.size() - kept;
  facets.resize(kept);
  return removed;
}

}  // namespace crustfill
