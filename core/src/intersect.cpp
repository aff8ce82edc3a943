// Exact triangle-triangle intersection tests and the face grid behind
// countSelfIntersections.
//
// Sources: the reduction of a triangle pair to six segment-triangle tests and
// the orientation-only segment/triangle test follow the classic treatment of
// O. Devillers and P. Guigue, "Faster triangle-triangle intersection tests"
// (INRIA RR-4488, 2002), here without their case tables: two closed triangles
// meet iff an edge of one meets the other (the ends of their common set lie on
// edges). Coplanar configurations are decided in a coordinate projection that
// is injective on the common plane, chosen by an exact orient2dProjected.
//
// Not supported: faces with a repeated vertex index (countSelfIntersections
// skips them; they are degenerate, not intersecting), and a collinear face
// sharing a vertex or an edge with another face (see intersect.h).
#include "intersect.h"

#include <cmath>

#include "crustfill/crustfill.h"
#include "debug_assert.h"
#include "predicates.h"

namespace crustfill {
namespace {

bool within(double v, double a, double b) {
  return a <= b ? (a <= v && v <= b) : (b <= v && v <= a);
}

// Point r on the closed segment pq, given that the three are collinear in the
// projection dropping `axis`.
bool onSegment2(const double* p, const double* q, const double* r, int axis) {
  const int u = (axis + 1) % 3, w = (axis + 2) % 3;
  return within(r[u], p[u], q[u]) && within(r[w], p[w], q[w]);
}

// Closed segments pq and ab meet in the projection dropping `axis`.
bool segmentsIntersect2(const double* p, const double* q, const double* a, const double* b,
                        int axis) {
  const int d1 = orient2dProjected(p, q, a, axis), d2 = orient2dProjected(p, q, b, axis);
  const int d3 = orient2dProjected(a, b, p, axis), d4 = orient2dProjected(a, b, q, axis);
  if (d1 * d2 < 0 && d3 * d4 < 0) return true;
  if (d1 == 0 && onSegment2(p, q, a, axis)) return true;
  if (d2 == 0 && onSegment2(p, q, b, axis)) return true;
  if (d3 == 0 && onSegment2(a, b, p, axis)) return true;
  if (d4 == 0 && onSegment2(a, b, q, axis)) return true;
  return false;
}

// Closed segments in 3D. When the four points are coplanar, some axis
// projection is injective on their plane (or line), and a projection never
// separates points that meet; so they meet iff they meet in all three.
bool segmentsIntersect3(const double* p, const double* q, const double* a, const double* b) {
  if (orient3d(p, q, a, b) != 0) return false;
  for (int k = 0; k < 3; ++k)
    if (!segmentsIntersect2(p, q, a, b, k)) return false;
  return true;
}

// An axis whose projection keeps the non-collinear triangle abc
// non-degenerate (hence is injective on its plane), with abc's orientation
// there in *o; -1 if none (collinear).
int projectionAxis(const double* a, const double* b, const double* c, int* o = nullptr) {
  // Try the dominant component of the float normal first: it almost always
  // works, and the exact predicate confirms it.
  const double n0 = (b[1] - a[1]) * (c[2] - a[2]) - (b[2] - a[2]) * (c[1] - a[1]);
  const double n1 = (b[2] - a[2]) * (c[0] - a[0]) - (b[0] - a[0]) * (c[2] - a[2]);
  const double n2 = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
  const double m[3] = {std::fabs(n0), std::fabs(n1), std::fabs(n2)};
  const int first = m[0] >= m[1] ? (m[0] >= m[2] ? 0 : 2) : (m[1] >= m[2] ? 1 : 2);
  for (int i = 0; i < 3; ++i) {
    const int k = (first + i) % 3;
    const int s = orient2dProjected(a, b, c, k);
    if (s != 0) {
      if (o) *o = s;
      return k;
    }
  }
  return -1;
}

// An axis k along which all six corners of two faces have the same
// coordinate: both lie in the plane x_k = const (their boxes are flat there),
// so they are coplanar and dropping k is injective on their plane; -1 if
// none. Coordinate comparisons only: axis-aligned CAD faces skip the exact
// orient3d zeros.
int commonAxisPlane(const double* xyz, const uint32_t* s, const uint32_t* t) {
  for (int k = 0; k < 3; ++k) {
    const double x = xyz[3 * size_t(s[0]) + k];
    if (xyz[3 * size_t(s[1]) + k] == x && xyz[3 * size_t(s[2]) + k] == x &&
        xyz[3 * size_t(t[0]) + k] == x && xyz[3 * size_t(t[1]) + k] == x &&
        xyz[3 * size_t(t[2]) + k] == x)
      return k;
  }
  return -1;
}

}  // namespace

bool isCollinear(const double* a, const double* b, const double* c) {
  return projectionAxis(a, b, c) < 0;
}

namespace {

// Closed segment pq against the closed triangle abc, which is not collinear,
// given s1 = orient3d(a, b, c, p) and s2 = orient3d(a, b, c, q).
bool segmentCrossesTriangle(const double* p, const double* q, int s1, int s2, const double* a,
                            const double* b, const double* c) {
  if (s1 == s2 && s1 != 0) return false;
  if (s1 == 0 && s2 == 0) {
    int o = 0;
    const int axis = projectionAxis(a, b, c, &o);
    auto inside = [&](const double* r) {
      const int x = orient2dProjected(a, b, r, axis), y = orient2dProjected(b, c, r, axis),
                z = orient2dProjected(c, a, r, axis);
      return (x == 0 || x == o) && (y == 0 || y == o) && (z == 0 || z == o);
    };
    return inside(p) || inside(q) || segmentsIntersect2(p, q, a, b, axis) ||
           segmentsIntersect2(p, q, b, c, axis) || segmentsIntersect2(p, q, c, a, axis);
  }
  // pq crosses (or touches) the plane in exactly one point; it lies in the
  // closed triangle iff the line pq does not pass strictly outside an edge.
  const int x = orient3d(p, q, a, b), y = orient3d(p, q, b, c), z = orient3d(p, q, c, a);
  const bool pos = x > 0 || y > 0 || z > 0, neg = x < 0 || y < 0 || z < 0;
  return !(pos && neg);
}

// Closed triangles in one plane, abc not collinear with orientation o in the
// projection dropping `axis` (injective on the plane). When def is not
// collinear either, they are disjoint iff an edge of one has the three
// corners of the other strictly on its outer side: the edges of the
// Minkowski difference abc - def are parallel to edges of the two, and the
// origin lies outside it iff strictly outside one of its edges. Most pairs
// are separated by the first edge tried, so this costs a few orient2d where
// the edge-crossing test below always costs 44. A collinear def is the union
// of its edges: they meet iff an edge of def crosses an edge of abc or a
// corner of def lies in abc.
bool coplanarTrianglesIntersect(const double* a, const double* b, const double* c, const double* d,
                                const double* e, const double* f, int axis, int o) {
  const double* s[3] = {a, b, c};
  const double* t[3] = {d, e, f};
  const int ot = orient2dProjected(d, e, f, axis);
  if (ot != 0) {
    auto separates = [axis](const double* const* u, int ou, const double* const* w) {
      for (int i = 0; i < 3; ++i) {
        const double* p = u[i];
        const double* q = u[(i + 1) % 3];
        if (orient2dProjected(p, q, w[0], axis) == -ou &&
            orient2dProjected(p, q, w[1], axis) == -ou &&
            orient2dProjected(p, q, w[2], axis) == -ou)
          return true;
      }
      return false;
    };
    return !separates(s, o, t) && !separates(t, ot, s);
  }
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (segmentsIntersect2(s[i], s[(i + 1) % 3], t[j], t[(j + 1) % 3], axis)) return true;
  const int x = orient2dProjected(a, b, d, axis), y = orient2dProjected(b, c, d, axis),
            z = orient2dProjected(c, a, d, axis);
  return (x == 0 || x == o) && (y == 0 || y == o) && (z == 0 || z == o);
}

// Closed triangles abc and def sharing the corner a == d (by index), both
// not collinear, in one plane, with orientations os and ot in the projection
// dropping `axis`. They meet beyond a iff their cones at a share a ray (near
// a each triangle is its cone; two points in both give the segment from a),
// iff a boundary ray of one cone lies in the other (the common cone's
// boundary rays are boundary rays of one of them).
bool coplanarCornerTrianglesIntersect(const double* a, const double* b, const double* c,
                                      const double* e, const double* f, int axis, int os, int ot) {
  auto inCone = [axis, a](const double* p, const double* q, int o, const double* x) {
    const int l = orient2dProjected(a, p, x, axis);
    if (l != 0 && l != o) return false;
    const int r = orient2dProjected(a, x, q, axis);
    return r == 0 || r == o;
  };
  return inCone(b, c, os, e) || inCone(b, c, os, f) || inCone(e, f, ot, b) || inCone(e, f, ot, c);
}

// The general test of trianglesIntersect; planeAxis >= 0 when the two are
// known to lie in the plane x_planeAxis = const.
bool trianglesMeet(const double* a, const double* b, const double* c, const double* d,
                   const double* e, const double* f, int planeAxis) {
  int sd = 0, se = 0, sf = 0;
  if (planeAxis < 0) {
    sd = orient3d(a, b, c, d), se = orient3d(a, b, c, e), sf = orient3d(a, b, c, f);
    if (sd != 0 && sd == se && se == sf) return false;
  }
  if (sd == 0 && se == 0 && sf == 0) {
    // Coplanar (or abc collinear): the signs against def's plane would all
    // be 0 too, unless abc is collinear.
    int o = 0;
    const int axis = planeAxis >= 0 ? (o = orient2dProjected(a, b, c, planeAxis), o != 0 ? planeAxis : -1)
                                    : projectionAxis(a, b, c, &o);
    if (axis >= 0) return coplanarTrianglesIntersect(a, b, c, d, e, f, axis, o);
    // abc collinear: the general tests below.
  } else {
    const int sa = orient3d(d, e, f, a), sb = orient3d(d, e, f, b), sc = orient3d(d, e, f, c);
    if (sa != 0 && sa == sb && sb == sc) return false;
    // abc is not collinear; def is collinear iff sa = sb = sc = 0 (otherwise
    // abc would lie in def's plane, and d, e, f in abc's).
    const bool defFlat = sa == 0 && sb == 0 && sc == 0;
    if (segmentCrossesTriangle(d, e, sd, se, a, b, c) ||
        segmentCrossesTriangle(e, f, se, sf, a, b, c) ||
        segmentCrossesTriangle(f, d, sf, sd, a, b, c))
      return true;
    if (!defFlat)
      return segmentCrossesTriangle(a, b, sa, sb, d, e, f) ||
             segmentCrossesTriangle(b, c, sb, sc, d, e, f) ||
             segmentCrossesTriangle(c, a, sc, sa, d, e, f);
  }
  return segmentTriangleIntersect(d, e, a, b, c) || segmentTriangleIntersect(e, f, a, b, c) ||
         segmentTriangleIntersect(f, d, a, b, c) || segmentTriangleIntersect(a, b, d, e, f) ||
         segmentTriangleIntersect(b, c, d, e, f) || segmentTriangleIntersect(c, a, d, e, f);
}

}  // namespace

bool segmentTriangleIntersect(const double* p, const double* q, const double* a, const double* b,
                              const double* c) {
  if (projectionAxis(a, b, c) < 0)  // the triangle is the union of its edges
    return segmentsIntersect3(p, q, a, b) || segmentsIntersect3(p, q, b, c) ||
           segmentsIntersect3(p, q, c, a);
  return segmentCrossesTriangle(p, q, orient3d(a, b, c, p), orient3d(a, b, c, q), a, b, c);
}

bool trianglesIntersect(const double* a, const double* b, const double* c, const double* d,
                        const double* e, const double* f) {
  return trianglesMeet(a, b, c, d, e, f, -1);
}

bool facesIntersect(const double* xyz, const uint32_t* s, const uint32_t* t) {
  CRUSTFILL_DEBUG_ASSERT(s[0] != s[1] && s[1] != s[2] && s[0] != s[2]);
  CRUSTFILL_DEBUG_ASSERT(t[0] != t[1] && t[1] != t[2] && t[0] != t[2]);
  int shared = 0, si[3], ti[3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (s[i] == t[j]) {
        si[shared] = i;
        ti[shared] = j;
        ++shared;
      }
  if (shared == 3) return true;
  auto P = [&](uint32_t v) { return xyz + 3 * size_t(v); };
  const int plane = commonAxisPlane(xyz, s, t);
  if (shared == 0)
    return trianglesMeet(P(s[0]), P(s[1]), P(s[2]), P(t[0]), P(t[1]), P(t[2]), plane);
  if (shared == 2) {
    // Planes through a common edge meet only in its line, which each face
    // meets only in the edge; so they overlap iff coplanar and on one side.
    // In a projection injective on the plane, abd is collinear iff its
    // projection is.
    const double* a = P(s[si[0]]);
    const double* b = P(s[si[1]]);
    const double* c = P(s[3 - si[0] - si[1]]);
    const double* d = P(t[3 - ti[0] - ti[1]]);
    int oc = 0, axis = plane;
    if (axis < 0) {
      if (orient3d(a, b, c, d) != 0) return false;
      axis = projectionAxis(a, b, c, &oc);
      if (axis < 0) return false;
    } else {
      oc = orient2dProjected(a, b, c, axis);
    }
    const int od = orient2dProjected(a, b, d, axis);
    return oc != 0 && od != 0 && oc == od;
  }
  // One shared vertex v: the common set is convex and contains v; it has
  // another point iff the edge of one face opposite v meets the other face
  // (walk from v through the common set: it leaves a face on that edge).
  // An edge strictly on one side of the other face's plane meets it nowhere
  // (and a collinear face puts no point strictly on a side): those signs
  // are computed once and reused. Coplanar faces go to the cone test.
  const int i = si[0], j = ti[0];
  const double* s0 = P(s[i]);
  const double* s1 = P(s[(i + 1) % 3]);
  const double* s2 = P(s[(i + 2) % 3]);
  const double* t1 = P(t[(j + 1) % 3]);
  const double* t2 = P(t[(j + 2) % 3]);
  int o1 = 0, o2 = 0;
  if (plane < 0) {
    o1 = orient3d(s0, s1, s2, t1), o2 = orient3d(s0, s1, s2, t2);
    if (o1 == o2 && o1 != 0) return false;
  }
  if (o1 == 0 && o2 == 0) {
    // t in s's plane, or s collinear (then false either way, as below).
    int os = 0, axis = plane;
    if (axis < 0) {
      axis = projectionAxis(s0, s1, s2, &os);
      if (axis < 0) return false;
    } else {
      os = orient2dProjected(s0, s1, s2, axis);
      if (os == 0) return false;
    }
    const int ot = orient2dProjected(s0, t1, t2, axis);
    if (ot == 0) return false;
    return coplanarCornerTrianglesIntersect(s0, s1, s2, t1, t2, axis, os, ot);
  }
  const int p1 = orient3d(s0, t1, t2, s1), p2 = orient3d(s0, t1, t2, s2);
  if (p1 == p2 && p1 != 0) return false;
  // s is not collinear (o1 or o2 is not 0). p1 = p2 = 0 puts s in t's plane,
  // which for a non-collinear t would make o1 = o2 = 0: so t is collinear.
  if (p1 == 0 && p2 == 0) return false;
  return segmentCrossesTriangle(t1, t2, o1, o2, s0, s1, s2) ||
         segmentCrossesTriangle(s1, s2, p1, p2, s0, t1, t2);
}

Box3 faceBox(const double* xyz, const uint32_t* f) {
  Box3 b;
  for (int k = 0; k < 3; ++k) {
    const double x = xyz[3 * size_t(f[0]) + k], y = xyz[3 * size_t(f[1]) + k],
                 z = xyz[3 * size_t(f[2]) + k];
    b.lo[k] = std::min(x, std::min(y, z));
    b.hi[k] = std::max(x, std::max(y, z));
  }
  return b;
}

// --- FaceGrid ---------------------------------------------------------------



size_t FaceGrid::numCells(const CellRange& r) const {
  double n = 1;
  for (int k = 0; k < 3; ++k) n *= double(r.hi[k] - r.lo[k] + 1);
  return n > 1e18 ? size_t(-1) : size_t(n);
}

namespace {

// The bucket of grid cell (x, y, z) in a table of mask + 1 buckets (both grids).
uint32_t hashCell(int64_t x, int64_t y, int64_t z, uint32_t mask) {
  const uint64_t h =
      uint64_t(x) * 73856093ull ^ uint64_t(y) * 19349663ull ^ uint64_t(z) * 83492791ull;
  return uint32_t((h ^ (h >> 29)) & mask);
}

// Cell coordinate of x along one axis, clamped to 2^40 cells each way.
int64_t cellCoordinate(double x, double origin, double cell) {
  constexpr double kLimit = 1099511627776.0;
  return int64_t(std::max(-kLimit, std::min(kLimit, std::floor((x - origin) / cell))));
}

}  // namespace

uint32_t FaceGrid::bucketOf(int64_t x, int64_t y, int64_t z) const {
  return hashCell(x, y, z, mask_);
}

FaceGrid::CellRange FaceGrid::cellsOf(const Box3& b) const {
  CellRange r;
  for (int k = 0; k < 3; ++k) {
    r.lo[k] = cellCoordinate(b.lo[k], origin_[k], cell_);
    r.hi[k] = cellCoordinate(b.hi[k], origin_[k], cell_);
  }
  return r;
}

bool FaceGrid::markVisited(uint32_t id) {
  if (stamp_[id] == query_) return false;
  stamp_[id] = query_;
  return true;
}

void FaceGrid::build(const double* xyz, const uint32_t* tri, size_t numFaces, double cellSize,
                     size_t minBuckets) {
  // Boxes are recomputed in each pass rather than stored: for large meshes
  // the memory traffic costs more than the arithmetic.
  auto usable = [&](size_t f) {
    const uint32_t* t = tri + 3 * f;
    return t[0] != t[1] && t[1] != t[2] && t[0] != t[2];  // else never a candidate
  };
  double extent = 0;
  size_t numUsable = 0;
  for (int k = 0; k < 3; ++k) origin_[k] = 0;
  for (size_t f = 0; f < numFaces; ++f) {
    if (!usable(f)) continue;
    const Box3 b = faceBox(xyz, tri + 3 * f);
    extent += std::max(b.hi[0] - b.lo[0], std::max(b.hi[1] - b.lo[1], b.hi[2] - b.lo[2]));
    for (int k = 0; k < 3; ++k)
      origin_[k] = numUsable == 0 ? b.lo[k] : std::min(origin_[k], b.lo[k]);
    ++numUsable;
  }
  // About two cells per face box and axis keeps the lists short while a
  // face is listed in few cells.
  cell_ = cellSize > 0 ? cellSize : (numUsable ? 2.0 * extent / double(numUsable) : 1.0);
  if (!(cell_ > 0) || !std::isfinite(cell_)) cell_ = 1.0;
  size_t buckets = 1024;
  while (buckets < std::max(numUsable, minBuckets) && buckets < (size_t(1) << 31)) buckets *= 2;
  mask_ = uint32_t(buckets - 1);
  offset_.assign(buckets + 1, 0);
  overflowHead_.clear();
  overflowNodes_.clear();
  big_.clear();
  stamp_.assign(numFaces, 0);
  query_ = 0;
  auto forCells = [&](size_t f, auto&& fn) {
    const CellRange r = cellsOf(faceBox(xyz, tri + 3 * f));
    if (numCells(r) > kMaxCellsPerFace) return false;
    for (int64_t z = r.lo[2]; z <= r.hi[2]; ++z)
      for (int64_t y = r.lo[1]; y <= r.hi[1]; ++y)
        for (int64_t x = r.lo[0]; x <= r.hi[0]; ++x) fn(bucketOf(x, y, z));
    return true;
  };
  for (size_t f = 0; f < numFaces; ++f)
    if (usable(f) && !forCells(f, [&](uint32_t bkt) { ++offset_[bkt + 1]; }))
      big_.push_back(uint32_t(f));
  for (size_t b = 0; b < buckets; ++b) offset_[b + 1] += offset_[b];
  items_.resize(offset_[buckets]);
  std::vector<uint32_t> fill(offset_.begin(), offset_.end() - 1);
  for (size_t f = 0; f < numFaces; ++f)
    if (usable(f)) forCells(f, [&](uint32_t bkt) { items_[fill[bkt]++] = uint32_t(f); });
}

void FaceGrid::insert(const double* xyz, const uint32_t* tri, uint32_t id) {
  if (stamp_.size() <= id) stamp_.resize(size_t(id) + 1, 0);
  const CellRange r = cellsOf(faceBox(xyz, tri + 3 * size_t(id)));
  if (numCells(r) > kMaxCellsPerFace) {
    big_.push_back(id);
    return;
  }
  if (overflowHead_.empty()) overflowHead_.assign(size_t(mask_) + 1, kEnd);
  for (int64_t z = r.lo[2]; z <= r.hi[2]; ++z)
    for (int64_t y = r.lo[1]; y <= r.hi[1]; ++y)
      for (int64_t x = r.lo[0]; x <= r.hi[0]; ++x) {
        const uint32_t bkt = bucketOf(x, y, z);
        overflowNodes_.push_back({id, overflowHead_[bkt]});
        overflowHead_[bkt] = uint32_t(overflowNodes_.size() - 1);
      }
}

void FaceGrid::removeLast(const double* xyz, const uint32_t* tri, uint32_t id) {
  const CellRange r = cellsOf(faceBox(xyz, tri + 3 * size_t(id)));
  if (numCells(r) > kMaxCellsPerFace) {
    CRUSTFILL_DEBUG_ASSERT(!big_.empty() && big_.back() == id);
    big_.pop_back();
    return;
  }
  // Its nodes are the newest ones, pushed in cell order: pop them in reverse.
  for (int64_t z = r.hi[2]; z >= r.lo[2]; --z)
    for (int64_t y = r.hi[1]; y >= r.lo[1]; --y)
      for (int64_t x = r.hi[0]; x >= r.lo[0]; --x) {
        const uint32_t bkt = bucketOf(x, y, z);
        CRUSTFILL_DEBUG_ASSERT(!overflowNodes_.empty() &&
                               overflowHead_[bkt] == overflowNodes_.size() - 1 &&
                               overflowNodes_.back().id == id);
        overflowHead_[bkt] = overflowNodes_.back().next;
        overflowNodes_.pop_back();
      }
}

// --- CornerGrid -------------------------------------------------------------

int64_t CornerGrid::cellOf(double x, int k) const {
  return cellCoordinate(x, origin_[k], cell_);
}

uint32_t CornerGrid::bucketOfCell(int64_t x, int64_t y, int64_t z) const {
  return hashCell(x, y, z, mask_);
}

void CornerGrid::build(const double* xyz, const uint32_t* tri, const uint32_t* faces,
                       size_t numFaces, double cellSize) {
  cell_ = cellSize > 0 && std::isfinite(cellSize) ? cellSize : 1.0;
  for (int k = 0; k < 3; ++k) origin_[k] = numFaces ? xyz[3 * size_t(tri[3 * size_t(faces[0])]) + k] : 0;
  size_t buckets = 1024;
  while (2 * buckets < numFaces && buckets < (size_t(1) << 31)) buckets *= 2;
  mask_ = uint32_t(buckets - 1);
  offset_.assign(buckets + 1, 0);
  std::vector<uint32_t> bucket(numFaces);
  for (size_t i = 0; i < numFaces; ++i) {
    const double* p = xyz + 3 * size_t(tri[3 * size_t(faces[i])]);
    bucket[i] = bucketOfCell(cellOf(p[0], 0), cellOf(p[1], 1), cellOf(p[2], 2));
    ++offset_[bucket[i] + 1];
  }
  for (size_t b = 0; b < buckets; ++b) offset_[b + 1] += offset_[b];
  items_.resize(numFaces);
  std::vector<uint32_t> fill(offset_.begin(), offset_.end() - 1);
  for (size_t i = 0; i < numFaces; ++i) items_[fill[bucket[i]]++] = faces[i];
}

// --- public -------------------------------------------------------------------

size_t countSelfIntersections(const double* xyz, size_t numVertices, const uint32_t* tri,
                              size_t numTriangles, std::vector<uint32_t>* pairs) {
  if (pairs) pairs->clear();
  if (!xyz || !tri || numTriangles == 0) return 0;
  // Faces that cannot be tested (bad index, repeated index, non-finite
  // vertex) are left out; inspection reports them.
  std::vector<uint8_t> usable(numTriangles, 1);
  for (size_t f = 0; f < numTriangles; ++f) {
    const uint32_t* t = tri + 3 * f;
    bool ok = t[0] < numVertices && t[1] < numVertices && t[2] < numVertices && t[0] != t[1] &&
              t[1] != t[2] && t[0] != t[2];
    for (int i = 0; ok && i < 3; ++i)
      for (int k = 0; k < 3; ++k) ok = ok && std::isfinite(xyz[3 * size_t(t[i]) + k]);
    usable[f] = ok;
  }
  std::vector<uint32_t> kept;
  std::vector<uint32_t> keptId;
  for (size_t f = 0; f < numTriangles; ++f)
    if (usable[f]) {
      kept.insert(kept.end(), tri + 3 * f, tri + 3 * f + 3);
      keptId.push_back(uint32_t(f));
    }
  FaceGrid grid;
  grid.build(xyz, kept.data(), keptId.size());
  size_t count = 0;
  for (uint32_t i = 0; i < keptId.size(); ++i) {
    const Box3 bi = faceBox(xyz, &kept[3 * size_t(i)]);
    grid.query(bi, [&](uint32_t j) {
      if (j <= i) return;
      if (!boxesOverlap(bi, faceBox(xyz, &kept[3 * size_t(j)]))) return;
      if (!facesIntersect(xyz, &kept[3 * size_t(i)], &kept[3 * size_t(j)])) return;
      ++count;
      if (pairs) {
        pairs->push_back(keptId[i]);
        pairs->push_back(keptId[j]);
      }
    });
  }
  return count;
}

}  // namespace crustfill
