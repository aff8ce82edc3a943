// No input may crash or hang a reader. Small valid files of every format and
// encoding are cut at every length, bit-flipped and mutated (deterministic
// seeds), and replaced by garbage; each variant must give a clean Result: ok
// with a well-formed mesh, or a failure with a non-empty message. Run under
// ASan + UBSan in CI, this is also the out-of-bounds check.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "crustfill/crustfill.h"
#include "io_binary.h"
#include "test_meshes.h"

using namespace crustfill;
using namespace std::string_literals;

namespace {

struct Seed {
  std::string name;
  FileFormat format;
  std::vector<uint8_t> bytes;
};

std::vector<uint8_t> bytesOf(const std::string& s) {
  return {s.begin(), s.end()};
}

std::vector<Seed> seeds() {
  Mesh m = crustfill::testing::makeIcosphere(0);
  m.xyz[4] = -0.000123456789;  // a few digits more to parse
  std::vector<Seed> s;
  auto written = [&](const char* name, FileFormat f, bool ascii) {
    WriteOptions wo;
    wo.asciiPly = ascii;
    std::vector<uint8_t> b;
    EXPECT_TRUE(writeMesh(m, f, wo, b).ok());
    s.push_back({name, f, b});
  };
  written("ply-binary", FileFormat::Ply, false);
  written("ply-ascii", FileFormat::Ply, true);
  written("obj", FileFormat::Obj, false);
  written("off", FileFormat::Off, false);
  written("stl-binary", FileFormat::Stl, false);
  written("xyz", FileFormat::Xyz, false);
  s.push_back({"csv", FileFormat::Xyz,
               bytesOf("x,y,z,r,g,b\n1,2,3,255,0,0\n-1.5e3,2,.5,0,0,0\n# c\n4;5;6\n")});
  s.push_back(
      {"pts", FileFormat::Xyz, bytesOf("3\n1 2 3 -1200 8 8 8\n4 5 6 7 8 8 8\n7 8 9 0 1 2 3\n")});
  s.push_back({"stl-ascii", FileFormat::Stl,
               bytesOf("solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
                       "vertex 0 1 0\nendloop\nendfacet\nfacet normal 0 0 1\nouter loop\n"
                       "vertex 1 0 0\nvertex 1 1 0\nvertex 0 1 0\nvertex 0.5 2 0\nendloop\n"
                       "endfacet\nendsolid t\n")});
  s.push_back({"coff", FileFormat::Off,
               bytesOf("COFF 4 2 0\n0 0 0 1 1 1 1\n1 0 0 1 1 1 1\n1 1 0 1 1 1 1\n# c\n"
                       "0 1 0 1 1 1 1\n4 0 1 2 3 9 9 9\n3 0 2 1\n")});
  // Big endian PLY with lists everywhere and odd types.
  {
    std::string h =
        "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty int16 x\n"
        "property list uint8 float n\nproperty double y\nproperty uint z\n"
        "element face 1\nproperty list int int16 vertex_indices\n"
        "element extra 2\nproperty list uint16 char c\nend_header\n";
    std::vector<uint8_t> b = bytesOf(h);
    auto put = [&](auto v) {
      v = io::byteSwapped(v);  // the host is little endian (x86, wasm)
      const uint8_t* p = reinterpret_cast<const uint8_t*>(&v);
      b.insert(b.end(), p, p + sizeof(v));
    };
    for (int v = 0; v < 3; ++v) {
      put(int16_t(v));
      b.push_back(2);
      put(1.5f);
      put(2.5f);
      put(double(v) * 0.25);
      put(uint32_t(7 - v));
    }
    put(int32_t(3));
    for (int16_t i : {0, 1, 2}) put(i);
    for (int e = 0; e < 2; ++e) {
      put(uint16_t(e + 1));
      for (int i = 0; i <= e; ++i) b.push_back(uint8_t('a' + i));
    }
    s.push_back({"ply-big", FileFormat::Ply, b});
  }
  return s;
}

// The contract of every read: ok with a valid mesh, or a named failure.
void checkRead(const std::vector<uint8_t>& bytes, FileFormat f, const ReadOptions& opt,
               const std::string& what) {
  Mesh m;
  ReadReport rep;
  Result r = readMesh(bytes.data(), bytes.size(), f, "fuzz", opt, m, &rep);
  if (!r.ok()) {
    ASSERT_FALSE(r.message.empty()) << what;
    ASSERT_TRUE(m.xyz.empty() && m.tri.empty()) << what;
    return;
  }
  ASSERT_EQ(m.xyz.size() % 3, 0u) << what;
  ASSERT_EQ(m.tri.size() % 3, 0u) << what;
  ASSERT_GT(m.numVertices(), 0u) << what;
  for (uint32_t i : m.tri) ASSERT_LT(i, m.numVertices()) << what;
  for (double c : m.xyz) ASSERT_TRUE(std::isfinite(c)) << what;
  if (!opt.readFaces) ASSERT_TRUE(m.tri.empty()) << what;
  SurfaceReport sr;
  ASSERT_TRUE(
      inspectSurface(m.xyz.data(), m.numVertices(), m.tri.data(), m.numTriangles(), sr).ok())
      << what;
}

ReadOptions optionsFor(size_t i) {
  ReadOptions o;
  o.readFaces = i % 3 != 1;
  o.dropNonFinite = i % 2 == 1;
  o.mergeDuplicates = i % 5 != 2;
  return o;
}

}  // namespace

TEST(IoFuzz, SeedsAreValid) {
  for (const Seed& s : seeds()) {
    Mesh m;
    Result r = readMesh(s.bytes.data(), s.bytes.size(), s.format, s.name, {}, m);
    EXPECT_TRUE(r.ok()) << s.name << ": " << r.message;
    EXPECT_GT(m.numTriangles() + (s.format == FileFormat::Xyz), 0u) << s.name;
  }
}

TEST(IoFuzz, EveryTruncation) {
  for (const Seed& s : seeds())
    for (size_t n = 0; n < s.bytes.size(); ++n) {
      std::vector<uint8_t> cut(s.bytes.begin(), s.bytes.begin() + long(n));
      checkRead(cut, s.format, optionsFor(n), s.name + " cut at " + std::to_string(n));
      if (::testing::Test::HasFatalFailure()) return;
    }
}

TEST(IoFuzz, BitFlips) {
  std::mt19937_64 rng(20261213);
  for (const Seed& s : seeds())
    for (int trial = 0; trial < 1500; ++trial) {
      std::vector<uint8_t> b = s.bytes;
      const int flips = 1 + int(rng() % 4);
      for (int k = 0; k < flips; ++k) b[rng() % b.size()] ^= uint8_t(1u << (rng() % 8));
      checkRead(b, s.format, optionsFor(size_t(trial)),
                s.name + " bit flip trial " + std::to_string(trial));
      if (::testing::Test::HasFatalFailure()) return;
    }
}

TEST(IoFuzz, Mutations) {
  // Splices of bytes that matter to the parsers: separators, signs, digits
  // and the counts that make readers allocate.
  const std::vector<std::string> tokens = {"\n",
                                           "\r",
                                           " ",
                                           ",",
                                           "-",
                                           "+",
                                           ".",
                                           "e",
                                           "#",
                                           "/",
                                           "0",
                                           "9",
                                           "nan",
                                           "inf",
                                           "4000000000",
                                           "-1",
                                           "99999999999999999999",
                                           "1e400",
                                           "\xff",
                                           std::string(1, '\0')};
  std::mt19937_64 rng(42);
  for (const Seed& s : seeds())
    for (int trial = 0; trial < 1500; ++trial) {
      std::vector<uint8_t> b = s.bytes;
      const int edits = 1 + int(rng() % 3);
      for (int k = 0; k < edits; ++k) {
        const size_t at = rng() % (b.size() + 1);
        switch (rng() % 4) {
          case 0: {  // insert a token
            const std::string& t = tokens[rng() % tokens.size()];
            b.insert(b.begin() + long(at), t.begin(), t.end());
            break;
          }
          case 1:  // delete a run
            if (at < b.size())
              b.erase(b.begin() + long(at),
                      b.begin() + long(std::min(b.size(), at + 1 + rng() % 8)));
            break;
          case 2:  // overwrite with a random byte
            if (at < b.size()) b[at] = uint8_t(rng());
            break;
          default:  // duplicate a run (repeats lines, records)
            if (at < b.size()) {
              const size_t len = std::min<size_t>(b.size() - at, 1 + rng() % 40);
              std::vector<uint8_t> run(b.begin() + long(at), b.begin() + long(at + len));
              b.insert(b.begin() + long(at), run.begin(), run.end());
            }
        }
      }
      checkRead(b, s.format, optionsFor(size_t(trial)),
                s.name + " mutation trial " + std::to_string(trial));
      if (::testing::Test::HasFatalFailure()) return;
    }
}

TEST(IoFuzz, AbsurdHeaderCounts) {
  const std::vector<std::pair<FileFormat, std::string>> files = {
      {FileFormat::Ply,
       "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
       "property float y\nproperty float z\nend_header\n\1\2\3\4\5\6\7\10\11\12\13\14"s},
      {FileFormat::Ply,
       "ply\nformat ascii 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\n"
       "property float z\nend_header\n1 2 3\n"},
      {FileFormat::Ply,
       "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\n"
       "property float y\nproperty float z\nelement face 1\n"
       "property list uint uint vertex_indices\nend_header\n"
       "\0\0\0\0\0\0\0\0\0\0\0\0\xff\xff\xff\xff\0\0\0\0"s},
      {FileFormat::Ply,
       "ply\nformat binary_little_endian 1.0\nelement junk 18446744073709551615\n"
       "element vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
       "\0\0\0\0\0\0\0\0\0\0\0\0"s},
      {FileFormat::Ply,
       "ply\nformat ascii 1.0\nelement junk 18446744073709551615\nelement vertex 1\n"
       "property float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n"},
      {FileFormat::Off, "OFF\n4000000000 4000000000 0\n0 0 0\n"},
      {FileFormat::Off, "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4000000000 0 1 2\n"},
      {FileFormat::Stl, std::string(80, 'x') + "\xff\xff\xff\xff" + std::string(50, '\0')},
      {FileFormat::Xyz, "4000000000\n1 2 3\n"},
  };
  for (const auto& [format, text] : files) {
    std::vector<uint8_t> b(text.begin(), text.end());
    Mesh m;
    Result r = readMesh(b.data(), b.size(), format, "absurd", {}, m);
    EXPECT_FALSE(r.ok()) << text;
    EXPECT_FALSE(r.message.empty());
  }
}

TEST(IoFuzz, Garbage) {
  std::mt19937_64 rng(99);
  for (int trial = 0; trial < 3000; ++trial) {
    std::vector<uint8_t> b(size_t(rng() % 300));
    const bool text = trial % 2 == 0;
    for (uint8_t& c : b)
      c = text ? uint8_t("0123456789 .-+eE\n,#vf/\tsolidfacetplyOFF"[rng() % 40]) : uint8_t(rng());
    if (trial % 7 == 0 && b.size() > 84) {  // a plausible binary STL count
      const uint32_t n = uint32_t((b.size() - 84) / 50);
      std::memcpy(b.data() + 80, &n, 4);
    }
    for (FileFormat f :
         {FileFormat::Xyz, FileFormat::Ply, FileFormat::Obj, FileFormat::Off, FileFormat::Stl}) {
      checkRead(b, f, optionsFor(size_t(trial)), "garbage trial " + std::to_string(trial));
      if (::testing::Test::HasFatalFailure()) return;
    }
  }
}
