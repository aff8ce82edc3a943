// Hole-filling benchmark (driven by bench/run-holes.sh).
//   holes_bench prepare DIR [DATA]   write the cases: DIR/<case>.off (input with
//                                    holes) and DIR/<case>.truth.off (ground truth)
//   holes_bench evaluate DIR         fill each case with every crustfill strategy,
//                                    score those and the CGAL outputs
//                                    DIR/<case>.cgal-<mode>.off (+ .txt with its
//                                    timing line); print a Markdown table
//   holes_bench compare DIR CGAL_HOLES ROUNDS N
//                                    speed against CGAL triangulate_hole,
//                                    alternating: each round runs, case by
//                                    case, CGAL_HOLES tri (a process) then
//                                    the four crustfill strategies, both best
//                                    of N after one warm-up; prints one table
//                                    row per case and round with the ratios,
//                                    against CGAL's filling alone and against
//                                    its whole task from the same arrays
//                                    (build the Surface_mesh, find the border
//                                    cycles, fill; see cgal_holes.cpp)
//   holes_bench speed                the target "10,000 holes of <= 50 edges in
//                                    under 1 s": a torus with 10,000 holes
// Scores: loops closed; new self-intersecting face pairs (exact, with
// bit-identical vertices merged); non-manifold edges; boundary edges left; mean
// distance from the ground truth (its vertices and face centroids) to the
// result, relative to the bounding-box diagonal; time (crustfill: all of
// fillHoles from the flat arrays, best of 50 after one warm-up call, and the
// filling alone, the sum of its per-hole times; CGAL: the triangulate_* calls
// on a built Surface_mesh, best of 50 after one warm-up fill; compare adds
// CGAL's whole task from the same indexed arrays as fillHoles).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "../tests/test_meshes.h"
#include "crustfill/crustfill.h"
#include "intersect.h"

using namespace crustfill;
using namespace crustfill::testing;

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

bool fileExists(const std::string& p) {
  return std::ifstream(p).good();
}

Mesh readOrDie(const std::string& path) {
  Mesh m;
  ReadOptions o;  // merges bit-identical vertices
  Result r = readMeshFile(path, o, m);
  if (!r.ok()) {
    std::fprintf(stderr, "holes_bench: %s\n", r.message.c_str());
    std::exit(1);
  }
  return m;
}

void writeOrDie(const std::string& path, const Mesh& m) {
  Result r = writeMeshFile(path, m, WriteOptions{});
  if (!r.ok()) {
    std::fprintf(stderr, "holes_bench: %s\n", r.message.c_str());
    std::exit(1);
  }
}

// Removes the faces within `radius` (through centroids) of `count` random
// vertices, skipping centres too close to earlier ones so holes stay apart.
Mesh cutRandomHoles(const Mesh& m, int count, double rmin, double rmax, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ur(rmin, rmax);
  std::vector<std::array<double, 4>> holes;
  for (int tries = 0; int(holes.size()) < count && tries < 100 * count; ++tries) {
    const uint32_t v = rng() % m.numVertices();
    const double* p = &m.xyz[3 * v];
    const double r = ur(rng);
    bool ok = true;
    for (const auto& h : holes)
      ok = ok && std::hypot(p[0] - h[0], p[1] - h[1], p[2] - h[2]) > 2.5 * (r + h[3]);
    if (ok) holes.push_back({p[0], p[1], p[2], r});
  }
  return removeFaces(m, [&](size_t f) {
    double c[3];
    faceCentroid(m, f, c);
    for (const auto& h : holes)
      if (std::hypot(c[0] - h[0], c[1] - h[1], c[2] - h[2]) < h[3]) return true;
    return false;
  });
}

double bboxDiagonal(const Mesh& m) {
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (size_t v = 0; v < m.numVertices(); ++v)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], m.xyz[3 * v + k]);
      hi[k] = std::max(hi[k], m.xyz[3 * v + k]);
    }
  return std::hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
}

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection
// 5.1.5, written out by region).
double pointTriangleDistance(const double* p, const double* a, const double* b, const double* c) {
  auto sub = [](const double* x, const double* y, double* o) {
    for (int k = 0; k < 3; ++k) o[k] = x[k] - y[k];
  };
  auto dot = [](const double* x, const double* y) {
    return x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
  };
  double ab[3], ac[3], ap[3], bp[3], cp[3], q[3];
  sub(b, a, ab);
  sub(c, a, ac);
  sub(p, a, ap);
  auto distTo = [&](const double* x) { return std::hypot(p[0] - x[0], p[1] - x[1], p[2] - x[2]); };
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return distTo(a);
  sub(p, b, bp);
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return distTo(b);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    for (int k = 0; k < 3; ++k) q[k] = a[k] + v * ab[k];
    return distTo(q);
  }
  sub(p, c, cp);
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return distTo(c);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    for (int k = 0; k < 3; ++k) q[k] = a[k] + w * ac[k];
    return distTo(q);
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    for (int k = 0; k < 3; ++k) q[k] = b[k] + w * (c[k] - b[k]);
    return distTo(q);
  }
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  for (int k = 0; k < 3; ++k) q[k] = a[k] + ab[k] * v + ac[k] * w;
  return distTo(q);
}

// Mean distance from the truth's vertices and face centroids to `m`.
double meanDistance(const Mesh& truth, const Mesh& m) {
  FaceGrid grid;
  grid.build(m.xyz.data(), m.tri.data(), m.numTriangles());
  double edge = 0;
  for (size_t f = 0; f < m.numTriangles(); ++f) {
    const Box3 b = faceBox(m.xyz.data(), &m.tri[3 * f]);
    edge += std::max({b.hi[0] - b.lo[0], b.hi[1] - b.lo[1], b.hi[2] - b.lo[2]});
  }
  edge /= double(std::max<size_t>(1, m.numTriangles()));
  const double diag = bboxDiagonal(m);
  double sum = 0;
  size_t count = 0;
  auto sample = [&](const double* p) {
    for (double r = edge; r < 4 * diag; r *= 2) {
      Box3 box;
      for (int k = 0; k < 3; ++k) box.lo[k] = p[k] - r, box.hi[k] = p[k] + r;
      double best = 1e300;
      grid.query(box, [&](uint32_t f) {
        const uint32_t* t = &m.tri[3 * f];
        best = std::min(
            best, pointTriangleDistance(p, &m.xyz[3 * t[0]], &m.xyz[3 * t[1]], &m.xyz[3 * t[2]]));
      });
      if (best <= r) {
        sum += best;
        ++count;
        return;
      }
    }
  };
  for (size_t v = 0; v < truth.numVertices(); ++v) sample(&truth.xyz[3 * v]);
  for (size_t f = 0; f < truth.numTriangles(); ++f) {
    double c[3];
    faceCentroid(truth, f, c);
    sample(c);
  }
  return count ? sum / double(count) / bboxDiagonal(truth) : 0;
}

struct Score {
  std::string method;
  size_t loops = 0, closed = 0;
  long long newIntersections = 0;
  size_t nonManifoldEdges = 0, boundaryEdges = 0;
  double distance = 0, ms = 0;
  double fillOnlyMs = -1;  // crustfill: the per-hole times, without the setup
};

Score score(const std::string& method, const Mesh& truth, size_t baseIntersections,
            const Mesh& out) {
  Score s;
  s.method = method;
  s.newIntersections = (long long)countSelfIntersections(out.xyz.data(), out.numVertices(),
                                                         out.tri.data(), out.numTriangles()) -
                       (long long)baseIntersections;
  SurfaceReport rep;
  inspectSurface(out.xyz.data(), out.numVertices(), out.tri.data(), out.numTriangles(), rep);
  s.nonManifoldEdges = rep.nonManifoldEdges;
  s.boundaryEdges = rep.boundaryEdges;
  s.distance = meanDistance(truth, out);
  return s;
}

void printRow(const std::string& name, const Score& s) {
  char fillOnly[32] = "";
  if (s.fillOnlyMs >= 0) std::snprintf(fillOnly, sizeof fillOnly, "%.2f", s.fillOnlyMs);
  std::printf("| %s | %s | %zu / %zu | %lld | %zu | %zu | %.2e | %.2f | %s |\n", name.c_str(),
              s.method.c_str(), s.closed, s.loops, s.newIntersections, s.nonManifoldEdges,
              s.boundaryEdges, s.distance, s.ms, fillOnly);
}

// The options of every crustfill row: CGAL fills every cycle, so compare on
// all of them.
FillOptions benchOptions(FillStrategy strategy, bool refineFair) {
  FillOptions o;
  o.strategy = strategy;
  o.refine = o.fair = refineFair;
  o.maxHoleEdges = 250;
  o.minWeightMaxEdges = 200;
  return o;
}

// Best of `tries` fillHoles calls after one warm-up call (as cgal_holes: the
// machine is shared); bestFill, when given, gets the least sum of the
// per-hole times.
double bestOf(const Mesh& in, const FillOptions& o, int tries, FillResult& r,
              double* bestFill = nullptr) {
  double best = 1e300;
  for (int rep = 0; rep <= tries; ++rep) {
    const Clock::time_point t = Clock::now();
    fillHoles(in.xyz.data(), in.numVertices(), in.tri.data(), in.numTriangles(), o, r);
    const double ms = msSince(t);
    if (rep == 0) continue;
    best = std::min(best, ms);
    double fill = 0;
    for (const HoleReport& h : r.holes) fill += h.ms;
    if (bestFill) *bestFill = std::min(*bestFill, fill);
  }
  return best;
}

const char* const kCases[] = {"sphere-holes",        "torus-holes",  "cube-edges",
                              "elephant-with-holes", "elephant-cut", "fandisk-cut"};

int prepare(const std::string& dir, const std::string& data) {
  auto emit = [&](const char* name, const Mesh& in, const Mesh& truth) {
    writeOrDie(dir + "/" + name + ".off", in);
    writeOrDie(dir + "/" + name + ".truth.off", truth);
  };
  const Mesh sphere = makeIcosphere(5);
  emit("sphere-holes", cutRandomHoles(sphere, 30, 0.03, 0.3, 1), sphere);
  const Mesh torus = makeTorus(160, 64);
  emit("torus-holes", cutRandomHoles(torus, 25, 0.03, 0.2, 2), torus);
  // Holes centred on the cube's edges, so each crosses a sharp edge.
  const Mesh cube = makeCube(24);
  {
    std::vector<std::array<double, 4>> centres;
    for (int a = 0; a < 3; ++a)
      for (double s1 : {-1.0, 1.0})
        for (double s2 : {-1.0, 1.0}) {
          std::array<double, 4> c{0, 0, 0, 0.12 + 0.03 * centres.size() / 2.0};
          c[(a + 1) % 3] = s1;
          c[(a + 2) % 3] = s2;
          c[a] = 0.3 * s1 * s2;
          centres.push_back(c);
        }
    Mesh in = removeFaces(cube, [&](size_t f) {
      double c[3];
      faceCentroid(cube, f, c);
      for (const auto& h : centres)
        if (std::hypot(c[0] - h[0], c[1] - h[1], c[2] - h[2]) < h[3]) return true;
      return false;
    });
    emit("cube-edges", in, cube);
  }
  const std::string meshes = data + "/meshes/";
  if (fileExists(meshes + "elephant-with-holes.off") && fileExists(meshes + "elephant.off")) {
    // CGAL reads the file as it is (its soup repair splits the touching
    // vertices); crustfill reads it with the duplicates merged.
    std::ifstream src(meshes + "elephant-with-holes.off", std::ios::binary);
    std::ofstream dst(dir + "/elephant-with-holes.off", std::ios::binary);
    dst << src.rdbuf();
    writeOrDie(dir + "/elephant-with-holes.truth.off", readOrDie(meshes + "elephant.off"));
    const Mesh elephant = readOrDie(meshes + "elephant.off");
    const double d = bboxDiagonal(elephant);
    emit("elephant-cut", cutRandomHoles(elephant, 12, 0.01 * d, 0.04 * d, 3), elephant);
  }
  if (fileExists(meshes + "fandisk.off")) {
    const Mesh fandisk = readOrDie(meshes + "fandisk.off");
    const double d = bboxDiagonal(fandisk);
    emit("fandisk-cut", cutRandomHoles(fandisk, 12, 0.01 * d, 0.04 * d, 4), fandisk);
  }
  return 0;
}

int evaluate(const std::string& dir) {
  std::printf(
      "| case | method | loops closed | new self-intersections | non-manifold edges |"
      " boundary edges left | mean distance / diagonal | ms | crustfill fill-only ms |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  struct Variant {
    const char* name;
    FillStrategy strategy;
    bool refineFair;
  };
  const Variant variants[] = {{"angle", FillStrategy::Angle, false},
                              {"length", FillStrategy::Length, false},
                              {"neighbours", FillStrategy::Neighbours, false},
                              {"minweight", FillStrategy::MinWeight, false},
                              {"minweight+refine+fair", FillStrategy::MinWeight, true},
                              {"neighbours+refine+fair", FillStrategy::Neighbours, true}};
  for (const char* name : kCases) {
    const std::string base = dir + "/" + name;
    if (!fileExists(base + ".off")) continue;
    const Mesh in = readOrDie(base + ".off");
    const Mesh truth = readOrDie(base + ".truth.off");
    const size_t baseX =
        countSelfIntersections(in.xyz.data(), in.numVertices(), in.tri.data(), in.numTriangles());
    Score unfilled = score("(unfilled input)", truth, baseX, in);
    std::vector<std::vector<uint32_t>> loops;
    traceHoles(in.xyz.data(), in.numVertices(), in.tri.data(), in.numTriangles(), loops);
    unfilled.loops = loops.size();
    printRow(name, unfilled);
    for (const Variant& v : variants) {
      const FillOptions o = benchOptions(v.strategy, v.refineFair);
      FillResult r;
      double bestFill = 1e300;
      const double best = bestOf(in, o, 50, r, &bestFill);
      Score s = score(v.name, truth, baseX, r.mesh);
      s.loops = r.found;
      s.closed = r.filled;
      s.ms = best;
      s.fillOnlyMs = bestFill;
      printRow(name, s);
    }
    for (const char* mode : {"tri", "cubic", "fair"}) {
      const std::string out = base + ".cgal-" + mode + ".off";
      if (!fileExists(out)) continue;
      const Mesh m = readOrDie(out);  // merges CGAL's split vertices back
      Score s = score(
          std::string("CGAL ") + (std::strcmp(mode, "tri") == 0     ? "triangulate_hole"
                                  : std::strcmp(mode, "cubic") == 0 ? "triangulate_hole (cubic)"
                                                                    : "refine_and_fair"),
          truth, baseX, m);
      std::ifstream timing(base + ".cgal-" + mode + ".txt");
      std::string line;
      std::getline(timing, line);
      size_t holes = 0, filled = 0;
      double ms = 0;
      std::sscanf(line.c_str(), "holes=%zu filled=%zu ms=%lf", &holes, &filled, &ms);
      s.loops = holes;
      s.closed = filled;
      s.ms = ms;
      printRow(name, s);
    }
  }
  return 0;
}

// crustfill against `cgalHoles tri` in alternation (see the usage above).
int compare(const std::string& dir, const std::string& cgalHoles, int rounds, int tries) {
  const FillStrategy strategies[] = {FillStrategy::Angle, FillStrategy::Length,
                                     FillStrategy::Neighbours, FillStrategy::MinWeight};
  std::printf(
      "| case | round | angle ms | length ms | neighbours ms | minweight ms |"
      " CGAL triangulate_hole ms | CGAL / ours (angle, length, neighbours, minweight) |"
      " CGAL whole ms | CGAL whole / ours |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (int round = 1; round <= rounds; ++round)
    for (const char* name : kCases) {
      const std::string base = dir + "/" + name;
      if (!fileExists(base + ".off")) continue;
      const std::string command = cgalHoles + " tri '" + base + ".off' '" + base +
                                  ".cgal-compare.off' " + std::to_string(tries);
      double cgal = -1, whole = -1;
      if (FILE* pipe = popen(command.c_str(), "r")) {
        char line[256] = "";
        size_t holes = 0, filled = 0;
        if (std::fgets(line, sizeof line, pipe))
          std::sscanf(line, "holes=%zu filled=%zu ms=%lf whole_ms=%lf", &holes, &filled, &cgal,
                      &whole);
        pclose(pipe);
      }
      if (cgal < 0 || whole < 0) {
        std::fprintf(stderr, "holes_bench: %s failed\n", command.c_str());
        return 1;
      }
      const Mesh in = readOrDie(base + ".off");
      double ours[4];
      for (int i = 0; i < 4; ++i) {
        FillResult r;
        ours[i] = bestOf(in, benchOptions(strategies[i], false), tries, r);
      }
      std::printf(
          "| %s | %d | %.3f | %.3f | %.3f | %.3f | %.3f | %.2f, %.2f, %.2f, %.2f | %.3f |"
          " %.2f, %.2f, %.2f, %.2f |\n",
          name, round, ours[0], ours[1], ours[2], ours[3], cgal, cgal / ours[0], cgal / ours[1],
          cgal / ours[2], cgal / ours[3], whole, whole / ours[0], whole / ours[1], whole / ours[2],
          whole / ours[3]);
      std::fflush(stdout);
    }
  return 0;
}

// 10,000 square holes of 4 to 24 edges in a 800 x 800 torus grid.
int speed() {
  const int n = 800, slot = 8;
  const Mesh torus = makeTorus(n, n, 1.0, 0.4);
  std::mt19937 rng(5);
  std::vector<uint8_t> removed(size_t(n) * n, 0);
  for (int sj = 0; sj < n / slot; ++sj)
    for (int si = 0; si < n / slot; ++si) {
      const int s = 1 + int(rng() % 6);
      for (int j = 1; j <= s; ++j)
        for (int i = 1; i <= s; ++i) removed[size_t(sj * slot + j) * n + si * slot + i] = 1;
    }
  const Mesh m = removeFaces(torus, [&](size_t f) { return removed[f / 2] != 0; });
  std::printf(
      "| strategy | holes | filled | new self-intersections | fillHoles ms (best of 5) |"
      " CPU ms (best of 5) | of which filling the holes (ms) |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (FillStrategy st : {FillStrategy::Neighbours, FillStrategy::Angle, FillStrategy::Length,
                          FillStrategy::MinWeight}) {
    FillOptions o;
    o.strategy = st;
    FillResult r;
    double best = 1e300, bestFill = 1e300, bestCpu = 1e300;
    for (int rep = 0; rep < 5; ++rep) {
      const Clock::time_point t = Clock::now();
      const std::clock_t c = std::clock();
      fillHoles(m.xyz.data(), m.numVertices(), m.tri.data(), m.numTriangles(), o, r);
      bestCpu = std::min(bestCpu, 1000.0 * double(std::clock() - c) / CLOCKS_PER_SEC);
      best = std::min(best, msSince(t));
      double fill = 0;
      for (const HoleReport& h : r.holes) fill += h.ms;
      bestFill = std::min(bestFill, fill);
    }
    const size_t x = countSelfIntersections(r.mesh.xyz.data(), r.mesh.numVertices(),
                                            r.mesh.tri.data(), r.mesh.numTriangles());
    std::printf("| %s | %zu | %zu | %zu | %.0f | %.0f | %.0f |\n", fillStrategyName(st), r.found,
                r.filled, x, best, bestCpu, bestFill);
  }
  std::printf("\n(%zu vertices, %zu faces after cutting)\n", m.numVertices(), m.numTriangles());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 3 && !std::strcmp(argv[1], "prepare"))
    return prepare(argv[2], argc >= 4 ? argv[3] : "../shared/data");
  if (argc >= 3 && !std::strcmp(argv[1], "evaluate")) return evaluate(argv[2]);
  if (argc >= 6 && !std::strcmp(argv[1], "compare"))
    return compare(argv[2], argv[3], std::atoi(argv[4]), std::max(1, std::atoi(argv[5])));
  if (argc >= 2 && !std::strcmp(argv[1], "speed")) return speed();
  std::fprintf(stderr,
               "usage: holes_bench prepare DIR [DATA] | evaluate DIR |"
               " compare DIR CGAL_HOLES ROUNDS N | speed\n");
  return 2;
}
