// How the bench drivers time a run (bench/delaunay_bench.cpp, recon_bench.cpp,
// cgal_delaunay.cpp): one untimed warm-up, then the median of
// CRUSTFILL_BENCH_REPEAT timed runs inside the process, the same for ours and
// for CGAL.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <vector>

#ifdef __EMSCRIPTEN__
#include <emscripten/em_asm.h>
#endif

// CRUSTFILL_BENCH_REPEAT: timed runs after the warm-up (default 5); 0 is one
// run without warm-up (for callgrind and perf record: one run per profile).
// Under Node the wasm build reads it from process.env (Emscripten's getenv
// sees only its own default environment).
inline int benchRepeat() {
#ifdef __EMSCRIPTEN__
  const int n = EM_ASM_INT({
    const v = process.env.CRUSTFILL_BENCH_REPEAT;
    return v === undefined ? 5 : parseInt(v, 10) | 0;
  });
#else
  const char* s = std::getenv("CRUSTFILL_BENCH_REPEAT");
  const int n = s ? std::atoi(s) : 5;
#endif
  return n < 0 ? 0 : n;
}

inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}
