// Delaunay benchmark driver (ours). The same source builds natively (g++ -O3
// against libcrustfill.a) and with em++ for Node (see bench/run-delaunay.sh).
//
//   delaunay_bench generate cube|sphere|torus N out.bin   fixed-seed input file
//   delaunay_bench convert in.xyz|in.off out.bin    vertices of a data file
//   delaunay_bench run in.bin                       triangulate, print one line
//   delaunay_bench serve in.bin                     the same, samples on command
//
// .bin: uint64 n, then n*3 little-endian doubles. Timing (bench_repeat.h, the
// same procedure as bench/cgal_delaunay.cpp's): an untimed warm-up, then
// samples of k runs of delaunay3d alone. `run` takes CRUSTFILL_BENCH_REPEAT
// samples (0: one run, no warm-up); `serve` takes them one at a time when
// bench/run-delaunay.sh asks, alternating with CGAL's. The last line has
// key=value pairs: n, cpums and ms (CPU and wall milliseconds per run, the
// median of the samples), min_cpums and min_ms (the smallest), runs
// (samples), reps (runs per sample), warmup (untimed runs), finite and
// infinite tets, predicate stage counts of one run, and peak memory (native:
// getrusage maxrss; wasm: heap size) right after the first run, output
// included: the repeats can raise the process's maximum by heap
// fragmentation (1M cube: 272 -> 276 MB), which one triangulation never sees;
// hash= (the output arrays as they are) and tetset= (the set of tetrahedra,
// order-independent; see tetSetHash).
#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "bench_repeat.h"
#include "crustfill/crustfill.h"

#ifdef __EMSCRIPTEN__
#include <emscripten/heap.h>
#endif

namespace {

uint64_t splitMix(uint64_t& s) {
  uint64_t z = (s += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}
double unit(uint64_t& s) {
  return double(splitMix(s) >> 11) * (1.0 / 9007199254740992.0);
}

// The browser bench's torus (bench/web-bench-data.mjs, torusCloud with seed
// 1): R = 1, r = 0.4, one point per cell of a jittered grid of the (u, v)
// domain, three patches left out. The same generator and formulas (the libm
// may round cos/sin differently from V8 in the last bit). Its rings of points
// on the tube's circles make about 20 finite tetrahedra per point.
std::vector<double> torusCloud(size_t n) {
  uint32_t s = 1;
  auto rnd = [&s] {
    s = s * 1664525u + 1013904223u;
    return double(s) / 4294967296.0;
  };
  const double kPi = 3.14159265358979323846, R = 1, r = 0.4, holeRadius = 0.3;
  const double holes[3][2] = {{0.5, 0.25}, {2.5, 1.5}, {4.5, 3.5}};
  size_t nv = std::max<size_t>(8, size_t(std::llround(std::sqrt(double(n) * r / R))));
  size_t nu = std::max<size_t>(8, size_t(std::llround(double(n) / double(nv))));
  std::vector<double> out;
  out.reserve(3 * nu * nv);
  for (size_t i = 0; i < nu; ++i) {
    for (size_t j = 0; j < nv; ++j) {
      double u = ((double(i) + 0.25 + 0.5 * rnd()) / double(nu)) * 2 * kPi;
      double v = ((double(j) + 0.25 + 0.5 * rnd()) / double(nv)) * 2 * kPi;
      bool cut = false;
      for (const auto& h : holes) cut |= std::hypot(u - h[0], (v - h[1]) * (r / R)) < holeRadius;
      if (cut) continue;
      double c = R + r * std::cos(v);
      out.insert(out.end(), {c * std::cos(u), c * std::sin(u), r * std::sin(v)});
    }
  }
  return out;
}

bool writeBin(const char* path, const std::vector<double>& xyz) {
  FILE* f = std::fopen(path, "wb");
  if (!f) return false;
  uint64_t n = xyz.size() / 3;
  bool ok =
      std::fwrite(&n, 8, 1, f) == 1 && std::fwrite(xyz.data(), 8, xyz.size(), f) == xyz.size();
  return std::fclose(f) == 0 && ok;
}

bool readBin(const char* path, std::vector<double>& xyz) {
  FILE* f = std::fopen(path, "rb");
  if (!f) return false;
  uint64_t n = 0;
  bool ok = std::fread(&n, 8, 1, f) == 1;
  if (ok) {
    xyz.resize(3 * n);
    ok = std::fread(xyz.data(), 8, xyz.size(), f) == xyz.size();
  }
  std::fclose(f);
  return ok;
}

// Vertices of an ASCII .off or the first three numbers of each .xyz line.
bool readText(const std::string& path, std::vector<double>& xyz) {
  std::ifstream in(path);
  if (!in) return false;
  std::string line;
  bool off = path.size() > 4 && path.substr(path.size() - 4) == ".off";
  if (off) {
    // Header "OFF", then "nv nf ne", then nv vertex lines; '#' lines skipped.
    std::vector<double> numbers;
    bool header = false;
    size_t nv = 0;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream ls(line);
      if (!header) {
        std::string tag;
        ls >> tag;
        if (tag != "OFF") return false;
        header = true;
        if (!(ls >> nv)) continue;
      } else if (nv == 0) {
        ls >> nv;
        continue;
      } else {
        double v;
        while (ls >> v) numbers.push_back(v);
        if (numbers.size() >= 3 * nv) break;
      }
    }
    if (nv == 0 || numbers.size() < 3 * nv) return false;
    xyz.assign(numbers.begin(), numbers.begin() + 3 * nv);
    return true;
  }
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    double p[3];
    if (ls >> p[0] >> p[1] >> p[2]) xyz.insert(xyz.end(), p, p + 3);
  }
  return !xyz.empty();
}

long peakBytes() {
#ifdef __EMSCRIPTEN__
  return long(emscripten_get_heap_size());
#else
  rusage u;
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss * 1024L;
#endif
}

// A checksum of the SET of oriented tetrahedra, infinite ones included,
// independent of the order of the tetrahedra and of the rotation of each one's
// vertices: a change that only reorders the output (another walk, another
// cavity search order) keeps it, hash= does not. Each tetrahedron's vertices
// are sorted, and when the sort was an odd permutation the last two are
// swapped: two listings of a tetrahedron give the same tuple exactly when they
// differ by an even permutation (the same orientation). The neighbours follow
// from the set, so they are not hashed.
uint64_t tetSetHash(const crustfill::TetMesh& tets) {
  std::vector<std::array<uint32_t, 4>> all(tets.numTets());
  for (size_t t = 0; t < all.size(); ++t) {
    std::array<uint32_t, 4>& k = all[t];
    for (int i = 0; i < 4; ++i) k[i] = tets.tetVerts[4 * t + i];
    bool odd = false;
    for (int i = 1; i < 4; ++i) {  // insertion sort, counting the swaps' parity
      for (int j = i; j > 0 && k[j - 1] > k[j]; --j) std::swap(k[j - 1], k[j]), odd = !odd;
    }
    if (odd) std::swap(k[2], k[3]);
  }
  std::sort(all.begin(), all.end());
  uint64_t hash = 0xcbf29ce484222325ull;
  for (const std::array<uint32_t, 4>& k : all) {
    for (uint32_t x : k) hash = (hash ^ x) * 0x100000001b3ull;
  }
  return hash;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 5 && std::strcmp(argv[1], "generate") == 0 && std::strcmp(argv[2], "torus") == 0) {
    return writeBin(argv[4], torusCloud(std::strtoull(argv[3], nullptr, 10))) ? 0 : 1;
  }
  if (argc >= 5 && std::strcmp(argv[1], "generate") == 0) {
    size_t n = std::strtoull(argv[3], nullptr, 10);
    bool sphere = std::strcmp(argv[2], "sphere") == 0;
    uint64_t s = sphere ? 0x5eed5eedull : 0xc0bec0beull;
    std::vector<double> xyz;
    xyz.reserve(3 * n);
    for (size_t i = 0; i < n; ++i) {
      if (sphere) {
        // Uniform on the unit sphere (Archimedes: z uniform, angle uniform).
        double z = 2 * unit(s) - 1, a = 2 * 3.14159265358979323846 * unit(s);
        double r = std::sqrt(std::fmax(0.0, 1 - z * z));
        xyz.insert(xyz.end(), {r * std::cos(a), r * std::sin(a), z});
      } else {
        xyz.insert(xyz.end(), {unit(s), unit(s), unit(s)});
      }
    }
    return writeBin(argv[4], xyz) ? 0 : 1;
  }
  if (argc >= 4 && std::strcmp(argv[1], "convert") == 0) {
    std::vector<double> xyz;
    if (!readText(argv[2], xyz)) {
      std::fprintf(stderr, "cannot read %s\n", argv[2]);
      return 1;
    }
    return writeBin(argv[3], xyz) ? 0 : 1;
  }
  const bool serve = argc >= 3 && std::strcmp(argv[1], "serve") == 0;
  if (argc >= 3 && (serve || std::strcmp(argv[1], "run") == 0)) {
    std::vector<double> xyz;
    if (!readBin(argv[2], xyz)) {
      std::fprintf(stderr, "cannot read %s\n", argv[2]);
      return 1;
    }
    long before = peakBytes();
    // Timed as bench/cgal_delaunay.cpp times CGAL (bench_repeat.h): the
    // triangulation alone; the previous output is freed before the clock
    // starts, as CGAL's triangulation is destroyed after its clock stops.
    crustfill::TetMesh tets;
    crustfill::DelaunayStats st;
    long peak = -1;  // after the first run: what one cold run needs (see the header)
    std::string error;
    const BenchSamples samples = benchMeasure(
        [&]() {
          tets = crustfill::TetMesh();
          const BenchTime t0 = benchStart();
          crustfill::Result r = crustfill::delaunay3d(xyz.data(), xyz.size() / 3,
                                                      crustfill::DelaunayOptions(), tets, &st);
          BenchTime t = benchSince(t0);
          if (!r.ok()) error = r.message, t.cpuMs = -1;
          if (peak < 0) peak = peakBytes();
          return t;
        },
        serve);
    if (!error.empty() || samples.cpuMs.empty()) {
      std::fprintf(stderr, "delaunay3d failed: %s\n", error.c_str());
      return 1;
    }
    // A checksum of the output arrays (tetrahedron order included), to see
    // that a change of the builder left its output identical.
    uint64_t hash = 0xcbf29ce484222325ull;
    for (const std::vector<uint32_t>* a : {&tets.tetVerts, &tets.tetNeighbors}) {
      for (uint32_t x : *a) hash = (hash ^ x) * 0x100000001b3ull;
    }
    const uint64_t setHash = tetSetHash(tets);
    std::printf("n=%zu ", xyz.size() / 3);
    benchPrintTimes(samples, "cpums", "ms", "min_cpums", "min_ms");
    std::printf(
        " finite=%zu infinite=%zu peak=%ld before=%ld "
        "orient=%llu/%llu/%llu/%llu "
        "insphere=%llu/%llu/%llu/%llu/%llu sos=%llu maxcavity=%zu hash=%016llx tetset=%016llx\n",
        st.finiteTets, st.infiniteTets, peak, before,
        (unsigned long long)st.orientCalls, (unsigned long long)st.orientStatic,
        (unsigned long long)st.orientDynamic, (unsigned long long)st.orientExact,
        (unsigned long long)st.insphereCalls, (unsigned long long)st.insphereStatic,
        (unsigned long long)st.insphereDynamic, (unsigned long long)st.insphereDoubleWord,
        (unsigned long long)st.insphereExact, (unsigned long long)st.insphereSymbolic,
        st.maxCavity, (unsigned long long)hash, (unsigned long long)setHash);
    return 0;
  }
  std::fprintf(stderr,
               "usage: delaunay_bench generate cube|sphere|torus N out.bin | convert in out.bin | "
               "run|serve in.bin\n");
  return 2;
}
