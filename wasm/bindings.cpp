// embind bindings: flat typed arrays in and out, Status -> JS Error. No
// geometry here. Every output is copied out of the wasm heap (.slice()), so
// JavaScript owns what it receives and no view survives a call. Only free
// functions are bound: JS never holds a C++ object that would need .delete().
// The one state kept between calls is the kept base (reconstructKept,
// keepMesh, fillKept, releaseKept below): a mesh the heap holds so that
// repeated fills of it copy nothing in; JS sees it only through copies.
//
// Inputs are copied into C++ vectors with one TypedArray.prototype.set on a
// view of the vector (the "malloc + HEAPF64.set" recipe of TOOLCHAIN.md done
// from C++), so callers may pass Float64Array, Float32Array or plain arrays.
//
// Errors: a failed Result becomes `throw new Error(message)` with
// `error.status` set to statusName(). The throw happens only after every C++
// object of the call has been destroyed, so the JS exception leaves no wasm
// frame to unwind. std::bad_alloc (malloc failure; the module is built with
// -fwasm-exceptions, wasm/CMakeLists.txt) becomes an "out-of-memory" Error
// that says how much the input needs and how much the browser allows; no C++
// exception escapes a binding (it would reach JS as a WebAssembly.Exception).
// A progress callback that throws unwinds the core with its destructors run
// (wasm exception handling runs the cleanups for a JS exception too: under
// the former -fexceptions it leaked the call's memory), and the callback's
// own exception reaches the caller. The threaded core-mt is built with
// -fexceptions instead (wasm exception handling does not catch there with
// -pthread, wasm/CMakeLists.txt): the same errors, but a throwing progress
// callback leaks the call's memory (the page never throws from one: it
// cancels by terminating the worker).
//
// Not supported: 64-bit seeds above 2^53 (JS numbers).
#include <emscripten/bind.h>
#include <emscripten/heap.h>
#include <emscripten/val.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <cstdint>
#include <memory>
#include <new>
#include <string>
#include <utility>
#include <vector>
#if defined(__EMSCRIPTEN_PTHREADS__)
#include <thread>
#endif

#include <malloc.h>  // mallinfo: the allocator's free bytes
#include <unistd.h>  // sbrk: the heap's break

#include "crustfill/crustfill.h"
#include "parallel.h"  // resolveThreads: what threads() reports

using emscripten::typed_memory_view;
using emscripten::val;

namespace {

using namespace crustfill;

// ---------------------------------------------------------------------------
// Errors
// ---------------------------------------------------------------------------

// Carries a failure out of the C++ part of a binding to the point where it
// is thrown into JS. Only thrown and caught inside this file.
struct BindingError {
  Status status;
  std::string message;
};

[[noreturn]] void fail(Status status, std::string message) {
  throw BindingError{status, std::move(message)};
}

void check(const Result& r) {
  if (!r.ok()) fail(r.status, r.message);
}

// Rough peak heap use per input element of each entry point, for the
// out-of-memory message only (Delaunay: ~6.5 tets per point, 32 bytes of
// vertices and neighbours plus 24 bytes of circumcentre, poles and the
// candidate triangles on top).
constexpr double kBytesPerByteRead = 6.0;
constexpr double kBytesPerPointDelaunay = 450.0;
constexpr double kBytesPerPointReconstruct = 900.0;
constexpr double kBytesPerTriangleMesh = 200.0;
constexpr double kMiB = 1024.0 * 1024.0;

std::string outOfMemoryMessage(double bytesNeeded) {
  const double allowed = static_cast<double>(emscripten_get_heap_max()) / kMiB;
  const double inUse = static_cast<double>(emscripten_get_heap_size()) / kMiB;
  const double needed = std::ceil(std::max(bytesNeeded / kMiB, inUse + 1.0));
  return "out of memory: this cloud needs about " + std::to_string(static_cast<long long>(needed)) +
         " MB; the browser allows " + std::to_string(static_cast<long long>(allowed)) +
         " MB (the wasm heap had grown to " + std::to_string(static_cast<long long>(inUse)) +
         " MB)";
}

// The heap a reconstruction of n points will use at least: kBytesPerPointReserve
// * n more than is in use (its peak, the allocator's break, on the web bench's
// tori of 40k / 200k / 1M points: 1.52 / 1.43 / 1.61 KB per point since the
// renumbering hands its scatter's block to the circumcentres, 1.66 / 1.59 /
// 1.79 before; session 10). The wasm memory grows in steps of at most
// 20% or 96 MB as the stages allocate (Emscripten's emscripten_resize_heap),
// each a memory.grow and new JS views: a fresh 190k-point run grew it 6
// times (90-424 ms of wall time in the grows, Node 20, loaded), and 3 times
// (43-79 ms) with this reservation first, to the same final size (303 MB;
// docs/benchmarks.md "Browser", session 9). Growing maps no page (each is
// mapped, and costs its fault, when a stage first writes it), so an estimate
// above the need costs address space only; a refusal leaves the growth to
// the allocations, as before.
constexpr double kBytesPerPointReserve = 1200.0;

// The allocator's break (every page below it has been written once) and the
// bytes it holds free below it (mallinfo walks its chunks: not for a hot loop).
double heapBreakBytes() {
  return static_cast<double>(reinterpret_cast<uintptr_t>(sbrk(0)));
}
double allocatorFreeBytes() {
  return static_cast<double>(static_cast<unsigned>(mallinfo().fordblks));
}

void reserveHeap(double bytes) {
  const double have = static_cast<double>(emscripten_get_heap_size());
  // In use: the break less what the allocator holds free below it (which a
  // run reuses before it grows the heap: a second file after a first).
  const double used = heapBreakBytes() - allocatorFreeBytes();
  const double want = std::min(used + bytes, static_cast<double>(emscripten_get_heap_max()));
  if (want > have) emscripten_resize_heap(static_cast<size_t>(want));
}

#if defined(__EMSCRIPTEN_PTHREADS__)
// The threaded core (core-mt) writes the pages a reconstruction is about to
// take from above the break once, on a pool thread of their own, while the
// caller's thread runs the Delaunay: each page's first write is a kernel
// trap (a 190k-point run took ~50k of them on the core thread in the
// Delaunay and the poles stage, ~2 us of system CPU each on the bench VM,
// docs/benchmarks.md "Browser", sessions 10 and 11), and a page cannot ask
// V8 for huge pages or MADV_POPULATE_WRITE (what the native build does,
// core/src/prefault.h). Each page gets an atomic add of 0 into its first
// word: a write access that changes no value and, being one indivisible
// read-modify-write, loses no store the run makes to the same word
// meanwhile (fresh heap memory is zero, and dlmalloc clears what calloc
// returns from it anyway). An add, not an OR: V8 compiles i32.atomic.rmw.add
// on x64 to one locked xadd, a single write access and so one fault a page,
// where x64 has no fetch-or and i32.atomic.rmw.or becomes a load and a
// cmpxchg loop: a read fault that maps the zero page, then the write's
// copy-on-write fault (a 190k-point run: 106.7k faults for 53.4k pages and
// 0.17-0.33 s of the toucher's CPU with the OR, 53.4k faults and 0.07-0.12 s
// with the add; docs/benchmarks.md "Browser", session 16). The
// access is volatile: LLVM folds an idempotent relaxed RMW whose result is
// unused into a load, which maps no page for writing
// (tests/js/page-toucher.test.js). Pages go in address order from
// the break, where the allocator takes fresh memory first, so the toucher
// (53k pages in ~0.35 s there) keeps ahead of the Delaunay's growth. It
// must not call anything proxied to the calling thread (stdio is), which is
// busy in the run until it joins. It costs the pages' traps once, on
// another core: a gain only where one is free, and resident memory for the
// estimate's pages a run does not reach (at most kBytesPerPointReserve a
// point in all). The pool has a worker for it (wasm/CMakeLists.txt); it is
// joined when the call ends.
class PageToucher {
 public:
  PageToucher(uintptr_t begin, uintptr_t end) {
    constexpr uintptr_t kPage = 4096;
    begin = (begin + kPage - 1) & ~(kPage - 1);
    if (end <= begin + kPage) return;
    try {
      thread_ = std::thread([begin, end]() {
        for (uintptr_t p = begin; p + sizeof(uint32_t) <= end; p += kPage) {
          __atomic_fetch_add(reinterpret_cast<volatile uint32_t*>(p), 0u, __ATOMIC_RELAXED);
        }
      });
    } catch (...) {
      // no pool worker free: the run's own writes fault as before
    }
  }
  ~PageToucher() {
    if (thread_.joinable()) thread_.join();
  }
  PageToucher(const PageToucher&) = delete;
  PageToucher& operator=(const PageToucher&) = delete;

 private:
  std::thread thread_;
};

// Touches the fresh pages of a run that takes `bytes` more than is in use:
// reserveHeap's estimate less what the allocator holds free below the break
// (a second file reuses the first's memory before it takes fresh pages).
std::unique_ptr<PageToucher> touchAhead(double bytes) {
  const double from = heapBreakBytes();
  const double fresh = std::max(0.0, bytes - allocatorFreeBytes());
  const double to = std::min(from + fresh, static_cast<double>(emscripten_get_heap_size()));
  return std::make_unique<PageToucher>(static_cast<uintptr_t>(from), static_cast<uintptr_t>(to));
}
#endif

// Runs body() and converts every C++ failure into a JS Error thrown after
// body's objects are gone. `bytesNeeded` feeds the out-of-memory message.
template <typename Body>
val guarded(double bytesNeeded, Body&& body) {
  Status status = Status::Ok;
  std::string message;
  {
    try {
      return body();
    } catch (const BindingError& e) {
      status = e.status;
      message = e.message;
    } catch (const std::bad_alloc&) {
      status = Status::OutOfMemory;
      message = outOfMemoryMessage(bytesNeeded);
    } catch (const std::exception& e) {
      status = Status::InvalidArgument;
      message = e.what();
    }
  }
  if (status == Status::OutOfMemory && message.find("needs about") == std::string::npos) {
    message += " (" + outOfMemoryMessage(bytesNeeded) + ")";
  }
  val error = val::global("Error").new_(val(message));
  error.set("status", val(statusName(status)));
  message = std::string();  // release the heap buffer before unwinding
  error.throw_();
  return val::undefined();  // not reached
}

// ---------------------------------------------------------------------------
// Inputs: JS values -> C++
// ---------------------------------------------------------------------------

bool isArrayLike(const val& v) {
  if (v.isNull() || v.isUndefined()) return false;
  if (val::global("Array").call<bool>("isArray", v)) return true;
  return val::global("ArrayBuffer").call<bool>("isView", v) &&
         !v.instanceof(val::global("DataView"));
}

size_t lengthOf(const val& v) { return static_cast<size_t>(v["length"].as<double>()); }

// Copies an array-like of numbers into a vector with one TypedArray.set.
template <typename T>
std::vector<T> copyIn(const val& array) {
  std::vector<T> out(lengthOf(array));
  if (!out.empty()) {
    val view(typed_memory_view(out.size(), out.data()));
    view.call<void>("set", array);
  }
  return out;
}

std::vector<double> positionsIn(const char* fn, const val& positions) {
  if (!isArrayLike(positions)) {
    fail(Status::InvalidArgument, std::string(fn) +
                                      ": positions must be a Float64Array (or Float32Array or "
                                      "array) of x y z triples");
  }
  if (lengthOf(positions) % 3 != 0) {
    fail(Status::InvalidArgument,
         std::string(fn) + ": positions has " + std::to_string(lengthOf(positions)) +
             " numbers, not a multiple of 3");
  }
  return copyIn<double>(positions);
}

std::vector<uint32_t> trianglesIn(const char* fn, const val& triangles) {
  if (!isArrayLike(triangles)) {
    fail(Status::InvalidArgument,
         std::string(fn) + ": triangles must be a Uint32Array (or array) of vertex index triples");
  }
  if (lengthOf(triangles) % 3 != 0) {
    fail(Status::InvalidArgument,
         std::string(fn) + ": triangles has " + std::to_string(lengthOf(triangles)) +
             " indices, not a multiple of 3");
  }
  if (triangles.instanceof(val::global("Float32Array")) ||
      triangles.instanceof(val::global("Float64Array"))) {
    fail(Status::InvalidArgument,
         std::string(fn) + ": triangles must hold integers (Uint32Array), not floats");
  }
  return copyIn<uint32_t>(triangles);
}

// Reads an options object field by field. Unknown keys are an error so a
// misspelt option is not silently ignored.
class OptionReader {
 public:
  OptionReader(const char* fn, const val& options, std::vector<std::string> known)
      : fn_(fn), options_(options) {
    if (options.isUndefined() || options.isNull()) {
      present_ = false;
      return;
    }
    if (options.typeOf().as<std::string>() != "object") {
      fail(Status::InvalidArgument, fn_ + ": options must be an object");
    }
    const val keys = val::global("Object").call<val>("keys", options);
    const size_t n = lengthOf(keys);
    for (size_t i = 0; i < n; ++i) {
      const std::string key = keys[i].as<std::string>();
      bool found = false;
      for (const std::string& k : known) found = found || k == key;
      if (!found) {
        std::string list;
        for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
        fail(Status::InvalidArgument,
             fn_ + ": unknown option '" + key + "' (known: " + list + ")");
      }
    }
  }

  void number(const char* key, double& out) const {
    const val v = get(key);
    if (v.isUndefined()) return;
    if (v.typeOf().as<std::string>() != "number" || !std::isfinite(v.as<double>())) {
      fail(Status::InvalidArgument, fn_ + ": options." + key + " must be a finite number");
    }
    out = v.as<double>();
  }

  void count(const char* key, uint32_t& out) const {
    double d = out;
    number(key, d);
    if (d < 0 || d > 4294967295.0 || d != std::floor(d)) {
      fail(Status::InvalidArgument,
           fn_ + ": options." + key + " must be a whole number in [0, 2^32)");
    }
    out = static_cast<uint32_t>(d);
  }

  void flag(const char* key, bool& out) const {
    const val v = get(key);
    if (v.isUndefined()) return;
    if (v.typeOf().as<std::string>() != "boolean") {
      fail(Status::InvalidArgument, fn_ + ": options." + key + " must be true or false");
    }
    out = v.as<bool>();
  }

  void text(const char* key, std::string& out) const {
    const val v = get(key);
    if (v.isUndefined()) return;
    if (v.typeOf().as<std::string>() != "string") {
      fail(Status::InvalidArgument, fn_ + ": options." + key + " must be a string");
    }
    out = v.as<std::string>();
  }

  // A JS function (stage, fraction) => boolean|undefined; false cancels.
  ProgressFn progress() const {
    const val v = get("progress");
    if (v.isUndefined() || v.isNull()) return ProgressFn();
    if (v.typeOf().as<std::string>() != "function") {
      fail(Status::InvalidArgument, fn_ + ": options.progress must be a function");
    }
    return [v](const char* stage, double fraction) {
      const val r = v(val(std::string(stage)), val(fraction));
      return !r.isFalse();
    };
  }

 private:
  val get(const char* key) const { return present_ ? options_[key] : val::undefined(); }

  std::string fn_;
  val options_;
  bool present_ = true;
};

// ---------------------------------------------------------------------------
// Outputs: C++ -> JS (always copies)
// ---------------------------------------------------------------------------

// Copies out v[from, end).
template <typename T>
val copyOutFrom(const std::vector<T>& v, size_t from) {
  const size_t n = v.size() > from ? v.size() - from : 0;
  return val(typed_memory_view(n, v.data() + from)).call<val>("slice");
}

template <typename T>
val copyOut(const std::vector<T>& v) {
  return copyOutFrom(v, 0);
}

val loopsOut(const std::vector<std::vector<uint32_t>>& loops) {
  val out = val::array();
  for (const std::vector<uint32_t>& loop : loops) out.call<void>("push", copyOut(loop));
  return out;
}

val delaunayStatsOut(const DelaunayStats& s) {
  val o = val::object();
  o.set("points", val(static_cast<double>(s.points)));
  o.set("duplicatesMerged", val(static_cast<double>(s.duplicatesMerged)));
  o.set("finiteTets", val(static_cast<double>(s.finiteTets)));
  o.set("infiniteTets", val(static_cast<double>(s.infiniteTets)));
  o.set("orientCalls", val(static_cast<double>(s.orientCalls)));
  o.set("orientExact", val(static_cast<double>(s.orientExact)));
  o.set("insphereCalls", val(static_cast<double>(s.insphereCalls)));
  o.set("insphereDoubleWord", val(static_cast<double>(s.insphereDoubleWord)));
  o.set("insphereExact", val(static_cast<double>(s.insphereExact)));
  o.set("insphereSymbolic", val(static_cast<double>(s.insphereSymbolic)));
  o.set("ms", val(s.ms));
  return o;
}

// A format named by a file name ("scan.ply") or a bare extension ("ply").
FileFormat formatOf(const std::string& nameOrExtension) {
  const bool hasDot = nameOrExtension.find('.') != std::string::npos;
  return formatFromPath(hasDot ? nameOrExtension : "mesh." + nameOrExtension);
}

// ---------------------------------------------------------------------------
// Entry points
// ---------------------------------------------------------------------------

std::string version() { return "0.1.0"; }

// The body of both readers: parses `size` bytes at `data` (see readMeshJs).
val readMeshFrom(const uint8_t* data, size_t size, const std::string& name, const val& options) {
  ReadOptions ro;
  OptionReader opts("readMesh", options, {"readFaces", "dropNonFinite", "mergeDuplicates"});
  opts.flag("readFaces", ro.readFaces);
  opts.flag("dropNonFinite", ro.dropNonFinite);
  opts.flag("mergeDuplicates", ro.mergeDuplicates);
  Mesh mesh;
  ReadReport report;
  check(readMesh(data, size, formatFromPath(name), name, ro, mesh, &report));
  val rep = val::object();
  rep.set("format", val(std::string(formatName(report.format))));
  rep.set("pointsRead", val(static_cast<double>(report.pointsRead)));
  rep.set("facesRead", val(static_cast<double>(report.facesRead)));
  rep.set("trianglesCreated", val(static_cast<double>(report.trianglesCreated)));
  rep.set("duplicatesMerged", val(static_cast<double>(report.duplicatesMerged)));
  rep.set("nonFinite", val(static_cast<double>(report.nonFinite)));
  rep.set("degenerateFacesRemoved", val(static_cast<double>(report.degenerateFacesRemoved)));
  val out = val::object();
  out.set("positions", copyOut(mesh.xyz));
  out.set("triangles", copyOut(mesh.tri));
  out.set("report", rep);
  return out;
}

val readMeshJs(val bytes, std::string name, val options) {
  const double size = isArrayLike(bytes) ? static_cast<double>(lengthOf(bytes)) : 0.0;
  return guarded(size * kBytesPerByteRead, [&]() {
    if (!isArrayLike(bytes) || !bytes.instanceof(val::global("Uint8Array"))) {
      fail(Status::InvalidArgument, "readMesh: bytes must be a Uint8Array");
    }
    const std::vector<uint8_t> data = copyIn<uint8_t>(bytes);
    return readMeshFrom(data.data(), data.size(), name, options);
  });
}

// readMesh of `size` bytes the caller wrote at `address` in the wasm heap
// (_malloc'd; the caller frees them). A big file then never exists as a JS
// ArrayBuffer and a copy in the heap at once: the worker streams it in, and
// fresh memory costs time (1M points, 23 MB: docs/benchmarks.md, "Browser").
val readMeshAtJs(uintptr_t address, size_t size, std::string name, val options) {
  return guarded(static_cast<double>(size) * kBytesPerByteRead, [&]() {
    if (address == 0 && size > 0) fail(Status::InvalidArgument, "readMeshAt: address is 0");
    return readMeshFrom(reinterpret_cast<const uint8_t*>(address), size, name, options);
  });
}

val writeMeshJs(val positions, val triangles, std::string format, val options) {
  return guarded(lengthOf(positions) * 16.0, [&]() {
    const FileFormat f = formatOf(format);  // the core rejects Unknown
    WriteOptions wo;
    OptionReader opts("writeMesh", options, {"asciiPly"});
    opts.flag("asciiPly", wo.asciiPly);
    Mesh mesh;
    mesh.xyz = positionsIn("writeMesh", positions);
    mesh.tri = trianglesIn("writeMesh", triangles);
    std::vector<uint8_t> bytes;
    const Result r = writeMesh(mesh, f, wo, bytes);
    if (!r.ok()) fail(r.status, "writeMesh '" + format + "': " + r.message);
    return copyOut(bytes);
  });
}

val inspectSurfaceJs(val positions, val triangles) {
  return guarded(lengthOf(triangles) / 3.0 * kBytesPerTriangleMesh, [&]() {
    const std::vector<double> xyz = positionsIn("inspectSurface", positions);
    const std::vector<uint32_t> tri = trianglesIn("inspectSurface", triangles);
    SurfaceReport r;
    check(inspectSurface(xyz.data(), xyz.size() / 3, tri.data(), tri.size() / 3, r));
    val o = val::object();
    o.set("vertices", val(static_cast<double>(r.vertices)));
    o.set("usedVertices", val(static_cast<double>(r.usedVertices)));
    o.set("faces", val(static_cast<double>(r.faces)));
    o.set("edges", val(static_cast<double>(r.edges)));
    o.set("components", val(static_cast<double>(r.components)));
    o.set("boundaryLoopSizes", copyOut(r.boundaryLoopSizes));
    o.set("boundaryEdges", val(static_cast<double>(r.boundaryEdges)));
    o.set("nonManifoldEdges", val(static_cast<double>(r.nonManifoldEdges)));
    o.set("nonManifoldVertices", val(static_cast<double>(r.nonManifoldVertices)));
    o.set("degenerateFaces", val(static_cast<double>(r.degenerateFaces)));
    o.set("duplicateFaces", val(static_cast<double>(r.duplicateFaces)));
    o.set("edgeManifold", val(r.edgeManifold));
    o.set("manifold", val(r.manifold));
    o.set("oriented", val(r.oriented));
    o.set("closed", val(r.closed));
    o.set("eulerCharacteristic", val(static_cast<double>(r.eulerCharacteristic)));
    o.set("genus", val(static_cast<double>(r.genus)));
    return o;
  });
}

// Returns {valid, message}: a mesh that violates a requirement is an answer,
// not an error. Bad arguments and unbuilt stages still throw.
val validateSurfaceJs(val positions, val triangles, val requirements) {
  return guarded(lengthOf(triangles) / 3.0 * kBytesPerTriangleMesh, [&]() {
    SurfaceRequirements req;
    OptionReader opts("validateSurface", requirements,
                      {"manifold", "oriented", "closed", "noDegenerate", "noDuplicate",
                       "noSelfIntersections"});
    opts.flag("manifold", req.manifold);
    opts.flag("oriented", req.oriented);
    opts.flag("closed", req.closed);
    opts.flag("noDegenerate", req.noDegenerate);
    opts.flag("noDuplicate", req.noDuplicate);
    opts.flag("noSelfIntersections", req.noSelfIntersections);
    const std::vector<double> xyz = positionsIn("validateSurface", positions);
    const std::vector<uint32_t> tri = trianglesIn("validateSurface", triangles);
    const Result r = validateSurface(xyz.data(), xyz.size() / 3, tri.data(), tri.size() / 3, req);
    if (!r.ok() && r.status != Status::InvalidMesh) check(r);
    val o = val::object();
    o.set("valid", val(r.ok()));
    o.set("message", val(r.message));
    return o;
  });
}

val delaunayJs(val positions, val options) {
  return guarded(lengthOf(positions) / 3.0 * kBytesPerPointDelaunay, [&]() {
    DelaunayOptions dopts;
    OptionReader opts("delaunay", options, {"seed", "progress", "validate"});
    double seed = -1;
    opts.number("seed", seed);
    if (seed >= 0) {
      if (seed != std::floor(seed) || seed > 9007199254740992.0) {
        fail(Status::InvalidArgument, "delaunay: options.seed must be a whole number below 2^53");
      }
      dopts.seed = static_cast<uint64_t>(seed);
    }
    bool validate = false;
    opts.flag("validate", validate);
    dopts.progress = opts.progress();
    const std::vector<double> xyz = positionsIn("delaunay", positions);
    TetMesh tets;
    DelaunayStats stats;
    check(delaunay3d(xyz.data(), xyz.size() / 3, dopts, tets, &stats));
    val o = delaunayStatsOut(stats);
    if (validate) {
      const Result v = validateTetMesh(xyz.data(), xyz.size() / 3, tets, true);
      if (!v.ok() && v.status == Status::NotImplemented) check(v);
      o.set("valid", val(v.ok()));
      o.set("validationMessage", val(v.message));
    }
    return o;
  });
}

// The body of reconstruct and reconstructKept: runs the reconstruction and
// returns its fields; `withPositions` false leaves out the vertices (the
// input points, crustfill.h) and `keep`, if set, receives the mesh.
val reconstructOut(const char* fn, const val& positions, const val& options, bool withPositions,
                   Mesh* keep) {
  ReconstructOptions ro;
  OptionReader opts(fn, options,
                    {"coconeAngle", "boundaryRatio", "boundaryNormalAngle", "undersampledEdgeFactor",
                     "filterBoundaries",
                     "closeGaps", "keepGenus", "progress",
                     "threads"});
  opts.number("coconeAngle", ro.coconeAngle);
  opts.number("boundaryRatio", ro.boundaryRatio);
  opts.number("boundaryNormalAngle", ro.boundaryNormalAngle);
  opts.number("undersampledEdgeFactor", ro.undersampledEdgeFactor);
  opts.flag("filterBoundaries", ro.filterBoundaries);
  opts.flag("closeGaps", ro.closeGaps);
  opts.flag("keepGenus", ro.keepGenus);
  uint32_t threads = ro.threads;
  opts.count("threads", threads);  // capped by resolveThreads (1 without -pthread)
  ro.threads = threads;
  ro.progress = opts.progress();
  ReconstructResult r;
  {
    const std::vector<double> xyz = positionsIn(fn, positions);
    const double reserve = static_cast<double>(xyz.size() / 3) * kBytesPerPointReserve;
    reserveHeap(reserve);
#if defined(__EMSCRIPTEN_PTHREADS__)
    const auto toucher = touchAhead(reserve);
#endif
    check(reconstruct(xyz.data(), xyz.size() / 3, ro, r));
  }
  std::vector<uint8_t> reasons(r.leftOutReason.size());
  for (size_t i = 0; i < reasons.size(); ++i) {
    reasons[i] = static_cast<uint8_t>(r.leftOutReason[i]);
  }
  val o = val::object();
  if (withPositions) o.set("positions", copyOut(r.mesh.xyz));
  o.set("triangles", copyOut(r.mesh.tri));
  o.set("poleNormals", copyOut(r.poleNormals));
  o.set("leftOut", copyOut(r.leftOut));
  o.set("leftOutReason", copyOut(reasons));
  o.set("delaunay", delaunayStatsOut(r.delaunay));
  o.set("candidateTriangles", val(static_cast<double>(r.candidateTriangles)));
  o.set("boundarySamples", val(static_cast<double>(r.boundarySamples)));
  o.set("msPoles", val(r.msPoles));
  o.set("msCocone", val(r.msCocone));
  o.set("msBoundary", val(r.msBoundary));
  o.set("msManifold", val(r.msManifold));
  o.set("msTotal", val(r.msTotal));
  if (keep != nullptr) *keep = std::move(r.mesh);
  return o;
}

val reconstructJs(val positions, val options) {
  return guarded(lengthOf(positions) / 3.0 * kBytesPerPointReconstruct, [&]() {
    return reconstructOut("reconstruct", positions, options, true, nullptr);
  });
}

val traceHolesJs(val positions, val triangles) {
  return guarded(lengthOf(triangles) / 3.0 * kBytesPerTriangleMesh, [&]() {
    const std::vector<double> xyz = positionsIn("traceHoles", positions);
    const std::vector<uint32_t> tri = trianglesIn("traceHoles", triangles);
    std::vector<std::vector<uint32_t>> loops;
    check(traceHoles(xyz.data(), xyz.size() / 3, tri.data(), tri.size() / 3, loops));
    return loopsOut(loops);
  });
}

// FillOptions from a JS options object (fn names the entry point in errors).
// facing and normals (fillKept only): also reads options.facing and
// options.normals, the binding's own flags.
FillOptions fillOptionsIn(const char* fn, const val& options, bool* facing = nullptr,
                          bool* normals = nullptr) {
  FillOptions fo;
  std::vector<std::string> known = {"strategy", "maxHoleEdges", "holeAngleLimit",
                                    "boundaryAngleLimit", "improveBoundaries", "refine", "fair",
                                    "fairWeights", "minWeightMaxEdges", "progress"};
  if (facing) known.push_back("facing");
  if (normals) known.push_back("normals");
  OptionReader opts(fn, options, std::move(known));
  if (facing) opts.flag("facing", *facing);
  if (normals) opts.flag("normals", *normals);
  std::string strategy = fillStrategyName(fo.strategy);
  opts.text("strategy", strategy);
  if (!parseFillStrategy(strategy, fo.strategy)) {
    fail(Status::InvalidArgument, std::string(fn) + ": unknown strategy '" + strategy +
                                      "' (angle, length, neighbours, minweight, none)");
  }
  opts.count("maxHoleEdges", fo.maxHoleEdges);
  opts.number("holeAngleLimit", fo.holeAngleLimit);
  opts.number("boundaryAngleLimit", fo.boundaryAngleLimit);
  opts.flag("improveBoundaries", fo.improveBoundaries);
  opts.flag("refine", fo.refine);
  opts.flag("fair", fo.fair);
  std::string weights = fo.fairWeights == FairWeights::Uniform ? "uniform" : "cotangent";
  opts.text("fairWeights", weights);
  if (weights != "uniform" && weights != "cotangent") {
    fail(Status::InvalidArgument,
         std::string(fn) + ": unknown fairWeights '" + weights + "' (uniform, cotangent)");
  }
  fo.fairWeights = weights == "uniform" ? FairWeights::Uniform : FairWeights::Cotangent;
  opts.count("minWeightMaxEdges", fo.minWeightMaxEdges);
  fo.progress = opts.progress();
  return fo;
}

// A fill's loops, hole reports, counts and time (both fill entry points).
val fillReportOut(const FillResult& r) {
  val holes = val::array();
  for (const HoleReport& h : r.holes) {
    val ho = val::object();
    ho.set("edges", val(h.edges));
    ho.set("strategy", val(std::string(fillStrategyName(h.strategy))));
    ho.set("outcome", val(std::string(holeOutcomeName(h.outcome))));
    ho.set("trianglesAdded", val(h.trianglesAdded));
    ho.set("ms", val(h.ms));
    holes.call<void>("push", ho);
  }
  val o = val::object();
  o.set("loops", loopsOut(r.loops));
  o.set("holes", holes);
  o.set("found", val(static_cast<double>(r.found)));
  o.set("filled", val(static_cast<double>(r.filled)));
  o.set("partial", val(static_cast<double>(r.partial)));
  o.set("boundary", val(static_cast<double>(r.boundary)));
  o.set("ms", val(r.ms));
  return o;
}

val fillHolesJs(val positions, val triangles, val options) {
  return guarded(lengthOf(triangles) / 3.0 * kBytesPerTriangleMesh, [&]() {
    const FillOptions fo = fillOptionsIn("fillHoles", options);
    const std::vector<double> xyz = positionsIn("fillHoles", positions);
    const std::vector<uint32_t> tri = trianglesIn("fillHoles", triangles);
    FillResult r;
    check(fillHoles(xyz.data(), xyz.size() / 3, tri.data(), tri.size() / 3, fo, r));
    val o = fillReportOut(r);
    o.set("positions", copyOut(r.mesh.xyz));
    o.set("triangles", copyOut(r.mesh.tri));
    o.set("patchOf", copyOut(r.patchOf));
    return o;
  });
}

// ---------------------------------------------------------------------------
// The kept base
// ---------------------------------------------------------------------------

// The mesh the worker fills again on every fill option change (four times
// for compare): the reconstruction, or an input mesh. Held here, a fill
// copies nothing in, and since the fill's input is a bit-identical prefix of
// its output (crustfill.h, fillHoles) the reply copies out only what the fill
// added; through fillHoles each fill of 1M points copied 46 MB into the heap
// and 54 MB out (docs/benchmarks.md, "Browser", session 7).
Mesh& keptBase() {
  static Mesh mesh;
  return mesh;
}

void releaseKeptJs() { keptBase() = Mesh(); }

// reconstruct, keeping the mesh as the base; the reply has no positions (the
// vertices are the input points, crustfill.h). The previous base is freed
// first, so it is not in the heap during the run.
val reconstructKeptJs(val positions, val options) {
  releaseKeptJs();
  return guarded(lengthOf(positions) / 3.0 * kBytesPerPointReconstruct, [&]() {
    return reconstructOut("reconstructKept", positions, options, false, &keptBase());
  });
}

// Copies a triangle mesh in as the base (the fill validates it).
val keepMeshJs(val positions, val triangles) {
  releaseKeptJs();
  return guarded(lengthOf(triangles) / 3.0 * kBytesPerTriangleMesh, [&]() {
    Mesh mesh;
    mesh.xyz = positionsIn("keepMesh", positions);
    mesh.tri = trianglesIn("keepMesh", triangles);
    keptBase() = std::move(mesh);
    return val::undefined();
  });
}

// fillHoles of the kept base. Returns fillHoles' report with, in place of
// the whole mesh, what the fill appended to the base: addedPositions (the
// coordinates of new vertices, numbered from baseVertices on), addedTriangles
// and addedPatchOf (the faces after the base's baseTriangles, and their hole
// id + 1; the base's own faces are 0). And enclosesVolume: asked for by
// options.facing (false otherwise) and with every traced loop filled (found
// == filled), whether each connected part of the filled mesh encloses a
// positive volume (crustfill.h); the page asks for a reconstruction's and
// draws only front faces of one that passes (web/src/render-core.js). 1-2
// passes over the faces, only then (25-30 ms at 200k points). And normals,
// with options.normals: the core's vertexNormals of the filled mesh
// (Float32Array, the bits of web/src/worker/protocol.js vertexNormals),
// computed here since the filled mesh is in the heap already: the page's JS
// normals of 1.9M triangles took 90-160 ms on the way from the fill's end to
// the run's reply (docs/benchmarks.md "Browser", session 14).
val fillKeptJs(val options) {
  const Mesh& base = keptBase();
  return guarded(static_cast<double>(base.numTriangles()) * kBytesPerTriangleMesh, [&]() {
    bool facing = false;
    bool normals = false;
    const FillOptions fo = fillOptionsIn("fillKept", options, &facing, &normals);
    if (base.numVertices() == 0) {
      fail(Status::InvalidArgument, "fillKept: no kept mesh (reconstructKept or keepMesh first)");
    }
    FillResult r;
    check(fillHoles(base.xyz.data(), base.numVertices(), base.tri.data(), base.numTriangles(), fo,
                    r));
    // The contract this reply relies on; a violation would draw a wrong mesh.
    const bool prefix =
        r.mesh.xyz.size() >= base.xyz.size() && r.mesh.tri.size() >= base.tri.size() &&
        std::equal(base.tri.begin(), base.tri.end(), r.mesh.tri.begin()) &&
        std::memcmp(base.xyz.data(), r.mesh.xyz.data(), base.xyz.size() * sizeof(double)) == 0;
    if (!prefix) fail(Status::InvalidMesh, "fillKept: the fill changed its input mesh");
    val o = fillReportOut(r);
    o.set("baseVertices", val(static_cast<double>(base.numVertices())));
    o.set("baseTriangles", val(static_cast<double>(base.numTriangles())));
    o.set("addedPositions", copyOutFrom(r.mesh.xyz, base.xyz.size()));
    o.set("addedTriangles", copyOutFrom(r.mesh.tri, base.tri.size()));
    o.set("addedPatchOf", copyOutFrom(r.patchOf, base.numTriangles()));
    // The facing check and the normals read the filled mesh and write their
    // own results: in core-mt the two run on two threads at once for a big
    // mesh (chunksFor's threshold), else one after the other.
    const bool checkFacing = facing && r.found == r.filled;
    bool encloses = false;
    std::vector<float> vn;
    const bool both = checkFacing && normals && chunksFor(0, r.mesh.numTriangles()) > 1;
    parallelChunks(0, 2, both ? 2 : 1, [&](size_t, size_t begin, size_t end) {
      for (size_t job = begin; job < end; ++job) {
        if (job == 0 && checkFacing) {
          encloses = partsEnclosePositiveVolume(r.mesh.xyz.data(), r.mesh.numVertices(),
                                                r.mesh.tri.data(), r.mesh.numTriangles());
        }
        if (job == 1 && normals) {
          vn = vertexNormals(r.mesh.xyz.data(), r.mesh.numVertices(), r.mesh.tri.data(),
                             r.mesh.numTriangles());
        }
      }
    });
    o.set("enclosesVolume", val(encloses));
    if (normals) o.set("normals", copyOut(vn));
    return o;
  });
}

// {maxBytes, heapBytes}: what the out-of-memory message quotes.
// breakBytes and freeBytes say how much of the heap the allocator has taken
// (the break: every page below it has been written once, and a fresh one
// costs a kernel fault on its first write) and how much of that it holds
// free for the next allocations (mallinfo, a walk over its chunks: not for
// a hot loop). bench/web-stage-faults.mjs reads them at each stage.
val memoryInfoJs() {
  val o = val::object();
  o.set("maxBytes", val(static_cast<double>(emscripten_get_heap_max())));
  o.set("heapBytes", val(static_cast<double>(emscripten_get_heap_size())));
  o.set("breakBytes", val(heapBreakBytes()));
  o.set("freeBytes", val(allocatorFreeBytes()));
  return o;
}

// A Uint8Array over [address, address + size) of the heap, for JS to fill a
// _malloc'd block. In core-mt the memory is shared and may have been grown
// by another thread, so core.HEAPU8 can be a view of its old, shorter
// buffer; this view is made from the current one.
val heapBytesJs(uintptr_t address, size_t size) {
  return val(typed_memory_view(size, reinterpret_cast<uint8_t*>(address)));
}

// Threads the reconstruction's threaded passes use for threads = 0 (the
// default): 1 in the universal build, min(cores, pool cap) in core-mt.
unsigned threadsJs() { return resolveThreads(0); }

}  // namespace

EMSCRIPTEN_BINDINGS(crustfill) {
  emscripten::function("version", &version);
  emscripten::function("readMesh", &readMeshJs);
  emscripten::function("readMeshAt", &readMeshAtJs);
  emscripten::function("writeMesh", &writeMeshJs);
  emscripten::function("inspectSurface", &inspectSurfaceJs);
  emscripten::function("validateSurface", &validateSurfaceJs);
  emscripten::function("delaunay", &delaunayJs);
  emscripten::function("reconstruct", &reconstructJs);
  emscripten::function("traceHoles", &traceHolesJs);
  emscripten::function("fillHoles", &fillHolesJs);
  emscripten::function("reconstructKept", &reconstructKeptJs);
  emscripten::function("keepMesh", &keepMeshJs);
  emscripten::function("fillKept", &fillKeptJs);
  emscripten::function("releaseKept", &releaseKeptJs);
  emscripten::function("memoryInfo", &memoryInfoJs);
  emscripten::function("threads", &threadsJs);
  emscripten::function("heapBytes", &heapBytesJs);
}
