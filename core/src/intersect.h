// Exact triangle-triangle intersection and a spatial hash over triangle boxes.
//
// Every decision is taken by the exact predicates of predicates.h (orient3d,
// orient2dProjected); coordinates are only ever compared, never combined, here.
// Triangles are closed point sets. Faces that share vertices (by index, not by
// position) intersect only if they meet beyond what they share.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace crustfill {

// True when the closed segment pq meets the closed triangle abc (which may be
// degenerate: collinear or with repeated points).
bool segmentTriangleIntersect(const double* p, const double* q, const double* a, const double* b,
                              const double* c);

// True when the closed triangles abc and def share a point (no index logic).
bool trianglesIntersect(const double* a, const double* b, const double* c, const double* d,
                        const double* e, const double* f);

// True when a, b, c are collinear (or coincide), exactly.
bool isCollinear(const double* a, const double* b, const double* c);

// Faces s and t (3 indices each into xyz) intersect other than in the
// vertices or the edge they share:
//   no shared index  -> any common point;
//   one shared index -> a common point other than that vertex;
//   two (an edge)    -> coplanar and folded onto each other across the edge;
//   three            -> always (a duplicate face).
// Not supported: a degenerate (collinear) face that shares a vertex or an edge
// with the other face never counts as intersecting it (it has no interior to
// overlap; inspection reports it as degenerate instead).
bool facesIntersect(const double* xyz, const uint32_t* s, const uint32_t* t);

// Axis-aligned box of a face; comparisons of boxes are exact.
struct Box3 {
  double lo[3], hi[3];
};
Box3 faceBox(const double* xyz, const uint32_t* f);
inline bool boxesOverlap(const Box3& a, const Box3& b) {
  return a.lo[0] <= b.hi[0] && b.lo[0] <= a.hi[0] && a.lo[1] <= b.hi[1] && b.lo[1] <= a.hi[1] &&
         a.lo[2] <= b.hi[2] && b.lo[2] <= a.hi[2];
}

// Spatial hash of face boxes on a uniform grid: a face is listed in every
// cell its box touches; cells are hashed into a power-of-two bucket table
// (collisions only add candidates). Faces given to build() are stored in CSR
// form (faces with a repeated index are left out: never candidates); faces added later go to
// per-bucket overflow lists and can be removed again in reverse order of insertion (undo of a
// tentative patch). Faces whose box spans more than kMaxCellsPerFace cells are kept in one list
// that every query visits, so one huge face cannot blow up the table.
class FaceGrid {
 public:
  static constexpr size_t kMaxCellsPerFace = 64;

  // `cellSize` <= 0 picks 2x the mean largest box extent of the faces.
  // `minBuckets`: size the table for faces inserted later.
  void build(const double* xyz, const uint32_t* tri, size_t numFaces, double cellSize = 0,
             size_t minBuckets = 0);
  // Adds face id (its box from xyz/tri); ids must grow monotonically.
  void insert(const double* xyz, const uint32_t* tri, uint32_t id);

  // Removes the most recently inserted face, which must be `id`.
  void removeLast(const double* xyz, const uint32_t* tri, uint32_t id);
  double cellSize() const { return cell_; }
  // How many grid cells the box spans (saturating).
  size_t cellsSpanned(const Box3& box) const { return numCells(cellsOf(box)); }
  // Calls visit(id) once for every face whose cells meet the box (a superset
  // of the faces whose boxes overlap it).
  template <class Visit>
  void query(const Box3& box, Visit&& visit);

 private:
  struct CellRange {
    int64_t lo[3], hi[3];
  };
  CellRange cellsOf(const Box3& b) const;
  size_t numCells(const CellRange& r) const;
  uint32_t bucketOf(int64_t x, int64_t y, int64_t z) const;
  bool markVisited(uint32_t id);
  template <class Visit>
  void visitOverflow(uint32_t bkt, Visit& visit);

  double origin_[3] = {0, 0, 0};
  double cell_ = 1;
  uint32_t mask_ = 0;
  std::vector<uint32_t> offset_;  // #buckets+1 (CSR of build-time faces)
  std::vector<uint32_t> items_;
  // Faces inserted after build(): per bucket a singly linked list through
  // overflowNodes_ (newest first), so the newest face is removed in O(1).
  struct OverflowNode {
    uint32_t id, next;
  };
  static constexpr uint32_t kEnd = 0xFFFFFFFFu;
  std::vector<uint32_t> overflowHead_;  // #buckets, lazily sized
  std::vector<OverflowNode> overflowNodes_;
  std::vector<uint32_t> big_;    // faces spanning many cells
  std::vector<uint32_t> stamp_;  // per face id: last query
  uint32_t query_ = 0;
};

template <class Visit>
void FaceGrid::query(const Box3& box, Visit&& visit) {
  if (++query_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0u);
    query_ = 1;
  }
  for (uint32_t id : big_)
    if (markVisited(id)) visit(id);
  const CellRange r = cellsOf(box);
  if (numCells(r) > size_t(mask_) + 1) {
    // The box covers more cells than there are buckets: visit every bucket.
    for (uint32_t bkt = 0; bkt <= mask_; ++bkt) {
      for (uint32_t i = offset_[bkt]; i < offset_[bkt + 1]; ++i)
        if (markVisited(items_[i])) visit(items_[i]);
      visitOverflow(bkt, visit);
    }
    return;
  }
  for (int64_t z = r.lo[2]; z <= r.hi[2]; ++z)
    for (int64_t y = r.lo[1]; y <= r.hi[1]; ++y)
      for (int64_t x = r.lo[0]; x <= r.hi[0]; ++x) {
        const uint32_t bkt = bucketOf(x, y, z);
        for (uint32_t i = offset_[bkt]; i < offset_[bkt + 1]; ++i)
          if (markVisited(items_[i])) visit(items_[i]);
        visitOverflow(bkt, visit);
      }
}

template <class Visit>
void FaceGrid::visitOverflow(uint32_t bkt, Visit& visit) {
  if (overflowHead_.empty()) return;
  for (uint32_t n = overflowHead_[bkt]; n != kEnd; n = overflowNodes_[n].next)
    if (markVisited(overflowNodes_[n].id)) visit(overflowNodes_[n].id);
}

// Spatial hash of faces by the cell of their first corner (CSR, one cell per
// face), for finding the faces near a box: a face whose box overlaps B and
// whose extent is at most r has its first corner in B grown by r. query
// visits every face whose first corner's cell meets the box, possibly more
// (hash collisions), possibly twice.
class CornerGrid {
 public:
  // Indexes faces[0 .. numFaces) (ids into tri).
  void build(const double* xyz, const uint32_t* tri, const uint32_t* faces, size_t numFaces,
             double cellSize);
  template <class Visit>
  void query(const Box3& box, Visit&& visit) const;

 private:
  uint32_t bucketOfCell(int64_t x, int64_t y, int64_t z) const;
  int64_t cellOf(double x, int k) const;
  double origin_[3] = {0, 0, 0};
  double cell_ = 1;
  uint32_t mask_ = 0;
  std::vector<uint32_t> offset_;  // #buckets+1
  std::vector<uint32_t> items_;   // face ids
};

template <class Visit>
void CornerGrid::query(const Box3& box, Visit&& visit) const {
  if (offset_.empty()) return;
  int64_t lo[3], hi[3];
  double cells = 1;
  for (int k = 0; k < 3; ++k) {
    lo[k] = cellOf(box.lo[k], k);
    hi[k] = cellOf(box.hi[k], k);
    cells *= double(hi[k] - lo[k] + 1);
  }
  if (cells > double(mask_) + 1) {  // more cells than buckets: every face
    for (uint32_t f : items_) visit(f);
    return;
  }
  for (int64_t z = lo[2]; z <= hi[2]; ++z)
    for (int64_t y = lo[1]; y <= hi[1]; ++y)
      for (int64_t x = lo[0]; x <= hi[0]; ++x) {
        const uint32_t b = bucketOfCell(x, y, z);
        for (uint32_t i = offset_[b]; i < offset_[b + 1]; ++i) visit(items_[i]);
      }
}

}  // namespace crustfill
