// Ear cutting of a hole in 3D.
//
// Source: M. Varnuska, I. Kolingerova, "Simple holes triangulation in surface
// reconstruction", section 3.2 and Fig. 3.3 (ear evaluation by smallest angle,
// smallest edge-length sum or smallest product of the normal angles to the two
// neighbouring triangles; cut the best correct ear, re-evaluate its two
// neighbours, stop when closed or when no ear is correct).
//
// Ear at v_i of the open polygon ... v(i-1) v(i) v(i+1) ... (filled side on
// the left of each edge) is the face (v(i+1), v(i), v(i-1)):
//
//      v(i-1) ------ v(i+1)      new edge v(i-1) v(i+1); the polygon loses
//          \  ear   /            v(i), and the ears at v(i-1) and v(i+1)
//           \      /             are re-evaluated
//            v(i)
//
// An ear is correct when (1) its three vertices are distinct and not
// collinear (exact), (2) its normal makes at most `angleLimit` with the
// normals of its neighbours across the polygon edges, (3) its new edge does
// not exist yet (it would become non-manifold), (4) with a notch limit, its
// angle at v(i) is at most that, (5) it intersects no face of the mesh or of
// the patch beyond the shared vertices and edges (exact, faces found with the
// grid). Adding faces only makes (3) and (5) stricter and (2) changes only
// for the two neighbours, so an incorrect ear stays incorrect until its
// neighbour is cut: a priority queue with lazy deletion gives O(n log n)
// evaluations plus the intersection tests. With four vertices left, an ear is
// cut only if the last triangle after it is correct too.
//
// Not supported: polygons that need a new vertex to be closed (the ear rule
// never adds vertices), and polygons with a zero-length edge (every ear on it
// is degenerate, so it is filled only partially).
#include <cmath>
#include <queue>

#include "hole_fill.h"

namespace crustfill {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Ear {
  double key[3];
  uint32_t node, version;
};

struct WorseEar {
  bool operator()(const Ear& x, const Ear& y) const {
    for (int i = 0; i < 3; ++i)
      if (x.key[i] != y.key[i]) return x.key[i] > y.key[i];
    return x.node > y.node;
  }
};

class EarCutter {
 public:
  EarCutter(PatchMesh& mesh, const HolePolygon& polygon, const EarCutParams& params)
      : m_(mesh), params_(params) {
    const size_t n = polygon.verts.size();
    vert_ = polygon.verts;
    across_ = polygon.across;
    next_.resize(n);
    prev_.resize(n);
    for (size_t i = 0; i < n; ++i) {
      next_[i] = uint32_t((i + 1) % n);
      prev_[i] = uint32_t((i + n - 1) % n);
    }
    version_.assign(n, 0);
    alive_.assign(n, 1);
    count_ = n;
    acrossN_.resize(3 * n);
    for (size_t i = 0; i < n; ++i) m_.faceNormal(across_[i], &acrossN_[3 * i]);
    cosLimit_ = std::cos(params_.angleLimit);
  }

  bool run() {
    if (count_ < 3) return false;
    for (uint32_t k = 0; k < count_; ++k) push(k);
    uint32_t some = 0;
    while (count_ > 3 && !heap_.empty()) {
      const Ear top = heap_.top();
      heap_.pop();
      const uint32_t k = top.node;
      if (!alive_[k] || top.version != version_[k] || !correct(k)) continue;
      const uint32_t p = prev_[k], q = next_[k];
      const size_t faces = m_.numFaces();
      cut(k);
      if (count_ == 3 && !correct(q)) {  // the last triangle would be wrong
        uncut(k, faces);
        continue;
      }
      ++version_[p];
      ++version_[q];
      push(p);
      push(q);
      some = q;
    }
    if (count_ == 3 && correct(some)) cut(some);
    return count_ == 2;
  }

 private:
  const double* P(uint32_t k) const { return m_.point(vert_[k]); }

  void push(uint32_t k) {
    Ear ear;
    ear.node = k;
    ear.version = version_[k];
    const uint32_t p = prev_[k], q = next_[k];
    // Neighbours does not use the angle at v(i): no atan2 for it.
    const double angle = params_.rule == EarRule::Neighbours ? 0 : angleAt(P(p), P(k), P(q));
    const double length = distance(P(p), P(k)) + distance(P(k), P(q)) + distance(P(q), P(p));
    switch (params_.rule) {
      case EarRule::Angle:
        ear.key[0] = angle, ear.key[1] = length, ear.key[2] = 0;
        break;
      case EarRule::Length:
        ear.key[0] = length, ear.key[1] = angle, ear.key[2] = 0;
        break;
      case EarRule::Neighbours: {
        double n[3];
        m_.triangleNormal(vert_[q], vert_[k], vert_[p], n);
        const double a1 = angleBetween(n, &acrossN_[3 * k]);  // face on edge v(i) v(i+1)
        const double a2 = angleBetween(n, &acrossN_[3 * p]);  // face on edge v(i-1) v(i)
        // The paper's product; its sum and the length break the ties of
        // flat holes, where every product is 0.
        ear.key[0] = a1 * a2, ear.key[1] = a1 + a2, ear.key[2] = length;
        break;
      }
    }
    heap_.push(ear);
  }

  // The angle between unit normals is at most the limit iff their dot
  // product is at least its cosine (no atan2 in the inner loop).
  bool normalWithinLimit(const double* n, uint32_t k) const {
    const double* nf = &acrossN_[3 * k];
    if (nf[0] == 0 && nf[1] == 0 && nf[2] == 0) return true;  // degenerate: no normal
    return n[0] * nf[0] + n[1] * nf[1] + n[2] * nf[2] >= cosLimit_;
  }

  bool correct(uint32_t k) const {
    const uint32_t p = prev_[k], q = next_[k];
    const uint32_t a = vert_[q], b = vert_[k], c = vert_[p];
    if (a == b || b == c || a == c) return false;
    if (isCollinear(m_.point(a), m_.point(b), m_.point(c))) return false;
    double n[3];
    m_.triangleNormal(a, b, c, n);
    if (!normalWithinLimit(n, k) || !normalWithinLimit(n, p)) return false;
    if (count_ == 3 && !normalWithinLimit(n, q)) return false;
    if (params_.notchLimit < kPi &&
        angleAt(m_.point(c), m_.point(b), m_.point(a)) > params_.notchLimit)
      return false;
    if (count_ > 3 && m_.edgeExists(a, c)) return false;
    return m_.faceIsFree(a, b, c);
  }

  void cut(uint32_t k) {
    const uint32_t p = prev_[k], q = next_[k];
    const uint32_t id = m_.addFace(vert_[q], vert_[k], vert_[p]);
    savedAcross_ = across_[p];
    for (int i = 0; i < 3; ++i) savedN_[i] = acrossN_[3 * p + i];
    next_[p] = q;
    prev_[q] = p;
    across_[p] = id;
    m_.faceNormal(id, &acrossN_[3 * p]);
    alive_[k] = 0;
    --count_;
  }

  void uncut(uint32_t k, size_t faces) {
    const uint32_t p = prev_[k], q = next_[k];
    m_.truncate(faces, m_.numVertices());
    next_[p] = k;
    prev_[q] = k;
    across_[p] = savedAcross_;
    for (int i = 0; i < 3; ++i) acrossN_[3 * p + i] = savedN_[i];
    alive_[k] = 1;
    ++count_;
  }

  PatchMesh& m_;
  const EarCutParams& params_;
  std::vector<uint32_t> vert_, across_, next_, prev_, version_;
  std::vector<uint8_t> alive_;
  std::vector<double> acrossN_;  // #n*3: unit normal of across_[i]
  double cosLimit_ = -0.5;
  size_t count_ = 0;
  uint32_t savedAcross_ = 0;
  double savedN_[3] = {0, 0, 0};
  std::priority_queue<Ear, std::vector<Ear>, WorseEar> heap_;
};

}  // namespace

bool earCut3d(PatchMesh& mesh, const HolePolygon& polygon, const EarCutParams& params) {
  EarCutter cutter(mesh, polygon, params);
  return cutter.run();
}

}  // namespace crustfill
