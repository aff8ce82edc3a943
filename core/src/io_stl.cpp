// STL (3D Systems stereolithography), ascii and binary.
//
// The encoding is decided by content, not by the "solid" prefix (binary
// files from many exporters start with "solid" too): a file whose size is
// exactly 84 + 50 * (the uint32 at byte 80) is binary; otherwise a file that
// starts with "solid" and holds only text bytes is ascii; anything else is
// reported as a binary file whose size does not match its triangle count.
// Ascii: solid / facet normal / outer loop / vertex x3 (more vertices are
// taken as a polygon and fan-triangulated) / endloop / endfacet / endsolid,
// several solids allowed; facet normals are ignored (orientation comes from
// the vertex order). STL has no shared vertices: corners with bit-identical
// coordinates are welded into one vertex, and a facet that welding leaves
// with a repeated vertex is removed and counted. Writes binary STL with
// float32 coordinates, so writing a mesh whose coordinates are not floats
// rounds them; an STL -> STL round trip is bit-exact.
// Not supported: colour extensions in the attribute bytes (ignored).
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "io_binary.h"
#include "io_formats.h"
#include "io_text.h"

namespace crustfill::io {
namespace {

constexpr size_t kHeaderBytes = 84, kFacetBytes = 50;

// `corners` holds 3 points per triangle (9 doubles); welds them into `out`.
void weldCorners(const std::vector<double>& corners, ParsedMesh& out) {
  const size_t n = corners.size() / 3;
  std::vector<uint32_t> rep = exactRepresentatives(corners.data(), n);
  std::vector<uint32_t> index(n);
  std::vector<double>& xyz = out.mesh.xyz;
  for (size_t c = 0; c < n; ++c) {
    if (rep[c] == c) {
      index[c] = uint32_t(xyz.size() / 3);
      xyz.insert(xyz.end(), &corners[3 * c], &corners[3 * c] + 3);
    } else {
      index[c] = index[rep[c]];
      ++out.cornersWelded;
    }
  }
  for (size_t f = 0; f < n / 3; ++f) {
    uint32_t a = index[3 * f], b = index[3 * f + 1], c = index[3 * f + 2];
    if (a == b || b == c || a == c) {
      ++out.degenerateFacesRemoved;
      continue;
    }
    out.mesh.tri.insert(out.mesh.tri.end(), {a, b, c});
  }
}

bool isTextByte(uint8_t c) {
  return (c >= 0x20 && c < 0x7f) || c == '\n' || c == '\r' || c == '\t' || c == '\f' || c == '\v';
}

bool looksAscii(const uint8_t* data, size_t size) {
  size_t i = 0;
  while (i < size && (data[i] == ' ' || data[i] == '\t' || data[i] == '\n' || data[i] == '\r')) ++i;
  if (size - i < 5 || std::memcmp(data + i, "solid", 5) != 0) return false;
  for (size_t j = 0; j < size; ++j)
    if (!isTextByte(data[j])) return false;
  return true;
}

Result readBinaryStl(const uint8_t* data, size_t size, const std::string& name, ParsedMesh& out) {
  if (size < kHeaderBytes)
    return binaryError(name, size,
                       "the file is " + std::to_string(size) +
                           " bytes: too short for a binary STL (84-byte header) and not ascii "
                           "STL (which starts with 'solid')");
  const uint64_t count = load<uint32_t>(data + 80, false);
  const uint64_t expected = kHeaderBytes + kFacetBytes * count;
  if (expected != size)
    return binaryError(name, 80,
                       "the binary STL header declares " + std::to_string(count) +
                           " triangles, which take " + std::to_string(expected) +
                           " bytes, but the file has " + std::to_string(size) +
                           (size < expected ? " (truncated)" : ""));
  std::vector<double> corners(9 * count);
  const uint8_t* p = data + kHeaderBytes;
  for (uint64_t f = 0; f < count; ++f, p += kFacetBytes)
    for (int k = 0; k < 9; ++k) corners[9 * f + k] = double(load<float>(p + 12 + 4 * k, false));
  out.pointsRead = 3 * count;
  out.facesRead = count;
  weldCorners(corners, out);
  return Result::success();
}

Result readAsciiStl(const uint8_t* data, size_t size, const std::string& name, ParsedMesh& out) {
  TextCursor in(data, data + size);
  std::vector<double> corners;
  std::vector<double> loop;
  auto expect = [&](std::string_view got, const char* what) {
    return textError(name, in.line(),
                     std::string("expected ") + what + ", found " +
                         (got.empty() ? std::string("the end of the file") : quoteToken(got)));
  };
  std::string_view t = in.anyToken();
  if (t != "solid") return expect(t, "'solid'");
  in.nextLine();  // the solid's name
  size_t solids = 1;
  for (;;) {
    t = in.anyToken();
    if (t == "endsolid") {
      in.nextLine();
      t = in.anyToken();
      if (t.empty()) break;
      if (t != "solid") return expect(t, "'solid' or the end of the file");
      in.nextLine();
      ++solids;
      continue;
    }
    if (t != "facet") return expect(t, "'facet' or 'endsolid'");
    in.nextLine();  // "normal nx ny nz": ignored
    t = in.anyToken();
    if (t != "outer") return expect(t, "'outer loop'");
    t = in.token();
    if (t != "loop") return expect(t, "'loop'");
    loop.clear();
    for (;;) {
      t = in.anyToken();
      if (t == "endloop") break;
      if (t != "vertex") return expect(t, "'vertex' or 'endloop'");
      for (int k = 0; k < 3; ++k) {
        std::string_view c = in.token();
        double v;
        if (!parseDouble(c, v)) return expect(c, "a vertex coordinate");
        loop.push_back(v);
      }
      if (!in.atLineEnd()) return expect(in.token(), "the end of the vertex line");
    }
    const size_t nc = loop.size() / 3;
    if (nc < 3)
      return textError(name, in.line(),
                       "a facet needs at least 3 vertices, found " + std::to_string(nc));
    for (size_t i = 1; i + 1 < nc; ++i)
      for (size_t c : {size_t(0), i, i + 1})
        corners.insert(corners.end(), &loop[3 * c], &loop[3 * c] + 3);
    t = in.anyToken();
    if (t != "endfacet") return expect(t, "'endfacet'");
    ++out.facesRead;
  }
  (void)solids;
  out.pointsRead = corners.size() / 3;
  weldCorners(corners, out);
  return Result::success();
}

}  // namespace

Result readStl(const uint8_t* data, size_t size, const std::string& name, ParsedMesh& out) {
  const bool binarySized =
      size >= kHeaderBytes &&
      kHeaderBytes + kFacetBytes * uint64_t(load<uint32_t>(data + 80, false)) == size;
  if (!binarySized && looksAscii(data, size)) return readAsciiStl(data, size, name, out);
  return readBinaryStl(data, size, name, out);
}

void writeStl(const Mesh& mesh, std::vector<uint8_t>& out) {
  const size_t nf = mesh.numTriangles();
  out.reserve(kHeaderBytes + kFacetBytes * nf);
  // The header must not start with "solid", or readers take it for ascii.
  char header[80] = {};
  std::snprintf(header, sizeof(header), "binary STL written by crustfill");
  out.insert(out.end(), header, header + 80);
  storeLittle(out, uint32_t(nf));
  for (size_t f = 0; f < nf; ++f) {
    float p[3][3];
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) p[c][k] = float(mesh.xyz[3 * size_t(mesh.tri[3 * f + c]) + k]);
    // Unit facet normal, informational only (readers use the vertex order);
    // zero for a degenerate facet.
    double u[3], w[3];
    for (int k = 0; k < 3; ++k) {
      u[k] = double(p[1][k]) - p[0][k];
      w[k] = double(p[2][k]) - p[0][k];
    }
    double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (int k = 0; k < 3; ++k)
      storeLittle(out, float(len > 0 && std::isfinite(len) ? n[k] / len : 0.0));
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) storeLittle(out, p[c][k]);
    storeLittle(out, uint16_t(0));
  }
}

}  // namespace crustfill::io
