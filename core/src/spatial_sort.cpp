// Spatial sort for incremental insertion.
//
// Sources: N. Amenta, S. Choi, G. Rote, "Incremental constructions con
// BRIO", SoCG 2003 (biased randomized insertion order: random rounds keep the
// expected-case bounds of a random order, sorting each round keeps the point
// location walks short); J. Skilling, "Programming the Hilbert curve", AIP
// Conf. Proc. 707 (2004) (the axes-to-transpose form of the Hilbert index).
//
// Not supported: more than 2^32 - 1 points (ids are uint32). Points are
// quantized to 21 bits per axis of the bounding box, so points closer than
// extent / 2^21 share a key (their relative order is then the shuffled one).
#include "spatial_sort.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace crustfill {
namespace {

constexpr int kBits = 21;
constexpr uint32_t kMaxCell = (1u << kBits) - 1;
// Rounds shorter than this are merged into the first round.
constexpr size_t kFirstRound = 128;

uint64_t splitMix64(uint64_t& state) {
  uint64_t z = (state += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// Skilling's AxesToTranspose for 3 axes, then the bits interleaved from the
// most significant: x[0] holds the top bit of each triple. Branch-free (the
// tested bits are random, so branches on them mispredict half the time).
uint64_t hilbertFromCells(uint32_t x[3]) {
  const uint32_t m = 1u << (kBits - 1);
  for (uint32_t q = m; q > 1; q >>= 1) {
    uint32_t p = q - 1;
    for (int i = 0; i < 3; ++i) {
      // Bit q of x[i] set: invert the low bits of x[0]; else exchange the
      // low bits of x[0] and x[i] (nothing for i = 0).
      uint32_t set = 0u - ((x[i] & q) >> __builtin_ctz(q));
      uint32_t t = (x[0] ^ x[i]) & p & ~set;
      x[0] ^= (p & set) | t;
      x[i] ^= t;
    }
  }
  x[1] ^= x[0];
  x[2] ^= x[1];
  uint32_t t = 0;
  for (uint32_t q = m; q > 1; q >>= 1) {
    t ^= (q - 1) & (0u - ((x[2] & q) >> __builtin_ctz(q)));
  }
  for (int i = 0; i < 3; ++i) x[i] ^= t;
  return spreadBits(x[0]) << 2 | spreadBits(x[1]) << 1 | spreadBits(x[2]);
}

}  // namespace

uint64_t hilbertKey(const double* p, const double* lo, const double* invExtent) {
  uint32_t cell[3];
  for (int k = 0; k < 3; ++k) {
    double f = (p[k] - lo[k]) * invExtent[k] * double(kMaxCell);
    cell[k] = f <= 0.0 ? 0u : (f >= double(kMaxCell) ? kMaxCell : uint32_t(f));
  }
  return hilbertFromCells(cell);
}

void brioSort(const double* xyz, std::vector<uint32_t>& ids, uint64_t seed) {
  const size_t n = ids.size();
  if (n < 2) return;
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) lo[k] = hi[k] = xyz[3 * size_t(ids[0]) + k];
  for (uint32_t id : ids) {
    for (int k = 0; k < 3; ++k) {
      double v = xyz[3 * size_t(id) + k];
      lo[k] = std::min(lo[k], v);
      hi[k] = std::max(hi[k], v);
    }
  }
  // One scale for all axes keeps the curve's cells cubic.
  double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  double inv = extent > 0.0 ? 1.0 / extent : 0.0;
  double invExtent[3] = {inv, inv, inv};

  // Keys first, in the order of ids (usually increasing input indices, so the
  // coordinates are read sequentially), then the shuffle of the keyed pairs.
  std::vector<std::pair<uint64_t, uint32_t>> keyed(n);
  for (size_t i = 0; i < n; ++i) {
    keyed[i] = {hilbertKey(xyz + 3 * size_t(ids[i]), lo, invExtent), ids[i]};
  }
  uint64_t state = seed;
  for (size_t i = n - 1; i > 0; --i) {
    size_t j = size_t(splitMix64(state) % uint64_t(i + 1));
    std::swap(keyed[i], keyed[j]);
  }
  // Round boundaries: n, n/2, n/4, ... down to kFirstRound.
  std::vector<size_t> ends;
  for (size_t e = n; e > kFirstRound; e /= 2) ends.push_back(e);
  ends.push_back(std::min(n, kFirstRound));
  std::reverse(ends.begin(), ends.end());
  size_t begin = 0;
  for (size_t e : ends) {
    if (e <= begin) continue;
    std::sort(keyed.begin() + begin, keyed.begin() + e);
    begin = e;
  }
  for (size_t i = 0; i < n; ++i) ids[i] = keyed[i].second;
}

}  // namespace crustfill
