// Readers and writers: round trips through every format, the parsing
// features of each reader on small inline files, and the error messages
// (which must name the file, the line or byte offset, and what was expected).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "crustfill/crustfill.h"
#include "io_binary.h"
#include "io_text.h"
#include "test_meshes.h"

using namespace crustfill;
using crustfill::testing::makeIcosphere;
using crustfill::testing::makeTorus;

namespace {

std::vector<uint8_t> bytesOf(const std::string& s) {
  return {s.begin(), s.end()};
}

Result readText(const std::string& text, FileFormat f, Mesh& m, ReadReport* rep = nullptr,
                ReadOptions opt = {}) {
  std::vector<uint8_t> b = bytesOf(text);
  return readMesh(b.data(), b.size(), f, "test.in", opt, m, rep);
}

bool sameBits(double a, double b) {
  return std::memcmp(&a, &b, sizeof(double)) == 0;
}

// A torus whose coordinates use all 53 significand bits, plus a few
// extreme values, so that ascii round trips must print enough digits.
Mesh hardMesh() {
  Mesh m = makeTorus(12, 8);
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> jitter(-1e-3, 1e-3);
  for (double& c : m.xyz) c += jitter(rng);
  // Extreme magnitudes on a few vertices (topology does not care).
  const double extremes[] = {5e-324, 1.7976931348623157e308, -2.2250738585072014e-308, -0.0, 1e23,
                             0.1,    123456789012345678.0,   4.9406564584124654e-320};
  for (size_t i = 0; i < sizeof(extremes) / sizeof(double); ++i) m.xyz[3 * i + 1] = extremes[i];
  return m;
}

void expectSameMesh(const Mesh& a, const Mesh& b) {
  ASSERT_EQ(a.xyz.size(), b.xyz.size());
  ASSERT_EQ(a.tri, b.tri);
  for (size_t i = 0; i < a.xyz.size(); ++i)
    ASSERT_TRUE(sameBits(a.xyz[i], b.xyz[i]))
        << "coordinate " << i << ": " << a.xyz[i] << " vs " << b.xyz[i];
}

Mesh roundTrip(const Mesh& m, FileFormat f, bool ascii = false) {
  std::vector<uint8_t> bytes;
  WriteOptions wo;
  wo.asciiPly = ascii;
  Result w = writeMesh(m, f, wo, bytes);
  EXPECT_TRUE(w.ok()) << w.message;
  Mesh back;
  ReadReport rep;
  Result r = readMesh(bytes.data(), bytes.size(), f, "roundtrip", ReadOptions(), back, &rep);
  EXPECT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(rep.duplicatesMerged, 0u);
  return back;
}

}  // namespace

// ---------------------------------------------------------------------------
// Round trips
// ---------------------------------------------------------------------------

TEST(IoRoundTrip, BinaryPlyIsBitExact) {
  Mesh m = hardMesh();
  expectSameMesh(m, roundTrip(m, FileFormat::Ply));
  std::vector<uint8_t> a, b;
  ASSERT_TRUE(writeMesh(m, FileFormat::Ply, {}, a).ok());
  ASSERT_TRUE(writeMesh(roundTrip(m, FileFormat::Ply), FileFormat::Ply, {}, b).ok());
  EXPECT_EQ(a, b);
}

TEST(IoRoundTrip, AsciiFormatsReadBackExactly) {
  Mesh m = hardMesh();
  expectSameMesh(m, roundTrip(m, FileFormat::Ply, /*ascii=*/true));
  expectSameMesh(m, roundTrip(m, FileFormat::Obj));
  expectSameMesh(m, roundTrip(m, FileFormat::Off));
}

TEST(IoRoundTrip, XyzKeepsVerticesOnly) {
  Mesh m = hardMesh();
  Mesh back = roundTrip(m, FileFormat::Xyz);
  Mesh cloud;
  cloud.xyz = m.xyz;
  expectSameMesh(cloud, back);
}

TEST(IoRoundTrip, StlStoresFloatsAndRoundTripsThemBitExactly) {
  Mesh m = makeIcosphere(2);
  // The reference: coordinates rounded to float, as STL stores them.
  Mesh rounded = m;
  for (double& c : rounded.xyz) c = double(float(c));
  Mesh back = roundTrip(m, FileFormat::Stl);
  // Welding numbers vertices in order of first use by a facet.
  ASSERT_EQ(back.numVertices(), m.numVertices());
  ASSERT_EQ(back.numTriangles(), m.numTriangles());
  for (size_t f = 0; f < m.numTriangles(); ++f)
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k)
        ASSERT_TRUE(
            sameBits(back.xyz[3 * back.tri[3 * f + c] + k], rounded.xyz[3 * m.tri[3 * f + c] + k]));
  std::vector<uint8_t> a, b;
  ASSERT_TRUE(writeMesh(back, FileFormat::Stl, {}, a).ok());
  Mesh again = roundTrip(back, FileFormat::Stl);
  expectSameMesh(back, again);
  ASSERT_TRUE(writeMesh(again, FileFormat::Stl, {}, b).ok());
  EXPECT_EQ(a, b);
}

TEST(IoRoundTrip, FilesOnDisk) {
  Mesh m = makeTorus(10, 6);
  const std::string dir = ::testing::TempDir();
  for (const char* ext : {".ply", ".obj", ".off", ".stl", ".xyz", ".PLY"}) {
    const std::string path = dir + "/crustfill_io_test" + ext;
    ASSERT_TRUE(writeMeshFile(path, m, {}).ok()) << ext;
    Mesh back;
    ReadReport rep;
    Result r = readMeshFile(path, {}, back, &rep);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_EQ(back.numVertices(), m.numVertices()) << ext;
    EXPECT_EQ(back.numTriangles(), std::string(ext) == ".xyz" ? 0 : m.numTriangles()) << ext;
    std::remove(path.c_str());
  }
}

TEST(IoRoundTrip, MeshReadAsCloudKeepsVertices) {
  Mesh m = makeIcosphere(1);
  std::vector<uint8_t> bytes;
  ASSERT_TRUE(writeMesh(m, FileFormat::Off, {}, bytes).ok());
  ReadOptions cloud;
  cloud.readFaces = false;
  Mesh back;
  ASSERT_TRUE(readMesh(bytes.data(), bytes.size(), FileFormat::Off, "c", cloud, back).ok());
  EXPECT_EQ(back.xyz, m.xyz);
  EXPECT_TRUE(back.tri.empty());
}

// ---------------------------------------------------------------------------
// Number parsing
// ---------------------------------------------------------------------------

TEST(IoNumbers, MatchesCorrectlyRoundedStrtod) {
  std::mt19937_64 rng(7);
  char buf[64];
  for (int i = 0; i < 20000; ++i) {
    uint64_t bits = rng();
    double v;
    std::memcpy(&v, &bits, sizeof(v));
    if (!std::isfinite(v)) continue;
    const char* fmts[] = {"%.17g", "%.6g", "%.3f", "%.15e", "%.1e", "%.20g"};
    for (const char* fmt : fmts) {
      std::snprintf(buf, sizeof(buf), fmt,
                    (i % 3 == 0) ? v : std::ldexp(double(bits % 100000), -int(i % 40)));
      double expected = std::strtod(buf, nullptr), got;
      ASSERT_TRUE(io::parseDouble(buf, got)) << buf;
      ASSERT_TRUE(sameBits(expected, got)) << buf;
    }
  }
  const char* tricky[] = {
      "1e23",
      "9007199254740993",
      "9007199254740992",
      "0.1",
      "-0",
      "2.2250738585072011e-308",
      "4.9e-324",
      "1e-400",
      "1e400",
      ".5",
      "5.",
      "-.5e-3",
      "+7",
      "00012.5000",
      "123456789012345678901234567890",
      "0.000000000000000000000000000001",
      "1E+2",
      "17976931348623158079372897140530341507993413271003782693617377898044496829276475094664901797"
      "75872070963302864166928879109465555478519404026306574886715058206819089020007083836762738548"
      "45817711531764475730270069855571366959622842914819860834936475292719074168444365510704342711"
      "559699508093042880177904174497791."
      "9999999999999999999999999999999999999999999999999999999999999999999999"};
  for (const char* t : tricky) {
    double got;
    ASSERT_TRUE(io::parseDouble(t, got)) << t;
    EXPECT_TRUE(sameBits(std::strtod(t, nullptr), got)) << t;
  }
  double v;
  EXPECT_TRUE(io::parseDouble("NaN", v) && std::isnan(v));
  EXPECT_TRUE(io::parseDouble("-inf", v) && std::isinf(v) && v < 0);
  EXPECT_TRUE(io::parseDouble("Infinity", v) && std::isinf(v));
  for (const char* bad : {"", "1e", "e5", ".", "+", "-", "0x10", "1.2.3", "--1", "1e+", "1,5",
                          "nan(1)", "infinit", "1d5", " 1", "1 "})
    EXPECT_FALSE(io::parseDouble(bad, v)) << "'" << bad << "'";
  int64_t n;
  EXPECT_TRUE(io::parseInt64("-9223372036854775808", n) && n == INT64_MIN);
  EXPECT_FALSE(io::parseInt64("9223372036854775808", n));
  EXPECT_FALSE(io::parseInt64("12a", n));
}

// ---------------------------------------------------------------------------
// xyz / txt / csv / pts
// ---------------------------------------------------------------------------

TEST(IoXyz, SeparatorsCommentsExtraColumnsAndLineEnds) {
  Mesh m;
  ReadReport rep;
  Result r = readText(
      "# a comment\r\n"
      "// another comment\n"
      "\n"
      "1 2 3\n"
      "4,5,6,0.1,0.2,0.3,255,255,0\n"
      "  7 ;\t8 ; 9   # trailing comment\r"
      "1e1, -2.5e-1 ,  .5 intensity-is-ignored\n"
      "   \n",
      FileFormat::Xyz, m, &rep);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(m.xyz, (std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, -0.25, 0.5}));
  EXPECT_EQ(rep.pointsRead, 4u);
  EXPECT_EQ(rep.format, FileFormat::Xyz);
}

TEST(IoXyz, PtsCountLinesAndCsvHeader) {
  Mesh m;
  ASSERT_TRUE(
      readText("2\n0 0 0 10 255 0 0\n1 1 1 10 255 0 0\n1\n2 2 2\n", FileFormat::Xyz, m).ok());
  EXPECT_EQ(m.numVertices(), 3u);
  ASSERT_TRUE(readText("x,y,z,nx,ny,nz\n1,2,3,0,0,1\n", FileFormat::Xyz, m).ok());
  EXPECT_EQ(m.xyz, (std::vector<double>{1, 2, 3}));
  Result r = readText("3\n0 0 0\n1 1 1\n", FileFormat::Xyz, m);
  EXPECT_EQ(r.status, Status::ParseError);
  EXPECT_NE(r.message.find("test.in:1:"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("declare 3 points but the file holds 2"), std::string::npos)
      << r.message;
}

TEST(IoXyz, NonNumericTokenNamesLineAndToken) {
  Mesh m;
  Result r = readText("1 2 3\n4 5 6\n7 abc 9\n", FileFormat::Xyz, m);
  EXPECT_EQ(r.status, Status::ParseError);
  EXPECT_NE(r.message.find("test.in:3:"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("'abc'"), std::string::npos) << r.message;
  EXPECT_TRUE(m.xyz.empty());
  r = readText("1 2\n", FileFormat::Xyz, m);
  EXPECT_NE(r.message.find("test.in:1: expected 3 coordinates"), std::string::npos) << r.message;
}

// Files of several MB are parsed in ranges of whole lines on several threads
// (io_xyz.cpp): the points, the header rule (first line with a token, here
// after 1.2 MB of comments), line numbers in messages and the count check
// must be those of one pass from the start, whatever the line ends.
TEST(IoXyz, LargeFileReadInRangesAsInOnePass) {
  std::string text;
  size_t line = 0;
  auto add = [&](const std::string& s, const char* end) {
    text += s;
    text += end;
    ++line;
  };
  while (text.size() < 1200000) add("# comment line that only takes up room", "\n");
  add("x y z", "\r\n");
  const size_t headerLine = line;
  std::vector<double> want;
  for (int i = 0; i < 150000; ++i) {
    if (i % 50000 == 0) add("50000", "\n");
    add(std::to_string(i) + " " + std::to_string(i) + ".5, -" + std::to_string(i),
        i % 3 == 0 ? "\r\n" : (i % 3 == 1 ? "\n" : "\r"));
    want.insert(want.end(), {double(i), i + 0.5, -double(i)});
  }
  ASSERT_GT(text.size(), size_t(3) << 20);
  Mesh m;
  ReadReport rep;
  Result r = readText(text, FileFormat::Xyz, m, &rep);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(m.xyz, want);
  EXPECT_EQ(rep.pointsRead, 150000u);
  // A second header-like line is not a header: an error on its line.
  const size_t badLine = line + 1;
  std::string bad = text + "1 2 3\n" + "4 5 6\n";
  bad.insert(text.size(), "x y z\n");
  r = readText(bad, FileFormat::Xyz, m);
  EXPECT_NE(r.message.find("test.in:" + std::to_string(badLine) + ": expected a number for x"),
            std::string::npos)
      << r.message;
  // The count check names the first count line (after the header).
  r = readText(text + "7 8 9\n", FileFormat::Xyz, m);
  EXPECT_NE(r.message.find("test.in:" + std::to_string(headerLine + 1) +
                           ": the point count lines declare 150000 points but the file holds "
                           "150001"),
            std::string::npos)
      << r.message;
}

// ---------------------------------------------------------------------------
// PLY
// ---------------------------------------------------------------------------

namespace {

// Builds a binary PLY body: values appended in a chosen byte order.
struct PlyBytes {
  bool big;
  std::vector<uint8_t> data;
  template <typename T>
  void put(T v) {
    if (big == io::kHostLittleEndian) v = io::byteSwapped(v);
    size_t at = data.size();
    data.resize(at + sizeof(T));
    std::memcpy(data.data() + at, &v, sizeof(T));
  }
};

std::string plyHeader(const char* format) {
  return std::string("ply\r\nformat ") + format +
         " 1.0\r\ncomment made by io_test\r\nobj_info nothing\r\n"
         "element vertex 4\r\nproperty uchar red\r\nproperty float z\r\nproperty double y\r\n"
         "property list uchar int junk\r\nproperty float x\r\n"
         "element edge 1\r\nproperty int vertex1\r\nproperty int vertex2\r\n"
         "element face 2\r\nproperty short tag\r\nproperty list ushort uint vertex_index\r\n"
         "end_header\r\n";
}

Result readBinaryPlyFixture(bool big, Mesh& m) {
  PlyBytes b{big, bytesOf(plyHeader(big ? "binary_big_endian" : "binary_little_endian"))};
  const double pts[4][3] = {{0, 0, 0}, {1, 0, 0.5}, {1, 1, 0.25}, {0, 1, 0.125}};
  for (int v = 0; v < 4; ++v) {
    b.put<uint8_t>(200);
    b.put<float>(float(pts[v][2]));
    b.put<double>(pts[v][1]);
    b.put<uint8_t>(uint8_t(v));  // list of v ints, skipped
    for (int i = 0; i < v; ++i) b.put<int32_t>(-i);
    b.put<float>(float(pts[v][0]));
  }
  b.put<int32_t>(0);
  b.put<int32_t>(1);
  b.put<int16_t>(-7);  // quad
  b.put<uint16_t>(4);
  for (uint32_t i : {0u, 1u, 2u, 3u}) b.put<uint32_t>(i);
  b.put<int16_t>(9);  // triangle
  b.put<uint16_t>(3);
  for (uint32_t i : {0u, 2u, 1u}) b.put<uint32_t>(i);
  b.data.push_back('\n');  // a trailing line end is tolerated
  return readMesh(b.data.data(), b.data.size(), FileFormat::Ply, "t.ply", {}, m);
}

}  // namespace

TEST(IoPly, BinaryBothEndiansAnyPropertyOrderListsAndOtherElements) {
  for (bool big : {false, true}) {
    Mesh m;
    Result r = readBinaryPlyFixture(big, m);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_EQ(m.xyz, (std::vector<double>{0, 0, 0, 1, 0, 0.5, 1, 1, 0.25, 0, 1, 0.125}));
    // The quad is fanned from its first vertex.
    EXPECT_EQ(m.tri, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 0, 2, 1}));
  }
}

TEST(IoPly, AsciiWithExtraPropertiesAndFaces) {
  const std::string text =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
      "property double z\nproperty float nx\nproperty uchar red\n"
      "element face 1\nproperty list uchar int vertex_indices\nproperty uchar flags\n"
      "end_header\n0 0 0 1 255\n1 0 0 1 255\n0 1 0 1 255\n3 0 1 2 7\n";
  Mesh m;
  ReadReport rep;
  ASSERT_TRUE(readText(text, FileFormat::Ply, m, &rep).ok());
  EXPECT_EQ(m.numVertices(), 3u);
  EXPECT_EQ(m.tri, (std::vector<uint32_t>{0, 1, 2}));
  EXPECT_EQ(rep.facesRead, 1u);
}

TEST(IoPly, ErrorsNameLineOrOffset) {
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  Mesh m;
  Result r = readText(head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", FileFormat::Ply, m);
  EXPECT_EQ(r.status, Status::ParseError);
  EXPECT_NE(r.message.find("test.in:13:"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("vertex index 3 out of range"), std::string::npos) << r.message;
  r = readText(head + "0 0 0\n1 0 0\n", FileFormat::Ply, m);
  EXPECT_NE(r.message.find("unexpected end of file in vertex 2 of 3"), std::string::npos)
      << r.message;
  r = readText(head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n5 5 5\n", FileFormat::Ply, m);
  EXPECT_NE(r.message.find("test.in:14: data continues after the last element"), std::string::npos)
      << r.message;
  r = readText(head + "0 0 0\n1 zz 0\n", FileFormat::Ply, m);
  EXPECT_NE(r.message.find("test.in:11: expected a number for property 'y' of vertex 1 of 3"),
            std::string::npos)
      << r.message;
  r = readText("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n",
               FileFormat::Ply, m);
  EXPECT_NE(r.message.find("no property 'y'"), std::string::npos) << r.message;
  r = readText("plx\n", FileFormat::Ply, m);
  EXPECT_NE(r.message.find("test.in:1: expected the PLY magic line"), std::string::npos);

  // Binary: truncation and counts the file cannot hold.
  std::string bin =
      "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty double x\n"
      "property double y\nproperty double z\nend_header\n";
  std::vector<uint8_t> b = bytesOf(bin);
  const size_t headerBytes = b.size();
  b.resize(b.size() + 40, 0);  // 40 of the 48 bytes
  r = readMesh(b.data(), b.size(), FileFormat::Ply, "t.ply", {}, m);
  EXPECT_EQ(r.status, Status::ParseError);
  EXPECT_NE(r.message.find("t.ply: byte offset " + std::to_string(headerBytes + 40)),
            std::string::npos)
      << r.message;
  EXPECT_NE(r.message.find("truncated"), std::string::npos) << r.message;
  b = bytesOf(
      "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty double x\n"
      "property double y\nproperty double z\nend_header\n");
  b.resize(b.size() + 48, 0);
  r = readMesh(b.data(), b.size(), FileFormat::Ply, "huge.ply", {}, m);
  EXPECT_EQ(r.status, Status::ParseError);
  EXPECT_NE(r.message.find("4000000000 vertex records"), std::string::npos) << r.message;
}

// ---------------------------------------------------------------------------
// OBJ
// ---------------------------------------------------------------------------

TEST(IoObj, CornerFormsNegativeIndicesPolygonsAndIgnoredStatements) {
  const std::string text =
      "# cube corner\nmtllib a.mtl\no thing\ng group\n"
      "v 0 0 0\nv 1 0 0 1.0\nv 1 1 0 0.5 0.5 0.5\nv 0 1 0\n"
      "vt 0 0\nvn 0 0 1\nusemtl red\ns off\n"
      "f 1 2 3\nf 1/1 3/1 4/1\nf 1//1 2//1 3//1\nf -4/1/1 -3/1/1 -2/1/1 -1/1/1\nl 1 2\n";
  Mesh m;
  ReadReport rep;
  Result r = readText(text, FileFormat::Obj, m, &rep);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(m.numVertices(), 4u);
  EXPECT_EQ(rep.facesRead, 4u);
  EXPECT_EQ(rep.trianglesCreated, 5u);
  EXPECT_EQ(m.tri, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 0, 1, 2, 0, 1, 2, 0, 2, 3}));
}

TEST(IoObj, IndexErrors) {
  Mesh m;
  Result r = readText("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n", FileFormat::Obj, m);
  EXPECT_NE(r.message.find("test.in:4: vertex index 0"), std::string::npos) << r.message;
  r = readText("v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 3\nf 1 2 9\n", FileFormat::Obj, m);
  EXPECT_NE(r.message.find("test.in:6: vertex index 9 out of range (the file has 3 vertices)"),
            std::string::npos)
      << r.message;
  r = readText("v 0 0 0\nf -1 -2 -3\n", FileFormat::Obj, m);
  EXPECT_NE(r.message.find("test.in:2: relative vertex index -2"), std::string::npos) << r.message;
  r = readText("v 0 0 0\nv 1 0 0\nf 1 2\n", FileFormat::Obj, m);
  EXPECT_NE(r.message.find("at least 3 vertices"), std::string::npos) << r.message;
  r = readText("v 0 0 0\nv 1 x 0\n", FileFormat::Obj, m);
  EXPECT_NE(r.message.find("test.in:2: expected a number for y, found 'x'"), std::string::npos)
      << r.message;
}

// ---------------------------------------------------------------------------
// OFF
// ---------------------------------------------------------------------------

TEST(IoOff, HeaderVariantsExtraColumnsAndComments) {
  Mesh m;
  ASSERT_TRUE(readText("COFF\n# colours follow\n4 2 0\n0 0 0 255 0 0 255\n1 0 0 255 0 0 255\n"
                       "1 1 0 255 0 0 255\n\n0 1 0 255 0 0 255\n4 0 1 2 3 0.5 0.5 0.5\n"
                       "3 0 2 1\n",
                       FileFormat::Off, m)
                  .ok());
  EXPECT_EQ(m.numVertices(), 4u);
  EXPECT_EQ(m.tri, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 0, 2, 1}));
  ASSERT_TRUE(
      readText("NOFF 3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n", FileFormat::Off, m)
          .ok());
  EXPECT_EQ(m.numTriangles(), 1u);
  ASSERT_TRUE(readText("3 1 3\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", FileFormat::Off, m).ok());
}

TEST(IoOff, CountMismatchesAndBadIndices) {
  Mesh m;
  Result r = readText("OFF\n3 1 0\n0 0 0\n1 0 0\n", FileFormat::Off, m);
  EXPECT_NE(r.message.find("expected vertex 2 of 3"), std::string::npos) << r.message;
  r = readText("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 2\n", FileFormat::Off, m);
  EXPECT_NE(r.message.find("test.in:7: data continues after the last of the 1 faces"),
            std::string::npos)
      << r.message;
  r = readText("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 -1\n", FileFormat::Off, m);
  EXPECT_NE(r.message.find("test.in:6: vertex index -1 out of range"), std::string::npos)
      << r.message;
  r = readText("OFF\n2000000000 1 0\n0 0 0\n", FileFormat::Off, m);
  EXPECT_NE(r.message.find("test.in:2: the header declares 2000000000 vertices"), std::string::npos)
      << r.message;
  r = readText("OFF BINARY\n", FileFormat::Off, m);
  EXPECT_NE(r.message.find("binary OFF is not supported"), std::string::npos) << r.message;
}

// ---------------------------------------------------------------------------
// STL
// ---------------------------------------------------------------------------

TEST(IoStl, AsciiWeldsCornersAndDropsCollapsedFacets) {
  const std::string text =
      "solid two\n"
      " facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 1 0\n"
      "  endloop\n endfacet\n"
      " facet normal 0 0 1\n  outer loop\n   vertex 1 0 0\n   vertex 1 1 0\n   vertex 0 1 0\n"
      "  endloop\n endfacet\n"
      " facet normal 0 0 0\n  outer loop\n   vertex 1 0 0\n   vertex 1 0 0\n   vertex 0 1 0\n"
      "  endloop\n endfacet\n"
      "endsolid two\n";
  Mesh m;
  ReadReport rep;
  Result r = readText(text, FileFormat::Stl, m, &rep);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(m.numVertices(), 4u);
  EXPECT_EQ(m.tri, (std::vector<uint32_t>{0, 1, 2, 1, 3, 2}));
  EXPECT_EQ(rep.pointsRead, 9u);
  EXPECT_EQ(rep.cornersWelded, 5u);
  EXPECT_EQ(rep.degenerateFacesRemoved, 1u);
  r = readText("solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n", FileFormat::Stl, m);
  EXPECT_EQ(r.status, Status::ParseError);
  EXPECT_NE(r.message.find("test.in:5: expected 'vertex' or 'endloop', found the end of the file"),
            std::string::npos)
      << r.message;
}

TEST(IoStl, BinaryDetectedByContentEvenWithSolidHeader) {
  Mesh m = makeIcosphere(0);
  std::vector<uint8_t> b;
  ASSERT_TRUE(writeMesh(m, FileFormat::Stl, {}, b).ok());
  std::memcpy(b.data(), "solid but binary", 16);
  Mesh back;
  Result r = readMesh(b.data(), b.size(), FileFormat::Stl, "s.stl", {}, back);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(back.numTriangles(), 20u);
  EXPECT_EQ(back.numVertices(), 12u);
  b.pop_back();
  r = readMesh(b.data(), b.size(), FileFormat::Stl, "s.stl", {}, back);
  EXPECT_EQ(r.status, Status::ParseError);
  EXPECT_NE(r.message.find("s.stl: byte offset 80: the binary STL header declares 20 triangles"),
            std::string::npos)
      << r.message;
}

// ---------------------------------------------------------------------------
// Shared rules: empty input, unknown extension, non-finite, duplicates
// ---------------------------------------------------------------------------

TEST(IoRules, EmptyAndUnknown) {
  Mesh m;
  for (FileFormat f :
       {FileFormat::Xyz, FileFormat::Ply, FileFormat::Obj, FileFormat::Off, FileFormat::Stl}) {
    Result r = readText("", f, m);
    EXPECT_EQ(r.status, Status::EmptyInput) << formatName(f);
    EXPECT_NE(r.message.find("test.in"), std::string::npos);
  }
  Result r = readText("# only a comment\n", FileFormat::Xyz, m);
  EXPECT_EQ(r.status, Status::EmptyInput);
  r = readMeshFile("points.las", {}, m);
  EXPECT_EQ(r.status, Status::UnknownFormat);
  EXPECT_NE(r.message.find("points.las: unknown extension '.las'"), std::string::npos) << r.message;
  r = readMeshFile(::testing::TempDir() + "/does-not-exist.xyz", {}, m);
  EXPECT_EQ(r.status, Status::IoError);
  EXPECT_NE(r.message.find("does-not-exist.xyz: cannot open"), std::string::npos) << r.message;
  const std::string dir = ::testing::TempDir() + "/crustfill_io_test_dir.ply";
  ASSERT_EQ(std::system(("mkdir -p '" + dir + "'").c_str()), 0);
  r = readMeshFile(dir, {}, m);
  EXPECT_EQ(r.status, Status::IoError);
  EXPECT_NE(r.message.find("crustfill_io_test_dir.ply: "), std::string::npos) << r.message;
  std::remove(dir.c_str());
  EXPECT_EQ(formatFromPath("a/b.c/D.Pts"), FileFormat::Xyz);
  EXPECT_EQ(formatFromPath("a.d/noext"), FileFormat::Unknown);
  std::vector<uint8_t> out;
  EXPECT_EQ(writeMesh(Mesh{{0, 0, 0}, {}}, FileFormat::Stl, {}, out).status,
            Status::InvalidArgument);
  EXPECT_EQ(writeMesh(Mesh{{0, 0, 0}, {0, 0, 1}}, FileFormat::Ply, {}, out).status,
            Status::InvalidArgument);
}

TEST(IoRules, NonFiniteRejectedWithCountOrDropped) {
  const std::string off =
      "OFF\n5 3 0\n0 0 0\nnan 0 0\n1 0 0\n0 1 inf\n1 1 0\n3 0 2 4\n3 0 1 2\n3 2 4 3\n";
  Mesh m;
  ReadReport rep;
  Result r = readText(off, FileFormat::Off, m, &rep);
  EXPECT_EQ(r.status, Status::NonFiniteInput);
  EXPECT_NE(r.message.find("2 of 5 vertices have non-finite coordinates"), std::string::npos)
      << r.message;
  EXPECT_EQ(rep.nonFinite, 2u);
  ReadOptions drop;
  drop.dropNonFinite = true;
  r = readText(off, FileFormat::Off, m, &rep, drop);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(m.xyz, (std::vector<double>{0, 0, 0, 1, 0, 0, 1, 1, 0}));
  EXPECT_EQ(m.tri, (std::vector<uint32_t>{0, 1, 2}));
  EXPECT_EQ(rep.nonFinite, 2u);
  EXPECT_EQ(rep.nonFiniteFacesDropped, 2u);
  r = readText("nan 1 2\n", FileFormat::Xyz, m, &rep, drop);
  EXPECT_EQ(r.status, Status::EmptyInput);
}

TEST(IoRules, ExactDuplicatesMergedAndCounted) {
  // Vertex 3 repeats vertex 1 bit for bit; -0.0 is not 0.0.
  const std::string off =
      "OFF\n6 3 0\n0 0 0\n1 0 0\n0 1 0\n1 0 0\n-0 0 0\n1 1 0\n3 0 1 2\n3 3 5 2\n3 1 3 5\n";
  Mesh m;
  ReadReport rep;
  ASSERT_TRUE(readText(off, FileFormat::Off, m, &rep).ok());
  EXPECT_EQ(rep.duplicatesMerged, 1u);
  EXPECT_EQ(rep.degenerateFacesRemoved, 1u);  // (1, 3, 5) collapses to (1, 1, 5)
  EXPECT_EQ(m.numVertices(), 5u);
  EXPECT_EQ(m.tri, (std::vector<uint32_t>{0, 1, 2, 1, 4, 2}));
  ReadOptions keep;
  keep.mergeDuplicates = false;
  ASSERT_TRUE(readText(off, FileFormat::Off, m, &rep, keep).ok());
  EXPECT_EQ(m.numVertices(), 6u);
  EXPECT_EQ(m.numTriangles(), 3u);
  EXPECT_EQ(rep.duplicatesMerged, 0u);
  // Faces degenerate in the file itself are kept for inspection to see.
  ASSERT_TRUE(
      readText("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 0 1\n", FileFormat::Off, m, &rep).ok());
  EXPECT_EQ(m.numTriangles(), 1u);
}
