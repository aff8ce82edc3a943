#include "halfedge.h"

#include <algorithm>

#include "debug_assert.h"

namespace crustfill {

void buildHalfedges(const uint32_t* tri, size_t numFaces, size_t numVertices, Halfedges& out) {
  out.tri = tri;
  out.numFaces = numFaces;
  out.numVertices = numVertices;
  const size_t numHalfedges = numFaces * 3;
  out.twin.assign(numHalfedges, kBorderHalfedge);

  // Outgoing halfedges per vertex (counting sort, CSR).
  out.outOffset.assign(numVertices + 1, 0);
  for (size_t e = 0; e < numHalfedges; ++e) {
    CRUSTFILL_DEBUG_ASSERT(tri[e] < numVertices);
    ++out.outOffset[tri[e] + 1];
  }
  for (size_t v = 0; v < numVertices; ++v) out.outOffset[v + 1] += out.outOffset[v];
  out.outgoing.resize(numHalfedges);
  {
    std::vector<uint32_t> fill(out.outOffset.begin(), out.outOffset.end() - 1);
    for (size_t e = 0; e < numHalfedges; ++e) out.outgoing[fill[tri[e]]++] = uint32_t(e);
  }

  // Group halfedges by undirected edge: sort (min, max, e) keys.
  struct Key {
    uint32_t lo, hi, e;
  };
  std::vector<Key> keys(numHalfedges);
  for (size_t e = 0; e < numHalfedges; ++e) {
    uint32_t a = tri[e], b = tri[nextHalfedge(uint32_t(e))];
    keys[e] = {std::min(a, b), std::max(a, b), uint32_t(e)};
  }
  std::sort(keys.begin(), keys.end(), [](const Key& x, const Key& y) {
    return x.lo != y.lo ? x.lo < y.lo : x.hi != y.hi ? x.hi < y.hi : x.e < y.e;
  });
  for (size_t i = 0; i < numHalfedges;) {
    size_t j = i + 1;
    while (j < numHalfedges && keys[j].lo == keys[i].lo && keys[j].hi == keys[i].hi) ++j;
    if (j - i == 2) {
      out.twin[keys[i].e] = int32_t(keys[i + 1].e);
      out.twin[keys[i + 1].e] = int32_t(keys[i].e);
    } else if (j - i > 2) {
      for (size_t k = i; k < j; ++k) out.twin[keys[k].e] = kNonManifoldHalfedge;
    }
    i = j;
  }
}

}  // namespace crustfill
