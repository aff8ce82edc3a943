// Names of statuses, formats and strategies: the one place where the enums of
// crustfill.h are turned into text (the CLI, the wasm module and the stats
// JSON all use these names).
#include "crustfill/crustfill.h"

namespace crustfill {

const char* statusName(Status s) {
  switch (s) {
    case Status::Ok: return "ok";
    case Status::InvalidArgument: return "invalid-argument";
    case Status::IoError: return "io-error";
    case Status::UnknownFormat: return "unknown-format";
    case Status::ParseError: return "parse-error";
    case Status::EmptyInput: return "empty-input";
    case Status::NonFiniteInput: return "non-finite-input";
    case Status::TooFewPoints: return "too-few-points";
    case Status::AllCollinear: return "all-collinear";
    case Status::AllCoplanar: return "all-coplanar";
    case Status::NotManifold: return "not-manifold";
    case Status::InvalidMesh: return "invalid-mesh";
    case Status::Cancelled: return "cancelled";
    case Status::OutOfMemory: return "out-of-memory";
    case Status::NotImplemented: return "not-implemented";
  }
  return "unknown-status";
}

const char* fillStrategyName(FillStrategy s) {
  switch (s) {
    case FillStrategy::Angle: return "angle";
    case FillStrategy::Length: return "length";
    case FillStrategy::Neighbours: return "neighbours";
    case FillStrategy::MinWeight: return "minweight";
    case FillStrategy::None: return "none";
  }
  return "unknown";
}

const char* holeOutcomeName(HoleOutcome o) {
  switch (o) {
    case HoleOutcome::Filled: return "filled";
    case HoleOutcome::Partial: return "partial";
    case HoleOutcome::Boundary: return "boundary";
    case HoleOutcome::Failed: return "failed";
    case HoleOutcome::Skipped: return "skipped";
  }
  return "unknown";
}

bool parseFillStrategy(const std::string& name, FillStrategy& out) {
  for (FillStrategy s : {FillStrategy::Angle, FillStrategy::Length, FillStrategy::Neighbours,
                         FillStrategy::MinWeight, FillStrategy::None}) {
    if (name == fillStrategyName(s)) {
      out = s;
      return true;
    }
  }
  return false;
}

}  // namespace crustfill
