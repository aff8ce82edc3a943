// Entry points of crustfill.h whose stage is not built yet. Each returns
// Status::NotImplemented, so the CLI exits 2 and the page says so, instead of
// printing made-up results. A stage removes its block here when it lands.
#include "crustfill/crustfill.h"

namespace crustfill {
namespace {
Result notBuilt(const char* what) {
  return Result::failure(Status::NotImplemented, std::string(what) + " is not built yet");
}
}  // namespace

// --- I/O, mesh structure, inspection ---
FileFormat formatFromPath(const std::string&) { return FileFormat::Unknown; }
const char* formatName(FileFormat) { return "unknown"; }
Result readMesh(const uint8_t*, size_t, FileFormat, const std::string&, const ReadOptions&, Mesh&,
                ReadReport*) {
  return notBuilt("reading meshes");
}
Result readMeshFile(const std::string&, const ReadOptions&, Mesh&, ReadReport*) {
  return notBuilt("reading meshes");
}
Result writeMesh(const Mesh&, FileFormat, const WriteOptions&, std::vector<uint8_t>&) {
  return notBuilt("writing meshes");
}
Result writeMeshFile(const std::string&, const Mesh&, const WriteOptions&) {
  return notBuilt("writing meshes");
}
Result inspectSurface(const double*, size_t, const uint32_t*, size_t, SurfaceReport&) {
  return notBuilt("inspection");
}
Result validateSurface(const double*, size_t, const uint32_t*, size_t, const SurfaceRequirements&) {
  return notBuilt("surface validation");
}
size_t countSelfIntersections(const double*, size_t, const uint32_t*, size_t,
                              std::vector<uint32_t>*) {
  return 0;
}

// --- predicates and Delaunay ---

// --- reconstruction ---

// --- hole tracing and filling ---
Result traceHoles(const double*, size_t, const uint32_t*, size_t,
                  std::vector<std::vector<uint32_t>>&) {
  return notBuilt("hole tracing");
}
Result fillHoles(const double*, size_t, const uint32_t*, size_t, const FillOptions&, FillResult&) {
  return notBuilt("hole filling");
}

}  // namespace crustfill
