// Local numbering of a tetrahedron and helpers shared by the Delaunay stage,
// its validator and the circumcentres (docs/data-structures.md, Tetrahedra).
//
// Face f is the triangle opposite local vertex f, listed as kFaceVertex[f]
// and oriented so that (kFaceVertex[f][0..2], f) is an even permutation of
// (0, 1, 2, 3): orient3d(face, v_f) > 0, so the face's CCW normal points
// into the tetrahedron. For v3 on top of the CCW base v0 v1 v2:
//
//              v3
//             / | .
//            /  |   .
//          v0 --|---- v2      face 3 = (v0, v1, v2), face 0 = (v1, v3, v2),
//            .  |   /         face 1 = (v0, v2, v3), face 2 = (v0, v3, v1)
//              .| /
//               v1
#pragma once

#include <cstdint>

#include "crustfill/crustfill.h"

namespace crustfill::tet {

constexpr int kFaceVertex[4][3] = {{1, 3, 2}, {0, 2, 3}, {0, 3, 1}, {0, 1, 2}};

// Inside the Delaunay builder a neighbour is a face reference 4 * t + f: the
// tetrahedron t and the local face f of t that is shared. The public TetMesh
// stores plain tetrahedron indices.
inline uint32_t faceRef(uint32_t t, int f) {
  return 4 * t + uint32_t(f);
}
inline uint32_t tetOfRef(uint32_t ref) {
  return ref >> 2;
}
inline int faceOfRef(uint32_t ref) {
  return int(ref & 3u);
}

// Local position of the infinite vertex, or -1 for a finite tetrahedron.
inline int infinitePosition(const uint32_t* v) {
  for (int i = 0; i < 4; ++i) {
    if (v[i] == kInfiniteVertex) return i;
  }
  return -1;
}

inline const double* point(const double* xyz, uint32_t v) {
  return xyz + 3 * size_t(v);
}

// delaunay3d() with the layout of the builder's tetrahedra chosen
// (delaunay3d.cpp, TetArrays and TetRecords): records (true) or two arrays.
// Both give the same output bit for bit; delaunay3d() takes
// kRecordsByDefault, records in wasm only (docs/benchmarks.md, session 12).
// For the tests that compare the two.
#ifdef __wasm__
constexpr bool kRecordsByDefault = true;
#else
constexpr bool kRecordsByDefault = false;
#endif
Result delaunay3dWithLayout(const double* xyz, size_t numPoints, const DelaunayOptions& options,
                            TetMesh& out, DelaunayStats* stats, bool records);

}  // namespace crustfill::tet
