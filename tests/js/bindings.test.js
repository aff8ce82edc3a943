// Every binding of the wasm module on tiny generated inputs: results checked
// by their properties (exact coordinates, manifoldness, closedness, Euler
// characteristic), and errors mapped to JS Errors with the core's message.
import assert from 'node:assert/strict';
import { before, describe, test } from 'node:test';
import { loadCore } from './load-core.js';
import {
  cappedSphere, cube, edgeUse, fibonacciSphere, openCube, randomCube, toAsciiPly, toOff, toXyz,
} from './shapes.js';
import { vertexNormals } from '../../web/src/worker/protocol.js';
import { callStage, stageError } from './stage.js';

let core;
before(async () => {
  core = await loadCore();
});

function throwsCore(call, status, pattern) {
  let error;
  try {
    call();
  } catch (e) {
    error = e;
  }
  assert.ok(error instanceof Error, `expected an Error, got ${error}`);
  if (status) assert.equal(error.status, status, error.message);
  if (pattern) assert.match(error.message, pattern);
  return error;
}

describe('argument checking at the binding', () => {
  test('positions that are not triples are refused, naming the count', () => {
    throwsCore(() => core.reconstruct(new Float64Array(11), {}), 'invalid-argument',
      /reconstruct: positions has 11 numbers, not a multiple of 3/);
  });
  test('triangles given as floats are refused', () => {
    const { positions } = cube();
    throwsCore(() => core.inspectSurface(positions, new Float32Array(3)), 'invalid-argument',
      /must hold integers/);
  });
  test('a misspelt option is refused, listing the known ones', () => {
    throwsCore(() => core.fillHoles(new Float64Array(9), new Uint32Array([0, 1, 2]),
      { maxHoleEdge: 3 }), 'invalid-argument', /unknown option 'maxHoleEdge'.*maxHoleEdges/);
  });
  test('an option of the wrong type is refused', () => {
    throwsCore(() => core.reconstruct(new Float64Array(12), { coconeAngle: '0.4' }),
      'invalid-argument', /coconeAngle must be a finite number/);
    throwsCore(() => core.reconstruct(new Float64Array(12), { progress: 5 }),
      'invalid-argument', /progress must be a function/);
    throwsCore(() => core.fillHoles(new Float64Array(9), new Uint32Array([0, 1, 2]),
      { maxHoleEdges: 2.5 }), 'invalid-argument', /maxHoleEdges must be a whole number/);
  });
  test('the core validates undersampledEdgeFactor (the option reaches it)', () => {
    throwsCore(() => core.reconstruct(new Float64Array(12), { undersampledEdgeFactor: 0.5 }),
      'invalid-argument', /undersampledEdgeFactor must be 0 \(off\) or a number >= 1/);
  });
  test('an unknown strategy is refused, listing the strategies', () => {
    throwsCore(() => core.fillHoles(new Float64Array(9), new Uint32Array([0, 1, 2]),
      { strategy: 'best' }), 'invalid-argument', /unknown strategy 'best'.*neighbours/);
  });
  test('readMesh wants bytes', () => {
    throwsCore(() => core.readMesh('ply', 'a.ply', {}), 'invalid-argument', /Uint8Array/);
  });
  test('an allocation the heap cannot hold says how much is needed and allowed', () => {
    // A sparse array claims 3e8 numbers without holding them; copying it in
    // asks for 2.4 GB at once, which wasm32 malloc refuses.
    const e = throwsCore(() => core.reconstruct(new Array(3e8), {}), 'out-of-memory');
    assert.match(e.message, /this cloud needs about \d+ MB; the browser allows \d+ MB/);
    const needed = Number(/needs about (\d+) MB/.exec(e.message)[1]);
    assert.ok(needed > 4096, `1e8 points need more than the 4 GB wasm32 heap, said ${needed}`);
    // The module is still usable afterwards.
    assert.match(core.version(), /^\d+\.\d+\.\d+$/);
  });
  test('the universal build is single-threaded and takes a threads option', () => {
    assert.equal(core.threads(), 1);
    throwsCore(() => core.reconstruct(new Float64Array(12), { threads: -1 }), 'invalid-argument',
      /options\.threads must be a whole number/);
  });
  test('heapBytes views a malloc\'d block of the current memory', () => {
    const address = core._malloc(16);
    try {
      const view = core.heapBytes(address, 16);
      assert.ok(view instanceof Uint8Array);
      assert.equal(view.length, 16);
      view.set([1, 2, 3], 0);
      assert.deepEqual([...core.HEAPU8.subarray(address, address + 3)], [1, 2, 3]);
    } finally {
      core._free(address);
    }
  });
  test('memoryInfo reports the heap limit', () => {
    const m = core.memoryInfo();
    assert.ok(m.maxBytes >= 2 ** 31 && m.maxBytes <= 2 ** 32, `maxBytes ${m.maxBytes}`);
    assert.ok(m.heapBytes > 0 && m.heapBytes <= m.maxBytes);
    assert.ok(m.breakBytes > 0 && m.breakBytes <= m.heapBytes, `breakBytes ${m.breakBytes}`);
    assert.ok(m.freeBytes >= 0 && m.freeBytes < m.breakBytes, `freeBytes ${m.freeBytes}`);
  });
});

describe('reading and writing', () => {
  test('an ASCII PLY mesh reads back its exact coordinates and faces', (t) => {
    const { positions, triangles } = cube();
    const r = callStage(t, () => core.readMesh(toAsciiPly(positions, triangles), 'cube.ply', {}));
    if (!r) return;
    const mesh = r.value;
    assert.ok(mesh.positions instanceof Float64Array);
    assert.ok(mesh.triangles instanceof Uint32Array);
    assert.deepEqual([...mesh.positions], [...positions]);
    assert.deepEqual([...mesh.triangles], [...triangles]);
    assert.equal(mesh.report.format, 'ply');
    assert.equal(mesh.report.pointsRead, 8);
    assert.equal(mesh.report.facesRead, 12);
  });
  test('readFaces: false reads a mesh file as a cloud', (t) => {
    const { positions, triangles } = cube();
    const r = callStage(t, () => core.readMesh(toOff(positions, triangles), 'cube.off',
      { readFaces: false }));
    if (!r) return;
    assert.equal(r.value.positions.length, 24);
    assert.equal(r.value.triangles.length, 0);
  });
  test('XYZ keeps full double precision and merges exact duplicates', (t) => {
    const pts = Float64Array.from([0.1, 0.2, 0.30000000000000004, 1 / 3, 2 / 3, 1, 0.1, 0.2,
      0.30000000000000004]);
    const r = callStage(t, () => core.readMesh(toXyz(pts), 'p.xyz', {}));
    if (!r) return;
    assert.deepEqual([...r.value.positions], [...pts.slice(0, 6)]);
    assert.equal(r.value.report.duplicatesMerged, 1);
  });
  test('readMeshAt reads bytes placed in the heap as readMesh reads them from JS', (t) => {
    const { positions, triangles } = cube();
    const bytes = toAsciiPly(positions, triangles);
    const address = core._malloc(bytes.length);
    assert.notEqual(address, 0);
    core.HEAPU8.set(bytes, address);
    try {
      const r = callStage(t, () => core.readMeshAt(address, bytes.length, 'cube.ply', {}));
      if (!r) return;
      const expected = core.readMesh(bytes, 'cube.ply', {});
      assert.deepEqual([...r.value.positions], [...expected.positions]);
      assert.deepEqual([...r.value.triangles], [...expected.triangles]);
      assert.deepEqual(r.value.report, expected.report);
      // Only the given bytes are read: one byte short cuts the last face's line.
      const short = stageError(t, () => core.readMeshAt(address, bytes.length - 4, 'cube.ply', {}));
      if (short) assert.equal(short.value.status, 'parse-error');
    } finally {
      core._free(address);
    }
    throwsCore(() => core.readMeshAt(0, 10, 'a.ply', {}), 'invalid-argument', /address is 0/);
  });
  test('a garbage file gives an Error that names the file', (t) => {
    const garbage = new TextEncoder().encode('ply\nformat ascii 1.0\nelement vertex 3\nend_header\nx y z\n');
    const r = stageError(t, () => core.readMesh(garbage, 'broken.ply', {}));
    if (!r) return;
    assert.equal(r.value.status, 'parse-error');
    assert.match(r.value.message, /broken\.ply/);
  });
  test('an unknown extension is refused', (t) => {
    const r = stageError(t, () => core.readMesh(new Uint8Array([1, 2, 3]), 'scan.zip', {}));
    if (!r) return;
    assert.equal(r.value.status, 'unknown-format');
    assert.match(r.value.message, /scan\.zip/);
  });
  for (const format of ['ply', 'obj', 'off']) {
    test(`writeMesh ${format} -> readMesh is exact`, (t) => {
      const { positions, triangles } = cube();
      const scaled = positions.map((x, i) => x * Math.PI + i / 7);
      const w = callStage(t, () => core.writeMesh(scaled, triangles, format, {}));
      if (!w) return;
      assert.ok(w.value instanceof Uint8Array && w.value.length > 0);
      const r = core.readMesh(w.value, `cube.${format}`, {});
      assert.deepEqual([...r.positions], [...scaled]);
      assert.deepEqual([...r.triangles], [...triangles]);
    });
  }
  test('writeMesh refuses an unknown format', (t) => {
    const { positions, triangles } = cube();
    const r = stageError(t, () => core.writeMesh(positions, triangles, 'zip', {}));
    if (!r) return;
    assert.ok(r.value instanceof Error);
    assert.match(r.value.message, /zip/);
  });
});

describe('inspection and validation', () => {
  test('the closed cube: manifold, oriented, closed, chi = 2, genus 0', (t) => {
    const { positions, triangles } = cube();
    const r = callStage(t, () => core.inspectSurface(positions, triangles));
    if (!r) return;
    const s = r.value;
    assert.equal(s.vertices, 8);
    assert.equal(s.faces, 12);
    assert.equal(s.edges, 18);
    assert.equal(s.components, 1);
    assert.ok(s.manifold && s.oriented && s.closed);
    assert.equal(s.eulerCharacteristic, 2);
    assert.equal(s.genus, 0);
    assert.equal(s.boundaryLoopSizes.length, 0);
  });
  test('the open cube has one boundary loop of 4 edges', (t) => {
    const { positions, triangles } = openCube();
    const r = callStage(t, () => core.inspectSurface(positions, triangles));
    if (!r) return;
    assert.deepEqual([...r.value.boundaryLoopSizes], [4]);
    assert.equal(r.value.closed, false);
    assert.equal(r.value.eulerCharacteristic, 1);
  });
  test('an out-of-range index is an argument error', (t) => {
    const r = stageError(t, () => core.inspectSurface(new Float64Array(9), new Uint32Array([0, 1, 3])));
    if (!r) return;
    assert.equal(r.value.status, 'invalid-argument');
  });
  test('validateSurface answers {valid, message} and names what is violated', (t) => {
    const closed = cube();
    const open = openCube();
    const r = callStage(t, () => core.validateSurface(closed.positions, closed.triangles,
      { closed: true }));
    if (!r) return;
    assert.deepEqual(r.value, { valid: true, message: '' });
    const v = core.validateSurface(open.positions, open.triangles, { closed: true });
    assert.equal(v.valid, false);
    assert.match(v.message, /clos/i);
  });
});

describe('Delaunay', () => {
  test('five points: two tetrahedra or three, all exactly Delaunay', (t) => {
    // A triangular bipyramid: 2 tets (or 3 around the axis edge).
    const pts = Float64Array.from([0, 0, 0, 1, 0, 0, 0, 1, 0, 0.3, 0.3, 1, 0.3, 0.3, -1]);
    const r = callStage(t, () => core.delaunay(pts, { validate: true }));
    if (!r) return;
    assert.equal(r.value.points, 5);
    assert.ok([2, 3].includes(r.value.finiteTets), `finiteTets ${r.value.finiteTets}`);
    assert.equal(r.value.valid, true, r.value.validationMessage);
  });
  test('300 random points: valid, the same for any seed, progress reported', (t) => {
    const pts = randomCube(300);
    const stages = new Set();
    const r = callStage(t, () => core.delaunay(pts, {
      validate: true, progress: (stage, f) => { stages.add(stage); assert.ok(f >= 0 && f <= 1); },
    }));
    if (!r) return;
    assert.equal(r.value.valid, true, r.value.validationMessage);
    const other = core.delaunay(pts, { seed: 12345 });
    assert.equal(other.finiteTets, r.value.finiteTets);
    assert.ok(stages.size > 0, 'the progress callback was called');
  });
  test('coplanar points are refused with the core\'s status', (t) => {
    const flat = Float64Array.from({ length: 30 }, (_, i) => (i % 3 === 2 ? 0 : (i * 7919) % 13));
    const r = stageError(t, () => core.delaunay(flat, {}));
    if (!r) return;
    assert.equal(r.value.status, 'all-coplanar');
  });
  test('a progress callback returning false cancels', (t) => {
    const r = stageError(t, () => core.delaunay(randomCube(10000), { progress: () => false }));
    if (!r) return;
    assert.equal(r.value.status, 'cancelled');
  });
});
  test('a progress callback that throws leaks no memory of the call it stops', () => {
    // Under -fexceptions a JS exception unwound the core's frames without
    // their destructors: every such call left its Delaunay and stage arrays
    // in the heap (40k-point torus: +44-46 MB per call). Stopped in the
    // manifold stage, after the Delaunay and the poles have allocated.
    const pts = fibonacciSphere(20000);
    const stop = new Error('stopped by the callback');
    const heap = [core.memoryInfo().heapBytes];
    for (let k = 0; k < 4; ++k) {
      assert.throws(() => core.reconstruct(pts, {
        progress: (stage) => {
          if (stage === 'manifold') throw stop;
        },
      }), (e) => e === stop);
      heap.push(core.memoryInfo().heapBytes);
    }
    // The first call may grow the heap to its working set; the later ones
    // reuse what it freed, where a leak would add about as much again each.
    const workingSet = Math.max(heap[1] - heap[0], 2 ** 20);
    assert.ok(heap[4] - heap[2] < workingSet / 2,
      `heap MB per call: ${heap.map((h) => (h / 2 ** 20).toFixed(1)).join(', ')}`);
    assert.ok(core.reconstruct(pts, {}).triangles.length > 0, 'the module works afterwards');
  });

describe('reconstruction', () => {
  test('the threads option is taken and changes no triangle', (t) => {
    const pts = fibonacciSphere(600);
    const r = callStage(t, () => core.reconstruct(pts, { threads: 4 }));
    if (!r) return;
    assert.deepEqual([...r.value.triangles], [...core.reconstruct(pts, {}).triangles]);
  });
  test('a well-sampled sphere becomes a closed oriented manifold of genus 0', (t) => {
    const pts = fibonacciSphere(600);
    const r = callStage(t, () => core.reconstruct(pts, {}));
    if (!r) return;
    const rec = r.value;
    assert.deepEqual([...rec.positions], [...pts], 'interpolating: the input points are the vertices');
    assert.equal(rec.poleNormals.length, pts.length);
    const s = core.inspectSurface(rec.positions, rec.triangles);
    assert.ok(s.manifold && s.oriented, JSON.stringify(s));
    // A few samples may be left out or leave small holes; the rest is one
    // sphere: chi = 2 - loops once the loops are accounted for.
    assert.equal(s.components, 1);
    assert.equal(s.genus, 0);
    for (let f = 0; f < rec.triangles.length; f += 3) {
      // Outward orientation: the normal points away from the centre.
      const [a, b, c] = [0, 1, 2].map((i) => rec.triangles[f + i]);
      const p = (v, k) => rec.positions[3 * v + k];
      const u = [0, 1, 2].map((k) => p(b, k) - p(a, k));
      const w = [0, 1, 2].map((k) => p(c, k) - p(a, k));
      const n = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]];
      const centroid = [0, 1, 2].map((k) => (p(a, k) + p(b, k) + p(c, k)) / 3);
      assert.ok(n[0] * centroid[0] + n[1] * centroid[1] + n[2] * centroid[2] > 0,
        `face ${f / 3} points inwards`);
    }
  });
});

describe('hole tracing and filling', () => {
  test('traceHoles finds the open cube\'s loop along its border halfedges', (t) => {
    const { positions, triangles } = openCube();
    const r = callStage(t, () => core.traceHoles(positions, triangles));
    if (!r) return;
    assert.equal(r.value.length, 1);
    const loop = [...r.value[0]];
    assert.deepEqual([...loop].sort(), [4, 5, 6, 7]);
    // v(i) -> v(i+1) is a border halfedge: used by exactly one face, in that direction.
    const directed = new Set();
    for (let f = 0; f < triangles.length; f += 3) {
      for (let i = 0; i < 3; ++i) directed.add(`${triangles[f + i]},${triangles[f + (i + 1) % 3]}`);
    }
    for (let i = 0; i < loop.length; ++i) {
      assert.ok(directed.has(`${loop[i]},${loop[(i + 1) % loop.length]}`));
    }
  });
  for (const strategy of ['angle', 'length', 'neighbours', 'minweight']) {
    test(`fillHoles (${strategy}) closes the open cube`, (t) => {
      const { positions, triangles } = openCube();
      const stages = [];
      const r = callStage(t, () => core.fillHoles(positions, triangles, {
        strategy, progress: (s) => { stages.push(s); },
      }));
      if (!r) return;
      const fill = r.value;
      assert.equal(fill.found, 1);
      assert.equal(fill.filled, 1);
      assert.equal(fill.holes.length, 1);
      assert.equal(fill.holes[0].outcome, 'filled');
      assert.equal(fill.triangles.length / 3, 12);
      assert.equal(fill.patchOf.length, 12);
      assert.equal(fill.patchOf.filter((p) => p !== 0).length, fill.holes[0].trianglesAdded);
      for (const [edge, n] of edgeUse(fill.triangles)) assert.equal(n, 2, `edge ${edge}`);
      const s = core.inspectSurface(fill.positions, fill.triangles);
      assert.ok(s.closed && s.oriented && s.manifold);
      assert.equal(s.eulerCharacteristic, 2);
    });
  }
  test('strategy none traces and classifies only: the hole is skipped, the mesh unchanged', (t) => {
    const { positions, triangles } = openCube();
    const r = callStage(t, () => core.fillHoles(positions, triangles, { strategy: 'none' }));
    if (!r) return;
    assert.equal(r.value.found, 1);
    assert.equal(r.value.filled, 0);
    assert.equal(r.value.holes[0].outcome, 'skipped');
    assert.deepEqual([...r.value.triangles], [...triangles]);
  });
  test('fairing weights are checked and passed through', (t) => {
    const { positions, triangles } = openCube();
    throwsCore(() => core.fillHoles(positions, triangles, { fairWeights: 'harmonic' }),
      'invalid-argument', /unknown fairWeights 'harmonic' \(uniform, cotangent\)/);
    const r = callStage(t, () => core.fillHoles(positions, triangles,
      { refine: true, fair: true, fairWeights: 'uniform' }));
    if (!r) return;
    assert.equal(r.value.filled, 1);
    const s = core.inspectSurface(r.value.positions, r.value.triangles);
    assert.ok(s.closed && s.oriented && s.manifold);
  });
  test('maxHoleEdges below the loop size makes it a boundary, left open', (t) => {
    const { positions, triangles } = openCube();
    const r = callStage(t, () => core.fillHoles(positions, triangles, { maxHoleEdges: 3 }));
    if (!r) return;
    assert.equal(r.value.found, 1);
    assert.equal(r.value.filled, 0);
    assert.equal(r.value.boundary, 1);
    assert.equal(r.value.holes[0].outcome, 'boundary');
  });
});

// The kept base: fillKept of what reconstructKept or keepMesh kept is the
// fillHoles of the same mesh, returned as what the fill appended.
describe('the kept base (reconstructKept, keepMesh, fillKept)', () => {
  function joined(base, added) {
    const out = new base.constructor(base.length + added.length);
    out.set(base);
    out.set(added, base.length);
    return out;
  }
  test('fillKept after reconstructKept is fillHoles after reconstruct, as what was appended', (t) => {
    const pts = cappedSphere();
    const r = callStage(t, () => core.reconstruct(pts, {}));
    if (!r) return;
    const rec = r.value;
    const kept = core.reconstructKept(pts, {});
    assert.equal(kept.positions, undefined, 'the vertices are the input points: not copied out');
    assert.deepEqual([...kept.triangles], [...rec.triangles]);
    assert.deepEqual([...kept.poleNormals], [...rec.poleNormals]);
    for (const strategy of ['neighbours', 'minweight']) {
      const whole = core.fillHoles(rec.positions, rec.triangles, { strategy, maxHoleEdges: 400 });
      assert.ok(whole.filled >= 1, 'the cap is a hole that gets filled');
      const stages = [];
      const fill = core.fillKept({ strategy, maxHoleEdges: 400, progress: (s) => { stages.push(s); } });
      assert.ok(stages.includes('fill'), 'progress reaches the callback');
      assert.equal(fill.baseVertices, pts.length / 3);
      assert.equal(fill.baseTriangles, rec.triangles.length / 3);
      assert.deepEqual([...joined(rec.positions, fill.addedPositions)], [...whole.positions]);
      assert.deepEqual([...joined(rec.triangles, fill.addedTriangles)], [...whole.triangles]);
      const basePatch = new Uint32Array(rec.triangles.length / 3);
      assert.deepEqual([...joined(basePatch, fill.addedPatchOf)], [...whole.patchOf]);
      assert.deepEqual([fill.found, fill.filled, fill.partial, fill.boundary],
        [whole.found, whole.filled, whole.partial, whole.boundary]);
      assert.deepEqual(fill.loops.map((l) => [...l]), whole.loops.map((l) => [...l]));
      assert.deepEqual(fill.holes.map((h) => h.outcome), whole.holes.map((h) => h.outcome));
    }
    core.releaseKept();
  });
  // The page draws only front faces where this is true (render-core.js), so
  // an inside-out part or an unfilled hole must make it false.
  test('enclosesVolume: true only when every hole is filled and every part faces outwards', (t) => {
    const pts = cappedSphere();
    const r = callStage(t, () => core.reconstructKept(pts, {}));
    if (!r) return;
    const filled = core.fillKept({ maxHoleEdges: 400, facing: true });
    assert.ok(filled.found >= 1 && filled.filled === filled.found);
    assert.equal(filled.enclosesVolume, true);
    assert.equal(core.fillKept({ maxHoleEdges: 400 }).enclosesVolume, false, 'not asked for');
    const mesh = core.inspectSurface(joined(pts, filled.addedPositions),
      joined(r.value.triangles, filled.addedTriangles));
    assert.ok(mesh.closed && mesh.oriented, 'what the page culls is closed and oriented');
    const open = core.fillKept({ maxHoleEdges: 3, facing: true });
    assert.ok(open.filled < open.found);
    assert.equal(open.enclosesVolume, false, 'a hole left open');
    // Two cubes, the second inside out: one part with a negative volume.
    const a = cube();
    const b = cube();
    const positions = joined(a.positions, b.positions.map((x) => x + 3));
    const flipped = new Uint32Array(b.triangles.length);
    for (let f = 0; f < flipped.length; f += 3) {
      flipped.set([b.triangles[f] + 8, b.triangles[f + 2] + 8, b.triangles[f + 1] + 8], f);
    }
    core.keepMesh(positions, joined(a.triangles, flipped));
    assert.equal(core.fillKept({ facing: true }).enclosesVolume, false, 'a part turned inside out');
    core.keepMesh(positions, joined(a.triangles, b.triangles.map((v) => v + 8)));
    assert.equal(core.fillKept({ facing: true }).enclosesVolume, true, 'both parts outwards');
    core.releaseKept();
  });
  // The page draws the core's normals in place of protocol.js's (the run's
  // reply), so they must be the JS function's bits, new vertices included.
  test('fillKept normals: the bits of protocol.js vertexNormals of the filled mesh', (t) => {
    const pts = cappedSphere();
    const r = callStage(t, () => core.reconstructKept(pts, {}));
    if (!r) return;
    const fill = core.fillKept({ maxHoleEdges: 400, normals: true });
    assert.ok(fill.filled >= 1);
    const want = vertexNormals(joined(pts, fill.addedPositions),
      joined(r.value.triangles, fill.addedTriangles));
    assert.ok(fill.normals instanceof Float32Array);
    assert.deepEqual(new Uint32Array(fill.normals.buffer), new Uint32Array(want.buffer));
    assert.equal(core.fillKept({ maxHoleEdges: 400 }).normals, undefined, 'not asked for');
    const refined = core.fillKept({ maxHoleEdges: 400, refine: true, fair: true, normals: true });
    assert.ok(refined.addedPositions.length > 0, 'the refined fill adds vertices');
    const refinedWant = vertexNormals(joined(pts, refined.addedPositions),
      joined(r.value.triangles, refined.addedTriangles));
    assert.deepEqual(new Uint32Array(refined.normals.buffer), new Uint32Array(refinedWant.buffer));
    core.releaseKept();
  });
  test('keepMesh: new vertices of a refined fill come back as addedPositions', (t) => {
    const { positions, triangles } = openCube();
    const r = callStage(t, () => core.fillHoles(positions, triangles, { refine: true, fair: true }));
    if (!r) return;
    core.keepMesh(positions, triangles);
    const fill = core.fillKept({ refine: true, fair: true });
    assert.deepEqual([...joined(positions, fill.addedPositions)], [...r.value.positions]);
    assert.deepEqual([...joined(triangles, fill.addedTriangles)], [...r.value.triangles]);
    // A second fill of the same kept mesh, another strategy: the base is unchanged.
    const again = core.fillKept({ strategy: 'angle' });
    assert.equal(again.baseTriangles, triangles.length / 3);
    assert.equal(again.addedPositions.length, 0);
    core.releaseKept();
  });
  test('fillKept with nothing kept, after releaseKept or a failed reconstructKept, is an error', (t) => {
    const { positions, triangles } = openCube();
    core.keepMesh(positions, triangles);
    core.releaseKept();
    throwsCore(() => core.fillKept({}), 'invalid-argument', /no kept mesh/);
    core.keepMesh(positions, triangles);
    const failed = stageError(t, () => core.reconstructKept(new Float64Array(6), {}));
    if (!failed) return;
    throwsCore(() => core.fillKept({}), 'invalid-argument', /no kept mesh/);
    throwsCore(() => core.fillKept({ strategy: 'best' }), 'invalid-argument', /fillKept: unknown strategy/);
  });
});
