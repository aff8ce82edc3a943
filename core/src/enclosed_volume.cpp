// partsEnclosePositiveVolume (crustfill.h): which way a mesh's parts face.
// Union-find with path halving over the vertices (Tarjan, "Efficiency of a
// good but not linear set union algorithm", JACM 1975), then one pass over
// the faces summing each part's signed volume (the divergence theorem: six
// times the volume enclosed by a closed oriented surface is the sum of its
// faces' triple products). Not supported: deciding closedness or
// orientation; see crustfill.h.
#include "crustfill/crustfill.h"

#include <cmath>
#include <cstdint>
#include <vector>

namespace crustfill {

bool partsEnclosePositiveVolume(const double* xyz, size_t numVertices, const uint32_t* tri,
                                size_t numTriangles) {
  if (numTriangles == 0) return false;
  std::vector<uint32_t> parent(numVertices);
  for (size_t v = 0; v < numVertices; ++v) parent[v] = static_cast<uint32_t>(v);
  auto find = [&parent](uint32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (size_t f = 0; f < numTriangles; ++f) {
    const uint32_t a = find(tri[3 * f]);
    const uint32_t b = find(tri[3 * f + 1]);
    const uint32_t c = find(tri[3 * f + 2]);
    if (b != a) parent[b] = a;
    if (c != a && c != b) parent[c] = a;
  }
  // Every vertex straight to its root (find compresses the paths it
  // walks), then the roots numbered: a root holds kRootBit | its part.
  for (size_t v = 0; v < numVertices; ++v) parent[v] = find(static_cast<uint32_t>(v));
  constexpr uint32_t kRootBit = 0x80000000u;  // indices stay below 2^31 (wasm32 heap)
  std::vector<uint32_t> rootOf;
  for (size_t v = 0; v < numVertices; ++v) {
    if (parent[v] != v) continue;
    parent[v] = kRootBit | static_cast<uint32_t>(rootOf.size());
    rootOf.push_back(static_cast<uint32_t>(v));
  }
  const size_t numParts = rootOf.size();
  auto partOf = [&parent](uint32_t v) {
    const uint32_t r = parent[v];
    return (r & kRootBit ? r : parent[r]) & ~kRootBit;
  };
  std::vector<double> volume(numParts, 0.0), magnitude(numParts, 0.0);
  std::vector<uint8_t> hasFaces(numParts, 0);  // unused vertices are parts without faces
  for (size_t f = 0; f < numTriangles; ++f) {
    const uint32_t part = partOf(tri[3 * f]);
    const double* p = xyz + 3 * size_t(rootOf[part]);
    const double* a = xyz + 3 * size_t(tri[3 * f]);
    const double* b = xyz + 3 * size_t(tri[3 * f + 1]);
    const double* c = xyz + 3 * size_t(tri[3 * f + 2]);
    const double ax = a[0] - p[0], ay = a[1] - p[1], az = a[2] - p[2];
    const double bx = b[0] - p[0], by = b[1] - p[1], bz = b[2] - p[2];
    const double cx = c[0] - p[0], cy = c[1] - p[1], cz = c[2] - p[2];
    const double term =
        ax * (by * cz - bz * cy) + ay * (bz * cx - bx * cz) + az * (bx * cy - by * cx);
    hasFaces[part] = 1;
    volume[part] += term;
    magnitude[part] += std::fabs(term);
  }
  for (size_t k = 0; k < numParts; ++k) {
    if (hasFaces[k] && !(volume[k] > 1e-9 * magnitude[k])) return false;  // flat: 0 > 0 fails
  }
  return true;
}

}  // namespace crustfill
