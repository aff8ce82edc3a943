// Object File Format (Geomview OFF).
//
// Reads the header keyword OFF with the optional prefixes ST, C, N (STOFF,
// COFF, NOFF, CNOFF, ...) or no keyword at all, then "numVertices numFaces
// [numEdges]" (on the keyword's line or the next), then one vertex per line
// (x y z, further columns such as normals or colours ignored), then one face
// per line ("n i1 ... in", further columns such as a colour ignored).
// Polygons are fan-triangulated; '#' starts a comment; blank lines are
// skipped. Writes "OFF", counts, round-trip decimal doubles, triangles.
// Not supported: binary OFF, 4OFF and nOFF (other dimensions), a vertex
// spread over several lines.
#include <string>

#include "io_formats.h"
#include "io_text.h"

namespace crustfill::io {
namespace {

// True when `t` is an OFF keyword; rejects what it recognizes but does not
// support with a message.
bool isOffKeyword(std::string_view t, std::string& unsupported) {
  std::string_view k = t;
  if (k.size() >= 2 && k.substr(0, 2) == "ST") k.remove_prefix(2);
  if (!k.empty() && k[0] == 'C') k.remove_prefix(1);
  if (!k.empty() && k[0] == 'N') k.remove_prefix(1);
  if (!k.empty() && (k[0] == '4' || k[0] == 'n') && k.substr(1) == "OFF") {
    unsupported = "only 3D OFF is supported, found the header " + quoteToken(t);
    return true;
  }
  return k == "OFF";
}

}  // namespace

Result readOff(const uint8_t* data, size_t size, const std::string& name, ParsedMesh& out) {
  TextCursor in(data, data + size);
  in.skipEmptyLines();
  if (in.atEnd()) return textError(name, in.line(), "expected an OFF header, found no data");
  std::string_view t = in.token();
  std::string unsupported;
  if (isOffKeyword(t, unsupported)) {
    if (!unsupported.empty()) return textError(name, in.line(), unsupported);
    std::string_view next = in.token();
    if (next == "BINARY") return textError(name, in.line(), "binary OFF is not supported");
    if (next.empty()) {
      in.nextLine();
      in.skipEmptyLines();
      t = in.token();
    } else {
      t = next;
    }
  }
  const size_t countLine = in.line();
  int64_t nv, nf, ne = 0;
  std::string_view tf = in.token();
  std::string_view te = in.token();
  if (!parseInt64(t, nv) || !parseInt64(tf, nf) || nv < 0 || nf < 0 ||
      (!te.empty() && !parseInt64(te, ne)))
    return textError(name, countLine,
                     "expected 'numVertices numFaces numEdges' (integers >= 0), found " +
                         quoteToken(t) + " " + quoteToken(tf));
  // A vertex line takes at least 6 bytes ("0 0 0\n"), a face line 8.
  if (uint64_t(nv) > size / 6 || uint64_t(nf) > size / 8)
    return textError(name, countLine,
                     "the header declares " + std::to_string(nv) + " vertices and " +
                         std::to_string(nf) + " faces, more than a file of " +
                         std::to_string(size) + " bytes can hold");
  if (uint64_t(nv) > 0xFFFFFFFEull)
    return textError(name, countLine, "too many vertices for 32-bit indices");
  std::vector<double>& xyz = out.mesh.xyz;
  std::vector<uint32_t>& tri = out.mesh.tri;
  xyz.reserve(3 * size_t(nv));
  for (int64_t v = 0; v < nv; ++v) {
    if (!in.nextLine())
      return textError(name, in.line(),
                       "unexpected end of file: expected vertex " + std::to_string(v) + " of " +
                           std::to_string(nv));
    in.skipEmptyLines();
    if (in.atEnd())
      return textError(name, in.line(),
                       "unexpected end of file: expected vertex " + std::to_string(v) + " of " +
                           std::to_string(nv));
    double p[3];
    for (int k = 0; k < 3; ++k) {
      std::string_view c = in.token();
      if (c.empty())
        return textError(name, in.line(),
                         "expected 3 coordinates for vertex " + std::to_string(v) + ", found " +
                             std::to_string(k));
      if (!parseDouble(c, p[k]))
        return textError(name, in.line(),
                         std::string("expected a number for ") + "xyz"[k] + " of vertex " +
                             std::to_string(v) + ", found " + quoteToken(c));
    }
    xyz.insert(xyz.end(), p, p + 3);
  }
  std::vector<uint32_t> polygon;
  for (int64_t f = 0; f < nf; ++f) {
    bool more = in.nextLine();
    if (more) in.skipEmptyLines();
    if (!more || in.atEnd())
      return textError(name, in.line(),
                       "unexpected end of file: expected face " + std::to_string(f) + " of " +
                           std::to_string(nf));
    const size_t line = in.line();
    std::string_view c = in.token();
    int64_t n;
    if (!parseInt64(c, n) || n < 3)
      return textError(name, line,
                       "expected the vertex count (>= 3) of face " + std::to_string(f) +
                           ", found " + quoteToken(c));
    if (uint64_t(n) > size)
      return textError(name, line,
                       "face " + std::to_string(f) + " declares " + std::to_string(n) +
                           " vertices, more than the file holds");
    polygon.resize(size_t(n));
    for (int64_t q = 0; q < n; ++q) {
      std::string_view it = in.token();
      int64_t idx;
      if (it.empty())
        return textError(name, line,
                         "face " + std::to_string(f) + " declares " + std::to_string(n) +
                             " vertices but lists " + std::to_string(q));
      if (!parseInt64(it, idx))
        return textError(name, line, "expected a vertex index, found " + quoteToken(it));
      if (idx < 0 || idx >= nv)
        return textError(name, line,
                         "vertex index " + std::to_string(idx) + " out of range (the file has " +
                             std::to_string(nv) + " vertices)");
      polygon[size_t(q)] = uint32_t(idx);
    }
    appendFan(polygon.data(), polygon.size(), tri);
  }
  if (in.nextLine()) {
    in.skipEmptyLines();
    if (!in.atEnd())
      return textError(name, in.line(),
                       "data continues after the last of the " + std::to_string(nf) +
                           " faces the header declares: the counts do not match the data");
  }
  out.pointsRead = size_t(nv);
  out.facesRead = size_t(nf);
  return Result::success();
}

void writeOff(const Mesh& mesh, std::vector<uint8_t>& out) {
  appendText(out, "OFF\n");
  appendUnsigned(out, mesh.numVertices());
  out.push_back(' ');
  appendUnsigned(out, mesh.numTriangles());
  appendText(out, " 0\n");
  appendVertexLines(out, mesh, "");
  appendTriangleLines(out, mesh, "3", 0);
}

}  // namespace crustfill::io
