// Disjoint sets over 0..n-1 with path halving (Tarjan and van Leeuwen,
// "Worst-case analysis of set union algorithms", JACM 1984): near-constant
// amortized time per operation, 4 bytes per element. unite() makes the
// smaller root the parent, so each set's root is its smallest element
// whatever the order of the unions.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <vector>

namespace crustfill {

class UnionFind {
 public:
  explicit UnionFind(size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0u); }
  uint32_t find(uint32_t x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  void unite(uint32_t a, uint32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<uint32_t> parent_;
};

}  // namespace crustfill
