// Internal interface of the hole stages (boundary_loops.cpp, ear_fill3d.cpp,
// min_weight.cpp, refine_fair.cpp), composed by fill_holes.cpp.
//
// Every stage works on a PatchMesh: the output mesh growing by patches, the
// halfedges of the input, the edges the patches added and spatial indices
// from which each hole gathers the faces near it, so a candidate triangle can
// be checked (no existing edge, no intersection with anything near it) before
// it is added, and a tentative patch can be undone exactly.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "crustfill/crustfill.h"
#include "halfedge.h"
#include "intersect.h"
#include "vec3.h"

namespace crustfill {

// A traced boundary loop: verts[i] -> verts[i+1] is the border halfedge
// halfedges[i] (indices into the Halfedges it was traced on). `closed` is
// false when the border halfedges did not chain back to the start (an
// inconsistently oriented mesh): such a chain cannot be filled.
struct TracedLoop {
  std::vector<uint32_t> verts;
  std::vector<uint32_t> halfedges;
  bool closed = true;
};

// Paper section 3.1 on a prepared edge index. Every border halfedge (alone on
// its edge, origin != target) is in exactly one loop.
void traceBoundaryLoops(const double* xyz, const EdgeIndex& he, std::vector<TracedLoop>& loops);

// Counts per undirected edge (open addressing, linear probing, deletion by
// backward shift): the edges the patches added.
class EdgeCounter {
 public:
  void reserve(size_t numEdges);
  uint32_t count(uint32_t a, uint32_t b) const;
  void add(uint32_t a, uint32_t b);
  void remove(uint32_t a, uint32_t b);  // the edge must be counted

 private:
  static constexpr uint64_t kEmpty = ~uint64_t(0);
  size_t slotOf(uint64_t key) const;
  std::vector<uint64_t> keys_;
  std::vector<uint32_t> counts_;
  size_t size_ = 0;
  int shift_ = 58;
};

class PatchMesh {
 public:
  // `inputEdges` is built on the faces of `tri` without repeated indices;
  // faceId maps its faces to faces of `tri` (empty: the identity). xyz and tri are the output
  // mesh, initially the input, and grow with the patches. Cheap: a sample of the face
  // extents; planHoles makes the one pass over the faces.
  PatchMesh(std::vector<double>& xyz, std::vector<uint32_t>& tri, const EdgeIndex& inputEdges,
            const std::vector<uint32_t>& faceId);

  const double* point(uint32_t v) const { return xyz_.data() + 3 * size_t(v); }
  size_t numFaces() const { return tri_.size() / 3; }
  size_t numVertices() const { return xyz_.size() / 3; }
  const uint32_t* face(size_t f) const { return tri_.data() + 3 * f; }
  const EdgeIndex& input() const { return he_; }
  // The input halfedges leaving input vertex v (ascending ids; built on the
  // first call, O(F)).
  std::pair<const uint32_t*, const uint32_t*> outgoing(uint32_t v);
  uint32_t outputFace(uint32_t inputFace) const {
    return faceId_.empty() ? inputFace : faceId_[inputFace];
  }

  // Gathers, in one pass over the input faces, the faces whose boxes overlap
  // each loop's bounding box (loops[i] is the vertex list of loop i). Loops
  // spanning much of the mesh are left to beginHole. Call once, before the
  // first beginHole.
  void planHoles(const std::vector<const std::vector<uint32_t>*>& loops);

  // Starts the patch of loop `plan` (its index in planHoles, or kUnplanned):
  // the faces near the loop's box are gathered once, so the checks of its
  // candidate faces test only them. Faces of earlier holes can no longer be
  // removed.
  static constexpr size_t kUnplanned = ~size_t(0);
  void beginHole(size_t plan, const std::vector<uint32_t>& loopVerts);

  // The undirected edge ab is used by an input face or by a patch face.
  bool edgeExists(uint32_t a, uint32_t b) const;
  // How many patch faces use the undirected edge ab.
  uint32_t patchEdgeCount(uint32_t a, uint32_t b) const { return patchEdges_.count(a, b); }
  // The face (a, b, c) would intersect no face of the mesh (facesIntersect).
  bool faceIsFree(uint32_t a, uint32_t b, uint32_t c);
  // Unit normal of face f (zero for a degenerate face).
  void faceNormal(size_t f, double* n) const;
  void triangleNormal(uint32_t a, uint32_t b, uint32_t c, double* n) const;

  // Expect about this many patch faces in total (sizes the edge table).
  void reserveFaces(size_t numPatchFaces);
  uint32_t addFace(uint32_t a, uint32_t b, uint32_t c);
  uint32_t addVertex(const double* p);
  void setVertex(uint32_t v, const double* p);
  // Undo: remove faces (and then vertices) down to the given counts, not
  // below the current hole's first face. Faces must be removed before the
  // vertices they use move.
  void truncate(size_t numFaces, size_t numVertices);

 private:
  // Appends to localTri_ the faces whose boxes may overlap `box`: input faces
  // (via the corner grid and the big-face grid) and patch faces below `patchEnd`.
  void collect(const Box3& box, size_t patchEnd);
  void collectPatches(const Box3& box, size_t patchEnd);
  // Builds corners_ and bigGrid_ on first use: only loops left out of the
  // plan and patches leaving their loop's box (fairing) need them.
  void buildInputGrids();
  // localTri_ for a region; planned: the input faces from the plan.
  void gather(const Box3& region, size_t plan = kUnplanned);
  bool freeAmongLocal(const uint32_t* f, const Box3& box);

  std::vector<double>& xyz_;
  std::vector<uint32_t>& tri_;
  const EdgeIndex& he_;
  std::vector<uint32_t> outOffset_, outgoing_;  // empty until outgoing() is called
  const std::vector<uint32_t>& faceId_;
  EdgeCounter patchEdges_;
  size_t numInputFaces_ = 0;
  // Input faces: those with a box extent above reach_ in bigGrid_, the others
  // in corners_ by their first corner, which lies within reach_ of any box the
  // face's box overlaps.
  bool inputGridsBuilt_ = false;
  double reach_ = 0;
  CornerGrid corners_;
  FaceGrid bigGrid_;
  std::vector<uint32_t> bigTri_;  // the faces of bigGrid_, 3 indices each
  // planHoles: the input faces near planned loop i are
  // planFace_[planOffset_[i] .. planOffset_[i+1]); planned_[i] is 0 for loops
  // left out.
  std::vector<uint32_t> planOffset_, planFace_;
  std::vector<uint8_t> planned_;
  // Patch faces (id - numInputFaces_), for the holes that come later.
  FaceGrid patchGrid_;
  // The current hole: every face whose box may overlap region_ is in
  // localTri_ (3 indices each; the hole's own faces, from holeFirstFace_ on,
  // at the end); a grid over them when there are many.
  Box3 region_{{0, 0, 0}, {-1, -1, -1}};
  bool direct_ = false;  // too many faces near the loop: collect per query
  size_t holeFirstFace_ = 0;
  std::vector<uint32_t> localTri_;
  std::vector<Box3> localBox_;
  bool localGridOn_ = false;
  FaceGrid localGrid_;
};

// Vector measures of the hole stages (values for scores and limits, never
// sign decisions). angleBetween: angle in [0, pi] between two vectors
// (robust near 0 and pi). angleAt: the angle at b of the triangle abc.
// crossAt is in vec3.h.
double angleBetween(const double* a, const double* b);
double angleAt(const double* a, const double* b, const double* c);
double distance(const double* a, const double* b);

// The polygon still open in a hole: verts[i] -> verts[i+1] (cyclic) runs with
// the filled side on its left; across[i] is the face on that side.
struct HolePolygon {
  std::vector<uint32_t> verts;
  std::vector<uint32_t> across;
};

enum class EarRule { Angle, Length, Neighbours };

struct EarCutParams {
  EarRule rule = EarRule::Neighbours;
  double angleLimit = 2.0943951023931953;  // ear normal vs. its neighbours
  // Ears whose angle at v_i exceeds this are not correct (boundary shape
  // improvement only closes sharp notches); >= pi disables the test.
  double notchLimit = 4.0;
};

// Paper Fig. 3.3 with a priority queue. Adds the ears to `mesh`; returns true
// when the polygon was closed. When no correct ear remains the ears cut so
// far stay (a partial fill: each was correct when it was added).
bool earCut3d(PatchMesh& mesh, const HolePolygon& polygon, const EarCutParams& params);

// Liepa's minimum-weight triangulation. Adds the patch and returns true when
// it exists and passes the ear correctness checks; otherwise adds nothing.
bool minWeightFill(PatchMesh& mesh, const HolePolygon& polygon, double angleLimit);

struct RefineFairParams {
  bool refine = true;
  bool fair = true;
  FairWeights weights = FairWeights::Cotangent;
};

// Replaces the closed patch faces [firstFace, numFaces) filling `polygon` by
// a refined and/or faired one when that is free of intersections; keeps the
// original patch otherwise. Returns the number of vertices added.
size_t refineAndFair(PatchMesh& mesh, const HolePolygon& polygon, size_t firstFace,
                     const RefineFairParams& params);

}  // namespace crustfill
