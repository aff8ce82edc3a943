// Renumbering of the tetrahedralization for memory locality, before the
// reconstruction stages (docs/reconstruction.md, Performance).
//
// The Delaunay stage returns vertex indices in input order and tetrahedra in
// its slot order. Every later stage walks per-tetrahedron arrays and jumps to
// per-point arrays through tetVerts; in input order (a scan, a random sample)
// nearly every jump is a cache miss. Here the distinct points are renumbered
// along a Morton (Z-order) curve of their 21-bit quantized coordinates (a
// few bit operations per point, against a loop per level for the Hilbert
// key of spatial_sort.h; locality is nearly as good) and the tetrahedra are
// sorted by their smallest new vertex, finite ones first. Consecutive
// tetrahedra then touch nearby points, and a tetrahedron's neighbours are
// near it in memory. The reorder needs half the mesh's size on top of it (one
// array and the map); the array is the block the circumcentres take next
// (spatial_renumber.h), so the scatter writes no page that the circumcentres
// would not write anyway.
//
// Only the numbering changes: the tetrahedra, their adjacency and their
// orientation (the local order of each tetrahedron's vertices) are kept, so
// every geometric quantity is computed from the same operands as before. The
// stages decide nothing by index (ties go by lexicographic rank of the
// coordinates); the order shows only where it always did through the
// Delaunay's slot order: the summation order of hull normals and the order in
// which pruning visits candidates (measured: same triangles on the generated
// shapes and on 5 of the 8 bench scans (CGAL's sample data); on the noisy ones the
// differences are smaller than those a shuffled input already caused).
#include <algorithm>
#include <cstring>
#include <utility>

#if defined(__linux__) && !defined(__EMSCRIPTEN__)
#include <sys/mman.h>
#include <unistd.h>
#endif

#include "parallel.h"
#include "spatial_renumber.h"
#include "spatial_sort.h"

namespace crustfill {

namespace {

// Gives the whole pages of v's capacity beyond its size back to the kernel
// (natively on Linux; elsewhere nothing happens). The Delaunay's arrays keep
// the capacity of its reservation, and the pages of its last growth chunk
// and of its free slots, written when they were prefaulted, stay resident
// after its compaction (with both arrays kept, the 1M-point sphere's peak
// RSS was ~2 MB above the old code's without this; docs/benchmarks.md,
// "Browser", session 10). The next write there, if any, maps a zeroed page;
// nothing reads beyond size() unwritten.
template <class T>
void releaseUnusedCapacity(std::vector<T>& v) {
#if defined(__linux__) && !defined(__EMSCRIPTEN__) && defined(MADV_DONTNEED)
  static const uintptr_t page = uintptr_t(sysconf(_SC_PAGESIZE));
  const uintptr_t b = (uintptr_t(v.data() + v.size()) + page - 1) & ~(page - 1);
  const uintptr_t e = uintptr_t(v.data() + v.capacity()) & ~(page - 1);
  if (e > b) madvise(reinterpret_cast<void*>(b), e - b, MADV_DONTNEED);
#else
  (void)v;
#endif
}

uint64_t mortonKey(const double* p, const double* lo, double scale) {
  uint64_t key = 0;
  for (int k = 0; k < 3; ++k) {
    const double f = (p[k] - lo[k]) * scale;
    const uint64_t cell = f <= 0 ? 0 : (f >= 2097151.0 ? 2097151u : uint64_t(f));
    key |= spreadBits(cell) << k;
  }
  return key;
}

}  // namespace

void radixSortByKey(std::vector<KeyedIndex>& items) {
  // A few hundred items: a comparison sort (stable, so the same order) costs
  // less than clearing and summing the 2048 counters of each digit.
  if (items.size() < 512) {
    std::stable_sort(items.begin(), items.end(),
                     [](const KeyedIndex& a, const KeyedIndex& b) { return a.key < b.key; });
    return;
  }
  std::vector<KeyedIndex> spare(items.size());
  radixSortStable<11>(items.data(), items.size(), spare.data(),
                      [](const KeyedIndex& it) { return it.key; });
}

void renumberForLocality(const double* xyz, size_t numPoints, TetMesh& tets,
                         std::vector<double>& localXyz, LocalOrder& order, unsigned threads) {
  std::vector<double> storage;
  renumberForLocality(xyz, numPoints, tets, localXyz, order, threads, storage);
}

void renumberForLocality(const double* xyz, size_t numPoints, TetMesh& tets,
                         std::vector<double>& localXyz, LocalOrder& order, unsigned threads,
                         std::vector<double>& storage) {
  const bool hasRep = !tets.representative.empty();
  auto isRep = [&](size_t p) { return !hasRep || tets.representative[p] == p; };

  // Points: Morton order of the distinct ones (ties by input index).
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  bool first = true;
  for (size_t p = 0; p < numPoints; ++p) {
    if (!isRep(p)) continue;
    for (int k = 0; k < 3; ++k) {
      const double v = xyz[3 * p + k];
      lo[k] = first ? v : std::min(lo[k], v);
      hi[k] = first ? v : std::max(hi[k], v);
    }
    first = false;
  }
  const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  const double scale = extent > 0 ? 2097151.0 / extent : 0.0;
  // Stable: equal keys stay in input order.
  std::vector<KeyedIndex> keyed;
  keyed.reserve(numPoints);
  for (size_t p = 0; p < numPoints; ++p)
    if (isRep(p)) keyed.push_back({mortonKey(xyz + 3 * p, lo, scale), uint32_t(p)});
  radixSortByKey(keyed);
  const size_t numLocal = keyed.size();
  order.toInput.resize(numLocal);
  order.fromInput.assign(numPoints, 0);
  localXyz.resize(3 * numLocal);
  for (size_t i = 0; i < numLocal; ++i) {
    const uint32_t p = keyed[i].index;
    order.toInput[i] = p;
    order.fromInput[p] = uint32_t(i);
    for (int k = 0; k < 3; ++k) localXyz[3 * i + k] = xyz[3 * size_t(p) + k];
  }
  std::vector<KeyedIndex>().swap(keyed);
  if (hasRep)
    for (size_t p = 0; p < numPoints; ++p)
      order.fromInput[p] = order.fromInput[tets.representative[p]];
  std::vector<uint32_t>().swap(tets.representative);
  // Split by tetrahedra (4 vertices each), not by vertex slots: at ~5
  // instructions a slot, 32,768 slots (parallel.h's threshold) are about
  // 50 us, less than a thread's start; every scan above ~1,300 points
  // started a thread here for it (hippo2.ply: the only one of its run).
  // Every per-tetrahedron pass here runs in forEachBlock's blocks (wasm
  // tiering, reconstruct_stages.h); the same stores in the same order.
  parallelFor(threads, tets.numTets(), [&](size_t, size_t begin, size_t end) {
    forEachBlock(begin, end, [&](size_t b, size_t e) CRUSTFILL_OUT_OF_LINE {
      for (size_t i = 4 * b; i < 4 * e; ++i) {
        uint32_t& v = tets.tetVerts[i];
        if (v != kInfiniteVertex) v = order.fromInput[v];
      }
    });
  });
  tets.numPoints = numLocal;

  // Tetrahedra: counting sort by (infinite, smallest vertex), stable.
  const size_t numTets = tets.numTets();
  std::vector<uint32_t> newTet(numTets);
  {
    std::vector<uint32_t> offset(2 * numLocal + 1, 0);
    auto bucket = [&](size_t t) {
      const uint32_t* v = &tets.tetVerts[4 * t];
      // The infinite vertex is the largest index, so it never is the minimum.
      const uint32_t m = std::min(std::min(v[0], v[1]), std::min(v[2], v[3]));
      const bool inf = v[0] == kInfiniteVertex || v[1] == kInfiniteVertex ||
                       v[2] == kInfiniteVertex || v[3] == kInfiniteVertex;
      return size_t(m) + (inf ? numLocal : 0);
    };
    forEachBlock(0, numTets, [&](size_t b, size_t e) CRUSTFILL_OUT_OF_LINE {
      for (size_t t = b; t < e; ++t) ++offset[bucket(t) + 1];
    });
    for (size_t b = 0; b < 2 * numLocal; ++b) offset[b + 1] += offset[b];
    order.numFinite = offset[numLocal];
    forEachBlock(0, numTets, [&](size_t b, size_t e) CRUSTFILL_OUT_OF_LINE {
      for (size_t t = b; t < e; ++t) newTet[t] = offset[bucket(t)]++;
    });
  }
  // Scatter, not permute in place: independent stores overlap their cache
  // misses, where an in-place permutation walks a dependent chain. The
  // vertices go into `storage`, the neighbours into the old vertex array,
  // whose pages are already mapped, and the new vertices are then copied
  // into the old neighbour array (a sequential pass): the only pages written
  // for the first time here are pages the circumcentres then overwrite. A
  // fresh scatter target was 16 bytes a tetrahedron of first writes; in wasm,
  // whose memory faults each fresh 4 KiB page on its first write and cannot
  // be populated ahead, they were the poles stage's largest cost after the
  // Delaunay (docs/benchmarks.md, "Browser", session 10). `storage` is
  // reserved for the centres (at least 16 bytes a tetrahedron) and written
  // only as far as the scatter needs: the rest is first written by
  // finiteCircumcenters, as before, so the peak of pages in use is not
  // raised here. newTet is a permutation, so the threads' stores never meet.
  storage.clear();
  storage.reserve(std::max(3 * order.numFinite, 2 * numTets));
  storage.resize(2 * numTets);
  // The words of the scatter live in storage's doubles until the copy reads
  // them back; nothing reads them as doubles (finiteCircumcenters writes
  // every value before it is read).
  typedef uint32_t __attribute__((may_alias)) Word;
  Word* scattered = reinterpret_cast<Word*>(storage.data());
  parallelFor(threads, numTets, [&](size_t, size_t begin, size_t end) {
    forEachBlock(begin, end, [&](size_t b, size_t e) CRUSTFILL_OUT_OF_LINE {
      for (size_t t = b; t < e; ++t)
        for (int k = 0; k < 4; ++k) scattered[4 * size_t(newTet[t]) + k] = tets.tetVerts[4 * t + k];
    });
  });
  std::vector<uint32_t>& nbrs = tets.tetVerts;  // its vertices are in storage now
  parallelFor(threads, numTets, [&](size_t, size_t begin, size_t end) {
    forEachBlock(begin, end, [&](size_t b, size_t e) CRUSTFILL_OUT_OF_LINE {
      for (size_t t = b; t < e; ++t)
        for (int k = 0; k < 4; ++k)
          nbrs[4 * size_t(newTet[t]) + k] = newTet[tets.tetNeighbors[4 * t + k]];
    });
  });
  std::vector<uint32_t>& verts = tets.tetNeighbors;  // read to its end above
  constexpr size_t kTetBytes = 4 * sizeof(uint32_t);
  parallelFor(threads, numTets, [&](size_t, size_t begin, size_t end) {
    std::memcpy(&verts[4 * begin],
                reinterpret_cast<const unsigned char*>(storage.data()) + kTetBytes * begin,
                kTetBytes * (end - begin));
  });
  tets.tetVerts.swap(tets.tetNeighbors);
  // Both arrays are the Delaunay's (the old code freed one of them).
  releaseUnusedCapacity(tets.tetVerts);
  releaseUnusedCapacity(tets.tetNeighbors);
}

// A radix sort on the key of x, then each run of equal x sorted by (y, z,
// index). O(P) where std::sort on coordinate records was O(P log P) and, at
// 1M points, a tenth of the extraction.
void lexicographicRanks(const double* xyz, size_t numPoints, std::vector<uint32_t>& rank) {
  std::vector<KeyedIndex> items(numPoints);
  for (size_t p = 0; p < numPoints; ++p) items[p] = {orderedKey(xyz[3 * p]), uint32_t(p)};
  radixSortByKey(items);
  for (size_t i = 0; i < numPoints;) {
    size_t j = i + 1;
    while (j < numPoints && items[j].key == items[i].key) ++j;
    if (j - i > 1)
      std::sort(items.begin() + std::ptrdiff_t(i), items.begin() + std::ptrdiff_t(j),
                [&](const KeyedIndex& a, const KeyedIndex& b) {
                  const double* pa = xyz + 3 * size_t(a.index) + 1;
                  const double* pb = xyz + 3 * size_t(b.index) + 1;
                  if (pa[0] != pb[0]) return pa[0] < pb[0];
                  if (pa[1] != pb[1]) return pa[1] < pb[1];
                  return a.index < b.index;
                });
    i = j;
  }
  rank.resize(numPoints);
  for (size_t i = 0; i < numPoints; ++i) rank[items[i].index] = uint32_t(i);
}

}  // namespace crustfill
