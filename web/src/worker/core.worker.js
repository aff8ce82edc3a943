// The one worker that runs the core: instantiates the wasm module once and
// answers requests through protocol.js, one at a time and in the order they
// came (each is a synchronous wasm call; progress events go out while it
// runs). A read may carry the file itself (`blob`, a File or Blob): its bytes
// are streamed straight into the wasm heap here and parsed there
// (readMeshAt), once a message arrives on its `parseAfter` port if it has
// one (a MessagePort, transferred), so a big file never passes through the page's main thread
// and never exists as a whole in a JS ArrayBuffer too (1M points: 23 MB of
// fresh memory less, docs/benchmarks.md "Browser"). The core is the threaded
// build when the page is cross-origin isolated, else the universal one
// (load-core.js); init's reply says which, and with how many threads.
import { loadCore } from './load-core.js';
import { createState, forcedCoreOf, handleMessage, Reply } from './protocol.js';

const state = createState();
const corePromise = loadCore({ force: forcedCoreOf(self.name) }).then(({ core, build, note }) => {
  state.build = build;
  state.buildNote = note;
  return core;
});
// Before any request: the reader's and the fill's warm-ups (a failure shows
// up in handle()).
let queue = corePromise.then((core) => {
  warmUpReader(core);
  warmUpFill(core, warmUpTorus());
}, () => {});

// Reads a small generated binary PLY (float and double coordinates) a few
// times at startup. Wasm has no on-stack replacement: the first call of a
// function runs to its end in V8's baseline code, so the first big file
// would be parsed there, and later calls run the optimized code the warm-up
// got compiled (1M points, Node 20: 290-330 ms of CPU instead of 420-470;
// the warm-up costs 40-60 ms; docs/benchmarks.md "Browser").
function warmUpReader(core) {
  const n = 5000;
  for (const type of ['float', 'double']) {
    const header = new TextEncoder().encode('ply\nformat binary_little_endian 1.0\n'
      + `element vertex ${n}\nproperty ${type} x\nproperty ${type} y\nproperty ${type} z\n`
      + 'end_header\n');
    const Coords = type === 'float' ? Float32Array : Float64Array;
    const xyz = new Coords(3 * n);
    for (let i = 0; i < n; ++i) xyz.set([i % 71, Math.floor(i / 71), (i * 7) % 13], 3 * i);
    const size = header.length + xyz.byteLength;
    const address = core._malloc(size) >>> 0;
    if (address === 0) return;
    const heap = core.heapBytes(address, size);
    heap.set(header, 0);
    heap.set(new Uint8Array(xyz.buffer), header.length);
    try {
      for (let k = 0; k < 5; ++k) core.readMeshAt(address, size, 'warm-up.ply', {});
    } catch {
      // only a warm-up: a real read reports its own errors
    } finally {
      core._free(address);
    }
  }
}

// A generated torus mesh for the fill's warm-up: 10240 vertices, 20000
// triangles, three holes of 16, 32 and 56 border edges.
function warmUpTorus() {
  const nu = 160;
  const nv = 64;
  const positions = new Float64Array(3 * nu * nv);
  for (let i = 0; i < nu; ++i) {
    const u = (2 * Math.PI * i) / nu;
    for (let j = 0; j < nv; ++j) {
      const v = (2 * Math.PI * j) / nv;
      const c = 1 + 0.4 * Math.cos(v);
      positions.set([c * Math.cos(u), c * Math.sin(u), 0.4 * Math.sin(v)], 3 * (i * nv + j));
    }
  }
  // Grid cells left out: three rectangles of 4x4, 8x8 and 20x8 cells.
  const holes = [[10, 10, 4, 4], [60, 20, 8, 8], [110, 30, 20, 8]];
  const inHole = (i, j) => holes.some(([i0, j0, di, dj]) => i >= i0 && i < i0 + di && j >= j0 && j < j0 + dj);
  const tri = [];
  const at = (i, j) => (i % nu) * nv + (j % nv);
  for (let i = 0; i < nu; ++i) {
    for (let j = 0; j < nv; ++j) {
      if (inHole(i, j)) continue;
      // Counter-clockwise seen from outside (docs/data-structures.md).
      tri.push(at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j), at(i + 1, j + 1), at(i, j + 1));
    }
  }
  return { positions, triangles: Uint32Array.from(tri) };
}

// Fills the holes of the warm-up torus three times at startup, for the reason the
// reader is warmed up: the fill's passes over all the faces (validation,
// edge index, loop tracing) are each entered once per call, and the demo's
// mesh (3.6k triangles) leaves them in V8's baseline code, so the first
// dropped cloud's fill ran there (200k points: 0.33-0.40 s in the browser
// against 0.12-0.16 s with every function compiled optimized up front,
// Chromium `--js-flags=--no-liftoff,--no-wasm-lazy-compilation`, loaded;
// docs/benchmarks.md "Browser", session 6). 0.14 s for the three calls in
// Node 20 here (loaded), before the demo runs. With the run's vertex normals
// (the core's vertexNormals, crustfill.h: one loop over the faces, entered
// once per run) and its facing check.
function warmUpFill(core, { positions, triangles }) {
  try {
    // The runs' own path: a kept base filled again (protocol.js runPipeline).
    core.keepMesh(positions, triangles);
    for (let k = 0; k < 3; ++k) core.fillKept({ maxHoleEdges: 400, facing: true, normals: true });
  } catch {
    // only a warm-up: a real fill reports its own errors
  } finally {
    core.releaseKept();
  }
}

async function handle(msg) {
  let core;
  try {
    core = await corePromise;
  } catch (e) {
    self.postMessage({
      type: Reply.Error,
      id: msg && msg.id,
      message: `the WebAssembly core could not start: ${e && e.message ? e.message : e}`,
      status: 'internal-error',
    });
    return;
  }
  if (msg && typeof msg === 'object' && msg.blob instanceof Blob) {
    const { blob, parseAfter, ...rest } = msg;
    let at;
    try {
      at = await streamIntoHeap(core, blob);
      // The page's go (main.js loadFile): the bytes are in while the render
      // worker draws its preview of the file, the parse waits for that frame.
      if (parseAfter instanceof MessagePort) await firstMessage(parseAfter);
    } catch (e) {
      self.postMessage({
        type: Reply.Error, id: msg.id, request: msg.type,
        message: `${msg.name || 'file'}: could not be read: ${e && e.message ? e.message : e}`,
        status: e && e.status ? e.status : 'io-error',
      });
      return;
    }
    try {
      reply(core, { ...rest, at });
    } finally {
      core._free(at.address);
    }
    return;
  }
  reply(core, msg);
}

// Resolves with the first message on `port`, then closes it.
function firstMessage(port) {
  return new Promise((resolve) => {
    port.onmessage = (event) => {
      port.close();
      resolve(event.data);
    };
  });
}

function reply(core, request) {
  const { message, transfer } = handleMessage(core, state, request, (m) => self.postMessage(m));
  self.postMessage(message, transfer);
}

// Copies the blob's bytes chunk by chunk into one heap block; returns
// {address, size} for protocol.js's read (the caller frees the block).
async function streamIntoHeap(core, blob) {
  const size = blob.size;
  const address = core._malloc(Math.max(1, size)) >>> 0;
  if (address === 0) {
    const error = new Error(`the file is ${Math.ceil(size / 2 ** 20)} MB, more than the `
      + `browser lets the page allocate (${Math.floor(core.memoryInfo().maxBytes / 2 ** 20)} MB in all)`);
    error.status = 'out-of-memory';
    throw error;
  }
  try {
    // One view for the whole stream: nothing allocates in the heap meanwhile
    // (requests run one at a time), so it is neither detached nor stale.
    const heap = core.heapBytes(address, size);
    const reader = blob.stream().getReader();
    let at = 0;
    for (;;) {
      const { done, value } = await reader.read();
      if (done) break;
      if (at + value.length > size) throw new Error('the file grew while it was read');
      heap.set(value, at);
      at += value.length;
    }
    if (at !== size) throw new Error(`read ${at} of ${size} bytes`);
  } catch (e) {
    core._free(address);
    throw e;
  }
  return { address, size };
}

self.onmessage = (event) => {
  queue = queue.then(() => handle(event.data));
};
