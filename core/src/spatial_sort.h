// Insertion order for incremental Delaunay: biased randomized insertion
// order (BRIO) rounds, each sorted along a 3D Hilbert curve.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace crustfill {

// 3D Hilbert index of a point quantized to 21 bits per axis inside the box
// [lo, hi] (63-bit key; nearby keys are nearby points).
uint64_t hilbertKey(const double* p, const double* lo, const double* invExtent);

// Reorders `ids` (indices of points in xyz) in place: a reproducible shuffle
// from `seed`, then rounds of geometrically growing size (the last holds
// about half of the points), each sorted by hilbertKey. O(n log n).
void brioSort(const double* xyz, std::vector<uint32_t>& ids, uint64_t seed);

}  // namespace crustfill
