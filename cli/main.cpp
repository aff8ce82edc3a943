// crustfill command-line tool. The contract (subcommands, option names, exit
// status, --stats keys) is fixed by issue 2 and README.md, "Command line":
//
//   crustfill reconstruct INPUT -o OUTPUT [--fill S] [--max-hole-edges N] [--stats F] [--quiet]
//   crustfill fill MESH -o OUTPUT [--fill S] [--max-hole-edges N] [--stats F]
//   crustfill delaunay INPUT [--validate] [--stats F]
//   crustfill inspect MESH                      (JSON on stdout)
//   crustfill convert INPUT -o OUTPUT
//
// Exit status: 0 success, 1 bad input (message on stderr), 2 usage error or a
// stage that is not built yet (Status::NotImplemented). Every other option
// mirrors one field of a core options struct.
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "crustfill/crustfill.h"
#include "json_writer.h"

#if defined(__linux__) && defined(__GLIBC__)
#include <unistd.h>
#endif

namespace crustfill::cli {
namespace {

constexpr int kExitOk = 0, kExitBadInput = 1, kExitUsage = 2;
constexpr double kDegree = 3.14159265358979323846 / 180.0;

const char* kUsage =
    "usage:\n"
    "  crustfill reconstruct INPUT -o OUTPUT [options]   points -> surface -> filled holes\n"
    "  crustfill fill MESH -o OUTPUT [options]           fill the holes of a mesh\n"
    "  crustfill delaunay INPUT [--validate] [--stats F] 3D Delaunay tetrahedralization\n"
    "  crustfill inspect MESH                            topology report as JSON on stdout\n"
    "  crustfill convert INPUT -o OUTPUT                 any supported format to any other\n"
    "  crustfill --help                                  every option\n";

const char* kHelp =
    "Formats (by extension, case-insensitive): .xyz .txt .csv .pts (points), .ply, .obj,\n"
    ".off, .stl. The output format follows the extension of -o.\n"
    "\n"
    "General options:\n"
    "  -o, --output FILE          output file (reconstruct, fill, convert)\n"
    "  --stats FILE               write run statistics as one JSON object (reconstruct, fill,\n"
    "                             delaunay). reconstruct/fill: input, delaunay, reconstruct,\n"
    "                             holes (with a per-hole list), output, total_ms; a stage that\n"
    "                             did not run is null. delaunay: points, finite_tets, ms,\n"
    "                             valid (null without --validate), predicate counters\n"
    "  --quiet                    no progress or summary on stderr\n"
    "  --validate                 delaunay: run the exact checks (exit 1 when they fail);\n"
    "                             reconstruct, fill: check that the output is a manifold,\n"
    "                             consistently oriented surface without degenerate or\n"
    "                             duplicate faces (exit 1 when not)\n"
    "Reading (ReadOptions):\n"
    "  --drop-nonfinite           drop vertices with NaN/infinite coordinates (and their\n"
    "                             faces) instead of failing\n"
    "  --keep-duplicates          do not merge vertices with bit-identical coordinates\n"
    "Writing (WriteOptions):\n"
    "  --ascii                    write ascii PLY (default: binary little endian)\n"
    "Reconstruction (ReconstructOptions; reconstruct):\n"
    "  --cocone-angle DEG         cocone half-opening around the pole plane (default 22.5)\n"
    "  --boundary-ratio R         boundary/undersampling filter ratio (default 1.3)\n"
    "  --boundary-normal-angle DEG  a sample whose pole line turns more than this from most\n"
    "                             of its neighbours' is a boundary sample (default 45)\n"
    "  --undersampled-edge-factor F  a candidate longer than F x the spacing at all its\n"
    "                             vertices spans an undersampled region: it becomes a hole\n"
    "                             (default 10; 0 = off)\n"
    "  --no-boundary-filter       do not filter boundary samples\n"
    "  --no-close-gaps            do not close candidate gaps with other Delaunay facets\n"
    "  --keep-genus               the advancing front makes no handles (more loops on noisy scans)\n"
    "  --threads N                threads for the per-tetrahedron/per-point passes (default 0 =\n"
    "                             every CPU this process may use, e.g. under taskset; the output\n"
    "                             is the same for every N)\n"
    "Hole filling (FillOptions; reconstruct, fill):\n"
    "  --fill S                   angle|length|neighbours|minweight|none (default neighbours;\n"
    "                             reconstruct with none skips filling, fill with none only\n"
    "                             traces and classifies the holes)\n"
    "  --max-hole-edges N         loops with at most N edges are holes (default 50)\n"
    "  --hole-angle-limit DEG     largest angle between an ear's normal and its neighbours'\n"
    "                             normals in a hole (default 120)\n"
    "  --boundary-angle-limit DEG the same limit when improving a boundary (default 30)\n"
    "  --no-improve-boundaries    leave boundaries (loops longer than N) alone\n"
    "  --refine                   refine the filled patches\n"
    "  --fair                     fair the filled patches\n"
    "  --fair-weights W           cotangent|uniform: the fairing's Laplacian (default\n"
    "                             cotangent)\n"
    "  --minweight-max-edges N    minweight falls back to ear cutting above N edges\n"
    "                             (default 200)\n"
    "\n"
    "Exit status: 0 success, 1 bad input (message on stderr), 2 usage error or a stage that\n"
    "is not built yet.\n";

enum class Command { Reconstruct, Fill, Delaunay, Inspect, Convert };

struct Args {
  Command command = Command::Convert;
  std::string input, output, statsPath;
  bool quiet = false, validate = false;
  ReadOptions read;
  WriteOptions write;
  ReconstructOptions recon;
  FillOptions fill;
};

struct UsageError {
  std::string message;
};

// Which subcommands take an option: bits of (1 << Command).
constexpr unsigned bit(Command c) {
  return 1u << unsigned(c);
}
constexpr unsigned kWithOutput =
    bit(Command::Reconstruct) | bit(Command::Fill) | bit(Command::Convert);
constexpr unsigned kWithFill = bit(Command::Reconstruct) | bit(Command::Fill);
constexpr unsigned kWithStats = kWithFill | bit(Command::Delaunay);
constexpr unsigned kAll = 0x1Fu;

bool parseCommand(const std::string& s, Command& c) {
  static const struct {
    const char* name;
    Command command;
  } kCommands[] = {{"reconstruct", Command::Reconstruct},
                   {"fill", Command::Fill},
                   {"delaunay", Command::Delaunay},
                   {"inspect", Command::Inspect},
                   {"convert", Command::Convert}};
  for (const auto& k : kCommands)
    if (s == k.name) {
      c = k.command;
      return true;
    }
  return false;
}

// No upper bound for parseNumber.
constexpr double kUnbounded = std::numeric_limits<double>::infinity();

std::string shortNumber(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

double parseNumber(const std::string& option, const std::string& text, double lo, double hi) {
  char* end = nullptr;
  errno = 0;
  double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v) || v < lo || v > hi) {
    const std::string range = hi == kUnbounded
                                  ? "a number >= " + shortNumber(lo)
                                  : "a number in [" + shortNumber(lo) + ", " + shortNumber(hi) + "]";
    throw UsageError{option + " expects " + range + ", got '" + text + "'"};
  }
  return v;
}

uint32_t parseCount(const std::string& option, const std::string& text, uint32_t lo) {
  char* end = nullptr;
  errno = 0;
  unsigned long long v = std::strtoull(text.c_str(), &end, 10);
  if (text.empty() || text[0] == '-' || *end != '\0' || errno == ERANGE || v < lo ||
      v > 0xFFFFFFFFull)
    throw UsageError{option + " expects an integer >= " + std::to_string(lo) + ", got '" + text +
                     "'"};
  return uint32_t(v);
}

Args parseArgs(int argc, char** argv) {
  Args a;
  if (argc < 2) throw UsageError{"missing subcommand"};
  const std::string sub = argv[1];
  if (!parseCommand(sub, a.command)) throw UsageError{"unknown subcommand '" + sub + "'"};
  const unsigned me = bit(a.command);
  std::vector<std::string> positional;
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    auto takes = [&](unsigned commands) {
      if (!(commands & me)) throw UsageError{"'" + sub + "' does not take the option " + arg};
    };
    auto valueOf = [&]() -> std::string {
      if (i + 1 >= argc) throw UsageError{arg + " needs a value"};
      return argv[++i];
    };
    if (arg == "-o" || arg == "--output") {
      takes(kWithOutput);
      a.output = valueOf();
    } else if (arg == "--stats") {
      takes(kWithStats);
      a.statsPath = valueOf();
    } else if (arg == "--quiet") {
      takes(kAll);
      a.quiet = true;
    } else if (arg == "--validate") {
      takes(kWithStats);
      a.validate = true;
    } else if (arg == "--drop-nonfinite") {
      takes(kAll);
      a.read.dropNonFinite = true;
    } else if (arg == "--keep-duplicates") {
      takes(kAll);
      a.read.mergeDuplicates = false;
    } else if (arg == "--ascii") {
      takes(kWithOutput);
      a.write.asciiPly = true;
    } else if (arg == "--cocone-angle") {
      takes(bit(Command::Reconstruct));
      a.recon.coconeAngle = parseNumber(arg, valueOf(), 0, 90) * kDegree;
    } else if (arg == "--boundary-ratio") {
      takes(bit(Command::Reconstruct));
      a.recon.boundaryRatio = parseNumber(arg, valueOf(), 0, kUnbounded);
    } else if (arg == "--boundary-normal-angle") {
      takes(bit(Command::Reconstruct));
      a.recon.boundaryNormalAngle = parseNumber(arg, valueOf(), 0, 90) * kDegree;
    } else if (arg == "--undersampled-edge-factor") {
      takes(bit(Command::Reconstruct));
      a.recon.undersampledEdgeFactor = parseNumber(arg, valueOf(), 0, kUnbounded);
    } else if (arg == "--no-boundary-filter") {
      takes(bit(Command::Reconstruct));
      a.recon.filterBoundaries = false;
    } else if (arg == "--no-close-gaps") {
      takes(bit(Command::Reconstruct));
      a.recon.closeGaps = false;
    } else if (arg == "--keep-genus") {
      takes(bit(Command::Reconstruct));
      a.recon.keepGenus = true;
    } else if (arg == "--threads") {
      takes(bit(Command::Reconstruct));
      a.recon.threads = parseCount(arg, valueOf(), 0);
    } else if (arg == "--fill") {
      takes(kWithFill);
      const std::string s = valueOf();
      if (!parseFillStrategy(s, a.fill.strategy))
        throw UsageError{"--fill expects angle|length|neighbours|minweight|none, got '" + s + "'"};
    } else if (arg == "--max-hole-edges") {
      takes(kWithFill);
      a.fill.maxHoleEdges = parseCount(arg, valueOf(), 3);
    } else if (arg == "--hole-angle-limit") {
      takes(kWithFill);
      a.fill.holeAngleLimit = parseNumber(arg, valueOf(), 0, 180) * kDegree;
    } else if (arg == "--boundary-angle-limit") {
      takes(kWithFill);
      a.fill.boundaryAngleLimit = parseNumber(arg, valueOf(), 0, 180) * kDegree;
    } else if (arg == "--no-improve-boundaries") {
      takes(kWithFill);
      a.fill.improveBoundaries = false;
    } else if (arg == "--refine") {
      takes(kWithFill);
      a.fill.refine = true;
    } else if (arg == "--fair") {
      takes(kWithFill);
      a.fill.fair = true;
    } else if (arg == "--fair-weights") {
      takes(kWithFill);
      const std::string s = valueOf();
      if (s == "cotangent") {
        a.fill.fairWeights = FairWeights::Cotangent;
      } else if (s == "uniform") {
        a.fill.fairWeights = FairWeights::Uniform;
      } else {
        throw UsageError{"--fair-weights expects cotangent|uniform, got '" + s + "'"};
      }
    } else if (arg == "--minweight-max-edges") {
      takes(kWithFill);
      a.fill.minWeightMaxEdges = parseCount(arg, valueOf(), 3);
    } else if (arg.size() > 1 && arg[0] == '-') {
      throw UsageError{"unknown option '" + arg + "'"};
    } else {
      positional.push_back(arg);
    }
  }
  if (positional.empty()) throw UsageError{"'" + sub + "' needs an input file"};
  if (positional.size() > 1)
    throw UsageError{"'" + sub + "' takes one input file, got also '" + positional[1] + "'"};
  a.input = positional[0];
  if (me & kWithOutput) {
    if (a.output.empty()) throw UsageError{"'" + sub + "' needs an output file: -o OUTPUT"};
    if (formatFromPath(a.output) == FileFormat::Unknown)
      throw UsageError{"cannot write '" + a.output +
                       "': unknown extension (expected .xyz, .txt, .csv, .pts, .ply, .obj, .off "
                       "or .stl)"};
  }
  return a;
}

// Exit status for a failed core call.
int exitFor(const Result& r) {
  return r.status == Status::NotImplemented ? kExitUsage : kExitBadInput;
}

int fail(const Result& r) {
  std::fprintf(stderr, "crustfill: %s\n", r.message.c_str());
  if (r.status == Status::NotImplemented)
    std::fprintf(stderr, "crustfill: this stage is not built yet; no output was written\n");
  return exitFor(r);
}

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Progress on stderr: one line per stage and tenth of it.
ProgressFn makeProgress(bool quiet) {
  if (quiet) return {};
  struct State {
    std::string stage;
    int tenth = -1;
  };
  auto state = std::make_shared<State>();
  return [state](const char* stage, double fraction) {
    const int tenth = int(std::floor(std::min(1.0, std::max(0.0, fraction)) * 10));
    if (state->stage != stage) {
      state->stage = stage;
      state->tenth = -1;
    }
    if (tenth > state->tenth) {
      state->tenth = tenth;
      std::fprintf(stderr, "crustfill: %s %d%%\n", stage, tenth * 10);
    }
    return true;
  };
}

std::string formatMs(double ms) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.1f ms", ms);
  return buf;
}

void say(const Args& a, const std::string& line) {
  if (!a.quiet) std::fprintf(stderr, "crustfill: %s\n", line.c_str());
}

Result writeText(const std::string& path, const std::string& text) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f)
    return Result::failure(Status::IoError,
                           path + ": cannot open for writing: " + std::strerror(errno));
  bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  ok = std::fclose(f) == 0 && ok;
  return ok ? Result::success() : Result::failure(Status::IoError, path + ": write failed");
}

void writeInputStats(JsonWriter& j, const ReadReport& rr, const Mesh& m) {
  j.key("input").beginObject();
  j.field("file_format", formatName(rr.format));
  j.field("points", uint64_t(m.numVertices()));
  j.field("faces", uint64_t(m.numTriangles()));
  j.field("points_read", uint64_t(rr.pointsRead));
  j.field("faces_read", uint64_t(rr.facesRead));
  j.field("duplicates_merged", uint64_t(rr.duplicatesMerged));
  j.field("nonfinite", uint64_t(rr.nonFinite));
  j.field("degenerate_faces_removed", uint64_t(rr.degenerateFacesRemoved));
  j.endObject();
}


void writeHoleStats(JsonWriter& j, const FillResult* fr) {
  j.key("holes");
  if (!fr) {
    j.null();
    return;
  }
  j.beginObject();
  j.field("found", uint64_t(fr->found));
  j.field("filled", uint64_t(fr->filled));
  j.field("partial", uint64_t(fr->partial));
  j.field("boundary", uint64_t(fr->boundary));
  j.field("ms", fr->ms);
  j.key("list").beginArray();
  for (const HoleReport& h : fr->holes) {
    j.beginObject();
    j.field("edges", h.edges);
    j.field("strategy", fillStrategyName(h.strategy));
    j.field("outcome", holeOutcomeName(h.outcome));
    j.field("triangles_added", h.trianglesAdded);
    j.field("ms", h.ms);
    j.endObject();
  }
  j.endArray();
  j.endObject();
}

// How often each predicate filter stage decided.
void writePredicateStats(JsonWriter& j, const DelaunayStats& d) {
  j.key("predicates").beginObject();
  j.field("orient_calls", uint64_t(d.orientCalls));
  j.field("orient_exact", uint64_t(d.orientExact));
  j.field("insphere_calls", uint64_t(d.insphereCalls));
  j.field("insphere_double_word", uint64_t(d.insphereDoubleWord));
  j.field("insphere_exact", uint64_t(d.insphereExact));
  j.field("insphere_symbolic", uint64_t(d.insphereSymbolic));
  j.endObject();
}

void writeDelaunayStats(JsonWriter& j, const DelaunayStats& d) {
  j.field("finite_tets", uint64_t(d.finiteTets));
  j.field("ms", d.ms);
  j.field("points", uint64_t(d.points));
  j.field("duplicates_merged", uint64_t(d.duplicatesMerged));
  j.field("infinite_tets", uint64_t(d.infiniteTets));
  writePredicateStats(j, d);
}

Result readInput(const Args& a, bool faces, Mesh& mesh, ReadReport& report) {
  ReadOptions ro = a.read;
  ro.readFaces = faces;
  Result r = readMeshFile(a.input, ro, mesh, &report);
  if (!r.ok()) return r;
  std::string line = "read " + std::to_string(mesh.numVertices()) + " vertices";
  if (faces) line += ", " + std::to_string(mesh.numTriangles()) + " triangles";
  line += " from " + a.input;
  if (report.duplicatesMerged)
    line += " (" + std::to_string(report.duplicatesMerged) + " duplicates merged)";
  if (report.nonFinite) line += " (" + std::to_string(report.nonFinite) + " non-finite dropped)";
  say(a, line);
  return r;
}

// --validate on a surface output.
Result validateOutput(const Mesh& m) {
  SurfaceRequirements req;  // manifold, oriented, no degenerate, no duplicate
  return validateSurface(m.xyz.data(), m.numVertices(), m.tri.data(), m.numTriangles(), req);
}

int runConvert(const Args& a) {
  Mesh mesh;
  ReadReport rr;
  Result r = readInput(a, true, mesh, rr);
  if (!r.ok()) return fail(r);
  r = writeMeshFile(a.output, mesh, a.write);
  if (!r.ok()) return fail(r);
  say(a, "wrote " + a.output);
  return kExitOk;
}

int runInspect(const Args& a) {
  Mesh mesh;
  ReadReport rr;
  Result r = readInput(a, true, mesh, rr);
  if (!r.ok()) return fail(r);
  SurfaceReport s;
  r = inspectSurface(mesh.xyz.data(), mesh.numVertices(), mesh.tri.data(), mesh.numTriangles(), s);
  if (!r.ok()) return fail(r);
  JsonWriter j;
  j.beginObject();
  j.field("file", a.input);
  j.field("format", formatName(rr.format));
  j.field("vertices", uint64_t(s.vertices));
  j.field("used_vertices", uint64_t(s.usedVertices));
  j.field("faces", uint64_t(s.faces));
  j.field("edges", uint64_t(s.edges));
  j.field("components", uint64_t(s.components));
  j.field("boundary_loops", uint64_t(s.boundaryLoopSizes.size()));
  j.key("boundary_loop_sizes").beginArray();
  for (uint32_t n : s.boundaryLoopSizes) j.value(n);
  j.endArray();
  j.field("boundary_edges", uint64_t(s.boundaryEdges));
  j.field("non_manifold_edges", uint64_t(s.nonManifoldEdges));
  j.field("non_manifold_vertices", uint64_t(s.nonManifoldVertices));
  j.field("degenerate_faces", uint64_t(s.degenerateFaces));
  j.field("duplicate_faces", uint64_t(s.duplicateFaces));
  j.field("edge_manifold", s.edgeManifold);
  j.field("manifold", s.manifold);
  j.field("oriented", s.oriented);
  j.field("closed", s.closed);
  j.field("euler_characteristic", int64_t(s.eulerCharacteristic));
  j.key("genus");
  if (s.genus >= 0) {
    j.value(int64_t(s.genus));
  } else {
    j.null();
  }
  j.key("read").beginObject();
  j.field("points_read", uint64_t(rr.pointsRead));
  j.field("faces_read", uint64_t(rr.facesRead));
  j.field("triangles_created", uint64_t(rr.trianglesCreated));
  j.field("duplicates_merged", uint64_t(rr.duplicatesMerged));
  j.field("nonfinite", uint64_t(rr.nonFinite));
  j.field("degenerate_faces_removed", uint64_t(rr.degenerateFacesRemoved));
  j.endObject();
  j.endObject();
  std::printf("%s\n", j.str().c_str());
  return kExitOk;
}

int runDelaunay(const Args& a) {
  Mesh cloud;
  ReadReport rr;
  Result r = readInput(a, false, cloud, rr);
  if (!r.ok()) return fail(r);
  DelaunayOptions opt;
  opt.progress = makeProgress(a.quiet);
  TetMesh tets;
  DelaunayStats ds;
  r = delaunay3d(cloud.xyz.data(), cloud.numVertices(), opt, tets, &ds);
  if (!r.ok()) return fail(r);
  say(a, std::to_string(ds.finiteTets) + " finite tetrahedra in " + formatMs(ds.ms));
  Result valid;
  if (a.validate) {
    valid = validateTetMesh(cloud.xyz.data(), cloud.numVertices(), tets, true);
    if (valid.status == Status::NotImplemented) return fail(valid);
  }
  if (!a.statsPath.empty()) {
    JsonWriter j;
    j.beginObject();
    j.field("points", uint64_t(ds.points));
    j.field("finite_tets", uint64_t(ds.finiteTets));
    j.field("ms", ds.ms);
    j.key("valid");
    if (a.validate) {
      j.value(valid.ok());
    } else {
      j.null();  // not checked: run with --validate
    }
    j.field("input_points", uint64_t(cloud.numVertices()));
    j.field("duplicates_merged", uint64_t(rr.duplicatesMerged + ds.duplicatesMerged));
    j.field("infinite_tets", uint64_t(ds.infiniteTets));
    writePredicateStats(j, ds);
    j.endObject();
    Result w = writeText(a.statsPath, j.str() + "\n");
    if (!w.ok()) return fail(w);
  }
  if (a.validate && !valid.ok()) {
    std::fprintf(stderr, "crustfill: validation failed: %s\n", valid.message.c_str());
    return kExitBadInput;
  }
  if (a.validate) say(a, "validation passed (exact checks)");
  return kExitOk;
}

// reconstruct and fill: the two pipelines that end in a surface.
int runSurface(const Args& a) {
  const auto t0 = std::chrono::steady_clock::now();
  const bool fromPoints = a.command == Command::Reconstruct;
  Mesh input;
  ReadReport rr;
  Result r = readInput(a, !fromPoints, input, rr);
  if (!r.ok()) return fail(r);

  ReconstructResult rec;
  if (fromPoints) {
    ReconstructOptions ro = a.recon;
    ro.progress = makeProgress(a.quiet);
    r = reconstruct(input.xyz.data(), input.numVertices(), ro, rec);
    if (!r.ok()) return fail(r);
    say(a, "reconstructed " + std::to_string(rec.mesh.numTriangles()) + " triangles");
  }
  const Mesh& surface = fromPoints ? rec.mesh : input;

  FillResult fr;
  const bool doFill = !(fromPoints && a.fill.strategy == FillStrategy::None);
  if (doFill) {
    FillOptions fo = a.fill;
    fo.progress = makeProgress(a.quiet);
    r = fillHoles(surface.xyz.data(), surface.numVertices(), surface.tri.data(),
                  surface.numTriangles(), fo, fr);
    if (!r.ok()) return fail(r);
    say(a, std::to_string(fr.found) + " loops: " + std::to_string(fr.filled) + " filled, " +
               std::to_string(fr.partial) + " partial, " + std::to_string(fr.boundary) +
               " boundaries");
  }
  const Mesh& output = doFill ? fr.mesh : surface;
  r = writeMeshFile(a.output, output, a.write);
  if (!r.ok()) return fail(r);
  say(a, "wrote " + a.output + " (" + std::to_string(output.numVertices()) + " vertices, " +
             std::to_string(output.numTriangles()) + " triangles)");
  const double totalMs = msSince(t0);

  if (!a.statsPath.empty()) {
    JsonWriter j;
    j.beginObject();
    writeInputStats(j, rr, input);
    j.key("delaunay");
    if (fromPoints) {
      j.beginObject();
      writeDelaunayStats(j, rec.delaunay);
      j.endObject();
    } else {
      j.null();
    }
    j.key("reconstruct");
    if (fromPoints) {
      j.beginObject();
      j.field("triangles", uint64_t(rec.mesh.numTriangles()));
      j.field("ms", rec.msTotal);
      j.field("candidate_triangles", uint64_t(rec.candidateTriangles));
      j.field("boundary_samples", uint64_t(rec.boundarySamples));
      j.field("left_out", uint64_t(rec.leftOut.size()));
      j.field("ms_poles", rec.msPoles);
      j.field("ms_cocone", rec.msCocone);
      j.field("ms_manifold", rec.msManifold);
      j.endObject();
    } else {
      j.null();
    }
    writeHoleStats(j, doFill ? &fr : nullptr);
    j.key("output").beginObject();
    j.field("vertices", uint64_t(output.numVertices()));
    j.field("triangles", uint64_t(output.numTriangles()));
    j.field("file", a.output);
    j.endObject();
    j.field("total_ms", totalMs);
    j.endObject();
    Result w = writeText(a.statsPath, j.str() + "\n");
    if (!w.ok()) return fail(w);
  }
  if (a.validate) {
    Result v = validateOutput(output);
    if (!v.ok()) {
      std::fprintf(stderr, "crustfill: output %s\n", v.message.c_str());
      return v.status == Status::NotImplemented ? kExitUsage : kExitBadInput;
    }
    say(a, "output validated: manifold, oriented, no degenerate or duplicate faces");
  }
  return kExitOk;
}

int run(int argc, char** argv) {
  if (argc >= 2 && (std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0 ||
                    std::strcmp(argv[1], "help") == 0)) {
    std::printf("%s\n%s", kUsage, kHelp);
    return kExitOk;
  }
  Args a;
  try {
    a = parseArgs(argc, argv);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "crustfill: %s\n%s", e.message.c_str(), kUsage);
    return kExitUsage;
  }
  switch (a.command) {
    case Command::Convert:
      return runConvert(a);
    case Command::Inspect:
      return runInspect(a);
    case Command::Delaunay:
      return runDelaunay(a);
    case Command::Reconstruct:
    case Command::Fill:
      return runSurface(a);
  }
  return kExitUsage;
}

}  // namespace
}  // namespace crustfill::cli

namespace {

// Transparent huge pages for glibc's large allocations. A reconstruction
// touches a few hundred MB of fresh memory in the order of the points and
// the tetrahedra; with 4 KiB pages that is ~10^5 page faults and as many TLB
// misses. glibc >= 2.35 madvises its mmapped chunks and heap for huge pages
// when the tunable glibc.malloc.hugetlb=1 is set (the kernel's default THP
// mode "madvise" then backs them with 2 MiB pages), but tunables are read
// only at process start, so the tool re-executes itself once with it set.
// Measured (docs/benchmarks.md, "Surface reconstruction", session 4): 1M
// sphere samples 8.31 -> 6.71 s wall (system time 1.41 -> 0.79 s), peak RSS
// 380 -> 384 MB. Skipped when CRUSTFILL_HUGEPAGES=0, when the tunable is
// set already, after one attempt (CRUSTFILL_REEXEC marks it: a secure-mode
// process whose loader drops GLIBC_TUNABLES cannot loop) and under valgrind
// (its tools do not follow the exec). An older glibc ignores the tunable;
// if the exec fails the run goes on unchanged.
void reexecWithHugePages(char** argv) {
#if defined(__linux__) && defined(__GLIBC__)
  const char* optOut = std::getenv("CRUSTFILL_HUGEPAGES");
  if ((optOut && std::strcmp(optOut, "0") == 0) || std::getenv("CRUSTFILL_REEXEC")) return;
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (tunables && std::strstr(tunables, "glibc.malloc.hugetlb")) return;
  const char* preload = std::getenv("LD_PRELOAD");
  if (preload && std::strstr(preload, "vgpreload")) return;
  std::string value = "glibc.malloc.hugetlb=1";
  if (tunables && *tunables) value = std::string(tunables) + ":" + value;
  if (setenv("GLIBC_TUNABLES", value.c_str(), 1) != 0 || setenv("CRUSTFILL_REEXEC", "1", 1) != 0)
    return;
  execv("/proc/self/exe", argv);
  // Still here: the exec failed; run without.
#else
  (void)argv;
#endif
}

}  // namespace

int main(int argc, char** argv) {
  reexecWithHugePages(argv);
  try {
    return crustfill::cli::run(argc, argv);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "crustfill: out of memory\n");
    return 1;
  }
}
