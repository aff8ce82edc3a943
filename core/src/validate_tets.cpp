// validateTetMesh: the invariants of a Delaunay tetrahedralization closed by
// infinite tetrahedra (docs/data-structures.md, Tetrahedra), checked with the
// exact predicates.
//
// Checked, each failure named with the tetrahedron or point involved:
//   - array sizes, index ranges, at most one infinite vertex and no repeated
//     vertex per tetrahedron;
//   - neighbour symmetry: t's neighbour across face f lists t across a face
//     with the same three vertices in the opposite orientation;
//   - orient3d > 0 for every finite tetrahedron; an infinite tetrahedron's
//     facet has a finite tetrahedron behind it (one per hull facet);
//   - local convexity of the hull at every hull edge; together with the
//     orientations and the Euler characteristic V - E + F - T = 1 of the
//     finite part this makes it a triangulation of the convex hull (a locally
//     convex closed surface bounding one ball is convex);
//   - every input point is a vertex or merged into an earlier identical one;
//   - (checkDelaunay) every interior facet is locally Delaunay by the exact
//     perturbed insphere, and coplanar hull facets are locally Delaunay in
//     their plane by the same rule the construction uses. By Delaunay's lemma
//     the triangulation is then the (perturbed, hence unique) Delaunay one.
//
// Not checked: that duplicates were merged into the *first* identical point
// beyond rep[i] <= i with equal coordinates.
#include <algorithm>
#include <string>
#include <vector>

#include "crustfill/crustfill.h"
#include "predicates.h"
#include "tet_mesh.h"

namespace crustfill {
namespace {

using tet::kFaceVertex;

Result invalid(std::string msg) {
  return Result::failure(Status::InvalidMesh, "validateTetMesh: " + std::move(msg));
}

std::string tetName(size_t t) {
  return "tetrahedron " + std::to_string(t);
}

// Face f of tet t as a vertex triple rotated so its smallest vertex is first
// (keeps the cyclic order, hence the orientation).
void canonicalFace(const uint32_t* v, int f, uint32_t out[3]) {
  uint32_t a = v[kFaceVertex[f][0]], b = v[kFaceVertex[f][1]], c = v[kFaceVertex[f][2]];
  if (a < b && a < c) {
    out[0] = a, out[1] = b, out[2] = c;
  } else if (b < a && b < c) {
    out[0] = b, out[1] = c, out[2] = a;
  } else {
    out[0] = c, out[1] = a, out[2] = b;
  }
}

}  // namespace

Result validateTetMesh(const double* xyz, size_t numPoints, const TetMesh& tets,
                       bool checkDelaunay) {
  const std::vector<uint32_t>& tv = tets.tetVerts;
  const std::vector<uint32_t>& tn = tets.tetNeighbors;
  if (tv.size() % 4 != 0 || tn.size() != tv.size()) {
    return invalid("tetVerts (" + std::to_string(tv.size()) + ") and tetNeighbors (" +
                   std::to_string(tn.size()) + ") must have the same size, a multiple of 4");
  }
  if (tets.numPoints != numPoints || tets.representative.size() != numPoints) {
    return invalid("the mesh is for " + std::to_string(tets.numPoints) + " points with " +
                   std::to_string(tets.representative.size()) + " representatives, not " +
                   std::to_string(numPoints));
  }
  if (numPoints > 0 && xyz == nullptr) return invalid("xyz is null");
  const size_t numTets = tets.numTets();
  if (numTets == 0) return invalid("no tetrahedra");
  auto pt = [&](uint32_t v) { return tet::point(xyz, v); };

  std::vector<uint8_t> used(numPoints, 0);
  size_t numFinite = 0, numInfinite = 0;
  for (size_t t = 0; t < numTets; ++t) {
    const uint32_t* v = &tv[4 * t];
    int infinite = 0;
    for (int i = 0; i < 4; ++i) {
      if (v[i] == kInfiniteVertex) {
        ++infinite;
        continue;
      }
      if (v[i] >= numPoints) {
        return invalid(tetName(t) + " has vertex " + std::to_string(v[i]) +
                       " >= " + std::to_string(numPoints) + " points");
      }
      used[v[i]] = 1;
      for (int j = 0; j < i; ++j) {
        if (v[j] == v[i]) return invalid(tetName(t) + " repeats vertex " + std::to_string(v[i]));
      }
    }
    if (infinite > 1) return invalid(tetName(t) + " has more than one infinite vertex");
    if (infinite == 1) {
      ++numInfinite;
    } else {
      ++numFinite;
      if (orient3d(pt(v[0]), pt(v[1]), pt(v[2]), pt(v[3])) <= 0) {
        return invalid(tetName(t) + " is not positively oriented");
      }
    }
  }

  // Representatives and coverage of the input.
  for (size_t i = 0; i < numPoints; ++i) {
    uint32_t r = tets.representative[i];
    if (r > i || tets.representative[r] != r) {
      return invalid("point " + std::to_string(i) + " has representative " + std::to_string(r) +
                     ", which is not an earlier unmerged point");
    }
    if (r == i && !used[i]) return invalid("point " + std::to_string(i) + " is in no tetrahedron");
    if (r != i) {
      if (used[i]) return invalid("merged point " + std::to_string(i) + " is still a vertex");
      const double* p = pt(uint32_t(i));
      const double* q = pt(r);
      if (p[0] != q[0] || p[1] != q[1] || p[2] != q[2]) {
        return invalid("point " + std::to_string(i) + " was merged into point " +
                       std::to_string(r) + " with different coordinates");
      }
    }
  }

  // Neighbour symmetry with opposite face orientation.
  for (size_t t = 0; t < numTets; ++t) {
    const uint32_t* v = &tv[4 * t];
    for (int f = 0; f < 4; ++f) {
      uint32_t u = tn[4 * t + f];
      if (u >= numTets) {
        return invalid(tetName(t) + " face " + std::to_string(f) + " has neighbour " +
                       std::to_string(u) + " out of range");
      }
      uint32_t mine[3];
      canonicalFace(v, f, mine);
      bool found = false;
      for (int g = 0; g < 4 && !found; ++g) {
        if (tn[4 * size_t(u) + g] != t) continue;
        uint32_t theirs[3];
        canonicalFace(&tv[4 * size_t(u)], g, theirs);
        // Opposite orientation: (a, b, c) against (a, c, b).
        found = mine[0] == theirs[0] && mine[1] == theirs[2] && mine[2] == theirs[1];
      }
      if (!found) {
        return invalid(tetName(t) + " and its neighbour " + std::to_string(u) + " across face " +
                       std::to_string(f) + " do not share that face back, oppositely oriented");
      }
    }
  }

  // Hull: the facet of each infinite tet has a finite tet behind it and the
  // hull is locally convex at each of its edges.
  for (size_t t = 0; t < numTets; ++t) {
    const uint32_t* v = &tv[4 * t];
    int k = tet::infinitePosition(v);
    if (k < 0) continue;
    uint32_t inner = tn[4 * t + k];
    if (tets.isInfinite(inner)) {
      return invalid("hull facet of " + tetName(t) + " has no finite tetrahedron behind it");
    }
    const double* a = pt(v[kFaceVertex[k][0]]);
    const double* b = pt(v[kFaceVertex[k][1]]);
    const double* c = pt(v[kFaceVertex[k][2]]);
    for (int f = 0; f < 4; ++f) {
      if (f == k) continue;
      uint32_t u = tn[4 * t + f];
      const uint32_t* w = &tv[4 * size_t(u)];
      // The vertex of the neighbouring hull facet that is not in this one.
      uint32_t x = kInfiniteVertex;
      for (int i = 0; i < 4; ++i) {
        if (w[i] != kInfiniteVertex && std::find(v, v + 4, w[i]) == v + 4) x = w[i];
      }
      if (x == kInfiniteVertex)
        return invalid(tetName(t) + " and " + std::to_string(u) + " coincide");
      int o = orient3d(a, b, c, pt(x));
      if (o > 0) return invalid("the hull is not convex at the facet of " + tetName(t));
      if (o == 0 && checkDelaunay) {
        const uint32_t* in = &tv[4 * size_t(inner)];
        if (insphereSoS(pt(in[0]), pt(in[1]), pt(in[2]), pt(in[3]), pt(x)) > 0) {
          return invalid("coplanar hull facets of " + tetName(t) + " and " + std::to_string(u) +
                         " are not locally Delaunay");
        }
      }
    }
  }

  // Euler characteristic of the finite part (a triangulated ball).
  {
    std::vector<uint64_t> edges;
    edges.reserve(6 * numFinite);
    size_t hullFacets = numInfinite;
    for (size_t t = 0; t < numTets; ++t) {
      const uint32_t* v = &tv[4 * t];
      if (tet::infinitePosition(v) >= 0) continue;
      for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j) {
          uint32_t a = std::min(v[i], v[j]), b = std::max(v[i], v[j]);
          edges.push_back(uint64_t(a) << 32 | b);
        }
    }
    std::sort(edges.begin(), edges.end());
    size_t numEdges = size_t(std::unique(edges.begin(), edges.end()) - edges.begin());
    size_t numVertices = 0;
    for (uint8_t u : used) numVertices += u;
    size_t numFaces = (4 * numFinite + hullFacets) / 2;
    long long chi =
        (long long)numVertices - (long long)numEdges + (long long)numFaces - (long long)numFinite;
    if (chi != 1) {
      return invalid("the finite tetrahedra have Euler characteristic " + std::to_string(chi) +
                     " (V=" + std::to_string(numVertices) + " E=" + std::to_string(numEdges) +
                     " F=" + std::to_string(numFaces) + " T=" + std::to_string(numFinite) +
                     "), not 1 as a ball");
    }
  }

  if (checkDelaunay) {
    for (size_t t = 0; t < numTets; ++t) {
      const uint32_t* v = &tv[4 * t];
      if (tet::infinitePosition(v) >= 0) continue;
      for (int f = 0; f < 4; ++f) {
        uint32_t u = tn[4 * t + f];
        if (u < t || tets.isInfinite(u)) continue;  // each interior facet once
        const uint32_t* w = &tv[4 * size_t(u)];
        uint32_t x = kInfiniteVertex;
        for (int i = 0; i < 4; ++i) {
          if (std::find(v, v + 4, w[i]) == v + 4) x = w[i];
        }
        if (insphereSoS(pt(v[0]), pt(v[1]), pt(v[2]), pt(v[3]), pt(x)) > 0) {
          return invalid("facet " + std::to_string(f) + " of " + tetName(t) +
                         " is not locally Delaunay: vertex " + std::to_string(x) + " of " +
                         tetName(u) + " is inside the perturbed circumsphere");
        }
      }
    }
  }
  return Result::success();
}

}  // namespace crustfill
