// Runs the built `crustfill` binary (CRUSTFILL_CLI, set by CMake) on files
// generated in a temporary directory: conversions between every format,
// inspect's JSON, and the exit status contract (0 ok, 1 bad input, 2 usage
// error or a stage not built) with its messages.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "crustfill/crustfill.h"
#include "test_meshes.h"

using namespace crustfill;
using namespace crustfill::testing;

namespace {

struct CliRun {
  int status = -1;
  std::string out, err;
};

// One scratch directory per test process, removed when the process ends.
struct ScratchDir {
  std::string path;
  ScratchDir() : path(::testing::TempDir() + "/crustfill_cli_test_" + std::to_string(getpid())) {
    const std::string cmd = "mkdir -p '" + path + "'";
    EXPECT_EQ(std::system(cmd.c_str()), 0);
  }
  ~ScratchDir() {
    const std::string cmd = "rm -rf '" + path + "'";
    if (std::system(cmd.c_str()) != 0) std::fprintf(stderr, "could not remove %s\n", path.c_str());
  }
};

std::string dir() {
  static const ScratchDir d;
  return d.path;
}

std::string path(const std::string& name) {
  return dir() + "/" + name;
}

std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool exists(const std::string& p) {
  return std::ifstream(p).good();
}

CliRun cli(const std::string& args) {
  CliRun r;
  const std::string out = path("stdout.txt"), err = path("stderr.txt");
  const std::string cmd =
      std::string("'") + CRUSTFILL_CLI + "' " + args + " >'" + out + "' 2>'" + err + "' </dev/null";
  const int raw = std::system(cmd.c_str());
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

void writeText(const std::string& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

Mesh readBack(const std::string& p) {
  Mesh m;
  Result r = readMeshFile(p, ReadOptions(), m);
  EXPECT_TRUE(r.ok()) << r.message;
  return m;
}

bool sameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

}  // namespace

TEST(Cli, ConvertRoundTripsBetweenAllFormats) {
  Mesh torus = makeTorus(16, 8);
  for (double& c : torus.xyz) c = c * (1 + 1e-9) + 1e-12;  // use all significand bits
  const std::string src = path("torus.ply");
  ASSERT_TRUE(writeMeshFile(src, torus, {}).ok());
  // A chain through every lossless mesh format ends where it started.
  const char* chain[] = {"a.obj", "b.off", "c.ply --ascii", "d.obj", "e.ply"};
  std::string from = src;
  for (const char* step : chain) {
    const std::string to = path(std::string(step).substr(0, std::string(step).find(' ')));
    const std::string extra = std::strchr(step, ' ') ? std::strchr(step, ' ') : "";
    CliRun r = cli("convert '" + from + "' -o '" + to + "'" + extra + " --quiet");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
    Mesh m = readBack(to);
    EXPECT_EQ(m.numVertices(), torus.numVertices()) << to;
    EXPECT_EQ(m.tri, torus.tri) << to;
    EXPECT_TRUE(sameBits(m.xyz, torus.xyz)) << to;
    from = to;
  }
  EXPECT_EQ(slurp(src), slurp(path("e.ply")));  // binary PLY: byte for byte
  // xyz keeps the vertices, bit-exact.
  CliRun r = cli("convert '" + src + "' -o '" + path("v.xyz") + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("wrote"), std::string::npos);  // a summary unless --quiet
  Mesh cloud = readBack(path("v.xyz"));
  EXPECT_TRUE(sameBits(cloud.xyz, torus.xyz));
  EXPECT_TRUE(cloud.tri.empty());
  // STL stores floats: counts are kept and STL -> STL is byte for byte.
  ASSERT_EQ(cli("convert '" + src + "' -o '" + path("s.stl") + "'").status, 0);
  ASSERT_EQ(cli("convert '" + path("s.stl") + "' -o '" + path("t.stl") + "'").status, 0);
  Mesh stl = readBack(path("s.stl"));
  EXPECT_EQ(stl.numVertices(), torus.numVertices());
  EXPECT_EQ(stl.numTriangles(), torus.numTriangles());
  EXPECT_EQ(slurp(path("s.stl")), slurp(path("t.stl")));
  // A point file converts to a point PLY.
  ASSERT_EQ(cli("convert '" + path("v.xyz") + "' -o '" + path("v.ply") + "'").status, 0);
  EXPECT_TRUE(sameBits(readBack(path("v.ply")).xyz, torus.xyz));
}

TEST(Cli, InspectPrintsTheReportAsJson) {
  ASSERT_TRUE(writeMeshFile(path("torus.off"), makeTorus(24, 12), {}).ok());
  CliRun r = cli("inspect '" + path("torus.off") + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* field :
       {"\"vertices\":288", "\"faces\":576", "\"edges\":864", "\"components\":1",
        "\"boundary_loops\":0", "\"closed\":true", "\"oriented\":true", "\"manifold\":true",
        "\"euler_characteristic\":0", "\"genus\":1", "\"format\":\"off\""})
    EXPECT_NE(r.out.find(field), std::string::npos) << field << " in " << r.out;
  EXPECT_EQ(r.out.front(), '{');
  EXPECT_EQ(r.out.substr(r.out.size() - 2), "}\n");

  // The file name is a JSON string: quotes, backslashes and tabs are escaped.
  const std::string odd = path("we\"ird\\na\tme.off");
  ASSERT_TRUE(writeMeshFile(odd, makeIcosphere(0), {}).ok());
  r = cli("inspect '" + odd + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("we\\\"ird\\\\na\\tme.off\","), std::string::npos) << r.out;

  const Mesh sphere = makeIcosphere(1);
  Mesh holed = removeFaces(sphere, [](size_t f) { return f == 0; });
  std::swap(holed.tri[3], holed.tri[4]);  // and one flipped face
  ASSERT_TRUE(writeMeshFile(path("holed.obj"), holed, {}).ok());
  r = cli("inspect '" + path("holed.obj") + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* field : {"\"faces\":79", "\"boundary_edges\":3", "\"oriented\":false",
                            "\"closed\":false", "\"genus\":null"})
    EXPECT_NE(r.out.find(field), std::string::npos) << field << " in " << r.out;
}

TEST(Cli, BadInputExitsOneWithTheProblemNamed) {
  writeText(path("bad.xyz"), "1 2 3\n4 five 6\n");
  CliRun r = cli("convert '" + path("bad.xyz") + "' -o '" + path("bad.ply") + "'");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("bad.xyz:2: expected a number for y, found 'five'"), std::string::npos)
      << r.err;
  EXPECT_FALSE(exists(path("bad.ply")));

  writeText(path("empty.off"), "");
  r = cli("inspect '" + path("empty.off") + "'");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("empty.off: the file is empty"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());

  writeText(path("nan.xyz"), "0 0 0\nnan 1 1\n1 1 1\n");
  r = cli("convert '" + path("nan.xyz") + "' -o '" + path("nan.ply") + "'");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("1 of 3 vertices have non-finite coordinates"), std::string::npos) << r.err;
  r = cli("convert '" + path("nan.xyz") + "' -o '" + path("nan.ply") + "' --drop-nonfinite");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(readBack(path("nan.ply")).numVertices(), 2u);

  r = cli("inspect '" + path("no-such-file.ply") + "'");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("no-such-file.ply: cannot open"), std::string::npos) << r.err;

  writeText(path("points.las"), "1 2 3\n");
  r = cli("convert '" + path("points.las") + "' -o '" + path("p.ply") + "'");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("unknown extension '.las'"), std::string::npos) << r.err;
}

TEST(Cli, UsageErrorsExitTwo) {
  CliRun r = cli("");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("missing subcommand"), std::string::npos) << r.err;
  r = cli("rebuild x.xyz");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("unknown subcommand 'rebuild'"), std::string::npos) << r.err;
  writeText(path("p.xyz"), "0 0 0\n1 0 0\n0 1 0\n0 0 1\n");
  r = cli("convert '" + path("p.xyz") + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("needs an output file: -o OUTPUT"), std::string::npos) << r.err;
  r = cli("convert '" + path("p.xyz") + "' -o '" + path("p.vtk") + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("p.vtk': unknown extension"), std::string::npos) << r.err;
  r = cli("reconstruct '" + path("p.xyz") + "' -o '" + path("o.ply") + "' --fill sideways");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--fill expects angle|length|neighbours|minweight|none"), std::string::npos)
      << r.err;
  r = cli("fill '" + path("p.xyz") + "' -o '" + path("o.ply") + "' --max-hole-edges -3");
  EXPECT_EQ(r.status, 2);
  // reconstruct p.xyz with `options`: its exit status and a piece of its message.
  auto expectReconstruct = [&](const std::string& options, int status, const std::string& message) {
    const CliRun run =
        cli("reconstruct '" + path("p.xyz") + "' -o '" + path("o.ply") + "' " + options);
    EXPECT_EQ(run.status, status) << options;
    EXPECT_NE(run.err.find(message), std::string::npos) << run.err;
  };
  expectReconstruct("--threads many", 2, "--threads expects an integer >= 0, got 'many'");
  // Fixture for the message that printed 1e300 as a 300-digit bound.
  expectReconstruct("--undersampled-edge-factor abc", 2,
                    "--undersampled-edge-factor expects a number >= 0, got 'abc'");
  expectReconstruct("--cocone-angle 95", 2, "--cocone-angle expects a number in [0, 90], got '95'");
  // In range for the parser, refused by the core's validation: exit 1, the core's message.
  expectReconstruct("--undersampled-edge-factor 0.5", 1,
                    "undersampledEdgeFactor must be 0 (off) or a number >= 1");
  r = cli("fill '" + path("p.xyz") + "' -o '" + path("o.ply") + "' --threads 2");
  EXPECT_EQ(r.status, 2);
  r = cli("inspect '" + path("p.xyz") + "' --fill angle");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("'inspect' does not take the option --fill"), std::string::npos) << r.err;
  r = cli("inspect '" + path("p.xyz") + "' --bogus");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("unknown option '--bogus'"), std::string::npos) << r.err;
  r = cli("--help");
  EXPECT_EQ(r.status, 0);
  for (const char* option :
       {"--fill", "--max-hole-edges", "--stats", "--quiet", "--validate", "--cocone-angle",
        "--hole-angle-limit", "--boundary-angle-limit", "--refine", "--fair", "--fair-weights", "--drop-nonfinite",
        "--ascii", "--threads", "--undersampled-edge-factor", "reconstruct", "fill", "delaunay",
        "inspect", "convert"})
    EXPECT_NE(r.out.find(option), std::string::npos) << option;
}

// Whether a stage is built is asked of the library itself, so this test
// keeps checking the contract as the stages land.
TEST(Cli, StagesReportWhetherTheyAreBuilt) {
  Mesh sphere = makeIcosphere(2);
  ASSERT_TRUE(writeMeshFile(path("sphere.xyz"), sphere, {}).ok());
  Mesh holed = removeFaces(sphere, [](size_t f) { return f < 2; });
  ASSERT_TRUE(writeMeshFile(path("holed.ply"), holed, {}).ok());

  TetMesh tets;
  const bool delaunayBuilt = delaunay3d(sphere.xyz.data(), sphere.numVertices(), {}, tets).status !=
                             Status::NotImplemented;
  CliRun r = cli("delaunay '" + path("sphere.xyz") + "' --validate --quiet --stats '" +
                 path("dt.json") + "'");
  if (!delaunayBuilt) {
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("not built yet"), std::string::npos) << r.err;
    EXPECT_FALSE(exists(path("dt.json")));
  } else {
    EXPECT_EQ(r.status, 0) << r.err;
    const std::string stats = slurp(path("dt.json"));
    for (const char* key : {"\"points\":162", "\"finite_tets\":", "\"ms\":", "\"valid\":true"})
      EXPECT_NE(stats.find(key), std::string::npos) << key << " in " << stats;
  }

  FillResult fr;
  FillOptions fo;
  const bool fillBuilt = fillHoles(holed.xyz.data(), holed.numVertices(), holed.tri.data(),
                                   holed.numTriangles(), fo, fr)
                             .status != Status::NotImplemented;
  r = cli("fill '" + path("holed.ply") + "' -o '" + path("filled.ply") + "' --stats '" +
          path("fill.json") + "'");
  if (!fillBuilt) {
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("hole filling is not built yet"), std::string::npos) << r.err;
    EXPECT_FALSE(exists(path("filled.ply")));
    EXPECT_FALSE(exists(path("fill.json")));
  } else {
    EXPECT_EQ(r.status, 0) << r.err;
    const std::string stats = slurp(path("fill.json"));
    for (const char* key : {"\"input\":{", "\"points\":162", "\"duplicates_merged\":0",
                            "\"nonfinite\":0", "\"holes\":{", "\"found\":", "\"filled\":",
                            "\"partial\":", "\"boundary\":", "\"output\":{", "\"total_ms\":"})
      EXPECT_NE(stats.find(key), std::string::npos) << key << " in " << stats;
  }

  ReconstructResult rr;
  const bool reconBuilt =
      reconstruct(sphere.xyz.data(), sphere.numVertices(), {}, rr).status != Status::NotImplemented;
  r = cli("reconstruct '" + path("sphere.xyz") + "' -o '" + path("recon.ply") +
          "' --fill none --quiet --stats '" + path("recon.json") + "'");
  if (!reconBuilt) {
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("surface reconstruction is not built yet"), std::string::npos) << r.err;
    EXPECT_FALSE(exists(path("recon.ply")));
  } else {
    EXPECT_EQ(r.status, 0) << r.err;
    const std::string stats = slurp(path("recon.json"));
    for (const char* key : {"\"delaunay\":{", "\"finite_tets\":", "\"reconstruct\":{",
                            "\"triangles\":", "\"holes\":null", "\"total_ms\":"})
      EXPECT_NE(stats.find(key), std::string::npos) << key << " in " << stats;
  }
}
