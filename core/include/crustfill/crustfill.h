// crustfill: point cloud -> triangle mesh -> filled holes.
//
// This is the only public header of the core library. Everything that crosses
// into the core is a flat array (`const double* xyz, size_t numPoints`), and
// everything that comes out is a struct of std::vectors. The core knows
// nothing of Emscripten, JavaScript or three.js.
//
// Shape notation (libigl): `xyz: #V*3` means 3 doubles per vertex, vertex v at
// xyz[3v..3v+2]; `tri: #F*3` means 3 vertex indices per triangle,
// counter-clockwise seen from outside. Conventions for tetrahedra, triangles
// and halfedges are written down once in docs/data-structures.md.
//
// Errors are values: every entry point returns a Result; on failure the
// output arguments are left empty (or, for in-place edits, unchanged) and
// Result::message names the problem (file, line or byte offset, and what was
// expected). No entry point throws.
//
// Pipeline (see docs/pipeline.md):
//   read*  ->  delaunay3d  ->  reconstruct (poles, cocone, manifold extraction,
//   boundary filtering)  ->  fillHoles (tracing, classification, ear cutting)
//   ->  write*
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace crustfill {

// ---------------------------------------------------------------------------
// Status
// ---------------------------------------------------------------------------

enum class Status : int {
  Ok = 0,
  InvalidArgument,  // a precondition on the arguments does not hold
  IoError,          // a file could not be opened, read or written
  UnknownFormat,    // the file extension names no supported format
  ParseError,       // the file content does not follow its format
  EmptyInput,       // nothing to work on (empty file, zero points)
  NonFiniteInput,   // NaN or infinite coordinates
  TooFewPoints,     // fewer than 4 distinct points: no tetrahedralization
  AllCollinear,     // all points on one line: no tetrahedralization
  AllCoplanar,      // all points in one plane: no tetrahedralization
  NotManifold,      // the input mesh violates a requirement of the stage
  InvalidMesh,      // a validator found a broken invariant
  Cancelled,        // the progress callback asked to stop
  OutOfMemory,      // an allocation failed
  NotImplemented,   // the stage is not built yet
};

// Short stable name of a status ("ok", "parse-error", ...).
const char* statusName(Status s);

struct Result {
  Status status = Status::Ok;
  std::string message;  // empty when ok; otherwise names the problem
  bool ok() const { return status == Status::Ok; }
  static Result success() { return {}; }
  static Result failure(Status s, std::string msg) { return {s, std::move(msg)}; }
};

// Progress callback: stage name ("delaunay", "poles", ...) and a fraction in
// [0, 1] of that stage. Returning false cancels the run (Status::Cancelled).
// Called at most a few hundred times per stage. May be empty.
using ProgressFn = std::function<bool(const char* stage, double fraction)>;

// ---------------------------------------------------------------------------
// Meshes and point clouds
// ---------------------------------------------------------------------------

// An indexed triangle mesh; a point cloud is a Mesh without triangles.
struct Mesh {
  std::vector<double> xyz;    // #V*3 vertex positions
  std::vector<uint32_t> tri;  // #F*3 vertex indices, CCW seen from outside
  size_t numVertices() const { return xyz.size() / 3; }
  size_t numTriangles() const { return tri.size() / 3; }
};

// ---------------------------------------------------------------------------
// Reading and writing (core/src/io_*.cpp)
// ---------------------------------------------------------------------------

enum class FileFormat { Unknown, Xyz, Ply, Obj, Off, Stl };

// Format from the file extension (case-insensitive): .xyz .txt .csv .pts ->
// Xyz; .ply; .obj; .off; .stl. Unknown otherwise.
FileFormat formatFromPath(const std::string& path);
const char* formatName(FileFormat f);

struct ReadOptions {
  // Keep faces (read as a mesh) or keep only the vertices (read as a cloud).
  bool readFaces = true;
  // Drop vertices with non-finite coordinates instead of failing with
  // Status::NonFiniteInput. Faces that use a dropped vertex are dropped too.
  bool dropNonFinite = false;
  // Merge vertices with bit-identical coordinates (faces are re-indexed; a
  // face that becomes degenerate is removed and counted).
  bool mergeDuplicates = true;
};

struct ReadReport {
  FileFormat format = FileFormat::Unknown;
  size_t pointsRead = 0;         // vertex records in the file
  size_t facesRead = 0;          // face records in the file (polygons)
  size_t trianglesCreated = 0;   // triangles after fan triangulation
  size_t duplicatesMerged = 0;   // vertices removed by mergeDuplicates
  size_t nonFinite = 0;          // vertices with NaN/inf (dropped or fatal)
  size_t degenerateFacesRemoved = 0;  // faces collapsed by merging (or STL welding)
  size_t nonFiniteFacesDropped = 0;   // faces that used a dropped vertex
  // STL only: facet corners are welded into shared vertices when their
  // coordinates are bit-identical (STL has no indices); pointsRead counts the
  // corners, this the corners that welding merged.
  size_t cornersWelded = 0;
};

// Parse a file held in memory. `name` is used in messages only. Complexity
// O(size). Never reads outside [data, data+size).
Result readMesh(const uint8_t* data, size_t size, FileFormat format,
                const std::string& name, const ReadOptions& options, Mesh& out,
                ReadReport* report = nullptr);
// Read a file from disk; the format follows the extension.
Result readMeshFile(const std::string& path, const ReadOptions& options,
                    Mesh& out, ReadReport* report = nullptr);

struct WriteOptions {
  bool asciiPly = false;  // PLY is binary little endian unless set
};

// Serialize. Xyz writes only the vertices. Stl writes only triangles.
Result writeMesh(const Mesh& mesh, FileFormat format,
                 const WriteOptions& options, std::vector<uint8_t>& out);
Result writeMeshFile(const std::string& path, const Mesh& mesh,
                     const WriteOptions& options);

// ---------------------------------------------------------------------------
// Surface inspection and validation (core/src/inspect.cpp)
// ---------------------------------------------------------------------------

// Faces with a repeated vertex index count as degenerate and take no part in
// the topology (edges, components, fans, boundary, Euler characteristic);
// every other face does, zero-area faces and duplicates included.
struct SurfaceReport {
  size_t vertices = 0;            // vertex records
  size_t usedVertices = 0;        // vertices referenced by a face
  size_t faces = 0;
  size_t edges = 0;               // distinct undirected edges
  size_t components = 0;          // face-connected through shared edges
  // Edges per loop, loops in order of their first border halfedge. A loop
  // follows the border around each vertex's fan, so two loops touching at a
  // vertex stay two loops.
  std::vector<uint32_t> boundaryLoopSizes;
  size_t boundaryEdges = 0;
  size_t nonManifoldEdges = 0;    // edges with more than 2 faces
  // Vertices whose faces form more than one fan (faces joined around the
  // vertex through shared edges, non-manifold edges included).
  size_t nonManifoldVertices = 0;
  // Repeated index, or zero area: three distinct but collinear vertices
  // (exact predicates).
  size_t degenerateFaces = 0;
  size_t duplicateFaces = 0;      // same vertex set as an earlier face
  bool edgeManifold = false;      // no edge with more than 2 faces
  bool manifold = false;          // edge- and vertex-manifold
  // Edge-manifold and every edge of two faces used once in each direction.
  bool oriented = false;
  bool closed = false;            // manifold, at least one face, no boundary edge
  long long eulerCharacteristic = 0;  // V - E + F over the non-degenerate faces
  // Genus from chi = 2c - 2g - b, only for an oriented manifold; -1 otherwise.
  long long genus = -1;
};

// O(V + F log F). Works on any index soup (indices are range-checked:
// an out-of-range index gives Status::InvalidArgument).
Result inspectSurface(const double* xyz, size_t numVertices,
                      const uint32_t* tri, size_t numTriangles,
                      SurfaceReport& report);

// Requirements that validateSurface checks; each failure is named.
struct SurfaceRequirements {
  bool manifold = true;
  bool oriented = true;
  bool closed = false;
  bool noDegenerate = true;
  bool noDuplicate = true;
  bool noSelfIntersections = false;  // exact triangle-triangle tests
};

// Status::InvalidMesh with a message listing every violated requirement.
Result validateSurface(const double* xyz, size_t numVertices,
                       const uint32_t* tri, size_t numTriangles,
                       const SurfaceRequirements& req);

// Pairs of faces that intersect other than in a shared vertex or edge, by
// exact predicates. Uses a spatial grid; about O(F log F) on meshes.
size_t countSelfIntersections(const double* xyz, size_t numVertices,
                              const uint32_t* tri, size_t numTriangles,
                              std::vector<uint32_t>* pairs = nullptr);

// Whether every connected part of the mesh (vertices joined by triangle
// edges) encloses a positive signed volume: the sum over its triangles
// (a, b, c) of (a - p) . ((b - p) x (c - p)), p one vertex of the part, is
// above 1e-9 of the sum of the terms' magnitudes, so rounding cannot pass a
// flat or inside-out part. For a closed, consistently oriented mesh this
// says that its faces look outwards, so a camera outside it sees front faces
// only (the page's choice of culling, web/src/render-core.js); a display
// decision in floating point, not a predicate: it decides no topology. On an
// open or unoriented mesh the answer means nothing (inspectSurface tells
// which it is). False without triangles. O(V + F) time, 8 bytes a vertex and
// 20 a part; indices must be below numVertices.
bool partsEnclosePositiveVolume(const double* xyz, size_t numVertices, const uint32_t* tri,
                                size_t numTriangles);

// Area-weighted unit vertex normals for display, #V*3 floats: the sum of the
// cross products of a vertex's faces, scaled to unit length (zero for a
// vertex in no face, or whose faces' normals cancel). Float32 sums rounded
// after every addition, so native, wasm and the page's JS fallback
// (web/src/worker/protocol.js) give the same bits. O(V + F) time; indices
// must be below numVertices.
std::vector<float> vertexNormals(const double* xyz, size_t numVertices, const uint32_t* tri,
                                 size_t numTriangles);

// ---------------------------------------------------------------------------
// Delaunay tetrahedralization (core/src/delaunay3d.cpp)
// ---------------------------------------------------------------------------

// The vertex index standing for the point at infinity in TetMesh::tetVerts.
constexpr uint32_t kInfiniteVertex = 0xFFFFFFFFu;
constexpr uint32_t kNoTet = 0xFFFFFFFFu;

// The Delaunay tetrahedralization of the distinct input points, closed by
// infinite tetrahedra (one per convex hull facet) so every facet has a
// tetrahedron on both sides.
struct TetMesh {
  // #T*4 vertex indices into the input points; finite tetrahedra have
  // orient3d(v0,v1,v2,v3) > 0. An infinite tetrahedron has kInfiniteVertex
  // at exactly one position.
  std::vector<uint32_t> tetVerts;
  // #T*4: tetNeighbors[4t+i] is the tetrahedron across the face opposite
  // local vertex i. Never kNoTet in a valid mesh.
  std::vector<uint32_t> tetNeighbors;
  // #P: for each input point, the input index of the first point with the
  // same coordinates (itself when unique). Duplicates appear in no tet.
  std::vector<uint32_t> representative;
  size_t numPoints = 0;
  size_t numTets() const { return tetVerts.size() / 4; }
  bool isInfinite(size_t t) const;
};

struct DelaunayOptions {
  // Points are inserted in BRIO rounds sorted along a Hilbert curve; the
  // seed makes the randomization reproducible (the output never depends on
  // it: the perturbed DT is unique).
  uint64_t seed = 0x9e3779b97f4a7c15ull;
  ProgressFn progress;
};

struct DelaunayStats {
  size_t points = 0;
  size_t duplicatesMerged = 0;
  size_t finiteTets = 0;
  size_t infiniteTets = 0;
  // Predicate counters: how often each filter stage decided. Calls =
  // Static (bound from coordinate extents) + Dynamic (permanent bound) +
  // DoubleWord (insphere only: double-word evaluation with a proven bound) +
  // Exact (integer or expansion arithmetic); Symbolic counts insphere ties
  // broken by the perturbation (each also counted as Exact).
  uint64_t orientCalls = 0, orientExact = 0;
  uint64_t insphereCalls = 0, insphereExact = 0, insphereSymbolic = 0;
  uint64_t orientStatic = 0, orientDynamic = 0;
  uint64_t insphereStatic = 0, insphereDynamic = 0, insphereDoubleWord = 0;
  size_t maxCavity = 0;  // largest number of tetrahedra removed by one insertion
  double ms = 0;
};

// Expected O(n log n) for well-distributed points. Fails with TooFewPoints,
// AllCollinear, AllCoplanar, NonFiniteInput or InvalidArgument; never crashes.
Result delaunay3d(const double* xyz, size_t numPoints,
                  const DelaunayOptions& options, TetMesh& out,
                  DelaunayStats* stats = nullptr);

// Neighbour symmetry, positive orientation of finite tets, one infinite tet
// per hull facet and a convex hull, every input point a vertex or a merged
// duplicate, and (when checkDelaunay) each interior facet locally Delaunay
// by the exact perturbed insphere. O(T).
Result validateTetMesh(const double* xyz, size_t numPoints, const TetMesh& tets,
                       bool checkDelaunay = true);

// Circumcentre of every tetrahedron (#T*3). For infinite tetrahedra the
// entry is the unit outward normal of the hull facet (a direction), so the
// Voronoi edge dual to a hull facet is a ray. Computed relative to the first
// vertex with the determinant (6 x volume) evaluated exactly, then rounded:
// finite for every positively oriented tetrahedron, flat slivers included.
// Absolute error about 1e-16 * L^4 / |6V| (L the longest edge): a few ulps of
// L for well-shaped tetrahedra, more for slivers, whose centres are far away
// and ill-conditioned in their input anyway.
void tetCircumcenters(const double* xyz, const TetMesh& tets,
                      std::vector<double>& centers);

// ---------------------------------------------------------------------------
// Surface reconstruction (core/src/reconstruct.cpp and its stages)
// ---------------------------------------------------------------------------

struct ReconstructOptions {
  // Cocone half-opening: a Delaunay triangle is a candidate when its dual
  // Voronoi edge meets, at each of its vertices, the cone of directions at
  // an angle within pi/2 +- coconeAngle of the pole vector.
  double coconeAngle = 3.14159265358979323846 / 8;
  // Boundary filtering (Dey-Giesen-Leekha-Wenger): a sample is a boundary or
  // undersampled sample when its Voronoi cell is not long and thin:
  // radius(cocone) > boundaryRatio * height(pole).
  double boundaryRatio = 1.3;
  // Normal test of the boundary detection: a sample whose pole line makes an
  // angle above this (radians, in (0, pi/2]) with the pole lines of most of
  // its well-shaped neighbours is also a boundary/undersampled sample.
  double boundaryNormalAngle = 3.14159265358979323846 / 4;
  // Undersampling test of the boundary detection (local uniformity, after
  // Dey-Giesen): the vertices of a cocone candidate whose longest edge is
  // more than this many times the spacing at each of its vertices (the
  // longest edge of the vertex's second smallest candidate) are
  // boundary/undersampled samples, and so are, in turn, the vertices of the
  // candidates at a flagged sample longer than 3x their vertices' spacing;
  // the region they span becomes a hole. Catches holes narrower than the
  // local feature size, which the ratio test passes; misses holes less than
  // about this many spacings across. 0 turns it off; otherwise >= 1.
  // Default 10 (docs/reconstruction.md, Boundary filtering).
  double undersampledEdgeFactor = 10;
  bool filterBoundaries = true;
  // Close the gaps of the cocone candidates with other Delaunay facets that
  // continue the surface smoothly (a turn of at most 60 degrees, at most
  // twice the neighbour's size), except between two boundary samples; then
  // grow the surface from its border by an advancing front over all
  // Delaunay facets (docs/reconstruction.md).
  bool closeGaps = true;
  // Keep the genus of the extracted surface in the advancing front: refuse
  // the joins that would make a handle (two border loops of one component
  // merged). Off by default: on noisy, non-uniform scans it leaves more
  // boundary loops (docs/reconstruction.md, Advancing front).
  bool keepGenus = false;
  // Threads for the per-tetrahedron and per-point passes after the Delaunay
  // (renumbering, circumcentres, poles, cocone test, the extraction's vertex
  // repair and component search, output normals); 0 = every CPU the process
  // may run on (Linux: its affinity mask, so `taskset` is honoured). The
  // result is bit-identical for every value. The Delaunay, the walk and the
  // advancing front stay on one thread. Ignored by the universal wasm build
  // (no threads); the threaded core-mt, which the page uses when it is
  // cross-origin isolated, takes min(navigator.hardwareConcurrency, its pool)
  // for 0. The UI has no such setting.
  unsigned threads = 0;
  // Stages reported: "delaunay", "poles", "cocone", "boundary", "manifold".
  ProgressFn progress;
};

enum class LeftOutReason : uint8_t {
  Duplicate = 1,     // merged with an identical point
  Boundary = 2,      // boundary/undersampled cell, kept from making faces
  Pruned = 3,        // its candidate triangles were pruned as non-manifold
  NoCandidate = 4,   // no Delaunay triangle passed the cocone test
};

struct ReconstructResult {
  Mesh mesh;  // input points as vertices (interpolating), oriented triangles
  std::vector<float> poleNormals;          // #P*3 unit pole vectors
  std::vector<uint32_t> leftOut;           // samples used by no triangle
  std::vector<LeftOutReason> leftOutReason;  // one per leftOut entry
  DelaunayStats delaunay;
  size_t candidateTriangles = 0;     // facets that passed the cocone test
  size_t boundarySamples = 0;        // samples flagged by boundary filtering
  size_t boundaryFacetsDropped = 0;  // candidates with three boundary samples
  size_t prunedTriangles = 0;        // candidates removed at sharp edges
  size_t rejectedTriangles = 0;      // candidates the manifold walk left out
  size_t gapTriangles = 0;           // added (net) by gap closing and the front
  // Stage times; the Delaunay time is delaunay.ms. msPoles includes the
  // circumcentres.
  double msPoles = 0, msCocone = 0, msBoundary = 0, msManifold = 0, msTotal = 0;
};

Result reconstruct(const double* xyz, size_t numPoints,
                   const ReconstructOptions& options, ReconstructResult& out);

// ---------------------------------------------------------------------------
// Hole tracing and filling (core/src/fill_holes.cpp and its stages)
// ---------------------------------------------------------------------------

enum class FillStrategy {
  Angle,       // paper: smallest angle at v_i
  Length,      // paper: smallest sum of the ear's edge lengths
  Neighbours,  // paper: smallest product of normal angles to the neighbours
  MinWeight,   // Liepa's minimum-weight triangulation (small holes)
  None,        // trace and classify only
};
const char* fillStrategyName(FillStrategy s);
bool parseFillStrategy(const std::string& name, FillStrategy& out);

// Weights of the discrete Laplacian used by fairing.
enum class FairWeights { Uniform, Cotangent };

struct FillOptions {
  FillStrategy strategy = FillStrategy::Neighbours;
  // Loops with at most this many edges are holes and get filled; longer
  // loops are boundaries and only get shape improvement.
  uint32_t maxHoleEdges = 50;
  // An ear is correct only if its normal makes at most this angle (radians)
  // with the normals of the triangles next to it.
  double holeAngleLimit = 2.0943951023931953;       // 120 degrees
  double boundaryAngleLimit = 0.52359877559829882;  // 30 degrees
  bool improveBoundaries = true;
  // Boundary shape improvement only cuts ears whose angle at their middle
  // vertex is at most this (radians): it closes sharp notches, nothing more.
  double notchAngleLimit = 1.5707963267948966;  // 90 degrees
  // Optional refinement (Liepa: split patch faces to the edge length around
  // the hole, swap edges) and fairing (new vertices minimise a discrete
  // bi-Laplacian energy, hole boundary and its ring fixed) of filled holes.
  bool refine = false;
  bool fair = false;
  FairWeights fairWeights = FairWeights::Cotangent;
  // MinWeight above this many edges falls back to ear cutting (it is
  // O(n^3)); ear rules fall back to MinWeight up to this many edges.
  uint32_t minWeightMaxEdges = 200;
  ProgressFn progress;
};

// Skipped: a hole (not a boundary) left alone because the strategy is None.
enum class HoleOutcome : uint8_t { Filled, Partial, Boundary, Failed, Skipped };
const char* holeOutcomeName(HoleOutcome o);  // "filled", "partial", ...

struct HoleReport {
  uint32_t edges = 0;
  FillStrategy strategy = FillStrategy::None;  // the one that produced it
  HoleOutcome outcome = HoleOutcome::Failed;
  uint32_t trianglesAdded = 0;
  double ms = 0;
};

struct FillResult {
  Mesh mesh;                         // input mesh plus patches (+ new verts)
  std::vector<uint32_t> patchOf;     // #F: 0 for input faces, else hole id+1
  std::vector<std::vector<uint32_t>> loops;  // traced loops (vertex ids)
  std::vector<HoleReport> holes;     // one per traced loop
  size_t found = 0, filled = 0, partial = 0, boundary = 0;
  double ms = 0;
};

// Trace the boundary loops of a triangle mesh (paper 3.1). Every boundary
// edge ends up in exactly one loop; a loop runs along the border halfedges,
// so the mesh is on its left and the hole on its right seen from outside
// (docs/data-structures.md). Where several boundary edges meet at a vertex,
// the paper's halfspace rule keeps each loop as small as possible. Faces with
// a repeated index are ignored. O(F). InvalidArgument for a null array
// or an index out of range, NonFiniteInput for NaN/inf coordinates.
Result traceHoles(const double* xyz, size_t numVertices, const uint32_t* tri,
                  size_t numTriangles,
                  std::vector<std::vector<uint32_t>>& loops);

// Trace, classify and fill (paper 3.2, Fig. 3.3). Every face added passes
// exact checks against the mesh built so far: no new non-manifold edge, no
// intersection, normals within the angle limit; so a hole ends Filled,
// Partial (only correct faces kept) or Failed with the mesh exactly as it
// was. The input is a bit-identical prefix of out.mesh. Strategies fall back
// (reported in HoleReport::strategy): MinWeight -> Neighbours above
// minWeightMaxEdges or when its optimum fails a check; the ear rules ->
// MinWeight when they leave a hole of at most minWeightMaxEdges partial.
// Methods and limits: docs/hole-filling.md. Errors as traceHoles, plus
// InvalidArgument for bad angle limits and Cancelled by the progress
// callback (stage "fill", called once per loop and at the end).
Result fillHoles(const double* xyz, size_t numVertices, const uint32_t* tri,
                 size_t numTriangles, const FillOptions& options,
                 FillResult& out);

}  // namespace crustfill
