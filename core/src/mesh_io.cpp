// Public reading and writing entry points (crustfill.h, "Reading and
// writing"): format dispatch, then the steps every format shares, in order:
//   1. non-finite vertices: fail with their count, or drop them and every
//      face that uses them (ReadOptions::dropNonFinite);
//   2. exact duplicates: vertices with bit-identical coordinates merged into
//      the first one (so 0.0 and -0.0 stay distinct), faces re-indexed, faces
//      that merging collapses removed and counted;
//   3. faces dropped when the file is read as a point cloud.
// Faces that are degenerate in the file itself are kept: inspection reports
// them.
#include <sys/stat.h>  // fstat (POSIX; Emscripten has it too)

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <new>
#include <string>

#include "crustfill/crustfill.h"
#include "io_formats.h"
#include "input_checks.h"

#if __has_include(<version>)
#include <version>  // __cpp_lib_to_chars
#endif
#if defined(__cpp_lib_to_chars) && __cpp_lib_to_chars >= 201611L
#include <charconv>
#define CRUSTFILL_HAVE_DOUBLE_TO_CHARS 1
#endif

namespace crustfill {
namespace io {

Result textError(const std::string& name, size_t line, const std::string& what) {
  return Result::failure(Status::ParseError, name + ":" + std::to_string(line) + ": " + what);
}

Result binaryError(const std::string& name, size_t offset, const std::string& what) {
  return Result::failure(Status::ParseError,
                         name + ": byte offset " + std::to_string(offset) + ": " + what);
}

void appendFan(const uint32_t* polygon, size_t n, std::vector<uint32_t>& tri) {
  for (size_t i = 1; i + 1 < n; ++i) {
    tri.push_back(polygon[0]);
    tri.push_back(polygon[i]);
    tri.push_back(polygon[i + 1]);
  }
}

void appendText(std::vector<uint8_t>& out, std::string_view text) {
  out.insert(out.end(), text.begin(), text.end());
}

void appendUnsigned(std::vector<uint8_t>& out, uint64_t v) {
  char buf[24];
  int n = std::snprintf(buf, sizeof(buf), "%llu", static_cast<unsigned long long>(v));
  out.insert(out.end(), buf, buf + n);
}

void appendDouble(std::vector<uint8_t>& out, double v) {
  char buf[32];
#ifdef CRUSTFILL_HAVE_DOUBLE_TO_CHARS
  auto r = std::to_chars(buf, buf + sizeof(buf), v);
  out.insert(out.end(), buf, r.ptr);
#else
  int n = std::snprintf(buf, sizeof(buf), "%.17g", v);
  out.insert(out.end(), buf, buf + n);
#endif
}

void appendVertexLines(std::vector<uint8_t>& out, const Mesh& mesh, std::string_view prefix) {
  out.reserve(out.size() + mesh.xyz.size() * 20);
  for (size_t v = 0; v < mesh.numVertices(); ++v) {
    appendText(out, prefix);
    for (int k = 0; k < 3; ++k) {
      if (k > 0 || !prefix.empty()) out.push_back(' ');
      appendDouble(out, mesh.xyz[3 * v + k]);
    }
    out.push_back('\n');
  }
}

void appendTriangleLines(std::vector<uint8_t>& out, const Mesh& mesh, std::string_view prefix,
                         uint32_t base) {
  out.reserve(out.size() + mesh.tri.size() * 8);
  for (size_t f = 0; f < mesh.numTriangles(); ++f) {
    appendText(out, prefix);
    for (int k = 0; k < 3; ++k) {
      out.push_back(' ');
      appendUnsigned(out, uint64_t(mesh.tri[3 * f + k]) + base);
    }
    out.push_back('\n');
  }
}

// Open addressing over the coordinates' bit patterns; the table holds point
// indices, so no key is copied.
std::vector<uint32_t> exactRepresentatives(const double* xyz, size_t n) {
  std::vector<uint32_t> rep(n);
  size_t capacity = 16;
  while (capacity < 2 * n) capacity *= 2;
  const size_t mask = capacity - 1;
  constexpr uint32_t kEmpty = 0xFFFFFFFFu;
  std::vector<uint32_t> table(capacity, kEmpty);
  for (size_t i = 0; i < n; ++i) {
    uint64_t bits[3];
    std::memcpy(bits, xyz + 3 * i, sizeof(bits));
    uint64_t h = bits[0] * 0x9E3779B97F4A7C15ull;
    h = (h ^ (h >> 29) ^ bits[1]) * 0xBF58476D1CE4E5B9ull;
    h = (h ^ (h >> 31) ^ bits[2]) * 0x94D049BB133111EBull;
    h ^= h >> 32;
    for (size_t slot = size_t(h) & mask;; slot = (slot + 1) & mask) {
      uint32_t j = table[slot];
      if (j == kEmpty) {
        table[slot] = uint32_t(i);
        rep[i] = uint32_t(i);
        break;
      }
      if (std::memcmp(xyz + 3 * size_t(j), xyz + 3 * i, 3 * sizeof(double)) == 0) {
        rep[i] = j;
        break;
      }
    }
  }
  return rep;
}

}  // namespace io

namespace {

bool hasRepeatedIndex(const uint32_t* t) {
  return t[0] == t[1] || t[1] == t[2] || t[0] == t[2];
}

// Keeps the vertices with keep[v] (in order) and re-indexes faces through
// `target` (old vertex -> old representative); a face is dropped when
// `dropFace` says so.
void compactMesh(Mesh& mesh, const std::vector<uint32_t>& target, const std::vector<bool>& keep,
                 const std::vector<bool>& dropFace) {
  const size_t nv = mesh.numVertices();
  std::vector<uint32_t> newIndex(nv, 0);
  size_t next = 0;
  for (size_t v = 0; v < nv; ++v) {
    if (!keep[v]) continue;
    newIndex[v] = uint32_t(next);
    if (next != v)
      for (int k = 0; k < 3; ++k) mesh.xyz[3 * next + k] = mesh.xyz[3 * v + k];
    ++next;
  }
  mesh.xyz.resize(3 * next);
  size_t f2 = 0;
  for (size_t f = 0; f < mesh.numTriangles(); ++f) {
    if (dropFace[f]) continue;
    for (int k = 0; k < 3; ++k) mesh.tri[3 * f2 + k] = newIndex[target[mesh.tri[3 * f + k]]];
    ++f2;
  }
  mesh.tri.resize(3 * f2);
}

Result finishRead(io::ParsedMesh& parsed, const std::string& name, const ReadOptions& options,
                  Mesh& out, ReadReport& report) {
  Mesh& mesh = parsed.mesh;
  report.pointsRead = parsed.pointsRead;
  report.facesRead = parsed.facesRead;
  report.trianglesCreated = parsed.mesh.numTriangles() + parsed.degenerateFacesRemoved;
  report.degenerateFacesRemoved = parsed.degenerateFacesRemoved;
  report.cornersWelded = parsed.cornersWelded;
  const size_t nv = mesh.numVertices();
  const size_t nf = mesh.numTriangles();

  // 1. Non-finite coordinates.
  std::vector<bool> finite(nv, true);
  size_t firstBad = nv;
  for (size_t v = 0; v < nv; ++v) {
    const double* p = &mesh.xyz[3 * v];
    if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]))) {
      finite[v] = false;
      ++report.nonFinite;
      if (firstBad == nv) firstBad = v;
    }
  }
  if (report.nonFinite > 0 && !options.dropNonFinite) {
    return Result::failure(Status::NonFiniteInput,
                           name + ": " + std::to_string(report.nonFinite) + " of " +
                               std::to_string(nv) +
                               " vertices have non-finite coordinates (NaN or infinity; the "
                               "first is vertex " +
                               std::to_string(firstBad) +
                               ", counting from 0); drop them with the drop-nonfinite option");
  }
  if (report.nonFinite > 0) {
    std::vector<uint32_t> identity(nv);
    for (size_t v = 0; v < nv; ++v) identity[v] = uint32_t(v);
    std::vector<bool> drop(nf, false);
    for (size_t f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k) drop[f] = drop[f] || !finite[mesh.tri[3 * f + k]];
    for (size_t f = 0; f < nf; ++f) report.nonFiniteFacesDropped += drop[f];
    compactMesh(mesh, identity, finite, drop);
  }

  // 2. Exact duplicates.
  if (options.mergeDuplicates && mesh.numVertices() > 1) {
    const size_t n = mesh.numVertices();
    std::vector<uint32_t> rep = io::exactRepresentatives(mesh.xyz.data(), n);
    std::vector<bool> keep(n);
    for (size_t v = 0; v < n; ++v) {
      keep[v] = rep[v] == v;
      report.duplicatesMerged += !keep[v];
    }
    if (report.duplicatesMerged > 0) {
      const size_t m = mesh.numTriangles();
      std::vector<bool> drop(m, false);
      for (size_t f = 0; f < m; ++f) {
        const uint32_t* t = &mesh.tri[3 * f];
        const uint32_t r[3] = {rep[t[0]], rep[t[1]], rep[t[2]]};
        drop[f] = !hasRepeatedIndex(t) && hasRepeatedIndex(r);
        report.degenerateFacesRemoved += drop[f];
      }
      compactMesh(mesh, rep, keep, drop);
    }
  }

  // 3. Point cloud.
  if (!options.readFaces) mesh.tri.clear();

  if (mesh.numVertices() == 0) {
    if (report.nonFinite > 0)
      return Result::failure(Status::EmptyInput, name + ": no vertices left: all " +
                                                     std::to_string(report.nonFinite) +
                                                     " were non-finite and dropped");
    return Result::failure(Status::EmptyInput, name + ": the file holds no vertices");
  }
  out = std::move(mesh);
  return Result::success();
}

std::string lowerExtension(const std::string& path) {
  size_t slash = path.find_last_of("/\\");
  size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot);
  for (char& c : ext)
    if (c >= 'A' && c <= 'Z') c = char(c - 'A' + 'a');
  return ext;
}

Result unknownFormat(const std::string& path) {
  std::string ext = lowerExtension(path);
  return Result::failure(
      Status::UnknownFormat,
      path + ": " +
          (ext.empty() ? std::string("no file extension") : "unknown extension '" + ext + "'") +
          " (expected .xyz, .txt, .csv, .pts, .ply, .obj, .off or .stl)");
}

}  // namespace

FileFormat formatFromPath(const std::string& path) {
  const std::string ext = lowerExtension(path);
  if (ext == ".xyz" || ext == ".txt" || ext == ".csv" || ext == ".pts") return FileFormat::Xyz;
  if (ext == ".ply") return FileFormat::Ply;
  if (ext == ".obj") return FileFormat::Obj;
  if (ext == ".off") return FileFormat::Off;
  if (ext == ".stl") return FileFormat::Stl;
  return FileFormat::Unknown;
}

const char* formatName(FileFormat f) {
  switch (f) {
    case FileFormat::Xyz:
      return "xyz";
    case FileFormat::Ply:
      return "ply";
    case FileFormat::Obj:
      return "obj";
    case FileFormat::Off:
      return "off";
    case FileFormat::Stl:
      return "stl";
    case FileFormat::Unknown:
      break;
  }
  return "unknown";
}

Result readMesh(const uint8_t* data, size_t size, FileFormat format, const std::string& name,
                const ReadOptions& options, Mesh& out, ReadReport* report) {
  out = Mesh();
  ReadReport local;
  ReadReport& rep = report ? *report : local;
  rep = ReadReport();
  rep.format = format;
  if (data == nullptr && size > 0)
    return Result::failure(Status::InvalidArgument, name + ": null data with nonzero size");
  if (format == FileFormat::Unknown)
    return Result::failure(Status::UnknownFormat, name + ": unknown file format");
  if (size == 0) return Result::failure(Status::EmptyInput, name + ": the file is empty");
  try {
    io::ParsedMesh parsed;
    Result r;
    switch (format) {
      case FileFormat::Xyz:
        r = io::readXyz(data, size, name, parsed);
        break;
      case FileFormat::Ply:
        r = io::readPly(data, size, name, parsed);
        break;
      case FileFormat::Obj:
        r = io::readObj(data, size, name, parsed);
        break;
      case FileFormat::Off:
        r = io::readOff(data, size, name, parsed);
        break;
      case FileFormat::Stl:
        r = io::readStl(data, size, name, parsed);
        break;
      case FileFormat::Unknown:
        break;
    }
    if (!r.ok()) return r;
    return finishRead(parsed, name, options, out, rep);
  } catch (const std::bad_alloc&) {
    out = Mesh();
    return Result::failure(Status::OutOfMemory, name + ": out of memory while reading");
  }
}

Result readMeshFile(const std::string& path, const ReadOptions& options, Mesh& out,
                    ReadReport* report) {
  out = Mesh();
  if (report) *report = ReadReport();
  const FileFormat format = formatFromPath(path);
  if (format == FileFormat::Unknown) return unknownFormat(path);
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (!file)
    return Result::failure(Status::IoError,
                           path + ": cannot open for reading: " + std::strerror(errno));
  // The buffer is not zero-filled first: for a file of tens of megabytes
  // that pass costs as much as parsing it.
  std::unique_ptr<uint8_t[]> bytes;
  size_t size = 0, capacity = 0;
  Result r;
  try {
    // Room for the whole file plus one byte when its size is known (a regular
    // file), so one fread reads it and the next one sees the end; doubling
    // for whatever else (pipes, files that grow).
    struct stat info;
    if (fstat(fileno(file), &info) == 0) {
      if (S_ISDIR(info.st_mode)) {
        std::fclose(file);
        return Result::failure(Status::IoError, path + ": is a directory, not a file");
      }
      if (S_ISREG(info.st_mode) && info.st_size > 0) capacity = size_t(info.st_size) + 1;
    }
    capacity = std::max<size_t>(capacity, 1 << 16);
    bytes.reset(new uint8_t[capacity]);
    for (;;) {
      if (size == capacity) {
        std::unique_ptr<uint8_t[]> grown(new uint8_t[2 * capacity]);
        std::memcpy(grown.get(), bytes.get(), size);
        bytes = std::move(grown);
        capacity *= 2;
      }
      const size_t got = std::fread(bytes.get() + size, 1, capacity - size, file);
      if (got == 0) break;
      size += got;
    }
    if (std::ferror(file))
      r = Result::failure(Status::IoError, path + ": read error: " + std::strerror(errno));
  } catch (const std::bad_alloc&) {
    r = Result::failure(Status::OutOfMemory, path + ": out of memory while reading the file");
  }
  std::fclose(file);
  if (!r.ok()) return r;
  return readMesh(bytes.get(), size, format, path, options, out, report);
}

Result writeMesh(const Mesh& mesh, FileFormat format, const WriteOptions& options,
                 std::vector<uint8_t>& out) {
  out.clear();
  if (mesh.xyz.size() % 3 != 0)
    return Result::failure(
        Status::InvalidArgument,
        "mesh.xyz has " + std::to_string(mesh.xyz.size()) + " entries, not a multiple of 3");
  if (mesh.tri.size() % 3 != 0)
    return Result::failure(
        Status::InvalidArgument,
        "mesh.tri has " + std::to_string(mesh.tri.size()) + " entries, not a multiple of 3");
  const size_t nv = mesh.numVertices();
  if (Result r = checkTriangleIndices(mesh.tri.data(), mesh.numTriangles(), nv); !r.ok())
    return r;
  if (format == FileFormat::Stl && mesh.numTriangles() == 0 && nv > 0)
    return Result::failure(Status::InvalidArgument,
                           "STL stores only triangles and the mesh has none (a point cloud): "
                           "write .ply, .xyz, .obj or .off instead");
  try {
    switch (format) {
      case FileFormat::Xyz:
        io::writeXyz(mesh, out);
        break;
      case FileFormat::Ply:
        io::writePly(mesh, options.asciiPly, out);
        break;
      case FileFormat::Obj:
        io::writeObj(mesh, out);
        break;
      case FileFormat::Off:
        io::writeOff(mesh, out);
        break;
      case FileFormat::Stl:
        io::writeStl(mesh, out);
        break;
      case FileFormat::Unknown:
        return Result::failure(Status::UnknownFormat, "cannot write an unknown file format");
    }
  } catch (const std::bad_alloc&) {
    out.clear();
    return Result::failure(Status::OutOfMemory, "out of memory while writing");
  }
  return Result::success();
}

Result writeMeshFile(const std::string& path, const Mesh& mesh, const WriteOptions& options) {
  const FileFormat format = formatFromPath(path);
  if (format == FileFormat::Unknown) return unknownFormat(path);
  std::vector<uint8_t> bytes;
  Result r = writeMesh(mesh, format, options, bytes);
  if (!r.ok()) return Result::failure(r.status, path + ": " + r.message);
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (!file)
    return Result::failure(Status::IoError,
                           path + ": cannot open for writing: " + std::strerror(errno));
  size_t written = bytes.empty() ? 0 : std::fwrite(bytes.data(), 1, bytes.size(), file);
  bool failed = written != bytes.size();
  failed = (std::fclose(file) != 0) || failed;
  if (failed) return Result::failure(Status::IoError, path + ": write failed");
  return Result::success();
}

}  // namespace crustfill
