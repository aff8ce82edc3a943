/**
 * The crustfill core compiled to WebAssembly (web/src/wasm/core.mjs, built by
 * `scripts/build.sh wasm` from wasm/bindings.cpp).
 *
 * Every function is a free function: nothing returned needs `.delete()`.
 * Inputs are copied into the wasm heap for the call, and every output is a
 * fresh JavaScript-owned copy, so no view into the heap survives a call and
 * heap growth never detaches a result. The one thing the module keeps
 * between calls is the kept base (`reconstructKept` / `keepMesh`, filled by
 * `fillKept`, freed by `releaseKept` or the next of those two calls).
 *
 * Every failure throws an `Error` whose message is the core's message and
 * whose `status` is the core's status name (see {@link CoreStatus}). A stage
 * not built yet throws with status `'not-implemented'` and a message saying
 * so. An allocation the heap cannot satisfy throws with status
 * `'out-of-memory'` and a message "this cloud needs about X MB; the browser
 * allows Y MB".
 *
 * Options objects are checked: an unknown key or a value of the wrong type
 * throws (`'invalid-argument'`). Pass `{}` for the defaults; the options
 * argument itself is required by embind (pass `{}` or `undefined`).
 *
 * Shapes: `positions` is `#V*3` numbers (vertex v at 3v..3v+2), `triangles`
 * is `#F*3` vertex indices, counter-clockwise seen from outside.
 *
 * @packageDocumentation
 */

/** Status names, as `crustfill::statusName` spells them. */
export type CoreStatus =
  | 'invalid-argument' | 'io-error' | 'unknown-format' | 'parse-error' | 'empty-input'
  | 'non-finite-input' | 'too-few-points' | 'all-collinear' | 'all-coplanar' | 'not-manifold'
  | 'invalid-mesh' | 'cancelled' | 'out-of-memory' | 'not-implemented';

/** What every function throws on failure. */
export interface CoreError extends Error {
  status: CoreStatus;
}

/** Positions as any array-like of numbers; copied in as float64. */
export type PositionsIn = Float64Array | Float32Array | number[];
/** Triangle indices as any array-like of whole numbers; copied in as uint32. */
export type TrianglesIn = Uint32Array | Int32Array | number[];

/**
 * Progress callback: the stage name ("delaunay", "poles", ...) and a fraction
 * in [0, 1] of it. Returning `false` cancels the call (it throws with status
 * `'cancelled'`). An exception thrown from the callback stops the call too
 * and reaches the caller as it was thrown (not as a core `Error`); the call's
 * memory is freed either way.
 */
export type Progress = (stage: string, fraction: number) => boolean | void;

/** `crustfill::ReadOptions`. */
export interface ReadOptions {
  /** Keep faces (read as a mesh) or only the vertices (a cloud). Default true. */
  readFaces?: boolean;
  /** Drop non-finite vertices (and their faces) instead of failing. Default false. */
  dropNonFinite?: boolean;
  /** Merge vertices with bit-identical coordinates. Default true. */
  mergeDuplicates?: boolean;
}

/** `crustfill::ReadReport`. */
export interface ReadReport {
  format: 'xyz' | 'ply' | 'obj' | 'off' | 'stl' | string;
  pointsRead: number;
  facesRead: number;
  trianglesCreated: number;
  duplicatesMerged: number;
  nonFinite: number;
  degenerateFacesRemoved: number;
}

/** `crustfill::SurfaceReport`. */
export interface SurfaceReport {
  vertices: number;
  usedVertices: number;
  faces: number;
  edges: number;
  components: number;
  boundaryLoopSizes: Uint32Array;
  boundaryEdges: number;
  nonManifoldEdges: number;
  nonManifoldVertices: number;
  degenerateFaces: number;
  duplicateFaces: number;
  edgeManifold: boolean;
  manifold: boolean;
  oriented: boolean;
  closed: boolean;
  eulerCharacteristic: number;
  /** -1 unless an oriented manifold. */
  genus: number;
}

/** `crustfill::SurfaceRequirements`. */
export interface SurfaceRequirements {
  manifold?: boolean;
  oriented?: boolean;
  closed?: boolean;
  noDegenerate?: boolean;
  noDuplicate?: boolean;
  noSelfIntersections?: boolean;
}

/** `crustfill::DelaunayOptions`, plus `validate`. */
export interface DelaunayOptions {
  /** BRIO seed, a whole number below 2^53. The output does not depend on it. */
  seed?: number;
  progress?: Progress;
  /** Also run the exact checks of validateTetMesh and report `valid`. */
  validate?: boolean;
}

/** `crustfill::DelaunayStats` (64-bit counters as numbers). */
export interface DelaunayStats {
  points: number;
  duplicatesMerged: number;
  finiteTets: number;
  infiniteTets: number;
  orientCalls: number;
  orientExact: number;
  insphereCalls: number;
  insphereExact: number;
  insphereSymbolic: number;
  ms: number;
  /** Present when `validate` was set. */
  valid?: boolean;
  validationMessage?: string;
}

/** `crustfill::ReconstructOptions`. */
export interface ReconstructOptions {
  /** Cocone half-opening in radians. Default pi/8. */
  coconeAngle?: number;
  /** Boundary filtering ratio. Default 1.3. */
  boundaryRatio?: number;
  /** Normal test of the boundary detection, radians in (0, pi/2]. Default pi/4. */
  boundaryNormalAngle?: number;
  /**
   * A candidate longer than this times the sampling spacing at all its vertices spans an
   * undersampled region and becomes a hole. Default 10; 0 turns the test off, else >= 1.
   */
  undersampledEdgeFactor?: number;
  filterBoundaries?: boolean;
  /** Close candidate gaps with other Delaunay facets. Default true. */
  closeGaps?: boolean;
  /** The advancing front makes no handles (more loops on noisy scans). Default false. */
  keepGenus?: boolean;
  /** Threads of the threaded passes; 0 (default) = all the core has (see
   *  `threads()`). Always 1 in the universal build, at most the pool's in core-mt. */
  threads?: number;
  progress?: Progress;
}

/** `crustfill::ReconstructResult`. */
export interface ReconstructResult {
  /** The input points (interpolating). */
  positions: Float64Array;
  triangles: Uint32Array;
  /** #P*3 unit pole vectors. */
  poleNormals: Float32Array;
  /** Samples used by no triangle, with one LeftOutReason each (1 duplicate,
   *  2 boundary, 3 pruned, 4 no candidate). */
  leftOut: Uint32Array;
  leftOutReason: Uint8Array;
  delaunay: DelaunayStats;
  candidateTriangles: number;
  boundarySamples: number;
  msPoles: number;
  msCocone: number;
  /** boundary filtering (detectBoundarySamples + dropBoundaryFacets) */
  msBoundary: number;
  /** manifold extraction, gap closing and the advancing front */
  msManifold: number;
  msTotal: number;
}

export type FillStrategy = 'angle' | 'length' | 'neighbours' | 'minweight' | 'none';

/** `crustfill::FillOptions`. */
export interface FillOptions {
  /** Default 'neighbours'. */
  strategy?: FillStrategy;
  /** Loops with at most this many edges are holes. Default 50. */
  maxHoleEdges?: number;
  /** Radians. Default 2pi/3. */
  holeAngleLimit?: number;
  /** Radians. Default pi/6. */
  boundaryAngleLimit?: number;
  improveBoundaries?: boolean;
  refine?: boolean;
  fair?: boolean;
  /** Laplacian weights of fairing. Default 'cotangent'. */
  fairWeights?: 'uniform' | 'cotangent';
  /** MinWeight above this many edges falls back to ear cutting. Default 200. */
  minWeightMaxEdges?: number;
  progress?: Progress;
}

/** `crustfill::HoleReport`. */
export interface HoleReport {
  edges: number;
  strategy: FillStrategy;
  /** 'skipped': a hole left alone because the strategy is 'none'. */
  outcome: 'filled' | 'partial' | 'boundary' | 'failed' | 'skipped';
  trianglesAdded: number;
  ms: number;
}

/** `crustfill::FillResult`. */
export interface FillResult {
  positions: Float64Array;
  triangles: Uint32Array;
  /** #F: 0 for input faces, hole id + 1 for patch faces. */
  patchOf: Uint32Array;
  /** Traced loops (vertex ids), one per hole report. */
  loops: Uint32Array[];
  holes: HoleReport[];
  found: number;
  filled: number;
  partial: number;
  boundary: number;
  ms: number;
}

/**
 * `fillKept`'s result: a FillResult whose mesh is the kept base followed by
 * what the fill appended (the base is a bit-identical prefix of the fill's
 * mesh): vertex `baseVertices + i` is addedPositions[3i..3i+2], face
 * `baseTriangles + j` is addedTriangles[3j..3j+2] with patch addedPatchOf[j]
 * (the base's own faces have patch 0). `enclosesVolume` (false unless the
 * options ask with `facing: true`): every traced loop
 * was filled (`found === filled`) and each connected part of the filled mesh
 * encloses a positive signed volume; for a reconstruction (an oriented
 * manifold) that means closed with its faces looking outwards, so a camera
 * outside it sees only front faces. Meaningless for an unoriented base.
 * `normals` (only with `normals: true` in the options): the filled mesh's
 * area-weighted unit vertex normals, #V*3 float32 (zero for a vertex in no
 * face), bit for bit what web/src/worker/protocol.js `vertexNormals` gives.
 */
export interface KeptFillResult extends Omit<FillResult, 'positions' | 'triangles' | 'patchOf'> {
  baseVertices: number;
  baseTriangles: number;
  addedPositions: Float64Array;
  addedTriangles: Uint32Array;
  addedPatchOf: Uint32Array;
  enclosesVolume: boolean;
  normals?: Float32Array;
}

export interface CrustfillModule {
  /** Module version, "major.minor.patch". */
  version(): string;

  /**
   * Parses a file held in memory. The format follows the extension of
   * `name`, which also names the file in error messages.
   */
  readMesh(bytes: Uint8Array, name: string, options: ReadOptions | undefined):
    { positions: Float64Array; triangles: Uint32Array; report: ReadReport };

  /**
   * readMesh of `size` bytes written at `address` in the module's heap
   * (from _malloc; the caller frees them): no copy of the file's bytes.
   */
  readMeshAt(address: number, size: number, name: string, options: ReadOptions | undefined):
    { positions: Float64Array; triangles: Uint32Array; report: ReadReport };

  /**
   * Serializes a mesh (or a cloud: empty triangles). `format` is a bare
   * extension ("ply", "obj", "off", "stl", "xyz") or a file name.
   * PLY is binary little endian unless `asciiPly`.
   */
  writeMesh(positions: PositionsIn, triangles: TrianglesIn, format: string,
    options: { asciiPly?: boolean } | undefined): Uint8Array;

  /** Topology report of any index soup (indices are range-checked). */
  inspectSurface(positions: PositionsIn, triangles: TrianglesIn): SurfaceReport;

  /**
   * Checks requirements. A violated requirement is an answer
   * (`valid: false`, message naming every violation), not an exception.
   */
  validateSurface(positions: PositionsIn, triangles: TrianglesIn,
    requirements: SurfaceRequirements | undefined): { valid: boolean; message: string };

  /** Delaunay tetrahedralization; returns its statistics (not the tets). */
  delaunay(positions: PositionsIn, options: DelaunayOptions | undefined): DelaunayStats;

  /** Cocone reconstruction of a point cloud. */
  reconstruct(positions: PositionsIn, options: ReconstructOptions | undefined): ReconstructResult;

  /**
   * reconstruct, keeping its mesh in the module as the base `fillKept`
   * fills. The result has no `positions`: the vertices are the input points.
   * The previous base is freed first.
   */
  reconstructKept(positions: PositionsIn, options: ReconstructOptions | undefined):
    Omit<ReconstructResult, 'positions'>;

  /** Copies a triangle mesh in as the base `fillKept` fills (freeing the previous one). */
  keepMesh(positions: PositionsIn, triangles: TrianglesIn): void;

  /**
   * fillHoles of the kept base: nothing is copied in, and only what the fill
   * appended is copied out. Throws `'invalid-argument'` when no base is kept.
   */
  fillKept(options: (FillOptions & { facing?: boolean; normals?: boolean }) | undefined):
    KeptFillResult;

  /** Frees the kept base (fillKept then throws until a new one is kept). */
  releaseKept(): void;

  /** Boundary loops, each along border halfedges (hole on the right). */
  traceHoles(positions: PositionsIn, triangles: TrianglesIn): Uint32Array[];

  /** Trace, classify and fill; atomic per hole. */
  fillHoles(positions: PositionsIn, triangles: TrianglesIn,
    options: FillOptions | undefined): FillResult;

  /** The heap limit and current size that the out-of-memory message quotes;
   *  the allocator's break (the heap's high-water mark: the pages below it
   *  have been written) and the bytes it holds free below the break. */
  memoryInfo(): { maxBytes: number; heapBytes: number; breakBytes: number; freeBytes: number };

  /** Threads the threaded passes use by default: 1 in the universal build
   *  (core.mjs), min(navigator.hardwareConcurrency, 8) in core-mt.mjs. */
  threads(): number;

  /** A view of [address, address + size) made from the current memory; use it
   *  to fill a `_malloc`'d block (in core-mt, HEAPU8 can be stale after
   *  another thread grew the shared memory). */
  heapBytes(address: number, size: number): Uint8Array;

  /** Heap allocation for readMeshAt's bytes (0 when the heap cannot grow). */
  _malloc(size: number): number;
  _free(address: number): void;
  /** The heap as bytes; a new view after every growth (read it after _malloc). */
  HEAPU8: Uint8Array;
}

/**
 * Instantiates the module. In browsers and workers call it with no
 * arguments; in Node 20 pass `{ wasmBinary }` (Emscripten 3.1.6 cannot fetch
 * a file path there; see tests/js/load-core.js).
 */
export default function createCore(moduleArg?: { wasmBinary?: ArrayBuffer | Uint8Array }):
  Promise<CrustfillModule>;
