// vertexNormals (crustfill.h): area-weighted vertex normals for display.
// Each face's cross product (twice its area times its unit normal) is added
// to its three vertices, then each sum is scaled to unit length, as three.js
// computeVertexNormals does for indexed geometry. The sums are float32,
// rounded after every addition, so that the result has the bits of the
// page's JS fallback (web/src/worker/protocol.js vertexNormals, `+=` on a
// Float32Array) whatever core computed it: the core is compiled without
// contraction (-ffp-contract=off, core/CMakeLists.txt), so native and wasm
// round every product and sum alike. Not supported: angle weighting, sharp
// creases (one normal per vertex); not a predicate: it decides nothing.
#include "crustfill/crustfill.h"

#include <cmath>
#include <cstdint>
#include <vector>

namespace crustfill {

std::vector<float> vertexNormals(const double* xyz, size_t numVertices, const uint32_t* tri,
                                 size_t numTriangles) {
  std::vector<float> out(3 * numVertices, 0.0f);
  const auto add = [&out](size_t at, double x) {
    out[at] = static_cast<float>(static_cast<double>(out[at]) + x);
  };
  for (size_t f = 0; f < numTriangles; ++f) {
    const size_t a = 3 * size_t(tri[3 * f]);
    const size_t b = 3 * size_t(tri[3 * f + 1]);
    const size_t c = 3 * size_t(tri[3 * f + 2]);
    const double ux = xyz[b] - xyz[a], uy = xyz[b + 1] - xyz[a + 1], uz = xyz[b + 2] - xyz[a + 2];
    const double vx = xyz[c] - xyz[a], vy = xyz[c + 1] - xyz[a + 1], vz = xyz[c + 2] - xyz[a + 2];
    const double nx = uy * vz - uz * vy;
    const double ny = uz * vx - ux * vz;
    const double nz = ux * vy - uy * vx;
    for (const size_t v : {a, b, c}) {
      add(v, nx);
      add(v + 1, ny);
      add(v + 2, nz);
    }
  }
  for (size_t v = 0; v < out.size(); v += 3) {
    const double x = out[v], y = out[v + 1], z = out[v + 2];
    const double len = std::sqrt(x * x + y * y + z * z);
    if (len > 0) {
      out[v] = static_cast<float>(x / len);
      out[v + 1] = static_cast<float>(y / len);
      out[v + 2] = static_cast<float>(z / len);
    }
  }
  return out;
}

}  // namespace crustfill
