// Checks of the arguments at the API edge, shared by the entry points that
// take a triangle mesh (inspection, hole filling, writing).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "crustfill/crustfill.h"

namespace crustfill {

// Status::InvalidArgument naming the first triangle with an index >= numVertices.
inline Result checkTriangleIndices(const uint32_t* tri, size_t numTriangles, size_t numVertices) {
  for (size_t i = 0; i < 3 * numTriangles; ++i)
    if (tri[i] >= numVertices)
      return Result::failure(Status::InvalidArgument,
                             "triangle " + std::to_string(i / 3) + " uses vertex " +
                                 std::to_string(tri[i]) + " but the mesh has " +
                                 std::to_string(numVertices) + " vertices");
  return Result::success();
}

}  // namespace crustfill
