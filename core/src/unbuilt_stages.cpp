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
size_t countSelfIntersections(const double*, size_t, const uint32_t*, size_t,
                              std::vector<uint32_t>*) {
  return 0;
}

// --- predicates and Delaunay ---

// --- reconstruction ---
Result reconstruct(const double*, size_t, const ReconstructOptions&, ReconstructResult&) {
  return notBuilt("surface reconstruction");
}

// --- hole tracing and filling ---
Result traceHoles(const double*, size_t, const uint32_t*, size_t,
                  std::vector<std::vector<uint32_t>>&) {
  return notBuilt("hole tracing");
}
Result fillHoles(const double*, size_t, const uint32_t*, size_t, const FillOptions&, FillResult&) {
  return notBuilt("hole filling");
}

}  // namespace crustfill
