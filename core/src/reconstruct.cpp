// Surface reconstruction: composes the stages (the only file that knows the
// pipeline). docs/reconstruction.md describes the method and its parameters.
//
// Sources: the one-pass CRUST of the paper "Simple holes triangulation in
// surface reconstruction" (section 2), that is N. Amenta, S. Choi, T. K. Dey,
// N. Leekha, "A simple algorithm for homeomorphic surface reconstruction"
// (Cocone) with the boundary detection of T. K. Dey, J. Giesen, N. Leekha,
// R. Wenger, "Detecting boundaries for surface reconstruction using co-cones".
//
//   points -> delaunay3d -> renumberForLocality -> finiteCircumcenters
//          -> computeVoronoiPoles -> selectCoconeTriangles
//          -> detectBoundarySamples/dropBoundaryFacets -> extractManifold
//          -> advanceFront -> oriented mesh over the input points (back in
//          input indices)
//
// Every stage runs in the local order of renumberForLocality and each
// stage's inputs are released as soon as they are consumed, so that the
// peak memory is the tetrahedralization plus one stage's working set.
//
// Not supported: normals given with the input (the pole vectors are used);
// adding vertices (the mesh interpolates the samples); closing the holes
// (fillHoles does that).
#include <chrono>
#include <cmath>
#include <new>
#include <string>

#include "parallel.h"
#include "reconstruct_stages.h"
#include "spatial_renumber.h"
#include "vec3.h"

namespace crustfill {

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

Result validateInput(const double* xyz, size_t numPoints, const ReconstructOptions& options) {
  if (numPoints == 0) return Result::failure(Status::EmptyInput, "reconstruct: no points");
  if (xyz == nullptr)
    return Result::failure(Status::InvalidArgument,
                           "reconstruct: xyz is null for " + std::to_string(numPoints) + " points");
  // 4 facet keys per tetrahedron must fit in 32 bits (about 6.5 tets per point).
  if (numPoints > (size_t(1) << 27))
    return Result::failure(Status::InvalidArgument,
                           "reconstruct: " + std::to_string(numPoints) +
                               " points is more than the supported 134217728");
  for (size_t i = 0; i < 3 * numPoints; ++i)
    if (!std::isfinite(xyz[i]))
      return Result::failure(Status::NonFiniteInput, "reconstruct: point " + std::to_string(i / 3) +
                                                         " coordinate " + std::to_string(i % 3) +
                                                         " is not finite");
  const double halfPi = 1.57079632679489661923;
  if (!(options.coconeAngle > 0 && options.coconeAngle < halfPi))
    return Result::failure(Status::InvalidArgument,
                           "reconstruct: coconeAngle must be in (0, pi/2), got " +
                               std::to_string(options.coconeAngle));
  if (!(options.boundaryRatio > 0) || !std::isfinite(options.boundaryRatio))
    return Result::failure(Status::InvalidArgument,
                           "reconstruct: boundaryRatio must be a positive number, got " +
                               std::to_string(options.boundaryRatio));
  if (!(options.undersampledEdgeFactor == 0 ||
        (options.undersampledEdgeFactor >= 1 && std::isfinite(options.undersampledEdgeFactor))))
    return Result::failure(Status::InvalidArgument,
                           "reconstruct: undersampledEdgeFactor must be 0 (off) or a number >= 1, got " +
                               std::to_string(options.undersampledEdgeFactor));
  if (!(options.boundaryNormalAngle > 0 && options.boundaryNormalAngle <= halfPi))
    return Result::failure(Status::InvalidArgument,
                           "reconstruct: boundaryNormalAngle must be in (0, pi/2], got " +
                               std::to_string(options.boundaryNormalAngle));
  return Result::success();
}

Result cancelled(const char* stage) {
  return Result::failure(Status::Cancelled, std::string("reconstruct: cancelled during ") + stage);
}

Result run(const double* xyz, size_t numPoints, const ReconstructOptions& options,
           ReconstructResult& out) {
  const auto tStart = Clock::now();
  TetMesh tets;
  DelaunayOptions dOptions;
  dOptions.progress = options.progress;
  Result r = delaunay3d(xyz, numPoints, dOptions, tets, &out.delaunay);
  if (!r.ok()) return r;
  r = reconstructFromTets(xyz, numPoints, tets, options, out);
  out.msTotal = msSince(tStart);
  return r;
}

}  // namespace

Result reconstructFromTets(const double* xyz, size_t numPoints, TetMesh& tets,
                           const ReconstructOptions& options, ReconstructResult& out) {
  const auto tStart = Clock::now();
  const ProgressFn& progress = options.progress;
  auto stageProgress = [&](const char* stage) -> StageProgress {
    if (!progress) return StageProgress();
    return [&progress, stage](double f) { return progress(stage, f); };
  };
  if (tets.numTets() > (size_t(1) << 30))
    return Result::failure(Status::InvalidArgument, "reconstruct: too many tetrahedra");
  if (progress && !progress("poles", 0.0)) return cancelled("poles");

  // Every stage runs in the local order (spatial_renumber.cpp); only the
  // result goes back to input indices. The time counts as poles.
  // The circumcentres are written into the block the renumbering scattered
  // the tetrahedra into (spatial_renumber.h): its pages have been written
  // once already, where a block of their own would be fresh pages.
  auto t0 = Clock::now();
  std::vector<double> localXyz;
  LocalOrder order;
  std::vector<double> centers;
  renumberForLocality(xyz, numPoints, tets, localXyz, order, options.threads, centers);
  const double* lxyz = localXyz.data();
  const size_t numLocal = order.toInput.size();

  Poles poles;
  finiteCircumcenters(lxyz, tets, order.numFinite, centers, options.threads);
  computeVoronoiPoles(lxyz, tets, order.numFinite, centers, options.threads, poles);
  out.msPoles = msSince(t0);
  if (progress && !progress("poles", 1.0)) return cancelled("poles");

  t0 = Clock::now();
  CoconeCandidates cands;
  if (!selectCoconeTriangles(lxyz, tets, order.numFinite, centers, poles, options.coconeAngle,
                             options.threads, stageProgress("cocone"), cands))
    return cancelled("cocone");
  std::vector<double>().swap(centers);
  out.candidateTriangles = cands.facets.size();
  out.msCocone = msSince(t0);

  t0 = Clock::now();
  if (progress && !progress("boundary", 0.0)) return cancelled("boundary");
  std::vector<uint8_t> boundary(numLocal, 0);
  std::vector<double> nearest2;  // the spacing pass, shared with the front
  if (options.filterBoundaries) {
    BoundaryOptions bOptions;
    bOptions.ratio = options.boundaryRatio;
    bOptions.normalAngle = options.boundaryNormalAngle;
    bOptions.undersampledEdgeFactor = options.undersampledEdgeFactor;
    detectBoundarySamples(lxyz, tets, poles, cands, bOptions, boundary);
    out.boundaryFacetsDropped =
        dropBoundaryFacets(lxyz, tets, boundary, bOptions.maxEdgeFactor, cands.facets, nearest2);
  }
  for (uint8_t b : boundary) out.boundarySamples += b;
  std::vector<double>().swap(cands.radius);
  std::vector<double>().swap(poles.height);
  out.msBoundary = msSince(t0);
  if (progress && !progress("boundary", 1.0)) return cancelled("boundary");

  t0 = Clock::now();
  ManifoldSurface surface;
  ExtractOptions eOptions;
  eOptions.closeGaps = options.closeGaps;
  eOptions.threads = options.threads;
  if (!extractManifold(lxyz, tets, order.numFinite, cands.facets, boundary, eOptions,
                       stageProgress("manifold"), surface))
    return cancelled("manifold");
  std::vector<uint32_t>().swap(cands.facets);
  // A closed extraction has no border for the front to grow from (the front
  // would find that out with a sort of all its edges).
  if (options.closeGaps && surface.hasBorder) {
    FrontOptions fOptions;
    fOptions.keepGenus = options.keepGenus;
    surface.gapTriangles +=
        advanceFront(lxyz, tets, boundary, fOptions, surface.tri, std::move(surface.rank),
                     std::move(nearest2), std::move(surface.tet));
  }
  std::vector<uint32_t>().swap(surface.rank);
  std::vector<uint32_t>().swap(surface.tet);
  tets = TetMesh();
  out.prunedTriangles = surface.pruned;
  out.rejectedTriangles = surface.rejected;
  out.gapTriangles = surface.gapTriangles;
  out.msManifold = msSince(t0);

  // Result: the input points as vertices, pole vectors turned to agree with
  // the surface normals where the sample is used (summed in local order).
  std::vector<double> normalSum(3 * numLocal, 0.0);
  std::vector<uint8_t> used(numLocal, 0);
  const std::vector<uint32_t>& tri = surface.tri;
  for (size_t f = 0; f < tri.size() / 3; ++f) {
    const uint32_t* v = &tri[3 * f];
    double n[3];
    crossAt(lxyz + 3 * size_t(v[0]), lxyz + 3 * size_t(v[1]), lxyz + 3 * size_t(v[2]), n);
    for (int i = 0; i < 3; ++i) {
      used[v[i]] = 1;
      for (int k = 0; k < 3; ++k) normalSum[3 * size_t(v[i]) + k] += n[k];
    }
  }
  std::vector<double>().swap(localXyz);
  out.mesh.xyz.assign(xyz, xyz + 3 * numPoints);
  // Back to input indices in place: no second array of #F*3 to map.
  for (uint32_t& v : surface.tri) v = order.toInput[v];
  out.mesh.tri = std::move(surface.tri);
  out.poleNormals.resize(3 * numPoints);
  parallelFor(options.threads, numPoints, [&](size_t, size_t begin, size_t end) {
    for (size_t p = begin; p < end; ++p) {
      const uint32_t q = order.fromInput[p];
      const double* d = &poles.direction[3 * size_t(q)];
      const double* s = &normalSum[3 * size_t(q)];
      const double sign = (d[0] * s[0] + d[1] * s[1] + d[2] * s[2] < 0) ? -1.0 : 1.0;
      for (int k = 0; k < 3; ++k) out.poleNormals[3 * p + k] = float(sign * d[k]);
    }
  });
  for (size_t p = 0; p < numPoints; ++p) {
    const uint32_t q = order.fromInput[p];
    const bool duplicate = order.toInput[q] != p;
    if (!duplicate && used[q]) continue;
    LeftOutReason why;
    if (duplicate)
      why = LeftOutReason::Duplicate;
    else if (boundary[q])
      why = LeftOutReason::Boundary;
    else if (surface.hadCandidate[q])
      why = LeftOutReason::Pruned;
    else
      why = LeftOutReason::NoCandidate;
    out.leftOut.push_back(uint32_t(p));
    out.leftOutReason.push_back(why);
  }
  out.msTotal = msSince(tStart);
  return Result::success();
}

Result reconstruct(const double* xyz, size_t numPoints, const ReconstructOptions& options,
                   ReconstructResult& out) {
  out = ReconstructResult();
  Result r = validateInput(xyz, numPoints, options);
  if (!r.ok()) return r;
  try {
    r = run(xyz, numPoints, options, out);
  } catch (const std::bad_alloc&) {
    r = Result::failure(Status::OutOfMemory,
                        "reconstruct: out of memory for " + std::to_string(numPoints) + " points");
  }
  if (!r.ok()) out = ReconstructResult();
  return r;
}

}  // namespace crustfill
