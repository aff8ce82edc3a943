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

  // Group halfedges by undirected edge: bucket them by their smaller endpoint
  // (counting sort, O(F)), then order each small bucket by the larger
  // endpoint. Buckets hold about 3 halfedges on a mesh, so insertion sort wins.
  std::vector<uint32_t> lowOffset(numVertices + 1, 0);
  for (size_t e = 0; e < numHalfedges; ++e) {
    uint32_t a = tri[e], b = tri[nextHalfedge(uint32_t(e))];
    ++lowOffset[std::min(a, b) + 1];
  }
  for (size_t v = 0; v < numVertices; ++v) lowOffset[v + 1] += lowOffset[v];
  std::vector<uint32_t> byLow(numHalfedges);
  {
    std::vector<uint32_t> fill(lowOffset.begin(), lowOffset.end() - 1);
    for (size_t e = 0; e < numHalfedges; ++e) {
      uint32_t a = tri[e], b = tri[nextHalfedge(uint32_t(e))];
      byLow[fill[std::min(a, b)]++] = uint32_t(e);
    }
  }
  auto high = [&](uint32_t e) { return std::max(tri[e], tri[nextHalfedge(e)]); };
  for (size_t v = 0; v < numVertices; ++v) {
    uint32_t* first = byLow.data() + lowOffset[v];
    uint32_t* last = byLow.data() + lowOffset[v + 1];
    for (uint32_t* i = first + 1; i < last; ++i) {  // insertion sort by (high, e)
      uint32_t e = *i, h = high(e);
      uint32_t* j = i;
      while (j > first && (high(j[-1]) > h || (high(j[-1]) == h && j[-1] > e))) {
        *j = j[-1];
        --j;
      }
      *j = e;
    }
    for (uint32_t* i = first; i < last;) {
      uint32_t* j = i + 1;
      while (j < last && high(*j) == high(*i)) ++j;
      if (j - i == 2) {
        out.twin[i[0]] = int32_t(i[1]);
        out.twin[i[1]] = int32_t(i[0]);
      } else if (j - i > 2) {
        for (uint32_t* k = i; k < j; ++k) out.twin[*k] = kNonManifoldHalfedge;
      }
      i = j;
    }
  }
}

}  // namespace crustfill
