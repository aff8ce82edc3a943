// Wavefront OBJ, geometry statements only.
//
// Reads `v x y z [w | r g b]` (extra values ignored) and `f` with corners
// `i`, `i/t`, `i//n` or `i/t/n`; positive indices count from 1, negative ones
// back from the last vertex read so far. Polygons are fan-triangulated. All
// other statements (vt, vn, g, o, s, usemtl, mtllib, l, p, ...) are ignored;
// '#' starts a comment. Writes `v` with round-trip decimal doubles and
// triangles as `f a b c`.
// Not supported: line continuation with '\', free-form geometry (curv,
// surf), texture coordinates and normals (ignored), materials.
#include <string>

#include "io_formats.h"
#include "io_text.h"

namespace crustfill::io {

Result readObj(const uint8_t* data, size_t size, const std::string& name, ParsedMesh& out) {
  TextCursor in(data, data + size);
  std::vector<double>& xyz = out.mesh.xyz;
  std::vector<uint32_t>& tri = out.mesh.tri;
  std::vector<uint32_t> polygon;
  // Positive indices may name vertices defined further down; they are
  // checked against the final count, and the largest one is remembered with
  // its line for the message.
  uint64_t maxIndex = 0;
  size_t maxIndexLine = 0;
  do {
    std::string_view key = in.token();
    if (key.empty()) continue;
    const size_t line = in.line();
    if (key == "v") {
      double p[3];
      for (int k = 0; k < 3; ++k) {
        std::string_view t = in.token();
        if (t.empty())
          return textError(
              name, line,
              std::string("expected 3 coordinates after 'v', found ") + std::to_string(k));
        if (!parseDouble(t, p[k]))
          return textError(
              name, line,
              std::string("expected a number for ") + "xyz"[k] + ", found " + quoteToken(t));
      }
      xyz.insert(xyz.end(), p, p + 3);
    } else if (key == "f") {
      polygon.clear();
      const uint64_t defined = xyz.size() / 3;
      for (std::string_view t = in.token(); !t.empty(); t = in.token()) {
        const size_t slash = t.find('/');
        std::string_view vertex = t.substr(0, slash);
        int64_t i;
        if (!parseInt64(vertex, i))
          return textError(name, line, "expected a vertex index in face corner " + quoteToken(t));
        if (slash != std::string_view::npos) {
          // "i/t", "i//n", "i/t/n": t and n must be integers when present.
          std::string_view rest = t.substr(slash + 1);
          const size_t slash2 = rest.find('/');
          std::string_view tex = rest.substr(0, slash2);
          std::string_view nor =
              slash2 == std::string_view::npos ? std::string_view() : rest.substr(slash2 + 1);
          int64_t unused;
          if ((!tex.empty() && !parseInt64(tex, unused)) ||
              (slash2 != std::string_view::npos && !parseInt64(nor, unused)))
            return textError(name, line, "malformed face corner " + quoteToken(t));
        }
        int64_t index;
        if (i > 0) {
          index = i - 1;
          if (uint64_t(i) > maxIndex) {
            maxIndex = uint64_t(i);
            maxIndexLine = line;
          }
        } else if (i < 0) {
          if (uint64_t(-(i + 1)) >= defined)
            return textError(name, line,
                             "relative vertex index " + std::to_string(i) +
                                 " reaches before the first vertex (" + std::to_string(defined) +
                                 " vertices defined so far)");
          index = int64_t(defined) + i;
        } else {
          return textError(name, line, "vertex index 0 in a face (OBJ indices start at 1)");
        }
        if (index > int64_t(0xFFFFFFFEu))
          return textError(name, line,
                           "vertex index " + std::to_string(i) + " exceeds 32-bit indices");
        polygon.push_back(uint32_t(index));
      }
      if (polygon.size() < 3)
        return textError(
            name, line,
            "a face needs at least 3 vertices, found " + std::to_string(polygon.size()));
      appendFan(polygon.data(), polygon.size(), tri);
      ++out.facesRead;
    }
  } while (in.nextLine());
  const uint64_t numVertices = xyz.size() / 3;
  if (maxIndex > numVertices)
    return textError(name, maxIndexLine,
                     "vertex index " + std::to_string(maxIndex) + " out of range (the file has " +
                         std::to_string(numVertices) + " vertices)");
  out.pointsRead = numVertices;
  return Result::success();
}

void writeObj(const Mesh& mesh, std::vector<uint8_t>& out) {
  appendText(out, "# written by crustfill\n");
  appendVertexLines(out, mesh, "v");
  appendTriangleLines(out, mesh, "f", 1);
}

}  // namespace crustfill::io
