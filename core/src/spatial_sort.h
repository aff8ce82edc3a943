// Insertion order for incremental Delaunay: biased randomized insertion
// order (BRIO) rounds, each sorted along a 3D Hilbert curve.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace crustfill {

// The 21 low bits of x moved to bits 0, 3, 6, ..., 60 (the "split by 3" of
// Morton codes; shared by the Hilbert keys and spatial_renumber's Morton keys).
inline uint64_t spreadBits(uint64_t x) {
  x &= 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffffull;
  x = (x | x << 16) & 0x1f0000ff0000ffull;
  x = (x | x << 8) & 0x100f00f00f00f00full;
  x = (x | x << 4) & 0x10c30c30c30c30c3ull;
  x = (x | x << 2) & 0x1249249249249249ull;
  return x;
}

// Stable least-significant-digit radix sort of a[0..n) by the 64-bit key
// keyOf(a[i]), kBits bits per digit, with tmp[0..n) as scratch (the result is
// in a). Equal keys keep their order. Every digit's counts come from one pass
// over the keys; a digit that all keys share is skipped (its pass would move
// nothing). Why: comparisons of spatial keys are coin tosses to the branch
// predictor, and these passes do not branch on the data. O(n) per digit
// pass, O(2^kBits * 64 / kBits) counters. Shared by the BRIO rounds here and
// spatial_renumber's Morton and coordinate orders.
template <int kBits, class T, class KeyOf>
void radixSortStable(T* a, size_t n, T* tmp, KeyOf keyOf) {
  static_assert(kBits >= 1 && kBits <= 16, "digit width");
  constexpr int kDigits = (64 + kBits - 1) / kBits;
  constexpr size_t kBuckets = size_t(1) << kBits;
  constexpr uint64_t kMask = kBuckets - 1;
  if (n < 2) return;
  std::vector<uint32_t> count(kDigits * kBuckets, 0);
  for (size_t i = 0; i < n; ++i) {
    const uint64_t k = keyOf(a[i]);
    for (int d = 0; d < kDigits; ++d) ++count[d * kBuckets + ((k >> (kBits * d)) & kMask)];
  }
  T* from = a;
  T* to = tmp;
  for (int d = 0; d < kDigits; ++d) {
    uint32_t* at = &count[d * kBuckets];
    if (at[(keyOf(from[0]) >> (kBits * d)) & kMask] == n) continue;
    uint32_t sum = 0;
    for (size_t b = 0; b < kBuckets; ++b) {
      const uint32_t c = at[b];
      at[b] = sum;
      sum += c;
    }
    for (size_t i = 0; i < n; ++i) to[at[(keyOf(from[i]) >> (kBits * d)) & kMask]++] = from[i];
    std::swap(from, to);
  }
  if (from != a) std::copy(from, from + n, a);
}

// 3D Hilbert index of a cell of the 2^21 grid (cell[k] < 2^21), as J.
// Skilling's AxesToTranspose followed by the interleaving of the transposed
// bits (X[0] most significant in each triple): a 63-bit key along which
// consecutive cells are face neighbours.
uint64_t hilbertIndex(const uint32_t cell[3]);

// 3D Hilbert index of a point quantized to 21 bits per axis inside the box
// [lo, hi] (63-bit key; nearby keys are nearby points).
uint64_t hilbertKey(const double* p, const double* lo, const double* invExtent);

// Reorders `ids` (indices of points in xyz) in place: a reproducible shuffle
// from `seed`, then rounds of geometrically growing size (the last holds
// about half of the points), each sorted by hilbertKey. O(n) after the keys
// (a radix sort of key prefixes, then the rare runs that share a prefix by
// the whole keys; ties by the ids, as std::sort of (key, id) pairs).
void brioSort(const double* xyz, std::vector<uint32_t>& ids, uint64_t seed);

}  // namespace crustfill
