// PLY (Turk, "The PLY polygon file format", 1994; the header grammar as
// written by rply, Blender and MeshLab).
//
// Reads ascii, binary_little_endian and binary_big_endian 1.0. The "vertex"
// element must have scalar x, y, z properties of any numeric type, in any
// order among other properties, which are skipped whatever their type (lists
// included). The optional "face" element needs a list property named
// vertex_indices or vertex_index with integer count and index types; its
// polygons are fan-triangulated. Other elements are skipped. Writes binary
// little endian (doubles and uint32 indices, so a round trip is bit-exact) or
// ascii with round-trip decimal doubles.
// Not supported: PLY versions other than 1.0, a face element without an
// index list, texture coordinates, triangle strips (skipped as an unknown
// element).
#include <cstring>
#include <string>

#include "io_binary.h"
#include "io_formats.h"
#include "io_text.h"

namespace crustfill::io {
namespace {

enum class PlyType : uint8_t { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

bool parsePlyType(std::string_view s, PlyType& t) {
  struct Named {
    const char* name;
    PlyType type;
  };
  static const Named kTypes[] = {
      {"char", PlyType::Int8},      {"int8", PlyType::Int8},       {"uchar", PlyType::UInt8},
      {"uint8", PlyType::UInt8},    {"short", PlyType::Int16},     {"int16", PlyType::Int16},
      {"ushort", PlyType::UInt16},  {"uint16", PlyType::UInt16},   {"int", PlyType::Int32},
      {"int32", PlyType::Int32},    {"uint", PlyType::UInt32},     {"uint32", PlyType::UInt32},
      {"float", PlyType::Float32},  {"float32", PlyType::Float32}, {"double", PlyType::Float64},
      {"float64", PlyType::Float64}};
  for (const Named& n : kTypes)
    if (s == n.name) {
      t = n.type;
      return true;
    }
  return false;
}

size_t typeSize(PlyType t) {
  switch (t) {
    case PlyType::Int8:
    case PlyType::UInt8:
      return 1;
    case PlyType::Int16:
    case PlyType::UInt16:
      return 2;
    case PlyType::Int32:
    case PlyType::UInt32:
    case PlyType::Float32:
      return 4;
    case PlyType::Float64:
      return 8;
  }
  return 0;
}

bool isInteger(PlyType t) {
  return t != PlyType::Float32 && t != PlyType::Float64;
}

double loadAsDouble(const uint8_t* p, PlyType t, bool big) {
  switch (t) {
    case PlyType::Int8:
      return double(int8_t(p[0]));
    case PlyType::UInt8:
      return double(p[0]);
    case PlyType::Int16:
      return double(load<int16_t>(p, big));
    case PlyType::UInt16:
      return double(load<uint16_t>(p, big));
    case PlyType::Int32:
      return double(load<int32_t>(p, big));
    case PlyType::UInt32:
      return double(load<uint32_t>(p, big));
    case PlyType::Float32:
      return double(load<float>(p, big));
    case PlyType::Float64:
      return load<double>(p, big);
  }
  return 0;
}

int64_t loadAsInteger(const uint8_t* p, PlyType t, bool big) {
  switch (t) {
    case PlyType::Int8:
      return int8_t(p[0]);
    case PlyType::UInt8:
      return p[0];
    case PlyType::Int16:
      return load<int16_t>(p, big);
    case PlyType::UInt16:
      return load<uint16_t>(p, big);
    case PlyType::Int32:
      return load<int32_t>(p, big);
    case PlyType::UInt32:
      return load<uint32_t>(p, big);
    default:
      return 0;  // not an integer type; rejected by the header check
  }
}

struct PlyProperty {
  std::string name;
  bool isList = false;
  PlyType type = PlyType::Float32;     // scalar type, or list entry type
  PlyType countType = PlyType::UInt8;  // list count type
};

struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> props;
  size_t line = 0;  // header line, for messages
  // Bytes of a binary record with every list empty.
  size_t minBytes() const {
    size_t b = 0;
    for (const PlyProperty& p : props) b += typeSize(p.isList ? p.countType : p.type);
    return b;
  }
};

enum class PlyEncoding { Ascii, BinaryLittle, BinaryBig };

struct PlyHeader {
  PlyEncoding encoding = PlyEncoding::Ascii;
  std::vector<PlyElement> elements;
  size_t dataOffset = 0;  // first byte after end_header's line end
  size_t dataLine = 0;    // line number of that byte (ascii)
};

Result parseHeader(const uint8_t* data, size_t size, const std::string& name, PlyHeader& h) {
  TextCursor in(data, data + size);
  if (in.token() != "ply" || !in.atLineEnd())
    return textError(name, 1, "expected the PLY magic line 'ply'");
  bool haveFormat = false;
  while (in.nextLine()) {
    const size_t line = in.line();
    // Header lines are checked byte by byte: binary data must not be taken
    // for a header line when end_header is missing.
    std::string_view key = in.token();
    if (key.empty()) continue;
    if (key == "comment" || key == "obj_info") continue;
    if (key == "format") {
      std::string_view enc = in.token(), version = in.token();
      if (enc == "ascii") {
        h.encoding = PlyEncoding::Ascii;
      } else if (enc == "binary_little_endian") {
        h.encoding = PlyEncoding::BinaryLittle;
      } else if (enc == "binary_big_endian") {
        h.encoding = PlyEncoding::BinaryBig;
      } else {
        return textError(name, line,
                         "expected ascii, binary_little_endian or binary_big_endian after "
                         "'format', found " +
                             quoteToken(enc));
      }
      if (version != "1.0")
        return textError(name, line, "expected PLY version 1.0, found " + quoteToken(version));
      haveFormat = true;
    } else if (key == "element") {
      PlyElement e;
      std::string_view ename = in.token(), count = in.token();
      int64_t c;
      if (ename.empty() || !parseInt64(count, c) || c < 0)
        return textError(
            name, line,
            "expected 'element NAME COUNT' with a count >= 0, found count " + quoteToken(count));
      e.name = std::string(ename);
      e.count = uint64_t(c);
      e.line = line;
      h.elements.push_back(std::move(e));
    } else if (key == "property") {
      if (h.elements.empty())
        return textError(name, line, "a 'property' line comes before any 'element' line");
      PlyProperty p;
      std::string_view t = in.token();
      if (t == "list") {
        p.isList = true;
        std::string_view ct = in.token(), it = in.token();
        if (!parsePlyType(ct, p.countType) || !isInteger(p.countType))
          return textError(name, line,
                           "expected an integer list count type, found " + quoteToken(ct));
        if (!parsePlyType(it, p.type))
          return textError(name, line, "expected a list entry type, found " + quoteToken(it));
      } else if (!parsePlyType(t, p.type)) {
        return textError(name, line, "expected a property type, found " + quoteToken(t));
      }
      std::string_view pname = in.token();
      if (pname.empty()) return textError(name, line, "expected a property name");
      p.name = std::string(pname);
      h.elements.back().props.push_back(std::move(p));
    } else if (key == "end_header") {
      if (!haveFormat) return textError(name, line, "the header has no 'format' line");
      in.nextLine();
      h.dataOffset = size_t(in.position() - data);
      h.dataLine = in.line();
      // nextLine() at the very end of the data leaves the cursor there.
      return Result::success();
    } else {
      return textError(name, line, "expected a PLY header keyword, found " + quoteToken(key));
    }
  }
  return textError(name, in.line(), "the header ends without 'end_header'");
}

// Where the reader finds what it needs in the header.
struct PlyLayout {
  int vertexElement = -1, faceElement = -1;
  int xyzProp[3] = {-1, -1, -1};
  int indexProp = -1;
};

Result findLayout(const PlyHeader& h, const std::string& name, PlyLayout& lay) {
  for (size_t i = 0; i < h.elements.size(); ++i) {
    const PlyElement& e = h.elements[i];
    if (e.name == "vertex" && lay.vertexElement < 0) lay.vertexElement = int(i);
    if (e.name == "face" && lay.faceElement < 0) lay.faceElement = int(i);
  }
  if (lay.vertexElement < 0) return textError(name, 1, "the header has no 'element vertex'");
  const PlyElement& v = h.elements[lay.vertexElement];
  for (size_t j = 0; j < v.props.size(); ++j)
    for (int k = 0; k < 3; ++k)
      if (v.props[j].name == std::string(1, "xyz"[k]) && lay.xyzProp[k] < 0) {
        if (v.props[j].isList)
          return textError(name, v.line, "vertex property " + v.props[j].name + " is a list");
        lay.xyzProp[k] = int(j);
      }
  for (int k = 0; k < 3; ++k)
    if (lay.xyzProp[k] < 0)
      return textError(name, v.line,
                       std::string("the vertex element has no property '") + "xyz"[k] + "'");
  if (v.count > 0xFFFFFFFEull)
    return textError(name, v.line,
                     "element vertex " + std::to_string(v.count) +
                         " exceeds the 32-bit vertex indices crustfill uses");
  if (lay.faceElement >= 0) {
    const PlyElement& f = h.elements[lay.faceElement];
    for (size_t j = 0; j < f.props.size(); ++j)
      if (f.props[j].isList &&
          (f.props[j].name == "vertex_indices" || f.props[j].name == "vertex_index")) {
        lay.indexProp = int(j);
        break;
      }
    if (lay.indexProp < 0 && f.count > 0)
      return textError(name, f.line,
                       "the face element has no list property vertex_indices or vertex_index");
    if (lay.indexProp >= 0 && !isInteger(f.props[lay.indexProp].type))
      return textError(name, f.line, "face vertex indices must have an integer type");
  }
  return Result::success();
}

std::string recordName(const PlyElement& e, uint64_t i) {
  return e.name + " " + std::to_string(i) + " of " + std::to_string(e.count);
}

Result readBinary(const uint8_t* data, size_t size, const std::string& name, const PlyHeader& h,
                  const PlyLayout& lay, ParsedMesh& out) {
  const bool big = h.encoding == PlyEncoding::BinaryBig;
  size_t at = h.dataOffset;
  // Every record needs at least minBytes(): refuse counts the file cannot hold
  // before allocating anything for them.
  {
    const uint64_t available = size - at;
    uint64_t need = 0;  // stays <= available
    for (const PlyElement& e : h.elements) {
      const uint64_t mb = e.minBytes();
      if (mb == 0) continue;
      if (e.count > (available - need) / mb)
        return binaryError(name, size,
                           "truncated: the header declares " + std::to_string(e.count) + " " +
                               e.name + " records of at least " + std::to_string(mb) +
                               " bytes each, but the file ends " + std::to_string(available) +
                               " bytes after the header" +
                               (need ? " (and earlier elements need " + std::to_string(need) + ")"
                                     : std::string()));
      need += mb * e.count;
    }
  }
  std::vector<double>& xyz = out.mesh.xyz;
  std::vector<uint32_t>& tri = out.mesh.tri;
  std::vector<uint32_t> polygon;
  const uint64_t numVertices = h.elements[lay.vertexElement].count;
  for (size_t ei = 0; ei < h.elements.size(); ++ei) {
    const PlyElement& e = h.elements[ei];
    const bool isVertex = int(ei) == lay.vertexElement;
    const bool isFace = int(ei) == lay.faceElement;
    bool allScalar = true;
    for (const PlyProperty& p : e.props) allScalar &= !p.isList;
    if (allScalar && !isVertex) {  // skip fixed-size records at once (checked above)
      at += e.minBytes() * e.count;
      continue;
    }
    if (isVertex && allScalar) {
      // Fixed stride: the common case and the fast path.
      const size_t stride = e.minBytes();
      size_t offset[3];
      PlyType type[3];
      for (int k = 0; k < 3; ++k) {
        size_t o = 0;
        for (int j = 0; j < lay.xyzProp[k]; ++j) o += typeSize(e.props[j].type);
        offset[k] = o;
        type[k] = e.props[lay.xyzProp[k]].type;
      }
      // reserve + push_back rather than resize: no zero-filling pass.
      xyz.reserve(3 * e.count);
      const uint8_t* src = data + at;
      if (type[0] == PlyType::Float64 && type[1] == PlyType::Float64 &&
          type[2] == PlyType::Float64) {
        for (uint64_t i = 0; i < e.count; ++i, src += stride)
          for (int k = 0; k < 3; ++k) xyz.push_back(load<double>(src + offset[k], big));
      } else if (type[0] == PlyType::Float32 && type[1] == PlyType::Float32 &&
                 type[2] == PlyType::Float32) {
        for (uint64_t i = 0; i < e.count; ++i, src += stride)
          for (int k = 0; k < 3; ++k) xyz.push_back(double(load<float>(src + offset[k], big)));
      } else {
        for (uint64_t i = 0; i < e.count; ++i, src += stride)
          for (int k = 0; k < 3; ++k) xyz.push_back(loadAsDouble(src + offset[k], type[k], big));
      }
      at += stride * e.count;
      continue;
    }
    if (isVertex) xyz.reserve(3 * e.count);  // bounded by the size check above
    for (uint64_t i = 0; i < e.count; ++i) {
      double p[3] = {0, 0, 0};
      for (size_t j = 0; j < e.props.size(); ++j) {
        const PlyProperty& prop = e.props[j];
        if (!prop.isList) {
          const size_t s = typeSize(prop.type);
          if (size - at < s)
            return binaryError(name, at,
                               "truncated: the file ends in " + recordName(e, i) + " (property '" +
                                   prop.name + "')");
          if (isVertex)
            for (int k = 0; k < 3; ++k)
              if (int(j) == lay.xyzProp[k]) p[k] = loadAsDouble(data + at, prop.type, big);
          at += s;
          continue;
        }
        const size_t cs = typeSize(prop.countType), es = typeSize(prop.type);
        if (size - at < cs)
          return binaryError(name, at,
                             "truncated: the file ends in " + recordName(e, i) +
                                 " (count of list '" + prop.name + "')");
        const int64_t n = loadAsInteger(data + at, prop.countType, big);
        if (n < 0)
          return binaryError(
              name, at, "negative list count " + std::to_string(n) + " in " + recordName(e, i));
        const size_t countAt = at;
        at += cs;
        if (uint64_t(n) > (size - at) / es)
          return binaryError(name, at,
                             "truncated: " + recordName(e, i) + " declares " + std::to_string(n) +
                                 " entries in list '" + prop.name + "' but only " +
                                 std::to_string(size - at) + " bytes remain");
        if (isFace && int(j) == lay.indexProp) {
          if (n < 3)
            return binaryError(name, countAt,
                               recordName(e, i) + " has " + std::to_string(n) +
                                   " vertices; a face needs at least 3");
          polygon.resize(size_t(n));
          for (int64_t q = 0; q < n; ++q, at += es) {
            const int64_t idx = loadAsInteger(data + at, prop.type, big);
            if (idx < 0 || uint64_t(idx) >= numVertices)
              return binaryError(name, at,
                                 recordName(e, i) + ": vertex index " + std::to_string(idx) +
                                     " out of range (the file has " + std::to_string(numVertices) +
                                     " vertices)");
            polygon[size_t(q)] = uint32_t(idx);
          }
          appendFan(polygon.data(), polygon.size(), tri);
        } else {
          at += size_t(n) * es;
        }
      }
      if (isVertex) xyz.insert(xyz.end(), p, p + 3);
    }
  }
  // Tolerate trailing line ends and padding, nothing else.
  for (size_t i = at; i < size; ++i) {
    const uint8_t c = data[i];
    if (c != '\n' && c != '\r' && c != ' ' && c != '\t' && c != 0)
      return binaryError(name, at,
                         std::to_string(size - at) +
                             " bytes follow the last element: the header counts do not match "
                             "the data");
  }
  return Result::success();
}

Result readAscii(const uint8_t* data, size_t size, const std::string& name, const PlyHeader& h,
                 const PlyLayout& lay, ParsedMesh& out) {
  TextCursor in(data + h.dataOffset, data + size);
  // Line numbers continue from the header.
  const size_t lineBase = h.dataLine - 1;
  auto line = [&] { return lineBase + in.line(); };
  // Every ascii value takes at least two bytes ("0 "): bound the counts.
  {
    const uint64_t available = size - h.dataOffset;
    for (const PlyElement& e : h.elements)
      if (!e.props.empty() && e.count > available / (2 * e.props.size()) + 1)
        return textError(name, e.line,
                         "the header declares " + std::to_string(e.count) + " " + e.name +
                             " records but only " + std::to_string(available) +
                             " bytes follow the header");
  }
  std::vector<double>& xyz = out.mesh.xyz;
  std::vector<uint32_t>& tri = out.mesh.tri;
  std::vector<uint32_t> polygon;
  const uint64_t numVertices = h.elements[lay.vertexElement].count;
  auto endOfFile = [&](const PlyElement& e, uint64_t i, const std::string& what) {
    return textError(name, line(),
                     "unexpected end of file in " + recordName(e, i) + ": expected " + what);
  };
  for (size_t ei = 0; ei < h.elements.size(); ++ei) {
    const PlyElement& e = h.elements[ei];
    const bool isVertex = int(ei) == lay.vertexElement;
    const bool isFace = int(ei) == lay.faceElement;
    if (e.props.empty()) continue;  // records without values take no tokens
    if (isVertex) xyz.reserve(3 * e.count);
    for (uint64_t i = 0; i < e.count; ++i) {
      double p[3] = {0, 0, 0};
      for (size_t j = 0; j < e.props.size(); ++j) {
        const PlyProperty& prop = e.props[j];
        std::string_view t = in.anyToken();
        if (t.empty()) return endOfFile(e, i, "property '" + prop.name + "'");
        if (!prop.isList) {
          double v;
          if (!parseDouble(t, v))
            return textError(name, line(),
                             "expected a number for property '" + prop.name + "' of " +
                                 recordName(e, i) + ", found " + quoteToken(t));
          if (isVertex)
            for (int k = 0; k < 3; ++k)
              if (int(j) == lay.xyzProp[k]) p[k] = v;
          continue;
        }
        int64_t n;
        if (!parseInt64(t, n) || n < 0)
          return textError(name, line(),
                           "expected a list count >= 0 for '" + prop.name + "' of " +
                               recordName(e, i) + ", found " + quoteToken(t));
        const bool indices = isFace && int(j) == lay.indexProp;
        if (indices && n < 3)
          return textError(name, line(),
                           recordName(e, i) + " has " + std::to_string(n) +
                               " vertices; a face needs at least 3");
        if (uint64_t(n) > size) return endOfFile(e, i, "the entries of list '" + prop.name + "'");
        if (indices) polygon.resize(size_t(n));
        for (int64_t q = 0; q < n; ++q) {
          std::string_view v = in.anyToken();
          if (v.empty()) return endOfFile(e, i, "an entry of list '" + prop.name + "'");
          if (indices) {
            int64_t idx;
            if (!parseInt64(v, idx))
              return textError(name, line(),
                               "expected an integer vertex index in " + recordName(e, i) +
                                   ", found " + quoteToken(v));
            if (idx < 0 || uint64_t(idx) >= numVertices)
              return textError(name, line(),
                               recordName(e, i) + ": vertex index " + std::to_string(idx) +
                                   " out of range (the file has " + std::to_string(numVertices) +
                                   " vertices)");
            polygon[size_t(q)] = uint32_t(idx);
          } else {
            double unused;
            if (!parseDouble(v, unused))
              return textError(name, line(),
                               "expected a number in list '" + prop.name + "' of " +
                                   recordName(e, i) + ", found " + quoteToken(v));
          }
        }
        if (indices) appendFan(polygon.data(), polygon.size(), tri);
      }
      if (isVertex) xyz.insert(xyz.end(), p, p + 3);
    }
  }
  std::string_view extra = in.anyToken();
  if (!extra.empty())
    return textError(name, line(),
                     "data continues after the last element (" + quoteToken(extra) +
                         "): the header counts do not match the data");
  return Result::success();
}

}  // namespace

Result readPly(const uint8_t* data, size_t size, const std::string& name, ParsedMesh& out) {
  PlyHeader header;
  Result r = parseHeader(data, size, name, header);
  if (!r.ok()) return r;
  PlyLayout layout;
  r = findLayout(header, name, layout);
  if (!r.ok()) return r;
  r = header.encoding == PlyEncoding::Ascii ? readAscii(data, size, name, header, layout, out)
                                            : readBinary(data, size, name, header, layout, out);
  if (!r.ok()) return r;
  out.pointsRead = out.mesh.numVertices();
  out.facesRead = layout.faceElement >= 0 ? header.elements[layout.faceElement].count : 0;
  return Result::success();
}

void writePly(const Mesh& mesh, bool ascii, std::vector<uint8_t>& out) {
  const size_t nv = mesh.numVertices(), nf = mesh.numTriangles();
  appendText(out, "ply\nformat ");
  appendText(out, ascii ? "ascii" : "binary_little_endian");
  appendText(out, " 1.0\ncomment written by crustfill\nelement vertex ");
  appendUnsigned(out, nv);
  appendText(out, "\nproperty double x\nproperty double y\nproperty double z\n");
  if (nf > 0) {
    appendText(out, "element face ");
    appendUnsigned(out, nf);
    appendText(out, "\nproperty list uchar uint vertex_indices\n");
  }
  appendText(out, "end_header\n");
  if (ascii) {
    appendVertexLines(out, mesh, "");
    appendTriangleLines(out, mesh, "3", 0);
    return;
  }
  // One resize, then stores into place: a resize per value (storeLittle)
  // was about 2.5x the instructions of this loop at 1M points.
  const size_t at = out.size();
  out.resize(at + nv * 24 + nf * 13);
  uint8_t* w = out.data() + at;
  if (kHostLittleEndian) {
    std::memcpy(w, mesh.xyz.data(), nv * 24);
    w += nv * 24;
  } else {
    for (double c : mesh.xyz) {
      const double le = byteSwapped(c);
      std::memcpy(w, &le, 8);
      w += 8;
    }
  }
  for (size_t f = 0; f < nf; ++f) {
    *w++ = 3;
    for (int k = 0; k < 3; ++k) {
      uint32_t v = mesh.tri[3 * f + k];
      if (!kHostLittleEndian) v = byteSwapped(v);
      std::memcpy(w, &v, 4);
      w += 4;
    }
  }
}

}  // namespace crustfill::io
