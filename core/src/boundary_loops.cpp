// Hole tracing: the boundary loops of a triangle mesh.
//
// Source: M. Varnuska, I. Kolingerova, "Simple holes triangulation in surface
// reconstruction", section 3.1 (the halfspace rule at a vertex with more
// than two empty edges).
//
// A loop follows border halfedges head to tail, so the mesh is on its left
// and the hole on its right (docs/data-structures.md, "Boundary loops"). At a
// vertex v reached by the border halfedge u -> v of face t, with several
// unused border halfedges leaving v, the plane through uv spanned by t's
// normal n_t splits space; the hole lies locally on the side of that plane
// opposite t's third vertex. Among the candidates v -> x with x strictly on
// the hole's side, the one making the smallest angle with v -> u is taken
// (the tightest turn into the hole); when none is on that side, the one with
// the largest angle. This keeps each traced hole as small as possible.
//
//        mesh (t)              u -> v is the current edge; x1 is on the
//     u --------> v            hole's side and turns most tightly: chosen.
//       hole     / \  x2
//              x1
//
// Not supported: border halfedges that do not chain head to tail (an
// inconsistently oriented mesh) give open chains (TracedLoop::closed false)
// instead of loops; degenerate faces with a repeated index must be left out
// of the halfedges by the caller.
#include <algorithm>
#include <cmath>

#include "crustfill/crustfill.h"
#include "hole_fill.h"
#include "predicates.h"

namespace crustfill {
namespace {

constexpr uint32_t kNone = 0xFFFFFFFFu;

// The next border halfedge after `cur` among `candidates` (paper 3.1).
uint32_t chooseNext(const double* xyz, const EdgeIndex& he, uint32_t cur,
                    const std::vector<uint32_t>& candidates) {
  if (candidates.size() == 1) return candidates[0];
  auto P = [&](uint32_t v) { return xyz + 3 * size_t(v); };
  const double* u = P(he.origin(cur));
  const double* v = P(he.target(cur));
  const double* w = P(he.tri[prevHalfedge(cur)]);
  double n[3];
  const double nl = crossAt(u, v, w, n);
  const double el = distance(u, v);
  // A point off the edge in the direction of n_t: the plane (u, v, p) is the
  // paper's separating plane; its sides are decided by the exact orient3d.
  int holeSide = 0;
  double p[3];
  if (nl > 0 && el > 0) {
    for (int k = 0; k < 3; ++k) p[k] = u[k] + n[k] * (el / nl);
    holeSide = -orient3d(u, v, p, w);
  }
  auto angleTo = [&](uint32_t c) { return angleAt(u, v, P(he.target(c))); };
  uint32_t best = kNone;
  double bestAngle = 0;
  if (holeSide != 0)
    for (uint32_t c : candidates) {
      if (orient3d(u, v, p, P(he.target(c))) != holeSide) continue;
      const double a = angleTo(c);
      if (best == kNone || a < bestAngle) best = c, bestAngle = a;
    }
  if (best != kNone) return best;
  for (uint32_t c : candidates) {
    const double a = angleTo(c);
    if (best == kNone || a > bestAngle) best = c, bestAngle = a;
  }
  return best;
}

}  // namespace

void traceBoundaryLoops(const double* xyz, const EdgeIndex& he, std::vector<TracedLoop>& loops) {
  loops.clear();
  // used[i]: border halfedge borderByOrigin[i] is in a loop.
  const std::vector<uint64_t>& byOrigin = he.borderByOrigin;
  std::vector<uint8_t> used(byOrigin.size(), 0);
  auto slotOf = [&](uint32_t e) {
    return size_t(std::lower_bound(byOrigin.begin(), byOrigin.end(),
                                   uint64_t(he.origin(e)) << 32 | e) -
                  byOrigin.begin());
  };
  std::vector<uint32_t> candidates;
  for (uint32_t e0 : he.border) {
    const size_t s0 = slotOf(e0);
    if (used[s0]) continue;
    TracedLoop loop;
    used[s0] = 1;
    loop.verts.push_back(he.origin(e0));
    loop.halfedges.push_back(e0);
    uint32_t cur = e0;
    for (;;) {
      const uint32_t v = he.target(cur);
      candidates.clear();
      // The border halfedges leaving v, ascending.
      for (size_t i = size_t(std::lower_bound(byOrigin.begin(), byOrigin.end(), uint64_t(v) << 32) -
                             byOrigin.begin());
           i < byOrigin.size() && uint32_t(byOrigin[i] >> 32) == v; ++i) {
        const uint32_t c = uint32_t(byOrigin[i]);
        if (!used[i] || c == e0) candidates.push_back(c);
      }
      if (candidates.empty()) {
        loop.closed = false;
        break;
      }
      const uint32_t next = chooseNext(xyz, he, cur, candidates);
      if (next == e0) break;
      used[slotOf(next)] = 1;
      loop.verts.push_back(v);
      loop.halfedges.push_back(next);
      cur = next;
    }
    loops.push_back(std::move(loop));
  }
}

}  // namespace crustfill
