// Hole tracing, classification and filling: the public entry points.
//
// Source: M. Varnuska, I. Kolingerova, "Simple holes triangulation in surface
// reconstruction", section 3 (tracing 3.1; classification by edge count and
// ear cutting 3.2), with Liepa's minimum-weight triangulation, refinement and
// fairing ("Filling holes in meshes", SGP 2003) as further strategies.
//
// Each traced loop with at most maxHoleEdges edges is a hole and is filled by
// the chosen strategy; longer loops are boundaries and only get ears that
// close sharp notches (boundaryAngleLimit, notchAngleLimit). Every face added
// has passed the ear checks against the whole mesh built so far (input plus
// earlier patches), so a hole is either closed, partially filled with correct
// faces, or left exactly as it was. MinWeight falls back to Neighbours ear
// cutting when the hole has more than minWeightMaxEdges edges, visits a vertex
// twice, or its optimum fails a check. The ear rules fall back to MinWeight
// when they leave a hole of at most minWeightMaxEdges edges partial (greedy
// ears can leave a last quad that folds); the report names the strategy that
// produced the patch. Refinement and fairing are applied to
// closed holes only and are undone when they would intersect anything.
//
// Not supported: islands inside a hole are not bridged to it (the hole is
// filled around them as far as correct ears allow, usually partially);
// faces with a repeated vertex index are kept in the output but ignored for
// tracing, edge and intersection checks.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <string>

#include "crustfill/crustfill.h"
#include "hole_fill.h"
#include "input_checks.h"
#include "predicates.h"

namespace crustfill {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

Result validateMesh(const double* xyz, size_t numVertices, const uint32_t* tri,
                    size_t numTriangles) {
  if (numVertices > 0 && !xyz)
    return Result::failure(Status::InvalidArgument,
                           "xyz is null but numVertices is " + std::to_string(numVertices));
  if (numTriangles > 0 && !tri)
    return Result::failure(Status::InvalidArgument,
                           "tri is null but numTriangles is " + std::to_string(numTriangles));
  if (numVertices >= 0xFFFFFFFFull)
    return Result::failure(Status::InvalidArgument, "too many vertices for 32-bit indices");
  if (numTriangles >= 0x55555555ull)
    return Result::failure(Status::InvalidArgument, "too many triangles for 32-bit halfedges");
  // One pass for the common case (every coordinate valid); the two passes
  // below only run to name the first problem.
  // On the bits: for x >= 0 (and NaN, infinities above every finite value)
  // the order of the doubles is that of their bit patterns, so |x| is 0 or
  // in [kMinCoordinate, kMaxCoordinate] iff its bits are 0 or in the range of
  // theirs; integer operations without branches.
  uint64_t lowBits, highBits;
  std::memcpy(&lowBits, &kMinCoordinate, 8);
  std::memcpy(&highBits, &kMaxCoordinate, 8);
  uint64_t bad = 0;
  for (size_t i = 0; i < 3 * numVertices; ++i) {
    uint64_t bits;
    std::memcpy(&bits, xyz + i, 8);
    bits &= ~(uint64_t(1) << 63);
    bad |= uint64_t(bits - lowBits > highBits - lowBits) & uint64_t(bits != 0);
  }
  const bool allValid = bad == 0;
  // A max instead of checkTriangleIndices' early exit vectorises; that one
  // runs only to name the bad index.
  uint32_t maxIndex = 0;
  for (size_t i = 0; i < 3 * numTriangles; ++i) maxIndex = std::max(maxIndex, tri[i]);
  const bool indicesValid = numTriangles == 0 || maxIndex < numVertices;
  if (allValid)
    return indicesValid ? Result::success() : checkTriangleIndices(tri, numTriangles, numVertices);
  for (size_t i = 0; i < 3 * numVertices; ++i)
    if (!std::isfinite(xyz[i]))
      return Result::failure(Status::NonFiniteInput,
                             "vertex " + std::to_string(i / 3) + " has a non-finite coordinate");
  for (size_t i = 0; i < 3 * numVertices; ++i)
    if (xyz[i] != 0 &&
        !(std::fabs(xyz[i]) >= kMinCoordinate && std::fabs(xyz[i]) <= kMaxCoordinate))
      return Result::failure(Status::InvalidArgument,
                             "vertex " + std::to_string(i / 3) +
                                 " has a coordinate outside the "
                                 "exact range of the predicates (0 or magnitude in [1e-30, 1e30])");
  return checkTriangleIndices(tri, numTriangles, numVertices);
}

// Edge index of the faces without a repeated index; faceId maps them back
// (empty when every face is kept: the input is used as it is, no copy).
struct Prepared {
  std::vector<uint32_t> tri;
  std::vector<uint32_t> faceId;
  EdgeIndex he;
  uint32_t outputFace(uint32_t f) const { return faceId.empty() ? f : faceId[f]; }
};

void prepare(const uint32_t* tri, size_t numTriangles, size_t numVertices, Prepared& out) {
  out.tri.clear();
  out.faceId.clear();
  if (buildEdgeIndex(tri, numTriangles, numVertices, out.he)) return;
  auto repeated = [&](size_t f) {
    const uint32_t* t = tri + 3 * f;
    return (t[0] == t[1]) | (t[1] == t[2]) | (t[0] == t[2]);
  };
  for (size_t f = 0; f < numTriangles; ++f) {
    if (repeated(f)) continue;
    out.tri.insert(out.tri.end(), tri + 3 * f, tri + 3 * f + 3);
    out.faceId.push_back(uint32_t(f));
  }
  buildEdgeIndex(out.tri.data(), out.faceId.size(), numVertices, out.he);
}

EarRule earRuleOf(FillStrategy s) {
  switch (s) {
    case FillStrategy::Angle:
      return EarRule::Angle;
    case FillStrategy::Length:
      return EarRule::Length;
    default:
      return EarRule::Neighbours;
  }
}

bool validAngle(double a) {
  return std::isfinite(a) && a >= 0;
}

}  // namespace

Result traceHoles(const double* xyz, size_t numVertices, const uint32_t* tri, size_t numTriangles,
                  std::vector<std::vector<uint32_t>>& loops) {
  loops.clear();
  Result r = validateMesh(xyz, numVertices, tri, numTriangles);
  if (!r.ok()) return r;
  Prepared prep;
  prepare(tri, numTriangles, numVertices, prep);
  std::vector<TracedLoop> traced;
  traceBoundaryLoops(xyz, prep.he, traced);
  for (TracedLoop& t : traced) loops.push_back(std::move(t.verts));
  return Result::success();
}

Result fillHoles(const double* xyz, size_t numVertices, const uint32_t* tri, size_t numTriangles,
                 const FillOptions& options, FillResult& out) {
  out = FillResult{};
  const Clock::time_point start = Clock::now();
  Result r = validateMesh(xyz, numVertices, tri, numTriangles);
  if (!r.ok()) return r;
  if (!validAngle(options.holeAngleLimit) || !validAngle(options.boundaryAngleLimit) ||
      !validAngle(options.notchAngleLimit))
    return Result::failure(Status::InvalidArgument,
                           "holeAngleLimit, boundaryAngleLimit and notchAngleLimit must be finite "
                           "and non-negative (radians)");
  switch (options.strategy) {
    case FillStrategy::Angle:
    case FillStrategy::Length:
    case FillStrategy::Neighbours:
    case FillStrategy::MinWeight:
    case FillStrategy::None:
      break;
    default:
      return Result::failure(Status::InvalidArgument, "unknown fill strategy");
  }

  FillResult res;
  Prepared prep;
  prepare(tri, numTriangles, numVertices, prep);
  std::vector<TracedLoop> traced;
  traceBoundaryLoops(xyz, prep.he, traced);
  res.found = traced.size();
  {
    // A closed disc patch of a loop of n edges has n - 2 faces; reserve
    // before copying so the output arrays are written once (refinement may
    // still add more).
    size_t patchFaces = 0;
    for (const TracedLoop& l : traced) patchFaces += l.verts.size();
    res.mesh.tri.reserve(3 * (numTriangles + patchFaces));
    res.patchOf.reserve(numTriangles + patchFaces);
  }
  res.mesh.xyz.assign(xyz, xyz + 3 * numVertices);
  res.mesh.tri.assign(tri, tri + 3 * numTriangles);
  res.patchOf.assign(numTriangles, 0);

  PatchMesh mesh(res.mesh.xyz, res.mesh.tri, prep.he, prep.faceId);
  mesh.reserveFaces(res.patchOf.capacity() - numTriangles);
  // The loops that get faces, in order: their nearby faces in one pass.
  auto works = [&](const TracedLoop& loop) {
    return options.strategy != FillStrategy::None && loop.closed &&
           (loop.verts.size() <= options.maxHoleEdges || options.improveBoundaries);
  };
  std::vector<const std::vector<uint32_t>*> worked;
  std::vector<size_t> planOf(traced.size(), PatchMesh::kUnplanned);
  for (size_t h = 0; h < traced.size(); ++h)
    if (works(traced[h])) {
      planOf[h] = worked.size();
      worked.push_back(&traced[h].verts);
    }
  mesh.planHoles(worked);
  RefineFairParams rf;
  rf.refine = options.refine;
  rf.fair = options.fair;
  rf.weights = options.fairWeights;

  for (size_t h = 0; h < traced.size(); ++h) {
    if (options.progress && !options.progress("fill", double(h) / double(traced.size())))
      return Result::failure(Status::Cancelled, "hole filling cancelled by the progress callback");
    const Clock::time_point holeStart = Clock::now();
    const TracedLoop& loop = traced[h];
    HoleReport rep;
    rep.edges = uint32_t(loop.verts.size());
    HolePolygon polygon;
    polygon.verts = loop.verts;
    for (uint32_t e : loop.halfedges) polygon.across.push_back(prep.outputFace(faceOf(e)));
    const bool isHole = rep.edges <= options.maxHoleEdges;
    const size_t firstFace = mesh.numFaces();
    if (works(loop)) mesh.beginHole(planOf[h], loop.verts);

    if (!isHole) {
      rep.outcome = HoleOutcome::Boundary;
      if (loop.closed && options.improveBoundaries && options.strategy != FillStrategy::None) {
        EarCutParams p;
        p.rule = earRuleOf(options.strategy);
        p.angleLimit = options.boundaryAngleLimit;
        p.notchLimit = options.notchAngleLimit;
        earCut3d(mesh, polygon, p);
        rep.strategy = mesh.numFaces() > firstFace ? options.strategy : FillStrategy::None;
        if (rep.strategy == FillStrategy::MinWeight) rep.strategy = FillStrategy::Neighbours;
      }
      ++res.boundary;
    } else if (options.strategy == FillStrategy::None) {
      rep.outcome = HoleOutcome::Skipped;
    } else if (!loop.closed) {
      rep.outcome = HoleOutcome::Failed;
    } else {
      bool closed = false;
      FillStrategy used = options.strategy;
      if (used == FillStrategy::MinWeight) {
        if (rep.edges <= options.minWeightMaxEdges)
          closed = minWeightFill(mesh, polygon, options.holeAngleLimit);
        if (!closed) used = FillStrategy::Neighbours;
      }
      if (!closed) {
        EarCutParams p;
        p.rule = earRuleOf(used);
        p.angleLimit = options.holeAngleLimit;
        closed = earCut3d(mesh, polygon, p);
        // Greedy ears can paint themselves into a corner (a last quad that
        // folds); the global optimum may still exist. Keep the partial fill
        // only if minweight cannot close the hole either.
        if (!closed && options.strategy != FillStrategy::MinWeight &&
            rep.edges <= options.minWeightMaxEdges) {
          const size_t partialFaces = mesh.numFaces();
          std::vector<uint32_t> partial(mesh.face(firstFace),
                                        mesh.face(firstFace) + 3 * (partialFaces - firstFace));
          mesh.truncate(firstFace, mesh.numVertices());
          closed = minWeightFill(mesh, polygon, options.holeAngleLimit);
          if (closed) {
            used = FillStrategy::MinWeight;
          } else {
            for (size_t i = 0; i < partial.size(); i += 3)
              mesh.addFace(partial[i], partial[i + 1], partial[i + 2]);
          }
        }
      }
      if (closed && (options.refine || options.fair)) refineAndFair(mesh, polygon, firstFace, rf);
      rep.strategy = used;
      if (closed) {
        rep.outcome = HoleOutcome::Filled;
        ++res.filled;
      } else if (mesh.numFaces() > firstFace) {
        rep.outcome = HoleOutcome::Partial;
        ++res.partial;
      } else {
        rep.outcome = HoleOutcome::Failed;
      }
    }
    rep.trianglesAdded = uint32_t(mesh.numFaces() - firstFace);
    res.patchOf.resize(mesh.numFaces(), uint32_t(h + 1));
    rep.ms = msSince(holeStart);
    res.holes.push_back(rep);
    res.loops.push_back(loop.verts);
  }
  if (options.progress && !options.progress("fill", 1.0))
    return Result::failure(Status::Cancelled, "hole filling cancelled by the progress callback");
  res.ms = msSince(start);
  out = std::move(res);
  return Result::success();
}

}  // namespace crustfill
