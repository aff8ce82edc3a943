// partsEnclosePositiveVolume (crustfill.h): which way a mesh's parts face.
// The parts by union-find over the vertices (union_find.h), then one pass
// over the faces summing each part's signed volume (the divergence theorem:
// six times the volume enclosed by a closed oriented surface is the sum of
// its faces' triple products). Not supported: deciding closedness or
// orientation; see crustfill.h.
#include "crustfill/crustfill.h"

#include <cmath>
#include <cstdint>
#include <vector>

#include "union_find.h"

namespace crustfill {

bool partsEnclosePositiveVolume(const double* xyz, size_t numVertices, const uint32_t* tri,
                                size_t numTriangles) {
  if (numTriangles == 0) return false;
  UnionFind parts(numVertices);
  for (size_t f = 0; f < numTriangles; ++f) {
    parts.unite(tri[3 * f], tri[3 * f + 1]);
    parts.unite(tri[3 * f], tri[3 * f + 2]);
  }
  // The parts with faces, numbered in the order their first face comes;
  // each sums its terms about its root (its smallest vertex), so that the
  // terms are small for a part far from the origin.
  constexpr uint32_t kNoPart = ~0u;
  std::vector<uint32_t> partOfRoot(numVertices, kNoPart);
  std::vector<uint32_t> rootOf;
  std::vector<double> volume, magnitude;
  for (size_t f = 0; f < numTriangles; ++f) {
    const uint32_t root = parts.find(tri[3 * f]);
    uint32_t& part = partOfRoot[root];
    if (part == kNoPart) {
      part = static_cast<uint32_t>(rootOf.size());
      rootOf.push_back(root);
      volume.push_back(0.0);
      magnitude.push_back(0.0);
    }
    const double* p = xyz + 3 * size_t(root);
    const double* a = xyz + 3 * size_t(tri[3 * f]);
    const double* b = xyz + 3 * size_t(tri[3 * f + 1]);
    const double* c = xyz + 3 * size_t(tri[3 * f + 2]);
    const double ax = a[0] - p[0], ay = a[1] - p[1], az = a[2] - p[2];
    const double bx = b[0] - p[0], by = b[1] - p[1], bz = b[2] - p[2];
    const double cx = c[0] - p[0], cy = c[1] - p[1], cz = c[2] - p[2];
    const double term =
        ax * (by * cz - bz * cy) + ay * (bz * cx - bx * cz) + az * (bx * cy - by * cx);
    volume[part] += term;
    magnitude[part] += std::fabs(term);
  }
  for (size_t k = 0; k < rootOf.size(); ++k) {
    if (!(volume[k] > 1e-9 * magnitude[k])) return false;  // flat: 0 > 0 fails
  }
  return true;
}

}  // namespace crustfill
