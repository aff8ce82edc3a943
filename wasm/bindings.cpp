// embind bindings: flat typed arrays in and out, Status -> JS Error. No
// geometry here. Every output is copied out of the wasm heap (.slice()), so
// JavaScript owns what it receives and no view survives a call.
#include <emscripten/bind.h>
#include <emscripten/val.h>

#include "crustfill/crustfill.h"

using namespace emscripten;

namespace {
std::string version() { return "0.1.0"; }
}  // namespace

EMSCRIPTEN_BINDINGS(crustfill) {
  function("version", &version);
}
