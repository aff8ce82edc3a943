// PatchMesh: the output mesh of fillHoles with the queries the hole stages
// need to keep it manifold and free of intersections (see hole_fill.h).
#include <cmath>

#include "debug_assert.h"
#include "hole_fill.h"

namespace crustfill {
namespace {
uint64_t edgeKey(uint32_t a, uint32_t b) {
  return a < b ? (uint64_t(a) << 32 | b) : (uint64_t(b) << 32 | a);
}
}  // namespace

double angleBetween(const double* a, const double* b) {
  const double cx = a[1] * b[2] - a[2] * b[1], cy = a[2] * b[0] - a[0] * b[2],
               cz = a[0] * b[1] - a[1] * b[0];
  return std::atan2(std::sqrt(cx * cx + cy * cy + cz * cz),
                    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]);
}

double angleAt(const double* a, const double* b, const double* c) {
  const double u[3] = {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
  const double v[3] = {c[0] - b[0], c[1] - b[1], c[2] - b[2]};
  return angleBetween(u, v);
}

double crossAt(const double* a, const double* b, const double* c, double* n) {
  const double e[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double f[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  n[0] = e[1] * f[2] - e[2] * f[1];
  n[1] = e[2] * f[0] - e[0] * f[2];
  n[2] = e[0] * f[1] - e[1] * f[0];
  return std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
}

double distance(const double* a, const double* b) {
  const double x = a[0] - b[0], y = a[1] - b[1], z = a[2] - b[2];
  return std::sqrt(x * x + y * y + z * z);
}

PatchMesh::PatchMesh(std::vector<double>& xyz, std::vector<uint32_t>& tri, const Halfedges& inputHe,
                     const std::vector<uint32_t>& faceId)
    : xyz_(xyz), tri_(tri), he_(inputHe), faceId_(faceId) {
  numInputFaces_ = tri_.size() / 3;
  grid_.build(xyz_.data(), tri_.data(), numInputFaces_);
}

bool PatchMesh::edgeExists(uint32_t a, uint32_t b) const {
  if (a < he_.numVertices && b < he_.numVertices) {
    for (uint32_t i = he_.outOffset[a]; i < he_.outOffset[a + 1]; ++i)
      if (he_.target(he_.outgoing[i]) == b) return true;
    for (uint32_t i = he_.outOffset[b]; i < he_.outOffset[b + 1]; ++i)
      if (he_.target(he_.outgoing[i]) == a) return true;
  }
  return patchEdgeCount(a, b) > 0;
}

uint32_t PatchMesh::patchEdgeCount(uint32_t a, uint32_t b) const {
  auto it = patchEdges_.find(edgeKey(a, b));
  return it == patchEdges_.end() ? 0 : it->second;
}

bool PatchMesh::faceIsFree(uint32_t a, uint32_t b, uint32_t c, size_t ignoreFrom) {
  const uint32_t f[3] = {a, b, c};
  const double* xyz = xyz_.data();
  const Box3 box = faceBox(xyz, f);
  bool free = true;
  const bool coarse = grid_.cellsSpanned(box) > kMaxFineCells;
  if (coarse && !coarseBuilt_) {
    // Same content as the fine level: input faces in CSR, patches inserted.
    coarse_.build(xyz, tri_.data(), numInputFaces_, kCoarseFactor * grid_.cellSize());
    for (size_t g = numInputFaces_; g < numFaces(); ++g)
      coarse_.insert(xyz, tri_.data(), uint32_t(g));
    coarseBuilt_ = true;
  }
  FaceGrid& grid = coarse ? coarse_ : grid_;
  grid.query(box, [&](uint32_t g) {
    if (!free || g >= ignoreFrom) return;
    const uint32_t* t = tri_.data() + 3 * size_t(g);
    if (!boxesOverlap(box, faceBox(xyz, t))) return;
    if (facesIntersect(xyz, f, t)) free = false;
  });
  return free;
}

void PatchMesh::triangleNormal(uint32_t a, uint32_t b, uint32_t c, double* n) const {
  const double l = crossAt(point(a), point(b), point(c), n);
  for (int k = 0; k < 3; ++k) n[k] = l > 0 ? n[k] / l : 0.0;
}

void PatchMesh::faceNormal(size_t f, double* n) const {
  const uint32_t* t = face(f);
  triangleNormal(t[0], t[1], t[2], n);
}

uint32_t PatchMesh::addFace(uint32_t a, uint32_t b, uint32_t c) {
  const uint32_t id = uint32_t(numFaces());
  tri_.insert(tri_.end(), {a, b, c});
  ++patchEdges_[edgeKey(a, b)];
  ++patchEdges_[edgeKey(b, c)];
  ++patchEdges_[edgeKey(c, a)];
  grid_.insert(xyz_.data(), tri_.data(), id);
  if (coarseBuilt_) coarse_.insert(xyz_.data(), tri_.data(), id);
  return id;
}

uint32_t PatchMesh::addVertex(const double* p) {
  const uint32_t id = uint32_t(numVertices());
  xyz_.insert(xyz_.end(), p, p + 3);
  return id;
}

void PatchMesh::setVertex(uint32_t v, const double* p) {
  for (int k = 0; k < 3; ++k) xyz_[3 * size_t(v) + k] = p[k];
}

void PatchMesh::truncate(size_t numFacesKept, size_t numVerticesKept) {
  CRUSTFILL_DEBUG_ASSERT(numFacesKept >= he_.numFaces);
  while (numFaces() > numFacesKept) {
    const uint32_t id = uint32_t(numFaces() - 1);
    grid_.removeLast(xyz_.data(), tri_.data(), id);
    if (coarseBuilt_) coarse_.removeLast(xyz_.data(), tri_.data(), id);
    const uint32_t* t = face(id);
    for (int i = 0; i < 3; ++i) {
      auto it = patchEdges_.find(edgeKey(t[i], t[(i + 1) % 3]));
      CRUSTFILL_DEBUG_ASSERT(it != patchEdges_.end());
      if (--it->second == 0) patchEdges_.erase(it);
    }
    tri_.resize(tri_.size() - 3);
  }
  if (numVertices() > numVerticesKept) xyz_.resize(3 * numVerticesKept);
}

}  // namespace crustfill
