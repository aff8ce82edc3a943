// Reading and writing speed of the core's file formats. Prints one Markdown
// table row per case: median of 5 runs, in milliseconds. Points are random
// (fixed seed) with full-precision coordinates; files go to a temporary
// directory and are read back from disk (readMeshFile), so the figure
// includes the read(2) of a warm page cache.
//   io_bench [DATA_DIR]   also reads the files of DATA_DIR when present.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "crustfill/crustfill.h"

using namespace crustfill;

namespace {

double cpuMs() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

struct Timing {
  double wallMs, cpuMs;
};

// Median wall-clock and CPU time (user + system) of `runs` calls. On a busy
// machine the CPU time is the steadier figure.
Timing median(int runs, const std::function<void()>& f) {
  std::vector<double> wall, cpu;
  for (int i = 0; i < runs; ++i) {
    auto t0 = std::chrono::steady_clock::now();
    const double c0 = cpuMs();
    f();
    cpu.push_back(cpuMs() - c0);
    wall.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(wall.begin(), wall.end());
  std::sort(cpu.begin(), cpu.end());
  return {wall[wall.size() / 2], cpu[cpu.size() / 2]};
}

long fileBytes(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return -1;
  std::fseek(f, 0, SEEK_END);
  long n = std::ftell(f);
  std::fclose(f);
  return n;
}

void benchFile(const std::string& label, const std::string& path, bool faces) {
  Mesh m;
  ReadOptions ro;
  ro.readFaces = faces;
  Result r = readMeshFile(path, ro, m);
  if (!r.ok()) {
    std::printf("| %s | read failed: %s | | | |\n", label.c_str(), r.message.c_str());
    return;
  }
  Timing t = median(3, [&] { readMeshFile(path, ro, m); });
  std::printf("| read %s | %zu | %zu | %.1f MB | %.1f | %.1f |\n", label.c_str(), m.numVertices(),
              m.numTriangles(), fileBytes(path) / 1e6, t.wallMs, t.cpuMs);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string tmp = std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp";
  const size_t n = 1000000;
  Mesh cloud;
  cloud.xyz.resize(3 * n);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  for (double& c : cloud.xyz) c = u(rng);

  // A mesh of about 1M vertices: a 1000 x 1000 grid.
  Mesh grid;
  const int g = 1000;
  for (int j = 0; j < g; ++j)
    for (int i = 0; i < g; ++i)
      grid.xyz.insert(grid.xyz.end(), {i * 1e-3, j * 1e-3, u(rng) * 1e-4});
  for (int j = 0; j + 1 < g; ++j)
    for (int i = 0; i + 1 < g; ++i) {
      uint32_t a = j * g + i, b = a + 1, c = a + g + 1, d = a + g;
      grid.tri.insert(grid.tri.end(), {a, b, c, a, c, d});
    }

  std::printf(
      "| case | vertices | triangles | size | median wall ms | median CPU ms |\n"
      "|---|---|---|---|---|---|\n");
  struct Case {
    const char* label;
    const Mesh* mesh;
    const char* ext;
    bool ascii;
  };
  const Case cases[] = {{"1M points, binary PLY (doubles)", &cloud, ".ply", false},
                        {"1M points, ascii PLY", &cloud, ".ply", true},
                        {"1M points, xyz", &cloud, ".xyz", false},
                        {"1M-vertex grid mesh, binary PLY", &grid, ".ply", false},
                        {"1M-vertex grid mesh, OBJ", &grid, ".obj", false},
                        {"1M-vertex grid mesh, OFF", &grid, ".off", false},
                        {"1M-vertex grid mesh, binary STL", &grid, ".stl", false}};
  int k = 0;
  for (const Case& c : cases) {
    const std::string path = tmp + "/crustfill_io_bench_" + std::to_string(k++) + c.ext;
    WriteOptions wo;
    wo.asciiPly = c.ascii;
    Timing w = median(3, [&] { writeMeshFile(path, *c.mesh, wo); });
    std::printf("| write %s | %zu | %zu | %.1f MB | %.1f | %.1f |\n", c.label,
                c.mesh->numVertices(), c.mesh->numTriangles(), fileBytes(path) / 1e6, w.wallMs,
                w.cpuMs);
    benchFile(c.label, path, c.mesh->numTriangles() > 0);
    std::remove(path.c_str());
  }
  if (argc > 1) {
    const std::string dir = argv[1];
    for (const char* f : {"points/hippo2.ply", "points/radar.xyz", "meshes/fandisk.off"}) {
      const std::string p = dir + "/" + f;
      if (fileBytes(p) > 0) benchFile(f, p, true);
    }
  }
  return 0;
}
