// The worker's message protocol, as plain functions so Node tests can drive
// it without a Worker. Every request is `{type, id, ...}`; every reply carries
// the same id and is either `{type: 'result', id, ...}` or
// `{type: 'error', id, message, status}`. Long requests also emit
// `{type: 'progress', id, stage, fraction}` while they run.
//
// The worker keeps, per input, the last reconstruction and the options that
// made it: a request whose reconstruction options are unchanged re-runs only
// the hole filling (never the Delaunay). Arrays in replies are listed in the
// transfer list and never share a buffer with what the worker keeps (copies,
// or results it keeps no reference to: keptMesh), so its cache stays intact.
// The core keeps the base of the fills (reconstructKept / keepMesh), and a
// run's mesh goes out without the input's positions (runPipeline).
import { displayInput } from '../bounds.js';

// The core worker's name. It carries a forced core build ('threaded' |
// 'universal', the page's `core=` URL parameter; load-core.js): the one
// thing a worker has before its first message.
export function coreWorkerName(core = '') {
  return core ? `crustfill-core core=${core}` : 'crustfill-core';
}

// The core build forced by a worker name from coreWorkerName, else ''.
export function forcedCoreOf(name) {
  const m = /(?:^| )core=(threaded|universal)$/.exec(name || '');
  return m ? m[1] : '';
}

/** Requests the page sends. */
export const Request = Object.freeze({
  // -> {version, memory, threads, build: 'threaded'|'universal', buildNote}
  // (buildNote: why the universal build runs, '' for the threaded one)
  Init: 'init',
  // {bytes: ArrayBuffer, name, options?} -> {points, triangles, bounds, report}
  // (core.worker.js also takes {blob: File|Blob} in place of bytes, and
  // passes it on as {at: {address, size}}: the bytes in the wasm heap)
  Read: 'read',
  // {positions, triangles?, name?} -> {points, triangles, bounds}
  SetInput: 'set-input',
  // In both replies, points is the input as float32 shifted by bounds.center
  // (bounds.js displayInput), ready to draw; the worker keeps the float64.
  Run: 'run', // {reconstruct?, fill?} -> run result (see runPipeline)
  Compare: 'compare', // {strategies: string[], fill?} -> {results: run result[]}
  Export: 'export', // {format: 'ply'|'obj'|'stl'|'off'|'xyz', asciiPly?} -> {bytes}
  Inspect: 'inspect', // {} -> {report}: SurfaceReport of the last result
  Mesh: 'mesh', // {} -> {positions, triangles}: copies of the last result's mesh
});

/** Replies the worker sends. */
export const Reply = Object.freeze({
  Result: 'result',
  Error: 'error',
  Progress: 'progress',
});

// Every progress event makes the page lay out, paint and composite a frame
// (the bar and its text), on the cores the run uses: at 50 ms, with the bar's
// width transition, the page drew 34 frames a second through a 200k run
// (1.25 s of the main thread's CPU and about as much again in the compositor
// and the GPU process over a 12.9 s run, loaded trace; docs/benchmarks.md
// "Browser", session 6). Four events a second still move the bar smoothly
// enough for runs of seconds to minutes.
const kProgressIntervalMs = 250;

export function createState() {
  return {
    input: null, // {positions: Float64Array, triangles: Uint32Array, name}
    recon: null, // reconstructKept() result for input with reconKey
    reconKey: '',
    keptFor: null, // the input whose base (reconstruction or mesh) the core keeps
    last: null, // {positions, triangles, patchOf}: the mesh shown on the page
    build: 'universal', // which core build runs (core.worker.js sets it)
    buildNote: '',
  };
}

class ProtocolError extends Error {
  constructor(message, status = 'invalid-argument') {
    super(message);
    this.status = status;
  }
}

function ensure(condition, message) {
  if (!condition) throw new ProtocolError(message);
}

function isTypedArray(v, Type) {
  return v instanceof Type;
}

// Unique ArrayBuffers of the typed arrays found in a reply (one level of
// objects and arrays deep is enough for the shapes below).
export function transferListOf(value, out = new Set()) {
  if (value === null || typeof value !== 'object') return [...out];
  if (ArrayBuffer.isView(value)) {
    out.add(value.buffer);
  } else if (value instanceof ArrayBuffer) {
    out.add(value);
  } else {
    for (const v of Array.isArray(value) ? value : Object.values(value)) transferListOf(v, out);
  }
  return [...out];
}

// A progress callback for the core that posts at most one event per stage
// every kProgressIntervalMs, plus each stage's first and last event.
function progressEmitter(id, emit, now) {
  let lastStage = '';
  let lastTime = -Infinity;
  return (stage, fraction) => {
    const t = now();
    if (stage !== lastStage || fraction >= 1 || t - lastTime >= kProgressIntervalMs) {
      lastStage = stage;
      lastTime = t;
      emit({ type: Reply.Progress, id, stage, fraction });
    }
    return true;
  };
}

// Boundary loops as three flat arrays, cheap to transfer.
function packLoops(loops, holes) {
  let total = 0;
  for (const l of loops) total += l.length;
  const vertices = new Uint32Array(total);
  const offsets = new Uint32Array(loops.length + 1);
  const outcome = [];
  let at = 0;
  loops.forEach((l, i) => {
    vertices.set(l, at);
    at += l.length;
    offsets[i + 1] = at;
    outcome.push(holes[i] ? holes[i].outcome : 'boundary');
  });
  return { vertices, offsets, outcome };
}

/**
 * Area-weighted vertex normals (#V*3, unit length; zero for unused
 * vertices), computed in the worker so the page's main thread does not
 * spend the time on large meshes. A run's reply takes the core's, the same
 * bits (fillKept's `normals`: crustfill.h vertexNormals); this one serves the
 * partial result of a failed fill.
 */
export function vertexNormals(positions, triangles) {
  // One pass over the faces and one over the vertices, no allocation in the
  // loops, and sqrt rather than Math.hypot (several times slower in V8): this
  // runs once per result, mostly before the JIT has warmed up. The sums go
  // straight into the float32 output (each face's cross product is taken in
  // double): a float64 accumulator would be one more fresh array the size of
  // the positions (1M points: 23 MB, about 70 ms of page faults here) for
  // normals that are only drawn.
  const out = new Float32Array(positions.length);
  for (let f = 0; f < triangles.length; f += 3) {
    const a = 3 * triangles[f];
    const b = 3 * triangles[f + 1];
    const c = 3 * triangles[f + 2];
    const ux = positions[b] - positions[a];
    const uy = positions[b + 1] - positions[a + 1];
    const uz = positions[b + 2] - positions[a + 2];
    const vx = positions[c] - positions[a];
    const vy = positions[c + 1] - positions[a + 1];
    const vz = positions[c + 2] - positions[a + 2];
    const nx = uy * vz - uz * vy;
    const ny = uz * vx - ux * vz;
    const nz = ux * vy - uy * vx;
    out[a] += nx;
    out[a + 1] += ny;
    out[a + 2] += nz;
    out[b] += nx;
    out[b + 1] += ny;
    out[b + 2] += nz;
    out[c] += nx;
    out[c + 1] += ny;
    out[c + 2] += nz;
  }
  for (let v = 0; v < out.length; v += 3) {
    const x = out[v];
    const y = out[v + 1];
    const z = out[v + 2];
    const len = Math.sqrt(x * x + y * y + z * z);
    if (len > 0) {
      out[v] = x / len;
      out[v + 1] = y / len;
      out[v + 2] = z / len;
    }
  }
  return out;
}

function optionsKey(options) {
  return JSON.stringify(options ?? {}, Object.keys(options ?? {}).sort());
}

// Strips what cannot cross into the core (progress comes from the worker).
function coreOptions(options, what) {
  if (options === undefined || options === null) return {};
  ensure(typeof options === 'object', `${what} options must be an object`);
  const { progress, ...rest } = options;
  void progress;
  return rest;
}

// The base the core keeps for fillKept (its reconstruction, or the input
// mesh), made if the kept one is not this input's. Returns the base
// {positions, triangles} as JS holds it.
function keptBase(core, state, msg, progress, now, stagesRun) {
  const { positions, triangles } = state.input;
  if (triangles.length > 0) {
    if (state.keptFor !== state.input) {
      state.keptFor = null;
      core.keepMesh(positions, triangles);
      state.keptFor = state.input;
    }
    return state.input;
  }
  const reconOptions = coreOptions(msg.reconstruct, 'reconstruct');
  const key = optionsKey(reconOptions);
  if (state.recon === null || state.reconKey !== key || state.keptFor !== state.input) {
    state.recon = null;
    state.keptFor = null;
    const tCall = now();
    state.recon = core.reconstructKept(positions, { ...reconOptions, progress });
    state.recon.callMs = now() - tCall;
    state.reconKey = key;
    state.keptFor = state.input;
    stagesRun.push('reconstruct');
  }
  // The reconstruction's vertices are the input points (crustfill.h).
  return { positions, triangles: state.recon.triangles };
}

// The filled mesh from the base and what fillKept appended to it:
// {positions, triangles, patchOf} (positions is the base's own array when
// the fill added no vertex; triangles and patchOf are fresh).
function filledMesh(base, fill) {
  let positions = base.positions;
  if (fill.addedPositions.length > 0) {
    positions = new Float64Array(base.positions.length + fill.addedPositions.length);
    positions.set(base.positions);
    positions.set(fill.addedPositions, base.positions.length);
  }
  const triangles = new Uint32Array(base.triangles.length + fill.addedTriangles.length);
  triangles.set(base.triangles);
  triangles.set(fill.addedTriangles, base.triangles.length);
  const patchOf = new Uint32Array(triangles.length / 3);
  patchOf.set(fill.addedPatchOf, base.triangles.length / 3);
  return { positions, triangles, patchOf };
}

// Runs (reconstruct if the input is a cloud and its options changed) + fill.
// The core keeps the base between runs (fillKept), so a fill copies none of
// it into the heap and gets back only the faces (and vertices) it added.
function runPipeline(core, state, msg, emit, now, strategyOverride) {
  ensure(state.input !== null, 'no input: send read or set-input first');
  const progress = progressEmitter(msg.id, emit, now);
  const t0 = now();
  const stagesRun = [];
  const { positions, triangles } = state.input;
  const isMesh = triangles.length > 0;
  const base = keptBase(core, state, msg, progress, now, stagesRun);
  const fillOptions = coreOptions(msg.fill, 'fill');
  if (strategyOverride !== undefined) fillOptions.strategy = strategyOverride;
  const tFill = now();
  let fill;
  try {
    // The facing check only where its answer is used (closedOutward below);
    // the filled mesh's vertex normals from the core, whose heap holds it
    // (crustfill.h vertexNormals: the bits of this file's vertexNormals, a
    // fraction of its time: 1.9M triangles in 90-160 ms of JS;
    // docs/benchmarks.md "Browser", session 14).
    fill = core.fillKept({ ...fillOptions, progress, facing: !isMesh, normals: true });
  } catch (e) {
    // Keep what was made (the reconstruction) so the page can still show it.
    if (!isMesh && stagesRun.length > 0) {
      e.partial = meshReply(base.positions, base.triangles, new Uint32Array(0));
    }
    throw e;
  }
  stagesRun.push('fill');
  const tEnd = now();
  const recon = isMesh ? null : state.recon;
  const mesh = filledMesh(base, fill);
  const stats = {
    points: positions.length / 3,
    inputTriangles: triangles.length / 3,
    reconstructedTriangles: recon ? recon.triangles.length / 3 : 0,
    triangles: mesh.triangles.length / 3,
    holesFound: fill.found,
    holesFilled: fill.filled,
    holesPartial: fill.partial,
    holesBoundary: fill.boundary,
    boundarySamples: recon ? recon.boundarySamples : 0,
    leftOut: recon ? recon.leftOut.length : 0,
    delaunayMs: recon ? recon.delaunay.ms : 0,
    finiteTets: recon ? recon.delaunay.finiteTets : 0,
    polesMs: recon ? recon.msPoles : 0,
    coconeMs: recon ? recon.msCocone : 0,
    boundaryMs: recon ? recon.msBoundary : 0,
    manifoldMs: recon ? recon.msManifold : 0,
    reconstructMs: recon ? recon.msTotal : 0,
    // The binding's call, its copies in and out included (reconstructMs is
    // the core's own time): the difference is what the JS <-> heap
    // conversions cost (docs/benchmarks.md, "Browser", session 6).
    reconstructCallMs: recon ? recon.callMs : 0,
    fillMs: tEnd - tFill,
    fillCoreMs: fill.ms,
    totalMs: tEnd - t0,
    stagesRun,
    strategy: fillOptions.strategy ?? 'neighbours',
    threads: core.threads(), // of the threaded passes of the reconstruction
  };
  return {
    stats,
    // The reply's mesh has no positions: its first vertices are the input's,
    // which the page has (read and set-input replies), and addedPositions
    // the fill's new ones after them (docs/embedding.md has the host API's
    // full mesh). What the worker keeps of it: keptMesh.
    mesh: {
      triangles: mesh.triangles,
      patchOf: mesh.patchOf,
      normals: fill.normals,
      addedPositions: fill.addedPositions.slice(),
      // Closed, one orientation throughout, every part facing outwards, so
      // the renderer draws front faces only (render-core.js): a
      // reconstruction is an oriented manifold (crustfill.h), every boundary
      // edge is in exactly one traced loop, a filled loop's patch keeps the
      // orientation and adds no non-manifold edge, and the core checked the
      // parts' volumes (fillKept's enclosesVolume, partsEnclosePositiveVolume
      // in crustfill.h). A mesh input's orientation is the user's: never
      // marked.
      closedOutward: !isMesh && fill.enclosesVolume === true,
    },
    kept: keptMesh(base, mesh.positions, fill.addedTriangles),
    loops: packLoops(fill.loops, fill.holes),
    holes: fill.holes,
    poleNormals: recon ? recon.poleNormals.slice() : new Float32Array(0),
  };
}

function meshReply(positions, triangles, patchOf, normals = vertexNormals(positions, triangles)) {
  return {
    positions: positions.slice(), triangles: triangles.slice(), patchOf: patchOf.slice(), normals,
  };
}

// What the worker keeps of a run's mesh for export, inspect and mesh: the
// base's arrays (or the filled positions, when the fill added vertices) and
// the patch faces, joined on first use. The reply transfers its own arrays,
// none of which this shares (1M points: no 46 MB copy for the reply).
function keptMesh(base, positions, patches) {
  const n = base.triangles.length;
  let triangles = patches.length === 0 ? base.triangles : null;
  return {
    positions,
    get triangles() {
      if (triangles === null) {
        triangles = new Uint32Array(n + patches.length);
        triangles.set(base.triangles);
        triangles.set(patches, n);
      }
      return triangles;
    },
  };
}

function setInput(core, state, positions, triangles, name) {
  state.input = { positions, triangles, name };
  state.recon = null;
  state.reconKey = '';
  state.last = null;
  state.keptFor = null;
  core.releaseKept();
}

const handlers = {
  [Request.Init](core, state) {
    return {
      version: core.version(), memory: core.memoryInfo(), threads: core.threads(),
      build: state.build, buildNote: state.buildNote,
    };
  },

  [Request.Read](core, state, msg) {
    const inHeap = msg.at !== undefined;
    ensure(inHeap || msg.bytes instanceof ArrayBuffer || ArrayBuffer.isView(msg.bytes),
      'read: bytes must be an ArrayBuffer or Uint8Array');
    ensure(typeof msg.name === 'string' && msg.name.length > 0, 'read: name must be a file name');
    let mesh;
    if (inHeap) {
      mesh = core.readMeshAt(msg.at.address, msg.at.size, msg.name, msg.options ?? {});
    } else {
      const bytes = ArrayBuffer.isView(msg.bytes)
        ? new Uint8Array(msg.bytes.buffer, msg.bytes.byteOffset, msg.bytes.byteLength)
        : new Uint8Array(msg.bytes);
      mesh = core.readMesh(bytes, msg.name, msg.options ?? {});
    }
    setInput(core, state, mesh.positions, mesh.triangles, msg.name);
    return { ...displayInput(mesh.positions), triangles: mesh.triangles.slice(), report: mesh.report };
  },

  [Request.SetInput](core, state, msg) {
    const p = msg.positions;
    ensure(isTypedArray(p, Float64Array) || isTypedArray(p, Float32Array) || Array.isArray(p),
      'set-input: positions must be a Float64Array, Float32Array or array');
    ensure(p.length % 3 === 0, `set-input: positions has ${p.length} numbers, not a multiple of 3`);
    const t = msg.triangles ?? new Uint32Array(0);
    ensure(isTypedArray(t, Uint32Array) || Array.isArray(t),
      'set-input: triangles must be a Uint32Array or array');
    ensure(t.length % 3 === 0, `set-input: triangles has ${t.length} indices, not a multiple of 3`);
    const positions = Float64Array.from(p);
    for (let i = 0; i < positions.length; ++i) {
      ensure(Number.isFinite(positions[i]), `set-input: coordinate ${i} is not a finite number`);
    }
    const triangles = Uint32Array.from(t);
    for (let i = 0; i < triangles.length; ++i) {
      ensure(triangles[i] < positions.length / 3,
        `set-input: triangle index ${triangles[i]} at ${i} is out of range`);
    }
    setInput(core, state, positions, triangles, msg.name ?? 'points');
    return { ...displayInput(positions), triangles: triangles.slice() };
  },

  [Request.Run](core, state, msg, emit, now) {
    const { kept, ...reply } = runPipeline(core, state, msg, emit, now);
    state.last = kept;
    return reply;
  },

  [Request.Compare](core, state, msg, emit, now) {
    ensure(Array.isArray(msg.strategies) && msg.strategies.length > 0,
      'compare: strategies must be a non-empty array of strategy names');
    const results = msg.strategies.map((s) => {
      const { kept, ...result } = runPipeline(core, state, msg, emit, now, s);
      void kept; // compare changes no kept result (export shows the last run's)
      return result;
    });
    return { results };
  },

  [Request.Export](core, state, msg) {
    ensure(typeof msg.format === 'string', 'export: format must be a string (ply, obj, stl, ...)');
    const mesh = state.last ?? state.input;
    ensure(mesh !== null, 'export: nothing to export yet');
    const options = msg.asciiPly === undefined ? {} : { asciiPly: Boolean(msg.asciiPly) };
    return { bytes: core.writeMesh(mesh.positions, mesh.triangles, msg.format, options) };
  },

  [Request.Mesh](core, state) {
    ensure(state.last !== null, 'mesh: no result yet');
    return { positions: state.last.positions.slice(), triangles: state.last.triangles.slice() };
  },

  [Request.Inspect](core, state) {
    const mesh = state.last ?? state.input;
    ensure(mesh !== null, 'inspect: nothing to inspect yet');
    return { report: core.inspectSurface(mesh.positions, mesh.triangles) };
  },
};

/**
 * Handles one request. Returns `{message, transfer}`: the reply and the
 * buffers to transfer with it. Never throws: failures become error replies.
 * @param core the wasm module (createCore())
 * @param state createState(), kept across requests
 * @param msg the request `{type, id, ...}`
 * @param emit posts an intermediate message (progress)
 * @param now clock in ms (performance.now in the worker)
 */
export function handleMessage(core, state, msg, emit = () => {}, now = () => performance.now()) {
  const id = msg && typeof msg === 'object' ? msg.id : undefined;
  try {
    ensure(msg !== null && typeof msg === 'object', 'a request must be an object {type, id, ...}');
    ensure(Number.isInteger(id), 'a request needs an integer id');
    const handler = Object.hasOwn(handlers, msg.type) ? handlers[msg.type] : undefined;
    ensure(handler !== undefined,
      `unknown request type '${msg.type}' (known: ${Object.values(Request).join(', ')})`);
    const result = handler(core, state, msg, emit, now);
    const message = { type: Reply.Result, id, request: msg.type, ...result };
    return { message, transfer: transferListOf(result) };
  } catch (e) {
    const message = {
      type: Reply.Error,
      id,
      request: msg && msg.type,
      message: e instanceof Error ? e.message : String(e),
      status: (e && e.status) || 'internal-error',
    };
    if (e && e.partial) message.partial = e.partial;
    return { message, transfer: e && e.partial ? transferListOf(e.partial) : [] };
  }
}
