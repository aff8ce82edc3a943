// Page prefaulting for the large scratch and output arrays of the Delaunay
// stage (delaunay3d.cpp, spatial_sort.cpp).
//
// Why: a fresh array's pages are mapped by the kernel at their first write,
// one trap per 4 KiB page. On the benchmark VM a trap costs ~10 us, so
// first touches were ~20% of the time of a 21k-point scan (perf: memset of
// std::vector's value-initialisation plus the kernel's fault path; 1,100
// faults per run). madvise(MADV_POPULATE_WRITE) (Linux 5.14) maps a whole
// range in one call, with the same pages and the same resident memory (only
// pages about to be written are populated). Elsewhere, under Emscripten, or
// when the kernel refuses, nothing happens and the writes fault as before.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#if defined(__linux__) && !defined(__EMSCRIPTEN__)
#include <sys/mman.h>
#include <unistd.h>
#endif

namespace crustfill {

// Populates the whole pages inside [begin, end), which must lie in one
// allocation that the caller is about to write.
inline void prefault(const void* begin, const void* end) {
#if defined(__linux__) && !defined(__EMSCRIPTEN__) && defined(MADV_POPULATE_WRITE)
  static const uintptr_t page = uintptr_t(sysconf(_SC_PAGESIZE));
  const uintptr_t b = (uintptr_t(begin) + page - 1) & ~(page - 1);
  const uintptr_t e = uintptr_t(end) & ~(page - 1);
  if (e > b) madvise(reinterpret_cast<void*>(b), e - b, MADV_POPULATE_WRITE);
#else
  (void)begin, (void)end;
#endif
}

// v.resize(n) with the new elements' pages populated first (reserve, prefault
// the tail, then the value-initialising resize).
template <class T>
void resizePrefaulted(std::vector<T>& v, size_t n) {
  if (n > v.capacity()) v.reserve(n);
  if (n > v.size()) prefault(v.data() + v.size(), v.data() + n);
  v.resize(n);
}

// v.assign(n, value) with its pages populated first.
template <class T>
void assignPrefaulted(std::vector<T>& v, size_t n,
                      const typename std::vector<T>::value_type& value) {
  v.clear();
  v.reserve(n);
  prefault(v.data(), v.data() + n);
  v.assign(n, value);
}

}  // namespace crustfill
