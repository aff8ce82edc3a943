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

  // Outgoing halfedges per vertex (counting sort, CSR), with their targets
  // alongside so the twin search below reads one short contiguous list.
  // Counts go to outOffset[v + 2] so that, after the prefix sums,
  // outOffset[v + 1] is v's insertion cursor and ends as v's end, which is
  // v + 1's start: no second array of cursors.
  std::vector<uint32_t>& offset = out.outOffset;
  offset.assign(numVertices + 2, 0);
  for (size_t e = 0; e < numHalfedges; ++e) {
    CRUSTFILL_DEBUG_ASSERT(tri[e] < numVertices);
    ++offset[tri[e] + 2];
  }
  for (size_t v = 1; v <= numVertices; ++v) offset[v + 1] += offset[v];
  out.outgoing.resize(numHalfedges);
  std::vector<uint32_t> target(numHalfedges);
  for (size_t f = 0; f < numFaces; ++f)
    for (uint32_t i = 0; i < 3; ++i) {
      const uint32_t e = uint32_t(3 * f + i);
      const uint32_t slot = offset[tri[e] + 1]++;
      out.outgoing[slot] = e;
      target[slot] = tri[3 * f + (i == 2 ? 0 : i + 1)];
    }
  offset.pop_back();

  // Twins: the halfedges of edge ab are the a -> b in a's list and the
  // b -> a in b's list. O(F * valence), each list a few entries long; the
  // first halfedge of an edge decides for all of them.
  for (uint32_t e = 0; e < numHalfedges; ++e) {
    if (out.twin[e] != kBorderHalfedge) continue;
    const uint32_t a = tri[e], b = tri[nextHalfedge(e)];
    // Branch-free scans (the matches are unpredictable): count the other
    // halfedges of the edge and keep the last one.
    uint32_t other = 0, count = 1;
    const uint32_t* outgoing = out.outgoing.data();
    auto scan = [&](uint32_t from, uint32_t to) {
      for (uint32_t i = out.outOffset[from]; i < out.outOffset[from + 1]; ++i) {
        const bool match = (target[i] == to) & (outgoing[i] != e);
        count += match;
        other = match ? outgoing[i] : other;
      }
    };
    scan(b, a);
    if (a != b) scan(a, b);
    if (count == 2) {
      out.twin[e] = int32_t(other);
      out.twin[other] = int32_t(e);
    } else if (count > 2) {
      out.twin[e] = kNonManifoldHalfedge;
      for (uint32_t i = out.outOffset[b]; i < out.outOffset[b + 1]; ++i)
        if (target[i] == a) out.twin[out.outgoing[i]] = kNonManifoldHalfedge;
      for (uint32_t i = out.outOffset[a]; i < out.outOffset[a + 1]; ++i)
        if (target[i] == b) out.twin[out.outgoing[i]] = kNonManifoldHalfedge;
    }
  }
}

bool buildEdgeIndex(const uint32_t* tri, size_t numFaces, size_t numVertices, EdgeIndex& out) {
  out.tri = tri;
  out.numFaces = numFaces;
  out.numVertices = numVertices;
  out.border.clear();
  out.borderByOrigin.clear();
  const size_t numHalfedges = numFaces * 3;
  // Counting sort by the lower end. The two edges at a face's smallest
  // vertex both go under it and the third under the middle one: two
  // increments per face, never two of the same counter in a row. Counts go
  // to offset[v + 2] so that offset[v + 1] is v's cursor during the fill and
  // ends as v + 1's start (as in buildHalfedges).
  std::vector<uint32_t>& offset = out.offset;
  offset.assign(numVertices + 2, 0);
  uint32_t repeated = 0;
  for (size_t f = 0; f < numFaces; ++f) {
    const uint32_t a = tri[3 * f], b = tri[3 * f + 1], c = tri[3 * f + 2];
    CRUSTFILL_DEBUG_ASSERT(a < numVertices && b < numVertices && c < numVertices);
    repeated |= (a == b) | (b == c) | (a == c);
    const uint32_t lo = std::min(a, std::min(b, c)), hi = std::max(a, std::max(b, c));
    offset[lo + 2] += 2;
    ++offset[(a ^ b ^ c ^ lo ^ hi) + 2];  // the middle one (one of a, b, c in any case)
  }
  if (repeated) return false;
  for (size_t v = 1; v <= numVertices; ++v) offset[v + 1] += offset[v];
  out.hi.reset(new uint32_t[numHalfedges]);
  out.id.reset(new uint32_t[numHalfedges]);
  uint32_t* hiOf = out.hi.get();
  uint32_t* idOf = out.id.get();
  for (size_t f = 0; f < numFaces; ++f) {
    const uint32_t* t = tri + 3 * f;
    // j: the corner with the smallest index; halfedges 3f + j (t[j] ->
    // t[j+1]) and 3f + j + 2 (t[j+2] -> t[j]) start or end there.
    const uint32_t j = t[0] < t[1] ? (t[0] < t[2] ? 0 : 2) : (t[1] < t[2] ? 1 : 2);
    const uint32_t j1 = j == 2 ? 0 : j + 1, j2 = j == 0 ? 2 : j - 1;
    const uint32_t e = uint32_t(3 * f);
    const uint32_t s = offset[t[j] + 1];
    offset[t[j] + 1] = s + 2;
    hiOf[s] = t[j1], idOf[s] = e + j;
    hiOf[s + 1] = t[j2], idOf[s + 1] = e + j2;
    const uint32_t mid = std::min(t[j1], t[j2]);
    const uint32_t r = offset[mid + 1]++;
    hiOf[r] = std::max(t[j1], t[j2]), idOf[r] = e + j1;
  }
  offset.pop_back();
  // offset[v] is now v's start. In each list, count the halfedges per
  // higher end (a counter per vertex, reset after the list: no sort, no
  // branches on the data) and pick those alone on their edge.
  std::vector<uint32_t> count(numVertices, 0);
  for (size_t v = 0; v < numVertices; ++v) {
    const uint32_t s = offset[v], e = offset[v + 1];
    for (uint32_t i = s; i < e; ++i) ++count[hiOf[i]];
    // Resetting at the first halfedge of an edge leaves 0 for the others,
    // which are then not alone either.
    for (uint32_t i = s; i < e; ++i) {
      uint32_t& c = count[hiOf[i]];
      if (c == 1) out.border.push_back(idOf[i]);
      c = 0;
    }
  }
  std::sort(out.border.begin(), out.border.end());
  out.borderByOrigin.resize(out.border.size());
  for (size_t i = 0; i < out.border.size(); ++i)
    out.borderByOrigin[i] = uint64_t(tri[out.border[i]]) << 32 | out.border[i];
  std::sort(out.borderByOrigin.begin(), out.borderByOrigin.end());
  return true;
}

void buildOutgoing(const uint32_t* tri, size_t numFaces, size_t numVertices,
                   std::vector<uint32_t>& offset, std::vector<uint32_t>& outgoing) {
  const size_t numHalfedges = numFaces * 3;
  offset.assign(numVertices + 2, 0);
  for (size_t e = 0; e < numHalfedges; ++e) ++offset[tri[e] + 2];
  for (size_t v = 1; v <= numVertices; ++v) offset[v + 1] += offset[v];
  outgoing.resize(numHalfedges);
  for (size_t e = 0; e < numHalfedges; ++e) outgoing[offset[tri[e] + 1]++] = uint32_t(e);
  offset.pop_back();
}

}  // namespace crustfill
