// The worker protocol handler called as a plain function: ids, error
// replies, transfer lists, progress, and the reconstruction cache (a fill
// option change re-runs only the filling). A recording stand-in for the core
// checks what the handler asks of it; the real module checks the error path.
import assert from 'node:assert/strict';
import { before, describe, test } from 'node:test';
import {
  createState, handleMessage, Reply, Request, transferListOf, vertexNormals,
} from '../../web/src/worker/protocol.js';
import { withKeptBase } from './fake-core.js';
import { loadCore } from './load-core.js';
import { cappedSphere, cube, openCube } from './shapes.js';

// A stand-in core: reconstruct returns the cube, fillHoles closes nothing but
// reports one loop; every call is recorded; the kept base as the binding's
// (fake-core.js).
function fakeCore() {
  const calls = [];
  const { positions, triangles } = openCube();
  const core = withKeptBase({
    calls,
    version: () => '9.9.9',
    memoryInfo: () => ({ maxBytes: 4 * 2 ** 30, heapBytes: 2 ** 24 }),
    threads: () => 3,
    reconstruct(xyz, options) {
      calls.push(['reconstruct', options]);
      options.progress('delaunay', 0);
      options.progress('delaunay', 1);
      return {
        positions: xyz.slice(), triangles: triangles.slice(), poleNormals: new Float32Array(xyz.length),
        leftOut: new Uint32Array(0), leftOutReason: new Uint8Array(0),
        delaunay: { ms: 1, finiteTets: 5 }, boundarySamples: 0, msPoles: 1, msCocone: 1,
        msBoundary: 0.5, msManifold: 1, msTotal: 4, candidateTriangles: 10,
      };
    },
    fillHoles(xyz, tri, options) {
      calls.push(['fillHoles', options]);
      options.progress('fill', 0.5);
      return {
        positions: xyz.slice(), triangles: tri.slice(), patchOf: new Uint32Array(tri.length / 3),
        loops: [new Uint32Array([4, 5, 6, 7])],
        holes: [{ edges: 4, strategy: options.strategy, outcome: 'boundary', trianglesAdded: 0, ms: 0 }],
        found: 1, filled: 0, partial: 0, boundary: 1, ms: 0.1,
      };
    },
    writeMesh: (xyz, tri, format) => new TextEncoder().encode(`${format}:${xyz.length}:${tri.length}`),
    inspectSurface: (xyz, tri) => ({ vertices: xyz.length / 3, faces: tri.length / 3 }),
    readMesh(bytes, name) {
      if (name.endsWith('.bad')) {
        const e = new Error(`${name}: line 1: expected a number`);
        e.status = 'parse-error';
        throw e;
      }
      return { positions: positions.slice(), triangles: new Uint32Array(0), report: { pointsRead: 8 } };
    },
  });
  return core;
}

function send(core, state, msg) {
  const events = [];
  let clock = 0;
  const { message, transfer } = handleMessage(core, state, msg, (m) => events.push(m), () => (clock += 100));
  return { message, transfer, events };
}

describe('protocol handler (stand-in core)', () => {
  test('replies carry the request id and type', () => {
    const core = fakeCore();
    const { message } = send(core, createState(), { type: Request.Init, id: 41 });
    assert.equal(message.type, Reply.Result);
    assert.equal(message.id, 41);
    assert.equal(message.request, 'init');
    assert.equal(message.version, '9.9.9');
    assert.equal(message.threads, 3);
    assert.equal(message.build, 'universal', 'a fresh state says universal until the worker sets it');
    const threaded = createState();
    threaded.build = 'threaded';
    assert.equal(send(core, threaded, { type: Request.Init, id: 42 }).message.build, 'threaded');
  });
  test('malformed requests get error replies, never throws', () => {
    const core = fakeCore();
    const state = createState();
    const noId = send(core, state, { type: Request.Init }).message;
    assert.equal(noId.type, Reply.Error);
    assert.match(noId.message, /integer id/);
    const unknown = send(core, state, { type: 'explode', id: 3 }).message;
    assert.equal(unknown.type, Reply.Error);
    assert.equal(unknown.id, 3);
    assert.match(unknown.message, /unknown request type 'explode'/);
    assert.equal(unknown.status, 'invalid-argument');
    assert.equal(send(core, state, null).message.type, Reply.Error);
    const proto = send(core, state, { type: 'toString', id: 4 }).message;
    assert.equal(proto.type, Reply.Error, 'inherited properties are not request types');
  });
  test('run before any input is an error reply', () => {
    const { message } = send(fakeCore(), createState(), { type: Request.Run, id: 1 });
    assert.equal(message.type, Reply.Error);
    assert.match(message.message, /no input/);
  });
  test('set-input validates counts, finiteness and indices', () => {
    const core = fakeCore();
    const state = createState();
    const bad = [
      [{ positions: new Float64Array(4) }, /not a multiple of 3/],
      [{ positions: Float64Array.from([0, 0, NaN]) }, /coordinate 2 is not a finite number/],
      [{ positions: new Float64Array(9), triangles: Uint32Array.from([0, 1, 3]) }, /index 3 .* out of range/],
      [{ positions: 'points' }, /positions must be/],
    ];
    for (const [payload, pattern] of bad) {
      const { message } = send(core, state, { type: Request.SetInput, id: 2, ...payload });
      assert.equal(message.type, Reply.Error);
      assert.match(message.message, pattern);
    }
    assert.equal(state.input, null, 'a refused input changes nothing');
  });
  test('a fill option change re-runs only the filling; a reconstruct change re-runs both', () => {
    const core = fakeCore();
    const state = createState();
    send(core, state, { type: Request.SetInput, id: 1, positions: cube().positions });
    const first = send(core, state, {
      type: Request.Run, id: 2, reconstruct: { coconeAngle: 0.4 }, fill: { strategy: 'angle' },
    });
    assert.equal(first.message.type, Reply.Result, first.message.message);
    assert.deepEqual(first.message.stats.stagesRun, ['reconstruct', 'fill']);
    assert.equal(first.message.stats.threads, 3, 'the stats say how many threads the core has');
    const second = send(core, state, {
      type: Request.Run, id: 3, reconstruct: { coconeAngle: 0.4 }, fill: { strategy: 'length' },
    });
    assert.deepEqual(second.message.stats.stagesRun, ['fill']);
    assert.deepEqual(core.calls.map((c) => c[0]), ['reconstruct', 'fillHoles', 'fillHoles']);
    assert.equal(core.calls[2][1].strategy, 'length');
    const third = send(core, state, {
      type: Request.Run, id: 4, reconstruct: { coconeAngle: 0.5 }, fill: { strategy: 'length' },
    });
    assert.deepEqual(third.message.stats.stagesRun, ['reconstruct', 'fill']);
    assert.equal(core.calls.filter((c) => c[0] === 'reconstruct').length, 2);
    // A new input drops the cache.
    send(core, state, { type: Request.SetInput, id: 5, positions: cube().positions });
    const fourth = send(core, state, {
      type: Request.Run, id: 6, reconstruct: { coconeAngle: 0.5 }, fill: {},
    });
    assert.deepEqual(fourth.message.stats.stagesRun, ['reconstruct', 'fill']);
  });
  test('a mesh input skips reconstruction', () => {
    const core = fakeCore();
    const state = createState();
    const { positions, triangles } = openCube();
    send(core, state, { type: Request.SetInput, id: 1, positions, triangles });
    const { message } = send(core, state, { type: Request.Run, id: 2, fill: { strategy: 'angle' } });
    assert.deepEqual(message.stats.stagesRun, ['fill']);
    assert.deepEqual(core.calls.map((c) => c[0]), ['keepMesh', 'fillHoles']);
    assert.equal(message.stats.points, 8);
    send(core, state, { type: Request.Run, id: 3, fill: { strategy: 'length' } });
    assert.deepEqual(core.calls.map((c) => c[0]), ['keepMesh', 'fillHoles', 'fillHoles'],
      'the kept mesh is filled again without a new copy');
    assert.equal(message.stats.holesFound, 1);
    assert.equal(message.stats.holesBoundary, 1);
  });
  test('the transfer list holds exactly the reply\'s buffers, which are copies', () => {
    const core = fakeCore();
    const state = createState();
    send(core, state, { type: Request.SetInput, id: 1, positions: cube().positions });
    const { message, transfer } = send(core, state, { type: Request.Run, id: 2 });
    const buffers = [message.mesh.triangles, message.mesh.patchOf, message.mesh.normals,
      message.mesh.addedPositions, message.loops.vertices, message.loops.offsets,
      message.poleNormals].map((a) => a.buffer);
    assert.equal(transfer.length, buffers.length);
    for (const b of buffers) assert.ok(transfer.includes(b));
    assert.equal(message.mesh.positions, undefined, 'the input\'s positions stay with the page');
    // Transferring them must not detach what the worker keeps.
    assert.notEqual(message.mesh.triangles.buffer, state.last.triangles.buffer);
    assert.notEqual(message.mesh.triangles.buffer, state.recon.triangles.buffer);
    assert.notEqual(message.poleNormals.buffer, state.recon.poleNormals.buffer);
    structuredClone(message, { transfer });
    assert.equal(state.last.positions.length, 24, 'the cache survives the transfer');
  });
  test('the kept mesh is the base plus the patch faces and new vertices; the reply has what was added', () => {
    const core = fakeCore();
    const { triangles } = openCube();
    const patch = [4, 5, 6, 4, 6, 7];
    let added = [];
    const fillHoles = core.fillHoles;
    core.fillHoles = (xyz, tri, options) => {
      fillHoles(xyz, tri, options);
      return {
        positions: Float64Array.from([...xyz, ...added]), triangles: Uint32Array.from([...tri, ...patch]),
        patchOf: Uint32Array.from([...new Array(tri.length / 3).fill(0), 1, 1]),
        loops: [], holes: [], found: 1, filled: 1, partial: 0, boundary: 0, ms: 0.1,
      };
    };
    const state = createState();
    send(core, state, { type: Request.SetInput, id: 1, positions: cube().positions });
    const { message, transfer } = send(core, state, { type: Request.Run, id: 2 });
    assert.deepEqual([...message.mesh.triangles], [...triangles, ...patch]);
    assert.deepEqual([...message.mesh.patchOf], [...new Array(triangles.length / 3).fill(0), 1, 1]);
    assert.equal(message.mesh.addedPositions.length, 0);
    assert.equal(message.mesh.normals.length, 24);
    structuredClone(message, { transfer }); // detaches every reply array
    assert.equal(state.last.positions, state.input.positions, 'no new vertex: the input\'s are kept');
    assert.deepEqual([...state.last.triangles], [...triangles, ...patch]);
    const exported = send(core, state, { type: Request.Export, id: 3, format: 'ply' }).message;
    assert.equal(new TextDecoder().decode(exported.bytes), `ply:24:${triangles.length + 6}`);
    added = [0.5, 0.5, 2];
    const second = send(core, state, { type: Request.Run, id: 4, fill: { strategy: 'angle' } });
    assert.deepEqual(second.message.stats.stagesRun, ['fill']);
    assert.deepEqual([...second.message.mesh.addedPositions], added);
    assert.equal(second.message.mesh.normals.length, 27, 'normals for the new vertex too');
    structuredClone(second.message, { transfer: second.transfer });
    assert.equal(state.last.positions.length, 27);
    assert.deepEqual([...state.last.positions.slice(24)], added);
    assert.equal(state.input.positions.length, 24, 'the input is not changed');
  });
  test('loops are packed as vertices + offsets with one outcome each', () => {
    const core = fakeCore();
    const state = createState();
    send(core, state, { type: Request.SetInput, id: 1, positions: cube().positions });
    const { loops } = send(core, state, { type: Request.Run, id: 2 }).message;
    assert.deepEqual([...loops.vertices], [4, 5, 6, 7]);
    assert.deepEqual([...loops.offsets], [0, 4]);
    assert.deepEqual(loops.outcome, ['boundary']);
  });
  test('run stats: every stage time of the core, and the calls\' times around them', () => {
    const core = fakeCore();
    const state = createState();
    send(core, state, { type: Request.SetInput, id: 1, positions: cube().positions });
    const { message } = send(core, state, { type: Request.Run, id: 2 });
    const s = message.stats;
    assert.deepEqual([s.delaunayMs, s.polesMs, s.coconeMs, s.boundaryMs, s.manifoldMs, s.reconstructMs],
      [1, 1, 1, 0.5, 1, 4]);
    assert.equal(s.fillCoreMs, 0.1);
    // send()'s clock advances 100 ms a reading (progress events read it too):
    // both calls took time, and inside the run's total.
    assert.ok(s.reconstructCallMs >= 100 && s.fillMs >= 100, JSON.stringify(s));
    assert.ok(s.reconstructCallMs + s.fillMs <= s.totalMs, JSON.stringify(s));
    // A fill-only re-run reports the kept reconstruction's call.
    const again = send(core, state, { type: Request.Run, id: 3, fill: { strategy: 'angle' } });
    assert.deepEqual(again.message.stats.stagesRun, ['fill']);
    assert.equal(again.message.stats.reconstructCallMs, s.reconstructCallMs);
  });

  test('progress events carry the request id and stage, throttled per stage', () => {
    const core = fakeCore();
    const state = createState();
    send(core, state, { type: Request.SetInput, id: 1, positions: cube().positions });
    const { events } = send(core, state, { type: Request.Run, id: 7 });
    assert.ok(events.length >= 2);
    for (const e of events) {
      assert.equal(e.type, Reply.Progress);
      assert.equal(e.id, 7);
      assert.ok(typeof e.stage === 'string' && e.fraction >= 0 && e.fraction <= 1);
    }
    assert.deepEqual([...new Set(events.map((e) => e.stage))], ['delaunay', 'fill']);
  });
  test('compare runs the filling once per strategy on one reconstruction', () => {
    const core = fakeCore();
    const state = createState();
    send(core, state, { type: Request.SetInput, id: 1, positions: cube().positions });
    const { message, transfer } = send(core, state, {
      type: Request.Compare, id: 2, strategies: ['angle', 'length', 'neighbours', 'minweight'],
    });
    assert.equal(message.type, Reply.Result, message.message);
    assert.deepEqual(message.results.map((r) => r.stats.strategy), ['angle', 'length', 'neighbours', 'minweight']);
    assert.equal(core.calls.filter((c) => c[0] === 'reconstruct').length, 1);
    assert.equal(core.calls.filter((c) => c[0] === 'fillHoles').length, 4);
    assert.ok(transfer.length >= 4 * 6);
  });
  test('read errors keep the previous input; export and inspect use the last result', () => {
    const core = fakeCore();
    const state = createState();
    send(core, state, { type: Request.Read, id: 1, bytes: new ArrayBuffer(4), name: 'a.xyz' });
    const before = state.input;
    const bad = send(core, state, { type: Request.Read, id: 2, bytes: new ArrayBuffer(4), name: 'b.bad' });
    assert.equal(bad.message.type, Reply.Error);
    assert.equal(bad.message.status, 'parse-error');
    assert.match(bad.message.message, /b\.bad: line 1/);
    assert.equal(state.input, before);
    send(core, state, { type: Request.Run, id: 3 });
    const exp = send(core, state, { type: Request.Export, id: 4, format: 'ply' });
    assert.equal(new TextDecoder().decode(exp.message.bytes), 'ply:24:30');
    assert.deepEqual(exp.transfer, [exp.message.bytes.buffer]);
    assert.deepEqual(send(core, state, { type: Request.Inspect, id: 5 }).message.report,
      { vertices: 8, faces: 10 });
  });
  test('vertexNormals: unit, outward for CCW faces, area-weighted, zero when unused', () => {
    // Two triangles sharing edge 0-1: one in z = 0 (normal +z, area 2), one
    // in y = 0 (normal +y, area 0.5), and vertex 4 unused.
    const positions = Float64Array.from([0, 0, 0, 2, 0, 0, 0, 2, 0, 0, 0, 0.5, 9, 9, 9]);
    const n = vertexNormals(positions, Uint32Array.from([0, 1, 2, 0, 3, 1]));
    const at = (v) => [...n.slice(3 * v, 3 * v + 3)];
    assert.deepEqual(at(2), [0, 0, 1]);
    assert.deepEqual(at(3), [0, 1, 0]);
    const [x, y, z] = at(0); // weights 4 : 1 (twice the areas)
    assert.ok(Math.abs(x) < 1e-7 && Math.abs(y - 1 / Math.sqrt(17)) < 1e-6 && Math.abs(z - 4 / Math.sqrt(17)) < 1e-6);
    assert.deepEqual(at(4), [0, 0, 0]);
  });
  test('transferListOf finds nested typed arrays once each', () => {
    const a = new Float64Array(3);
    const list = transferListOf({ a, b: [a, { c: new Uint8Array(2) }], d: 'x' });
    assert.equal(list.length, 2);
  });
});

describe('protocol handler (wasm module)', () => {
  let core;
  before(async () => {
    core = await loadCore();
  });
  test('init answers with the module version and memory limit', () => {
    const { message } = send(core, createState(), { type: Request.Init, id: 1 });
    assert.match(message.version, /^\d+\.\d+\.\d+$/);
    assert.ok(message.memory.maxBytes > 0);
  });
  test('a core failure becomes an error reply with its status and message', () => {
    const state = createState();
    send(core, state, { type: Request.SetInput, id: 1, positions: new Float64Array(6) });
    const { message } = send(core, state, { type: Request.Run, id: 2, fill: { strategy: 'best' } });
    assert.equal(message.type, Reply.Error);
    assert.equal(message.id, 2);
    // Either reconstruction refuses two points, or (not built) says so.
    assert.ok(['too-few-points', 'not-implemented', 'invalid-argument'].includes(message.status),
      message.status);
    assert.ok(message.message.length > 0);
  });
  test('a run\'s reply is fillHoles of reconstruct, without the input\'s positions', () => {
    const pts = cappedSphere();
    const rec = core.reconstruct(pts, {});
    const state = createState();
    send(core, state, { type: Request.SetInput, id: 1, positions: pts });
    for (const [id, strategy] of [[2, 'neighbours'], [3, 'angle']]) {
      const whole = core.fillHoles(rec.positions, rec.triangles, { strategy });
      const { message } = send(core, state, { type: Request.Run, id, fill: { strategy } });
      assert.equal(message.type, Reply.Result, message.message);
      assert.ok(message.stats.holesFilled >= 1);
      assert.equal(message.mesh.positions, undefined);
      assert.equal(message.mesh.addedPositions.length, whole.positions.length - pts.length);
      assert.deepEqual([...message.mesh.triangles], [...whole.triangles]);
      assert.deepEqual([...message.mesh.patchOf], [...whole.patchOf]);
      assert.deepEqual([...state.last.triangles], [...whole.triangles]);
      assert.deepEqual([...state.last.positions], [...whole.positions]);
    }
    // A new input frees the kept base: the next run reconstructs again.
    send(core, state, { type: Request.SetInput, id: 4, positions: pts });
    const again = send(core, state, { type: Request.Run, id: 5 }).message;
    assert.deepEqual(again.stats.stagesRun, ['reconstruct', 'fill']);
  });
  test('an unreadable file becomes an error reply naming the file', () => {
    const state = createState();
    const bytes = new TextEncoder().encode('\x00\x01garbage').buffer;
    const { message } = send(core, state, { type: Request.Read, id: 3, bytes, name: 'junk.ply' });
    assert.equal(message.type, Reply.Error);
    if (message.status !== 'not-implemented') {
      assert.match(message.message, /junk\.ply/);
    } else {
      assert.match(message.message, /not built yet/);
    }
  });
});
