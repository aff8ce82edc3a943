// The promise client over a worker: ids, transfer lists, progress, the
// running guard and cancel (terminate + a fresh worker). The worker is an
// in-process stand-in that answers through the real protocol handler.
import assert from 'node:assert/strict';
import { describe, test } from 'node:test';
import { CoreClient, CoreError } from '../../web/src/worker/client.js';
import { createState, handleMessage, Request } from '../../web/src/worker/protocol.js';
import { withKeptBase } from './fake-core.js';

// A Worker look-alike: answers each message on a later macrotask, like a real
// worker, unless `hold` is set (then it never answers: a long run).
function fakeWorkerFactory(core) {
  const workers = [];
  const spawn = () => {
    const state = createState();
    const w = {
      posted: [],
      terminated: false,
      hold: false,
      onmessage: null,
      onerror: null,
      postMessage(msg, transfer = []) {
        w.posted.push({ msg, transfer });
        if (w.hold && msg.type !== Request.Init) return;
        setTimeout(() => {
          if (w.terminated) return;
          const { message } = handleMessage(core, state, msg, (m) => w.onmessage({ data: m }));
          w.onmessage({ data: message });
        }, 0);
      },
      terminate() {
        w.terminated = true;
      },
    };
    workers.push(w);
    return w;
  };
  return { spawn, workers };
}

const core = withKeptBase({
  version: () => '1.2.3',
  readMesh: () => ({ positions: new Float64Array(9), triangles: new Uint32Array(0), report: {} }),
  memoryInfo: () => ({ maxBytes: 1, heapBytes: 1 }),
  threads: () => 1,
  reconstruct(xyz, o) {
    o.progress('delaunay', 0.5);
    return {
      positions: xyz, triangles: new Uint32Array([0, 1, 2]), poleNormals: new Float32Array(xyz.length),
      leftOut: new Uint32Array(0), delaunay: { ms: 0, finiteTets: 1 }, boundarySamples: 0,
      msPoles: 0, msCocone: 0, msManifold: 0, msTotal: 0,
    };
  },
  fillHoles(xyz, tri, o) {
    o.progress('fill', 1);
    return {
      positions: xyz, triangles: tri, patchOf: new Uint32Array(tri.length / 3), loops: [], holes: [],
      found: 0, filled: 0, partial: 0, boundary: 0, ms: 0,
    };
  },
});

// A client whose worker has answered init and then holds every request:
// the state of a long run in flight.
async function heldClient() {
  const { spawn, workers } = fakeWorkerFactory(core);
  const client = new CoreClient(spawn);
  await client.ready;
  workers[0].hold = true;
  return { client, workers, run: client.request(Request.Run, {}) };
}

describe('CoreClient', () => {
  test('ready resolves with the init reply; ids increase; transfers are passed on', async () => {
    const { spawn, workers } = fakeWorkerFactory(core);
    const client = new CoreClient(spawn);
    const ready = await client.ready;
    assert.equal(ready.version, '1.2.3');
    const positions = new Float64Array(9);
    await client.request(Request.SetInput, { positions }, { transfer: [positions.buffer] });
    const [init, set] = workers[0].posted;
    assert.equal(init.msg.type, 'init');
    assert.ok(set.msg.id > init.msg.id);
    assert.deepEqual(set.transfer, [positions.buffer]);
    client.dispose();
  });
  test('progress reaches the callback; the result resolves', async () => {
    const { spawn } = fakeWorkerFactory(core);
    const client = new CoreClient(spawn);
    await client.request(Request.SetInput, { positions: new Float64Array(9) });
    const seen = [];
    const reply = await client.request(Request.Run, {}, { onProgress: (s, f) => seen.push([s, f]) });
    assert.deepEqual(seen, [['delaunay', 0.5], ['fill', 1]]);
    assert.deepEqual(reply.stats.stagesRun, ['reconstruct', 'fill']);
    assert.equal(client.running, false);
    client.dispose();
  });
  test('an error reply rejects with a CoreError carrying status and message', async () => {
    const { spawn } = fakeWorkerFactory(core);
    const client = new CoreClient(spawn);
    await assert.rejects(client.request(Request.Run, {}), (e) => {
      assert.ok(e instanceof CoreError);
      assert.equal(e.status, 'invalid-argument');
      assert.match(e.message, /no input/);
      return true;
    });
    assert.equal(client.running, false, 'a failed run releases the guard');
    client.dispose();
  });
  test('a second long request while one runs is refused', async () => {
    const { client, run: first } = await heldClient();
    assert.equal(client.running, true);
    await assert.rejects(client.request(Request.Compare, { strategies: ['angle'] }),
      (e) => e.status === 'busy' && /already in progress/.test(e.message));
    client.cancel();
    await assert.rejects(first, (e) => e.status === 'cancelled');
    client.dispose();
  });
  test('cancel terminates the worker, rejects what was pending and starts a fresh one', async () => {
    const { client, workers, run } = await heldClient();
    const ready = client.cancel();
    await assert.rejects(run, (e) => e instanceof CoreError && e.status === 'cancelled');
    assert.equal(workers[0].terminated, true);
    assert.equal(workers.length, 2);
    assert.equal((await ready).version, '1.2.3');
    assert.equal(client.running, false);
    // The new worker is usable (and has no input: the page re-sends it).
    await client.request(Request.SetInput, { positions: new Float64Array(9) });
    const reply = await client.request(Request.Run, {});
    assert.equal(reply.type, 'result');
    client.dispose();
  });
  test('after cancel the restore requests reach the new worker before any later one', async () => {
    const { spawn, workers } = fakeWorkerFactory(core);
    let input = null;
    const client = new CoreClient(spawn, {
      restore: () => (input ? [[Request.SetInput, input]] : []),
    });
    await client.ready;
    input = { positions: new Float64Array(9) };
    await client.request(Request.SetInput, input);
    workers[0].hold = true;
    const run = client.request(Request.Run, {});
    client.cancel();
    await assert.rejects(run);
    const later = client.request(Request.SetInput, { positions: new Float64Array(3) });
    assert.deepEqual(workers[1].posted.map((p) => p.msg.type), ['init', 'set-input', 'set-input']);
    assert.equal(workers[1].posted[1].msg.positions.length, 9, 'the kept input comes first');
    await later;
    client.dispose();
  });
  test('a restore that is a long request (a file read again) does not make the client busy', async () => {
    const { spawn, workers } = fakeWorkerFactory(core);
    const client = new CoreClient(spawn, {
      restore: () => [[Request.Read, { bytes: new ArrayBuffer(4), name: 'kept.xyz' }]],
    });
    await client.ready;
    workers[0].hold = true;
    const run = client.request(Request.Run, {});
    client.cancel();
    await assert.rejects(run);
    assert.equal(client.running, false);
    // A new file dropped while the restore read is still in flight is sent, not refused.
    const next = client.request(Request.Read, { bytes: new ArrayBuffer(4), name: 'next.xyz' });
    assert.deepEqual(workers[1].posted.map((p) => p.msg.name), [undefined, 'kept.xyz', 'next.xyz']);
    await next;
    client.dispose();
  });
  test('a worker crash rejects every pending request', async () => {
    const { client, workers, run } = await heldClient();
    workers[0].onerror({ message: 'boom' });
    await assert.rejects(run, (e) => e.status === 'internal-error' && /boom/.test(e.message));
    client.dispose();
  });
});
