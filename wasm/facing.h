// Which way the parts of a mesh face, for the page's choice of culling
// (web/src/render-core.js): a display decision, it decides no topology.
#pragma once

#include <cstddef>
#include <cstdint>

namespace crustfill {

// Whether every connected part of the mesh (vertices joined by triangle
// edges) encloses a positive signed volume: the sum over its triangles
// (a, b, c) of (a - p) . ((b - p) x (c - p)), p one vertex of the part, is
// above 1e-9 of the sum of the terms' magnitudes, so rounding cannot pass a
// flat or inside-out part. For a closed, consistently oriented mesh this
// says that its faces look outwards, so a camera outside it sees front faces
// only; on an open or unoriented mesh the answer means nothing (the caller
// knows which it has). False without triangles. O(V + F) time, 4 bytes a
// vertex and 16 a part; indices must be below numVertices.
bool partsEnclosePositiveVolume(const double* xyz, size_t numVertices, const uint32_t* tri,
                                size_t numTriangles);

}  // namespace crustfill
