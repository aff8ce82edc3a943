// Point lists: .xyz, .txt, .csv, .pts.
//
// One point per line: the first three tokens are x y z, separated by blanks,
// commas or semicolons; further columns (normals, colours, intensity) are
// ignored unread. '#' and "//" start comments; blank lines are skipped.
// A line holding a single integer is a point count (the Leica PTS header, one
// per scan); when count lines are present the points must add up to their
// sum. The first line may be a column header made only of names ("x,y,z,nx").
// Not supported: quoted CSV fields, a decimal comma, binary point formats.
#include <string>

#include "io_formats.h"
#include "io_text.h"

namespace crustfill::io {
namespace {

bool looksLikeName(std::string_view t) {
  char c = t[0];
  double unused;
  return ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' || c == '"') &&
         !parseDouble(t, unused);
}

}  // namespace

Result readXyz(const uint8_t* data, size_t size, const std::string& name, ParsedMesh& out) {
  TextCursor in(data, data + size, /*commas=*/true, /*slashComments=*/true);
  std::vector<double>& xyz = out.mesh.xyz;
  // A guess (typical lines are longer than 32 bytes); growth covers the rest.
  xyz.reserve(3 * (size / 32 + 1));
  uint64_t declared = 0;
  bool haveCount = false;
  size_t firstCountLine = 0;
  bool firstLine = true;
  do {
    std::string_view t0 = in.token();
    if (t0.empty()) continue;
    const size_t line = in.line();
    std::string_view t1 = in.token();
    if (t1.empty()) {
      int64_t count;
      if (parseInt64(t0, count) && count >= 0) {
        declared += uint64_t(count);
        if (!haveCount) firstCountLine = line;
        haveCount = true;
        firstLine = false;
        continue;
      }
      return textError(name, line,
                       "expected x y z (or a point count), found only " + quoteToken(t0));
    }
    std::string_view t2 = in.token();
    if (firstLine && looksLikeName(t0) && looksLikeName(t1) && (t2.empty() || looksLikeName(t2))) {
      bool header = true;  // every column must be a name
      for (std::string_view t = in.token(); !t.empty(); t = in.token()) header &= looksLikeName(t);
      if (header) {
        firstLine = false;
        continue;
      }
    }
    firstLine = false;
    if (t2.empty()) return textError(name, line, "expected 3 coordinates x y z, found 2 values");
    double p[3];
    const std::string_view tokens[3] = {t0, t1, t2};
    for (int k = 0; k < 3; ++k)
      if (!parseDouble(tokens[k], p[k]))
        return textError(
            name, line,
            std::string("expected a number for ") + "xyz"[k] + ", found " + quoteToken(tokens[k]));
    xyz.insert(xyz.end(), p, p + 3);
  } while (in.nextLine());
  out.pointsRead = xyz.size() / 3;
  if (haveCount && declared != out.pointsRead)
    return textError(name, firstCountLine,
                     "the point count lines declare " + std::to_string(declared) +
                         " points but the file holds " + std::to_string(out.pointsRead));
  return Result::success();
}

void writeXyz(const Mesh& mesh, std::vector<uint8_t>& out) {
  appendVertexLines(out, mesh, "");
}

}  // namespace crustfill::io
