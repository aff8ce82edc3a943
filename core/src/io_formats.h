// Private interface between mesh_io.cpp (the public read/write entry points,
// duplicate merging, non-finite handling) and the per-format files
// io_xyz.cpp, io_ply.cpp, io_obj.cpp, io_off.cpp, io_stl.cpp.
//
// A format reader parses the bytes as they are: every vertex record becomes a
// vertex, every polygon is fan-triangulated, every index is range-checked. It
// does not merge, drop or judge coordinates; mesh_io.cpp does that once for
// all formats. On failure the reader's Result names the file, the line (text)
// or byte offset (binary) and what was expected.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "crustfill/crustfill.h"

namespace crustfill::io {

struct ParsedMesh {
  Mesh mesh;
  size_t pointsRead = 0;  // vertex records in the file
  size_t facesRead = 0;   // polygon records in the file
  // STL only: corners welded into shared vertices, and facets that welding
  // left with a repeated vertex (removed).
  size_t cornersWelded = 0;
  size_t degenerateFacesRemoved = 0;
};

// `data` may be empty only when `size` is 0; readers never read outside
// [data, data + size). `name` appears in messages only.
Result readXyz(const uint8_t* data, size_t size, const std::string& name, ParsedMesh& out);
Result readPly(const uint8_t* data, size_t size, const std::string& name, ParsedMesh& out);
Result readObj(const uint8_t* data, size_t size, const std::string& name, ParsedMesh& out);
Result readOff(const uint8_t* data, size_t size, const std::string& name, ParsedMesh& out);
Result readStl(const uint8_t* data, size_t size, const std::string& name, ParsedMesh& out);

// Writers get a mesh whose indices were checked by writeMesh.
void writeXyz(const Mesh& mesh, std::vector<uint8_t>& out);
void writePly(const Mesh& mesh, bool ascii, std::vector<uint8_t>& out);
void writeObj(const Mesh& mesh, std::vector<uint8_t>& out);
void writeOff(const Mesh& mesh, std::vector<uint8_t>& out);
void writeStl(const Mesh& mesh, std::vector<uint8_t>& out);

// "name:line: what" and "name: byte offset N: what".
Result textError(const std::string& name, size_t line, const std::string& what);
Result binaryError(const std::string& name, size_t offset, const std::string& what);

// Appends the fan triangulation (v0, v[i], v[i+1]) of a polygon with
// n >= 3 vertices.
void appendFan(const uint32_t* polygon, size_t n, std::vector<uint32_t>& tri);

// Appends the shortest decimal that reads back as exactly v (or, where the
// standard library lacks floating-point to_chars, "%.17g", which also reads
// back exactly).
void appendDouble(std::vector<uint8_t>& out, double v);
void appendText(std::vector<uint8_t>& out, std::string_view text);
void appendUnsigned(std::vector<uint8_t>& out, uint64_t v);

// The ascii body shared by xyz, OBJ, OFF and ascii PLY: one line per vertex,
// `prefix` then " x y z" (the leading blank dropped when prefix is empty),
// and one line per triangle, `prefix` then " a b c" with indices + base.
void appendVertexLines(std::vector<uint8_t>& out, const Mesh& mesh, std::string_view prefix);
void appendTriangleLines(std::vector<uint8_t>& out, const Mesh& mesh, std::string_view prefix,
                         uint32_t base);

// For every point, the index of the first point whose three coordinates are
// bit-identical to its own (itself when it is the first). O(n) expected.
std::vector<uint32_t> exactRepresentatives(const double* xyz, size_t n);

}  // namespace crustfill::io
