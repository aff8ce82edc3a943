// Surface reconstruction benchmark driver (ours), see bench/run-recon.sh.
//
//   recon_bench generate sphere|torus|noisy-sphere N out.xyz   fixed-seed sample
//   recon_bench run in.xyz|in.ply [truth]   reconstruct, print one line
//   recon_bench serve in.xyz|in.ply [truth] the same, samples on command
//   recon_bench inspect mesh.off [truth]    statistics of another tool's mesh
//
// `truth` names the analytic surface a generated file was sampled from
// (sphere, torus, noisy-sphere); the line then includes the largest distance
// from a triangle centroid to it, relative to the bounding-box diagonal.
// Timing (bench_repeat.h, the same procedure as bench/cgal_afsr.cpp's): an
// untimed warm-up, then samples of k whole reconstructions (Delaunay
// included); `run` takes CRUSTFILL_BENCH_REPEAT samples (0: one run, no
// warm-up), `serve` takes them one at a time when bench/run-recon.sh asks,
// alternating with AFSR's. Printed key=value pairs: n, cpu_ms and wall_ms
// (per run, the median of the samples), cpu_min_ms and wall_min_ms (the
// smallest), runs (samples), reps (runs per sample), warmup (untimed runs),
// triangles, loops, components, manifold, closed, genus, used (fraction of
// the points used as vertices), dist (of the last run's mesh), and peak
// memory (getrusage maxrss of the whole process, input included, right after
// the first run) in bytes per point.
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "bench_repeat.h"
#include "crustfill/crustfill.h"
#include "surface_samplers.h"

namespace {

constexpr double kPi = 3.14159265358979323846;

// Uniform random samples (by area) of the analytic surfaces.
std::vector<double> generate(const std::string& what, size_t n) {
  crustfill::testing::SampleRng rng(0x1234567ull);
  std::vector<double> xyz;
  xyz.reserve(3 * n);
  while (xyz.size() < 3 * n) {
    if (what == "sphere" || what == "noisy-sphere") {
      double z = 2 * rng.uniform() - 1, phi = 2 * kPi * rng.uniform(), r = std::sqrt(1 - z * z);
      double f = what == "noisy-sphere" ? 1 + 0.005 * (2 * rng.uniform() - 1) : 1.0;
      xyz.insert(xyz.end(), {f * r * std::cos(phi), f * r * std::sin(phi), f * z});
    } else {  // torus R = 1, r = 0.35, area-uniform by rejection
      double u = 2 * kPi * rng.uniform(), v = 2 * kPi * rng.uniform();
      if (rng.uniform() * 1.35 > 1 + 0.35 * std::cos(v)) continue;
      xyz.insert(xyz.end(), {(1 + 0.35 * std::cos(v)) * std::cos(u),
                             (1 + 0.35 * std::cos(v)) * std::sin(u), 0.35 * std::sin(v)});
    }
  }
  return xyz;
}

std::function<double(const double*)> truthDistance(const std::string& truth) {
  if (truth == "sphere" || truth == "noisy-sphere")
    return [](const double* p) {
      return std::abs(std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) - 1);
    };
  if (truth == "torus")
    return [](const double* p) {
      double q = std::sqrt(p[0] * p[0] + p[1] * p[1]) - 1;
      return std::abs(std::sqrt(q * q + p[2] * p[2]) - 0.35);
    };
  return nullptr;
}

long peakBytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss * 1024L;
}

void printSurface(const crustfill::Mesh& m, const std::string& truth) {
  crustfill::SurfaceReport rep;
  crustfill::Result r =
      crustfill::inspectSurface(m.xyz.data(), m.numVertices(), m.tri.data(), m.numTriangles(), rep);
  if (!r.ok()) {
    std::printf(" inspect_error=\"%s\"", r.message.c_str());
    return;
  }
  std::printf(" triangles=%zu loops=%zu components=%zu manifold=%d closed=%d genus=%lld used=%.4f",
              rep.faces, rep.boundaryLoopSizes.size(), rep.components, rep.manifold ? 1 : 0,
              rep.closed ? 1 : 0, rep.genus,
              m.numVertices() ? double(rep.usedVertices) / double(m.numVertices()) : 0.0);
  auto dist = truthDistance(truth);
  if (dist) {
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300}, worst = 0;
    for (size_t v = 0; v < m.numVertices(); ++v)
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], m.xyz[3 * v + a]);
        hi[a] = std::max(hi[a], m.xyz[3 * v + a]);
      }
    for (size_t f = 0; f < m.numTriangles(); ++f) {
      double c[3] = {0, 0, 0};
      for (int i = 0; i < 3; ++i)
        for (int a = 0; a < 3; ++a) c[a] += m.xyz[3 * size_t(m.tri[3 * f + i]) + a] / 3;
      worst = std::max(worst, dist(c));
    }
    const double diag =
        std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                  (hi[2] - lo[2]) * (hi[2] - lo[2]));
    std::printf(" dist=%.5f", worst / diag);
  }
}

bool readPoints(const char* path, crustfill::Mesh& m, bool faces) {
  crustfill::ReadOptions ro;
  ro.readFaces = faces;
  crustfill::Result r = crustfill::readMeshFile(path, ro, m);
  if (!r.ok()) std::fprintf(stderr, "recon_bench: %s\n", r.message.c_str());
  return r.ok();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 5 && std::strcmp(argv[1], "generate") == 0) {
    std::vector<double> xyz = generate(argv[2], std::strtoull(argv[3], nullptr, 10));
    FILE* f = std::fopen(argv[4], "w");
    if (!f) return 1;
    for (size_t i = 0; i < xyz.size(); i += 3)
      std::fprintf(f, "%.17g %.17g %.17g\n", xyz[i], xyz[i + 1], xyz[i + 2]);
    return std::fclose(f) == 0 ? 0 : 1;
  }
  const bool serve = argc >= 3 && std::strcmp(argv[1], "serve") == 0;
  if (argc >= 3 && (serve || std::strcmp(argv[1], "run") == 0)) {
    crustfill::Mesh in;
    if (!readPoints(argv[2], in, false)) return 1;
    const std::string truth = argc >= 4 ? argv[3] : "";
    crustfill::ReconstructResult res;
    crustfill::ReconstructOptions options;
    // CRUSTFILL_THREADS=N sets ReconstructOptions::threads (default 0: all
    // cores). cpu_ms counts the CPU time of every thread.
    if (const char* t = std::getenv("CRUSTFILL_THREADS")) options.threads = unsigned(std::atoi(t));
    // Timed as bench/cgal_afsr.cpp times AFSR (bench_repeat.h): from the
    // points in memory to the mesh in memory; the previous result is freed
    // before the clock starts.
    crustfill::Result r;
    long peak = -1;  // after the first run: what one reconstruction needs
    const BenchSamples samples = benchMeasure(
        [&]() {
          res = crustfill::ReconstructResult();
          const BenchTime t0 = benchStart();
          r = crustfill::reconstruct(in.xyz.data(), in.numVertices(), options, res);
          BenchTime t = benchSince(t0);
          if (peak < 0) peak = peakBytes();
          if (!r.ok()) t.cpuMs = -1;
          return t;
        },
        serve);
    if (!r.ok() || samples.cpuMs.empty()) {
      std::printf("error=\"%s\"\n", r.message.c_str());
      return 1;
    }
    std::printf("n=%zu ", in.numVertices());
    benchPrintTimes(samples, "cpu_ms", "wall_ms", "cpu_min_ms", "wall_min_ms");
    std::printf(" delaunay_ms=%.1f", res.delaunay.ms);
    printSurface(res.mesh, truth);
    std::printf(" bytes_per_point=%.0f\n", double(peak) / double(in.numVertices()));
    return 0;
  }
  if (argc >= 3 && std::strcmp(argv[1], "inspect") == 0) {
    crustfill::Mesh m;
    if (!readPoints(argv[2], m, true)) return 1;
    std::printf("n=%zu", m.numVertices());
    printSurface(m, argc >= 4 ? argv[3] : "");
    std::printf("\n");
    return 0;
  }
  std::fprintf(stderr,
               "usage: recon_bench generate sphere|torus|noisy-sphere N out.xyz\n"
               "       recon_bench run|serve in.xyz [truth]\n"
               "       recon_bench inspect mesh.off [truth]\n");
  return 2;
}
