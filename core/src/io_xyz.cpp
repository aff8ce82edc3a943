// Point lists: .xyz, .txt, .csv, .pts.
//
// One point per line: the first three tokens are x y z, separated by blanks,
// commas or semicolons; further columns (normals, colours, intensity) are
// ignored unread. '#' and "//" start comments; blank lines are skipped.
// A line holding a single integer is a point count (the Leica PTS header, one
// per scan); when count lines are present the points must add up to their
// sum. The first line may be a column header made only of names ("x,y,z,nx").
// Not supported: quoted CSV fields, a decimal comma, binary point formats.
#include <algorithm>
#include <string>
#include <vector>

#include "io_formats.h"
#include "io_text.h"
#include "parallel.h"

namespace crustfill::io {
namespace {

bool looksLikeName(std::string_view t) {
  char c = t[0];
  double unused;
  return ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' || c == '"') &&
         !parseDouble(t, unused);
}

}  // namespace

namespace {

// What one range of whole lines holds. Lines are numbered from 1 within the
// range; readXyz adds the lines of the ranges before it.
struct XyzChunk {
  std::vector<double> xyz;
  uint64_t declared = 0;  // sum of the count lines
  bool haveCount = false;
  size_t firstCountLine = 0;
  bool sawToken = false;  // a line with a token (the header rule needs it)
  size_t lineEnds = 0;    // line ends in the range (complete unless failed)
  bool failed = false;
  size_t errorLine = 0;
  std::string error;
};

// The grammar of the file header above over [data, end), which starts at a
// line start. `firstLine`: its first line with a token may be a column header.
void parseXyzLines(const uint8_t* data, const uint8_t* end, bool firstLine, XyzChunk& out) {
  TextCursor in(data, end, /*commas=*/true, /*slashComments=*/true);
  std::vector<double>& xyz = out.xyz;
  // A guess (typical lines are longer than 32 bytes); growth covers the rest.
  xyz.reserve(3 * (size_t(end - data) / 32 + 1));
  auto fail = [&](size_t line, std::string what) {
    out.failed = true;
    out.errorLine = line;
    out.error = std::move(what);
  };
  do {
    std::string_view t0 = in.token();
    if (t0.empty()) continue;
    out.sawToken = true;
    const size_t line = in.line();
    std::string_view t1 = in.token();
    if (t1.empty()) {
      int64_t count;
      if (parseInt64(t0, count) && count >= 0) {
        out.declared += uint64_t(count);
        if (!out.haveCount) out.firstCountLine = line;
        out.haveCount = true;
        firstLine = false;
        continue;
      }
      return fail(line, "expected x y z (or a point count), found only " + quoteToken(t0));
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
    if (t2.empty()) return fail(line, "expected 3 coordinates x y z, found 2 values");
    double p[3];
    const std::string_view tokens[3] = {t0, t1, t2};
    for (int k = 0; k < 3; ++k)
      if (!parseDouble(tokens[k], p[k]))
        return fail(line, std::string("expected a number for ") + "xyz"[k] + ", found " +
                              quoteToken(tokens[k]));
    xyz.insert(xyz.end(), p, p + 3);
  } while (in.nextLine());
  out.lineEnds = in.line() - 1;
}

// Ranges of at least this many bytes per thread are parsed in parallel.
constexpr size_t kParallelBytes = size_t(1) << 20;

}  // namespace

// Large files are cut into one range of whole lines per core (after a '\n',
// which ends a line in every line-end convention) and the ranges parsed in
// parallel (parallel.h; one thread in wasm). The result and every message
// are those of one pass from the start: points concatenated in range order,
// the first error in file order, line numbers offset by the earlier ranges,
// the header rule applied to the first line with a token. Parsing is about
// 3,000 instructions a line for 17-digit coordinates (the correctly rounded
// slow path of parseDouble), the largest cost outside the reconstruction
// stages at 1M points.
Result readXyz(const uint8_t* data, size_t size, const std::string& name, ParsedMesh& out) {
  const size_t chunks =
      std::max<size_t>(1, std::min<size_t>(resolveThreads(0), size / kParallelBytes));
  std::vector<size_t> cut(chunks + 1, size);
  cut[0] = 0;
  for (size_t c = 1; c < chunks; ++c) {
    size_t at = std::max(cut[c - 1], size * c / chunks);
    while (at < size && data[at] != '\n') ++at;
    cut[c] = at < size ? at + 1 : size;
  }
  std::vector<XyzChunk> part(chunks);
  parallelChunks(0, chunks, chunks, [&](size_t c, size_t, size_t) {
    parseXyzLines(data + cut[c], data + cut[c + 1], c == 0, part[c]);
  });
  // The header rule belongs to the first line with a token of the file.
  for (size_t c = 0; c < chunks; ++c) {
    if (!part[c].sawToken) continue;
    if (c > 0) {
      part[c] = XyzChunk();
      parseXyzLines(data + cut[c], data + cut[c + 1], true, part[c]);
    }
    break;
  }
  std::vector<double>& xyz = out.mesh.xyz;
  uint64_t declared = 0;
  bool haveCount = false;
  size_t firstCountLine = 0, lineBase = 0, total = 0;
  for (const XyzChunk& ch : part) {
    if (ch.failed) return textError(name, lineBase + ch.errorLine, ch.error);
    declared += ch.declared;
    if (ch.haveCount && !haveCount) firstCountLine = lineBase + ch.firstCountLine;
    haveCount |= ch.haveCount;
    lineBase += ch.lineEnds;
    total += ch.xyz.size();
  }
  if (chunks == 1) {
    xyz = std::move(part[0].xyz);
  } else {
    xyz.reserve(total);
    for (XyzChunk& ch : part) {
      xyz.insert(xyz.end(), ch.xyz.begin(), ch.xyz.end());
      std::vector<double>().swap(ch.xyz);
    }
  }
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
