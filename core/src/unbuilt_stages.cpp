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

// --- predicates and Delaunay ---

// --- reconstruction ---

// --- hole tracing and filling ---

}  // namespace crustfill
