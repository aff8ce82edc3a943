// PatchMesh: the output mesh of fillHoles with the queries the hole stages
// need to keep it manifold and free of intersections (see hole_fill.h).
//
// The cost is proportional to the work near the holes, not to the mesh: the
// setup (planHoles) is one pass over the vertices (their cells in a grid of
// the loop boxes) and one over the faces, which hands each loop the faces
// near it; the grids over all input faces are built only if a loop is too
// large for that grid or a patch leaves its loop's box.
// Every patch face of a loop (ears, minimum-weight faces, refinement
// centroids) lies in the loop's bounding box, the convex hull of its
// vertices; only fairing moves vertices out of it, and a query outside the
// gathered region gathers again for a larger one.
#include <algorithm>
#include <cmath>

#include "debug_assert.h"
#include "hole_fill.h"

namespace crustfill {
namespace {

uint64_t edgeKey(uint32_t a, uint32_t b) {
  return a < b ? (uint64_t(a) << 32 | b) : (uint64_t(b) << 32 | a);
}

double extentOf(const Box3& b) {
  return std::max(b.hi[0] - b.lo[0], std::max(b.hi[1] - b.lo[1], b.hi[2] - b.lo[2]));
}

bool contains(const Box3& outer, const Box3& inner) {
  for (int k = 0; k < 3; ++k)
    if (inner.lo[k] < outer.lo[k] || inner.hi[k] > outer.hi[k]) return false;
  return true;
}

// Up to this many faces near a loop are tested one by one; more get a grid.
constexpr size_t kLinearFaces = 96;

}  // namespace

// --- EdgeCounter --------------------------------------------------------------

size_t EdgeCounter::slotOf(uint64_t key) const {
  return size_t((key * 0x9E3779B97F4A7C15ull) >> shift_);
}

void EdgeCounter::reserve(size_t numEdges) {
  size_t cap = 64;
  int shift = 58;
  while (cap < 2 * numEdges) cap *= 2, --shift;
  if (cap <= keys_.size()) return;
  std::vector<uint64_t> oldKeys(cap, kEmpty);
  std::vector<uint32_t> oldCounts(cap, 0);
  oldKeys.swap(keys_);
  oldCounts.swap(counts_);
  shift_ = shift;
  for (size_t i = 0; i < oldKeys.size(); ++i) {
    if (oldKeys[i] == kEmpty) continue;
    size_t s = slotOf(oldKeys[i]);
    while (keys_[s] != kEmpty) s = (s + 1) & (keys_.size() - 1);
    keys_[s] = oldKeys[i];
    counts_[s] = oldCounts[i];
  }
}

uint32_t EdgeCounter::count(uint32_t a, uint32_t b) const {
  if (keys_.empty()) return 0;
  const uint64_t key = edgeKey(a, b);
  for (size_t s = slotOf(key);; s = (s + 1) & (keys_.size() - 1)) {
    if (keys_[s] == key) return counts_[s];
    if (keys_[s] == kEmpty) return 0;
  }
}

void EdgeCounter::add(uint32_t a, uint32_t b) {
  if (2 * (size_ + 1) > keys_.size()) reserve(2 * (size_ + 1));
  const uint64_t key = edgeKey(a, b);
  size_t s = slotOf(key);
  while (keys_[s] != kEmpty && keys_[s] != key) s = (s + 1) & (keys_.size() - 1);
  if (keys_[s] == kEmpty) {
    keys_[s] = key;
    counts_[s] = 0;
    ++size_;
  }
  ++counts_[s];
}

void EdgeCounter::remove(uint32_t a, uint32_t b) {
  const uint64_t key = edgeKey(a, b);
  const size_t mask = keys_.size() - 1;
  size_t s = slotOf(key);
  while (keys_[s] != key) {
    CRUSTFILL_DEBUG_ASSERT(keys_[s] != kEmpty);
    s = (s + 1) & mask;
  }
  if (--counts_[s] > 0) return;
  // Backward shift: move later entries of the probe run into the hole when
  // their home slot is not after it (cyclically).
  for (size_t hole = s, j = (s + 1) & mask;; j = (j + 1) & mask) {
    if (keys_[j] == kEmpty) {
      keys_[hole] = kEmpty;
      break;
    }
    const size_t home = slotOf(keys_[j]);
    if (((j - home) & mask) >= ((j - hole) & mask)) {
      keys_[hole] = keys_[j];
      counts_[hole] = counts_[j];
      hole = j;
    }
  }
  --size_;
}

// --- vector measures ----------------------------------------------------------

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

double distance(const double* a, const double* b) {
  const double x = a[0] - b[0], y = a[1] - b[1], z = a[2] - b[2];
  return std::sqrt(x * x + y * y + z * z);
}

// --- PatchMesh ------------------------------------------------------------------

PatchMesh::PatchMesh(std::vector<double>& xyz, std::vector<uint32_t>& tri, const EdgeIndex& inputEdges,
                     const std::vector<uint32_t>& faceId)
    : xyz_(xyz), tri_(tri), he_(inputEdges), faceId_(faceId) {
  numInputFaces_ = tri_.size() / 3;
  const double* p = xyz_.data();
  const size_t numFaces = he_.numFaces;
  // reach_: the 95th percentile of the extents of a sample of the faces, so
  // about one face in twenty is big and goes to a grid of its own.
  const size_t step = std::max<size_t>(1, numFaces / 1024);
  std::vector<double> sample;
  for (size_t f = 0; f < numFaces; f += step)
    sample.push_back(extentOf(faceBox(p, he_.tri + 3 * f)));
  double mean = 0;
  for (double e : sample) mean += e / double(sample.size());
  if (!sample.empty()) {
    const size_t q = sample.size() * 95 / 100;
    std::nth_element(sample.begin(), sample.begin() + q, sample.end());
    reach_ = sample[q];
  }
  patchGrid_.build(p, nullptr, 0, mean > 0 ? 2 * mean : 1.0);
}

void PatchMesh::buildInputGrids() {
  if (inputGridsBuilt_) return;
  inputGridsBuilt_ = true;
  const double* p = xyz_.data();
  const size_t numFaces = he_.numFaces;
  std::vector<uint32_t> small;
  small.reserve(numFaces);
  for (size_t f = 0; f < numFaces; ++f) {
    const uint32_t* t = he_.tri + 3 * f;
    // Three push_backs, not a range insert: under core-mt's -fexceptions the
    // out-of-line insert is a JS invoke_ trampoline per face (23k at 200k).
    if (extentOf(faceBox(p, t)) > reach_) {
      for (int i = 0; i < 3; ++i) bigTri_.push_back(t[i]);
    } else {
      small.push_back(uint32_t(f));
    }
  }
  bigGrid_.build(p, bigTri_.data(), bigTri_.size() / 3);
  // Cells of 2.5 reach_: a query grown by reach_ spans two or three cells
  // per axis (fewer cells to visit beat fewer faces per cell, measured).
  corners_.build(p, he_.tri, small.data(), small.size(), reach_ > 0 ? 2.5 * reach_ : 1.0);
}

namespace {

Box3 loopBox(const double* xyz, const std::vector<uint32_t>& verts) {
  Box3 box{{0, 0, 0}, {-1, -1, -1}};
  for (size_t i = 0; i < verts.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      const double x = xyz[3 * size_t(verts[i]) + k];
      box.lo[k] = i == 0 ? x : std::min(box.lo[k], x);
      box.hi[k] = i == 0 ? x : std::max(box.hi[k], x);
    }
  return box;
}

// A loop whose box spans more cells of the plan grid than this is left to
// the input grids.
constexpr size_t kMaxPlanCells = 1024;

}  // namespace

void PatchMesh::planHoles(const std::vector<const std::vector<uint32_t>*>& loops) {
  const double* p = xyz_.data();
  const size_t numLoops = loops.size();
  planned_.assign(numLoops, 0);
  planOffset_.assign(numLoops + 1, 0);
  planFace_.clear();
  if (numLoops == 0 || he_.numFaces == 0) return;
  std::vector<Box3> box(numLoops);
  Box3 all = loopBox(p, *loops[0]);
  for (size_t i = 0; i < numLoops; ++i) {
    box[i] = loopBox(p, *loops[i]);
    for (int k = 0; k < 3; ++k) {
      all.lo[k] = std::min(all.lo[k], box[i].lo[k]);
      all.hi[k] = std::max(all.hi[k], box[i].hi[k]);
    }
  }
  // A uniform grid over the loops' boxes (CSR of loop ids per cell). Cells
  // about as wide as the faces (reach_), so the cells of a loop box and their
  // neighbours cover little beyond it; coarser when that would take more
  // than max(8192, F) cells; at most 1024 per axis.
  double cell = reach_;
  if (!(cell > 0) || !std::isfinite(cell)) cell = std::max(extentOf(all), 1.0);
  const double maxCells = std::max(8192.0, double(he_.numFaces));
  int n[3];
  for (;;) {
    double total = 1;
    for (int k = 0; k < 3; ++k) {
      n[k] = int(std::min(1024.0, std::floor((all.hi[k] - all.lo[k]) / cell) + 1));
      total *= n[k];
    }
    if (total <= maxCells) break;
    cell *= 2;
  }
  const double inv = 1 / cell;
  // Clamped first, so the truncation is a floor (and monotone).
  auto cellRange = [&](const Box3& b, int* lo, int* hi) {
    for (int k = 0; k < 3; ++k) {
      const double top = double(n[k] - 1);
      lo[k] = int(std::min(top, std::max(0.0, (b.lo[k] - all.lo[k]) * inv)));
      hi[k] = int(std::min(top, std::max(0.0, (b.hi[k] - all.lo[k]) * inv)));
    }
  };
  auto cellId = [&](int x, int y, int z) { return (size_t(z) * n[1] + y) * n[0] + x; };
  const size_t numCells = size_t(n[0]) * n[1] * n[2];
  // nearLoops of cell c (CSR): the loops whose cell range, grown by one cell
  // per axis, holds c. Written over the grown ranges only (no pass over all
  // cells but the prefix sum).
  std::vector<int> range(6 * numLoops);
  // Counts go to nearOffset[c + 2], so that nearOffset[c + 1] is c's cursor
  // during the fill and ends as c + 1's start (as in buildEdgeIndex).
  std::vector<uint32_t> nearOffset(numCells + 2, 0), nearLoops;
  for (size_t i = 0; i < numLoops; ++i) {
    int* lo = &range[6 * i];
    int* hi = lo + 3;
    cellRange(box[i], lo, hi);
    const double cells = double(hi[0] - lo[0] + 1) * (hi[1] - lo[1] + 1) * (hi[2] - lo[2] + 1);
    if (cells > double(kMaxPlanCells)) continue;
    planned_[i] = 1;
    for (int k = 0; k < 3; ++k)
      lo[k] = std::max(0, lo[k] - 1), hi[k] = std::min(n[k] - 1, hi[k] + 1);
  }
  for (int pass = 0; pass < 2; ++pass) {
    for (size_t i = 0; i < numLoops; ++i) {
      if (!planned_[i]) continue;
      const int* lo = &range[6 * i];
      const int* hi = lo + 3;
      for (int z = lo[2]; z <= hi[2]; ++z)
        for (int y = lo[1]; y <= hi[1]; ++y)
          for (int x = lo[0]; x <= hi[0]; ++x) {
            const size_t c = cellId(x, y, z);
            if (pass == 0)
              ++nearOffset[c + 2];
            else
              nearLoops[nearOffset[c + 1]++] = uint32_t(i);
          }
    }
    if (pass == 0) {
      for (size_t c = 1; c <= numCells; ++c) nearOffset[c + 1] += nearOffset[c];
      nearLoops.resize(nearOffset[numCells + 1]);
    }
  }
  nearOffset.pop_back();
  // The cell of every input vertex, and whether a loop's grown range holds
  // it. A face's cell range is the range of its corners' cells (the cell map
  // is monotone). A face box overlapping a loop box shares a cell with the
  // loop's range; so when the face's corners lie within one cell (per axis)
  // of its first corner's cell c0, such a loop is in nearLoops of c0: a face
  // whose c0 has none is skipped without computing its box, and the others
  // test only those loops. Wider faces visit the cells of their range.
  // Each vertex's cell as 16-bit fields x | y << 16 | z << 32 (n <= 1024 per
  // axis), bit 63 set when nearLoops of the cell is not empty.
  constexpr uint64_t kNear = uint64_t(1) << 63;
  std::vector<uint64_t> vertexCell(he_.numVertices);
  for (size_t v = 0; v < he_.numVertices; ++v) {
    uint64_t key = 0;
    int x[3];
    for (int k = 0; k < 3; ++k) {
      const double t = (p[3 * v + k] - all.lo[k]) * inv;
      x[k] = int(std::min(double(n[k] - 1), std::max(0.0, t)));
      key |= uint64_t(x[k]) << (16 * k);
    }
    const size_t c = cellId(x[0], x[1], x[2]);
    vertexCell[v] = key | (nearOffset[c + 1] != nearOffset[c] ? kNear : 0);
  }
  auto field = [](uint64_t key, int k) { return int((key >> (16 * k)) & 0xFFFF); };
  // Every field of b - a in {-1, 0, 1}, all three at once: per field,
  // t = 0x8000 + b - a + 1 stays within its 16 bits (no borrow between
  // fields); it is 0x8000, 0x8001 or 0x8002 iff its bits 2..15 are 0x8000
  // and its bits 0 and 1 are not both set.
  auto within1 = [](uint64_t a, uint64_t b) {
    const uint64_t kTop = 0x0000800080008000ull, kOnes = 0x0000000100010001ull,
                   kHigh = 0x0000FFFCFFFCFFFCull;
    const uint64_t t = (b | kTop) - a + kOnes;
    return ((t & kHigh) == kTop) & ((t & (t >> 1) & kOnes) == 0);
  };
  // One pass over the faces: (loop, face) pairs in face order, then a
  // counting sort by loop (stable: faces stay in order within a loop).
  std::vector<uint64_t> pairs;
  std::vector<uint32_t> last(numLoops, ~0u);
  for (size_t f = 0; f < he_.numFaces; ++f) {
    const uint32_t* t = he_.tri + 3 * f;
    const uint64_t c0 = vertexCell[t[0]], c1 = vertexCell[t[1]], c2 = vertexCell[t[2]];
    const bool small = within1(c0, c1) & within1(c0, c2);
    if (small && !(c0 & kNear)) continue;
    const Box3 b = faceBox(p, t);
    if (small) {
      const size_t c = cellId(field(c0, 0), field(c0, 1), field(c0, 2));
      for (uint32_t j = nearOffset[c]; j < nearOffset[c + 1]; ++j) {
        const uint32_t i = nearLoops[j];
        if (boxesOverlap(b, box[i])) pairs.push_back(uint64_t(i) << 32 | f);
      }
      continue;
    }
    int lo[3], hi[3];
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(field(c0, k), std::min(field(c1, k), field(c2, k)));
      hi[k] = std::max(field(c0, k), std::max(field(c1, k), field(c2, k)));
    }
    for (int z = lo[2]; z <= hi[2]; ++z)
      for (int y = lo[1]; y <= hi[1]; ++y)
        for (int x = lo[0]; x <= hi[0]; ++x) {
          const size_t c = cellId(x, y, z);
          for (uint32_t j = nearOffset[c]; j < nearOffset[c + 1]; ++j) {
            const uint32_t i = nearLoops[j];
            if (last[i] == f) continue;
            last[i] = uint32_t(f);
            if (boxesOverlap(b, box[i])) pairs.push_back(uint64_t(i) << 32 | f);
          }
        }
  }
  // Pairs of one face are in nearLoops order, not by loop: the sort below
  // is by loop and stable, so each loop still gets its faces ascending.
  for (uint64_t q : pairs) ++planOffset_[(q >> 32) + 1];
  for (size_t i = 0; i < numLoops; ++i) planOffset_[i + 1] += planOffset_[i];
  planFace_.resize(pairs.size());
  std::vector<uint32_t> fill(planOffset_.begin(), planOffset_.end() - 1);
  for (uint64_t q : pairs) planFace_[fill[q >> 32]++] = uint32_t(q);
}

void PatchMesh::reserveFaces(size_t numPatchFaces) {
  patchEdges_.reserve(3 * numPatchFaces);
  if (numFaces() == numInputFaces_)
    patchGrid_.build(xyz_.data(), nullptr, 0, patchGrid_.cellSize(), numPatchFaces);
}

void PatchMesh::collect(const Box3& box, size_t patchEnd) {
  buildInputGrids();
  const double* p = xyz_.data();
  auto push = [&](const uint32_t* t, const Box3& b) {
    localTri_.insert(localTri_.end(), t, t + 3);
    localBox_.push_back(b);
  };
  Box3 wide = box;
  for (int k = 0; k < 3; ++k) wide.lo[k] -= reach_, wide.hi[k] += reach_;
  corners_.query(wide, [&](uint32_t f) {
    const uint32_t* t = he_.tri + 3 * size_t(f);
    const Box3 b = faceBox(p, t);
    if (boxesOverlap(b, box)) push(t, b);
  });
  bigGrid_.query(box, [&](uint32_t g) {
    const uint32_t* t = bigTri_.data() + 3 * size_t(g);
    const Box3 b = faceBox(p, t);
    if (boxesOverlap(b, box)) push(t, b);
  });
  collectPatches(box, patchEnd);
}

void PatchMesh::collectPatches(const Box3& box, size_t patchEnd) {
  const double* p = xyz_.data();
  const uint32_t* patchTri = tri_.data() + 3 * numInputFaces_;
  patchGrid_.query(box, [&](uint32_t g) {
    if (numInputFaces_ + g >= patchEnd) return;
    const uint32_t* t = patchTri + 3 * size_t(g);
    const Box3 b = faceBox(p, t);
    if (boxesOverlap(b, box)) {
      localTri_.insert(localTri_.end(), t, t + 3);
      localBox_.push_back(b);
    }
  });
}

void PatchMesh::beginHole(size_t plan, const std::vector<uint32_t>& loopVerts) {
  holeFirstFace_ = numFaces();
  direct_ = false;
  const bool planned = plan < planned_.size() && planned_[plan];
  gather(loopBox(xyz_.data(), loopVerts), planned ? plan : kUnplanned);
  // A loop around much of the mesh (a long boundary): gather per query.
  if (localBox_.size() > 4096 + 64 * loopVerts.size()) {
    direct_ = true;
    localTri_.clear();
    localBox_.clear();
    localGridOn_ = false;
  }
}

void PatchMesh::gather(const Box3& region, size_t plan) {
  region_ = region;
  localTri_.clear();
  localBox_.clear();
  if (plan == kUnplanned) {
    collect(region, holeFirstFace_);
  } else {
    const double* p = xyz_.data();
    for (uint32_t i = planOffset_[plan]; i < planOffset_[plan + 1]; ++i) {
      const uint32_t* t = he_.tri + 3 * size_t(planFace_[i]);
      localTri_.insert(localTri_.end(), t, t + 3);
      localBox_.push_back(faceBox(p, t));
    }
    collectPatches(region, holeFirstFace_);
  }
  // The hole's own faces go in last, inserted one by one, so truncate() can
  // remove them again from the end.
  const double* p = xyz_.data();
  const size_t numOld = localBox_.size();
  localGridOn_ = numOld + (numFaces() - holeFirstFace_) > kLinearFaces;
  if (localGridOn_) localGrid_.build(p, localTri_.data(), numOld);
  for (size_t g = holeFirstFace_; g < numFaces(); ++g) {
    for (int i = 0; i < 3; ++i) localTri_.push_back(face(g)[i]);
    localBox_.push_back(faceBox(p, face(g)));
    if (localGridOn_) localGrid_.insert(p, localTri_.data(), uint32_t(localBox_.size() - 1));
  }
}

bool PatchMesh::freeAmongLocal(const uint32_t* f, const Box3& box) {
  const double* p = xyz_.data();
  if (!localGridOn_) {
    for (size_t g = 0; g < localBox_.size(); ++g)
      if (boxesOverlap(box, localBox_[g]) && facesIntersect(p, f, &localTri_[3 * g])) return false;
    return true;
  }
  bool free = true;
  localGrid_.query(box, [&](uint32_t g) {
    if (free && boxesOverlap(box, localBox_[g]) && facesIntersect(p, f, &localTri_[3 * size_t(g)]))
      free = false;
  });
  return free;
}

bool PatchMesh::edgeExists(uint32_t a, uint32_t b) const {
  if (a < he_.numVertices && b < he_.numVertices && he_.hasEdge(a, b)) return true;
  return patchEdges_.count(a, b) > 0;
}

std::pair<const uint32_t*, const uint32_t*> PatchMesh::outgoing(uint32_t v) {
  CRUSTFILL_DEBUG_ASSERT(v < he_.numVertices);
  if (outOffset_.empty()) buildOutgoing(he_.tri, he_.numFaces, he_.numVertices, outOffset_, outgoing_);
  return {outgoing_.data() + outOffset_[v], outgoing_.data() + outOffset_[v + 1]};
}

bool PatchMesh::faceIsFree(uint32_t a, uint32_t b, uint32_t c) {
  const uint32_t f[3] = {a, b, c};
  const Box3 box = faceBox(xyz_.data(), f);
  if (direct_) {
    localTri_.clear();
    localBox_.clear();
    collect(box, SIZE_MAX);
    const bool free = freeAmongLocal(f, box);
    localTri_.clear();
    localBox_.clear();
    return free;
  }
  if (!contains(region_, box)) {
    // Grow by a quarter each way so a patch drifting out (fairing) gathers
    // a few times, not at every face.
    Box3 r = region_;
    for (int k = 0; k < 3; ++k) {
      r.lo[k] = std::min(r.lo[k], box.lo[k]);
      r.hi[k] = std::max(r.hi[k], box.hi[k]);
      const double grow = 0.25 * (r.hi[k] - r.lo[k]);
      r.lo[k] -= grow;
      r.hi[k] += grow;
    }
    gather(r);
  }
  return freeAmongLocal(f, box);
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
  patchEdges_.add(a, b);
  patchEdges_.add(b, c);
  patchEdges_.add(c, a);
  const double* p = xyz_.data();
  patchGrid_.insert(p, tri_.data() + 3 * numInputFaces_, uint32_t(id - numInputFaces_));
  if (!direct_) {
    localTri_.push_back(a);
    localTri_.push_back(b);
    localTri_.push_back(c);
    localBox_.push_back(faceBox(p, face(id)));
    if (localGridOn_) localGrid_.insert(p, localTri_.data(), uint32_t(localBox_.size() - 1));
  }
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
  CRUSTFILL_DEBUG_ASSERT(numFacesKept >= holeFirstFace_ && numFacesKept >= numInputFaces_);
  const double* p = xyz_.data();
  while (numFaces() > numFacesKept) {
    const uint32_t id = uint32_t(numFaces() - 1);
    patchGrid_.removeLast(p, tri_.data() + 3 * numInputFaces_, uint32_t(id - numInputFaces_));
    if (!direct_) {
      if (localGridOn_) localGrid_.removeLast(p, localTri_.data(), uint32_t(localBox_.size() - 1));
      localTri_.resize(localTri_.size() - 3);
      localBox_.pop_back();
    }
    const uint32_t* t = face(id);
    for (int i = 0; i < 3; ++i) patchEdges_.remove(t[i], t[(i + 1) % 3]);
    tri_.resize(tri_.size() - 3);
  }
  if (numVertices() > numVerticesKept) xyz_.resize(3 * numVerticesKept);
}

}  // namespace crustfill
