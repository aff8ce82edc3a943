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

#include "prefault.h"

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

// Skilling's AxesToTranspose for 3 axes, run as a finite-state machine, one
// level (one bit of each axis) per step from the most significant; the same
// keys as the transform itself (tests/delaunay3d_test.cpp compares them with
// a transcription of Skilling's loop), at a third of its instructions
// (callgrind: 1,100 -> 350 per point with the quantization; the loop was 7%
// of the Delaunay's instructions on a 21k-point scan).
//
// Why a state machine: at level Q the loop inverts the bits below Q of X[0]
// or exchanges them with those of X[i], depending on bit Q of each X[i]; bit
// Q itself is final once the levels above are done. So after the levels
// above, the lower bits of transposed axis i are those of input axis perm[i],
// inverted when flip bit i is set: a state (perm, flip), 6 x 8 of them. At a
// level, x[i] = (bit of input axis perm[i]) ^ flip[i] are the transposed bits,
// and the loop body applied to (perm, flip) gives the next state. The Gray
// code (X[1] ^= X[0], X[2] ^= X[1]) is per level, and the final inversion by
// t flips a level's three bits when the Gray-coded X[2] bits of the levels
// above have odd parity.
struct HilbertFsm {
  // [state * 8 + octant], octant bit k = the level's bit of axis k:
  // next state * 8 | the level's digit (X[0] << 2 | X[1] << 1 | X[2]).
  // State = ((perm[0] * 3 + perm[1]) * 8 + flip bits) * 2 + parity, the
  // parity of the Gray-coded X[2] bits above (the final inversion by t).
  uint16_t step[144 * 8];
};

constexpr HilbertFsm makeHilbertFsm() {
  HilbertFsm m{};
  for (int p0 = 0; p0 < 3; ++p0) {
    for (int p1 = 0; p1 < 3; ++p1) {
      if (p1 == p0) continue;
      for (int flips = 0; flips < 16; ++flips) {
        const int state = (p0 * 3 + p1) * 16 + flips;
        const int parity = flips & 1;
        for (int octant = 0; octant < 8; ++octant) {
          int perm[3] = {p0, p1, 3 - p0 - p1};
          int flip[3] = {(flips >> 1) & 1, (flips >> 2) & 1, (flips >> 3) & 1};
          int x[3] = {0, 0, 0};
          for (int i = 0; i < 3; ++i) x[i] = ((octant >> perm[i]) & 1) ^ flip[i];
          for (int i = 0; i < 3; ++i) {
            if (x[i]) {
              flip[0] ^= 1;  // invert the lower bits of X[0]
            } else {         // exchange the lower bits of X[0] and X[i]
              const int tp = perm[0], tf = flip[0];
              perm[0] = perm[i], flip[0] = flip[i];
              perm[i] = tp, flip[i] = tf;
            }
          }
          const int g0 = x[0], g1 = x[1] ^ g0, g2 = x[2] ^ g1;  // Gray code
          const int digit = (g0 << 2 | g1 << 1 | g2) ^ (parity ? 7 : 0);
          const int next = (perm[0] * 3 + perm[1]) * 16 +
                           ((flip[0] | flip[1] << 1 | flip[2] << 2) << 1 | (parity ^ g2));
          m.step[state * 8 + octant] = uint16_t(next * 8 | digit);
        }
      }
    }
  }
  return m;
}

constexpr HilbertFsm kHilbertFsm = makeHilbertFsm();
constexpr uint32_t kHilbertStart = (0 * 3 + 1) * 16;  // perm = identity, no flips, parity 0

using Keyed = std::pair<uint64_t, uint32_t>;

// Sorts a[0..n) as std::sort does (by key, then id; the pairs are distinct),
// using tmp[0..n) as scratch: the radix sort of the keys (8-bit digits), then
// each run of equal keys (points in one cell, rare) handed to fixRun(begin,
// end), which sorts it (by id, or by longer keys first: brioSort). Why not
// std::sort: its comparisons of Hilbert keys are coin tosses to the branch
// predictor (kitten: 44k mispredictions, 8 per point, and 4% of the
// Delaunay's instructions).
template <class FixRun>
void sortKeyed(Keyed* a, size_t n, Keyed* tmp, FixRun fixRun) {
  if (n < 64) {
    std::sort(a, a + n);
  } else {
    radixSortStable<8>(a, n, tmp, [](const Keyed& k) { return k.first; });
  }
  for (size_t i = 0; i + 1 < n;) {
    size_t j = i + 1;
    while (j < n && a[j].first == a[i].first) ++j;
    if (j - i > 1) fixRun(a + i, a + j);
    i = j;
  }
}

// The digits of the first `levels` levels of hilbertIndex(cell), i.e.
// hilbertIndex(cell) >> 3 * (kBits - levels): the state machine runs from the
// most significant level, so a prefix of the key costs only its levels.
uint64_t hilbertPrefix(const uint32_t cell[3], int levels) {
  // All levels' octants at once: bits 3b, 3b + 1, 3b + 2 hold level b of
  // axes 0, 1, 2 (level 20, the first, at bits 60-62).
  uint64_t octants = spreadBits(cell[0]) | spreadBits(cell[1]) << 1 | spreadBits(cell[2]) << 2;
  uint32_t at = kHilbertStart * 8;  // state * 8
  uint64_t key = 0;
  for (int b = 0; b < levels; ++b) {
    const uint32_t e = kHilbertFsm.step[at + uint32_t(octants >> 60)];
    octants = (octants << 3) & 0x7FFFFFFFFFFFFFFFull;
    key = key << 3 | (e & 7);
    at = e & ~7u;
  }
  return key;
}

void quantize(const double* p, const double* lo, const double* invExtent, uint32_t cell[3]) {
  for (int k = 0; k < 3; ++k) {
    double f = (p[k] - lo[k]) * invExtent[k] * double(kMaxCell);
    cell[k] = f <= 0.0 ? 0u : (f >= double(kMaxCell) ? kMaxCell : uint32_t(f));
  }
}

// Levels of the keys that brioSort sorts first: enough for the cells of
// that level to hold about one point each (2^levels >= 16 sqrt(n): points on
// a surface; points filling a volume need fewer), at most all 21.
int prefixLevels(size_t n) {
  int levels = 4;
  while (levels < kBits && (uint64_t(1) << (2 * (levels - 4))) < uint64_t(n)) ++levels;
  return levels;
}

}  // namespace

uint64_t hilbertIndex(const uint32_t cell[3]) {
  return hilbertPrefix(cell, kBits);
}

uint64_t hilbertKey(const double* p, const double* lo, const double* invExtent) {
  uint32_t cell[3];
  quantize(p, lo, invExtent, cell);
  return hilbertIndex(cell);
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

  // Round boundaries: n, n/2, n/4, ... down to kFirstRound.
  std::vector<size_t> ends;
  for (size_t e = n; e > kFirstRound; e /= 2) ends.push_back(e);
  ends.push_back(std::min(n, kFirstRound));
  std::reverse(ends.begin(), ends.end());
  // The radix sort's scratch for the largest round (the last, about half of
  // the points) at the end of the same allocation: a second block (8 bytes
  // per point) raised the peak of the 1M cube's whole run by as much
  // (272.0 -> 278.9 MB: it changed where the allocator put later blocks).
  size_t largest = 0;
  for (size_t k = 0, b = 0; k < ends.size(); ++k) {
    if (ends[k] > b) largest = std::max(largest, ends[k] - b), b = ends[k];
  }

  // Keys first, in the order of ids (usually increasing input indices, so the
  // coordinates are read sequentially), then the shuffle of the keyed pairs.
  // The keys are prefixes of hilbertKey (prefixLevels of its 21 levels):
  // a prefix orders two points as the whole key does unless the two share
  // it, and each run of pairs that share one inside a sorted round is then
  // sorted again by the whole keys (and the ids). So the order is the one of
  // the whole keys, for fewer levels of the state machine per point and
  // fewer digit passes of the radix sort (half.xyz, 325 points: 9 levels).
  const int levels = prefixLevels(n);
  std::vector<Keyed> keyed;
  resizePrefaulted(keyed, n + largest);
  for (size_t i = 0; i < n; ++i) {
    uint32_t cell[3];
    quantize(xyz + 3 * size_t(ids[i]), lo, invExtent, cell);
    keyed[i] = {hilbertPrefix(cell, levels), ids[i]};
  }
  uint64_t state = seed;
  for (size_t i = n - 1; i > 0; --i) {
    size_t j = size_t(splitMix64(state) % uint64_t(i + 1));
    std::swap(keyed[i], keyed[j]);
  }
  Keyed* const scratch = keyed.data() + n;
  size_t begin = 0;
  for (size_t e : ends) {
    if (e <= begin) continue;
    sortKeyed(keyed.data() + begin, e - begin, scratch, [&](Keyed* b, Keyed* end) {
      if (levels < kBits) {
        for (Keyed* k = b; k != end; ++k) {
          k->first = hilbertKey(xyz + 3 * size_t(k->second), lo, invExtent);
        }
      }
      std::sort(b, end);
    });
    begin = e;
  }
  for (size_t i = 0; i < n; ++i) ids[i] = keyed[i].second;
}

}  // namespace crustfill
