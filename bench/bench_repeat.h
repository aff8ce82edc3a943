// The one timing procedure of the bench drivers (bench/delaunay_bench.cpp,
// cgal_delaunay.cpp, recon_bench.cpp, cgal_afsr.cpp; natively and, for
// delaunay_bench, compiled by em++ for Node), so ours and CGAL are timed by the
// same code with the same rule:
//
//  1. Warm-up, not timed: at least two runs, and runs until their CPU time
//     adds up to at least CRUSTFILL_BENCH_MIN_MS (default 100), so the runs
//     per sample are not counted from a cold first run (page faults of the
//     first allocations, Node's compilation and tier-up of the wasm); only
//     when the first run alone took 10x CRUSTFILL_BENCH_MIN_MS or more is it
//     the whole warm-up (large inputs: one run per sample anyway).
//  2. Runs per sample: k = ceil(CRUSTFILL_BENCH_MIN_MS / CPU time of the last
//     warm-up run), at least 1. A sample is k consecutive runs and reports the
//     time per run (the sum of the k runs' times / k), so a 0.4 ms input is
//     measured over ~100 ms, not over one 0.4 ms run of timer and scheduler
//     noise; an input of 100 ms or more has k = 1.
//  3. Timed samples: CRUSTFILL_BENCH_REPEAT (default 7). In `serve` mode the
//     samples are taken one at a time on command (a line "sample" on stdin, a
//     line "sample cpums=.. ms=.." back), so bench/run-*.sh can alternate
//     the tools' samples (ours, CGAL, CGAL, ours, ...) while both processes
//     stay warm: a slow phase of the shared machine then hits both tools.
//     CRUSTFILL_BENCH_REPEAT=0: one run, no warm-up (callgrind, perf record).
//
// Each run times only what it measures (the driver calls benchStart() and
// benchSince() around the call; setting up and freeing the output stay
// outside, for both tools alike). CPU time is the process's (native:
// clock(), all threads; wasm: Node's process.cpuUsage(), all of Node's
// threads); wall time is std::chrono::steady_clock.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <vector>

#ifdef __EMSCRIPTEN__
#include <emscripten/em_asm.h>
#endif

// An environment variable as an integer, `fallback` when unset. Under Node
// the wasm build reads process.env (Emscripten's getenv sees only its own
// default environment).
inline int benchEnvInt(const char* name, int fallback) {
#ifdef __EMSCRIPTEN__
  return EM_ASM_INT(
      {
        const v = process.env[UTF8ToString($0)];
        return v === undefined ? $1 : parseInt(v, 10) | 0;
      },
      name, fallback);
#else
  const char* s = std::getenv(name);
  return s ? std::atoi(s) : fallback;
#endif
}

// CRUSTFILL_BENCH_REPEAT: timed samples after the warm-up (default 7, as the
// rounds of bench/run-*.sh); 0 is one run without warm-up (for callgrind and
// perf record: one run per profile).
inline int benchRepeat() { return std::max(0, benchEnvInt("CRUSTFILL_BENCH_REPEAT", 7)); }

// CRUSTFILL_BENCH_MIN_MS: the least CPU time of the warm-up and of a sample.
inline double benchMinSampleMs() {
  return double(std::max(1, benchEnvInt("CRUSTFILL_BENCH_MIN_MS", 100)));
}

inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

// CPU milliseconds of the process. Under Node, clock() is wall time, so the
// wasm build asks Node (user + system of all its threads, which includes
// the background compilation of the module and the garbage collector).
inline double benchCpuMs() {
#ifdef __EMSCRIPTEN__
  return EM_ASM_DOUBLE({
    const u = process.cpuUsage();
    return (u.user + u.system) / 1000;
  });
#else
  return 1000.0 * double(std::clock()) / CLOCKS_PER_SEC;
#endif
}

inline double benchWallMs() {
  return std::chrono::duration<double, std::milli>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

struct BenchTime {
  double cpuMs = 0, wallMs = 0;
};

inline BenchTime benchStart() { return {benchCpuMs(), benchWallMs()}; }
inline BenchTime benchSince(const BenchTime& t0) {
  return {benchCpuMs() - t0.cpuMs, benchWallMs() - t0.wallMs};
}

// The timed samples of one tool on one input: time per run of each sample.
struct BenchSamples {
  int reps = 1;     // runs per sample
  int warmups = 0;  // untimed runs before the first sample
  std::vector<double> cpuMs, wallMs;
};

// The procedure of the header. `run` does one run and returns the time of
// what it measures (benchStart/benchSince), or a negative cpuMs on failure
// (benchMeasure then stops and returns what it has; the caller reports the
// failure). `serve`: take the samples on command from stdin (see the header);
// otherwise take CRUSTFILL_BENCH_REPEAT of them at once.
template <class Run>
BenchSamples benchMeasure(Run&& run, bool serve) {
  BenchSamples s;
  const int repeat = benchRepeat();
  if (repeat == 0 && !serve) {  // one run, no warm-up
    const BenchTime t = run();
    if (t.cpuMs >= 0) s.cpuMs.push_back(t.cpuMs), s.wallMs.push_back(t.wallMs);
    return s;
  }
  const double minMs = benchMinSampleMs();
  double warmMs = 0, lastMs = 0;
  while (warmMs < minMs || s.warmups < 2) {
    const BenchTime t = run();
    if (t.cpuMs < 0) return s;
    ++s.warmups;
    warmMs += t.cpuMs;
    lastMs = t.cpuMs;
    if (s.warmups == 1 && t.cpuMs >= 10 * minMs) break;
  }
  s.reps = std::max(1, int(std::ceil(minMs / std::max(lastMs, 1e-3))));
  auto sample = [&]() {
    BenchTime sum;
    for (int i = 0; i < s.reps; ++i) {
      const BenchTime t = run();
      if (t.cpuMs < 0) return false;
      sum.cpuMs += t.cpuMs;
      sum.wallMs += t.wallMs;
    }
    s.cpuMs.push_back(sum.cpuMs / s.reps);
    s.wallMs.push_back(sum.wallMs / s.reps);
    return true;
  };
  if (!serve) {
    for (int i = 0; i < repeat; ++i)
      if (!sample()) break;
    return s;
  }
  std::printf("ready reps=%d warmup=%d\n", s.reps, s.warmups);
  std::fflush(stdout);
  char line[64];
  while (std::fgets(line, sizeof line, stdin) && std::strncmp(line, "sample", 6) == 0) {
    if (!sample()) break;
    std::printf("sample cpums=%.4f ms=%.4f\n", s.cpuMs.back(), s.wallMs.back());
    std::fflush(stdout);
  }
  return s;
}

// The summary fields every driver prints: medians and minima of the samples'
// times per run, samples (runs=), runs per sample (reps=), warm-up runs.
inline void benchPrintTimes(const BenchSamples& s, const char* cpuKey, const char* wallKey,
                            const char* cpuMinKey, const char* wallMinKey) {
  if (s.cpuMs.empty()) return;
  std::printf("%s=%.4f %s=%.4f %s=%.4f %s=%.4f runs=%zu reps=%d warmup=%d", cpuKey,
              median(s.cpuMs), wallKey, median(s.wallMs), cpuMinKey,
              *std::min_element(s.cpuMs.begin(), s.cpuMs.end()), wallMinKey,
              *std::min_element(s.wallMs.begin(), s.wallMs.end()), s.cpuMs.size(), s.reps,
              s.warmups);
}
