// A small fork-join loop for the embarrassingly parallel passes of the
// reconstruction (per tetrahedron, per point, per input chunk).
//
// Contract: parallelChunks(threads, n, chunks, fn) splits [0, n) into
// `chunks` contiguous ranges of near-equal size, calls fn(chunk, begin, end)
// once per range, chunk c on worker c % workers (worker 0 is the calling
// thread, the others are std::threads started for the call), and returns
// when all are done. The split depends only on n and the chunk count,
// never on timing, so a caller that writes per-chunk results and combines
// them in chunk order gets the same output however the chunks were
// scheduled. An exception thrown by fn (std::bad_alloc) is caught in its
// thread and the one of the lowest chunk is rethrown on the calling thread
// after all have finished.
//
// Under __EMSCRIPTEN__ without -pthread (the universal wasm build: Node, file://,
// pages without COOP/COEP headers) everything runs on the calling thread, in
// chunk order. Under __EMSCRIPTEN_PTHREADS__ (core-mt, used by the page's core
// worker when it is cross-origin isolated) the passes use std::thread as
// natively, on at most CRUSTFILL_WASM_MAX_THREADS threads, because each
// thread needs a Web Worker of the pre-created pool: the link sets
// PTHREAD_POOL_SIZE to min(navigator.hardwareConcurrency, that cap) - 1, and
// a thread joined by the calling thread returns its worker to the pool at
// once, so no pass waits for a worker to start (which needs the event loop
// the blocked caller holds). See wasm/CMakeLists.txt.
#pragma once

#include <algorithm>
#include <cstddef>
#include <exception>
#include <vector>

#if !defined(__EMSCRIPTEN__) || defined(__EMSCRIPTEN_PTHREADS__)
#define CRUSTFILL_PARALLEL_THREADS 1
#include <thread>
#endif
#if defined(__linux__) && !defined(__EMSCRIPTEN__)
#include <sched.h>
#endif
#if defined(__EMSCRIPTEN_PTHREADS__) && !defined(CRUSTFILL_WASM_MAX_THREADS)
#error "the pthread wasm build sets CRUSTFILL_WASM_MAX_THREADS (wasm/CMakeLists.txt)"
#endif

namespace crustfill {

// Threads to use for a request of `threads` (0 = every CPU the calling thread
// may run on: on Linux the CPUs of its affinity mask, so `taskset` and a
// container's CPU set are honoured, where hardware_concurrency() counts all
// online CPUs; elsewhere hardware_concurrency()).
inline unsigned resolveThreads(unsigned threads) {
#if defined(__EMSCRIPTEN_PTHREADS__)
  // hardware_concurrency() is navigator.hardwareConcurrency here. The pool
  // has cap - 1 workers: one thread more would find none (and fail, as
  // PTHREAD_POOL_SIZE_STRICT=2; a worker started later could only load
  // once the caller returned to the event loop).
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const unsigned cap = std::min(cores, unsigned(CRUSTFILL_WASM_MAX_THREADS));
  return threads == 0 || threads > cap ? cap : threads;
#elif defined(__EMSCRIPTEN__)
  (void)threads;
  return 1;
#else
  if (threads != 0) return threads;
#if defined(__linux__)
  cpu_set_t allowed;
  if (sched_getaffinity(0, sizeof allowed, &allowed) == 0 && CPU_COUNT(&allowed) > 0)
    return unsigned(CPU_COUNT(&allowed));
#endif
  threads = std::thread::hardware_concurrency();
  return threads == 0 ? 1 : threads;
#endif
}

// Below this many items a pass runs on one thread: starting threads costs
// more CPU than it saves (measured on v-elephant.xyz, 2775 points, 17k
// tetrahedra: 3 ms more CPU of 36 with two threads at a threshold of 4096).
constexpr size_t kMinParallelItems = size_t(1) << 15;

// Chunks for a pass over n items: one per thread, or 1 for small passes.
inline size_t chunksFor(unsigned threads, size_t n) {
  return n < kMinParallelItems ? 1 : resolveThreads(threads);
}

// Range of chunk c of `chunks` over [0, n).
inline void chunkRange(size_t n, size_t chunks, size_t c, size_t& begin, size_t& end) {
  begin = n * c / chunks;
  end = n * (c + 1) / chunks;
}

// Runs fn(chunk, begin, end) for `chunks` ranges over [0, n) on at most
// `threads` threads (resolved), chunk c on thread c % threads.
template <class Fn>
void parallelChunks(unsigned threads, size_t n, size_t chunks, Fn&& fn) {
  if (chunks == 0) return;
  const size_t workers = std::min<size_t>(resolveThreads(threads), chunks);
  if (workers <= 1) {
    for (size_t c = 0; c < chunks; ++c) {
      size_t b, e;
      chunkRange(n, chunks, c, b, e);
      fn(c, b, e);
    }
    return;
  }
#ifdef CRUSTFILL_PARALLEL_THREADS
  std::vector<std::exception_ptr> errors(chunks);
  auto runWorker = [&](size_t w) {
    for (size_t c = w; c < chunks; c += workers) {
      size_t b, e;
      chunkRange(n, chunks, c, b, e);
      try {
        fn(c, b, e);
      } catch (...) {
        errors[c] = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(workers - 1);
  for (size_t w = 1; w < workers; ++w) pool.emplace_back(runWorker, w);
  runWorker(0);
  for (std::thread& t : pool) t.join();
  for (std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
#endif
}

// One chunk per thread: for passes whose result does not depend on where
// the ranges are cut (per-element outputs, exact max/min reductions).
template <class Fn>
void parallelFor(unsigned threads, size_t n, Fn&& fn) {
  parallelChunks(threads, n, chunksFor(threads, n), fn);
}

// dst[i] = max(dst[i], parts[0][i], parts[1][i], ...) for every i, on
// `threads`; the parts are freed after. For passes whose chunks each keep a
// per-point maximum of their own (poles, cocone radii): max is exact, so
// the result does not depend on how the pass was split.
template <class T>
void mergeMaxInto(unsigned threads, std::vector<T>& dst, std::vector<std::vector<T>>& parts) {
  if (parts.empty()) return;
  parallelFor(threads, dst.size(), [&](size_t, size_t b, size_t e) {
    for (const std::vector<T>& part : parts)
      for (size_t i = b; i < e; ++i) dst[i] = std::max(dst[i], part[i]);
  });
  std::vector<std::vector<T>>().swap(parts);
}

}  // namespace crustfill
