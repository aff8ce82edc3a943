// Insertion order for incremental Delaunay: biased randomized insertion
// order (BRIO) rounds, each sorted along a 3D Hilbert curve.
#pragma once

#include <cstddef>
#include <cstdint>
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
// (a radix sort; ties by the ids, as std::sort of (key, id) pairs).
void brioSort(const double* xyz, std::vector<uint32_t>& ids, uint64_t seed);

}  // namespace crustfill
