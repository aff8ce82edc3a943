// The render worker's fast PLY point reader (web/src/ply-points.js) against
// the core's reader: for every file it takes, the points and box it gives
// must be the core worker's read reply's, bit for bit (the renderer keeps its
// frame only then); every file it does not take gives null.
import assert from 'node:assert/strict';
import { before, describe, test } from 'node:test';
import { displayInput } from '../../web/src/bounds.js';
import { plyPointCount, plyPointLayout, readPlyPoints } from '../../web/src/ply-points.js';
import { loadCore } from './load-core.js';

// A binary little-endian PLY whose vertex records hold `props` ([type, name]),
// filled from xyz for x, y, z and from the record index elsewhere.
function binaryPly(xyz, props, { extra = '', tail = new Uint8Array(0) } = {}) {
  const sizes = { float: 4, double: 8, uchar: 1, int: 4, short: 2 };
  const n = xyz.length / 3;
  const header = new TextEncoder().encode(
    `ply\r\nformat binary_little_endian 1.0\r\ncomment made by a test\r\nelement vertex ${n}\r\n`
    + `${props.map(([t, name]) => `property ${t} ${name}\r\n`).join('')}${extra}end_header\r\n`);
  const stride = props.reduce((s, [t]) => s + sizes[t], 0);
  const bytes = new Uint8Array(header.length + n * stride + tail.length);
  bytes.set(header);
  const view = new DataView(bytes.buffer, header.length);
  const setters = {
    float: 'setFloat32', double: 'setFloat64', uchar: 'setUint8', int: 'setInt32', short: 'setInt16',
  };
  for (let i = 0; i < n; ++i) {
    let at = i * stride;
    for (const [t, name] of props) {
      const k = 'xyz'.indexOf(name);
      view[setters[t]](at, k >= 0 ? xyz[3 * i + k] : i % 100, true);
      at += sizes[t];
    }
  }
  bytes.set(tail, header.length + n * stride);
  return bytes;
}

// Far from the origin, with values float32 rounds and some exact duplicates
// of neither: the shift by the box centre must be the core worker's.
function cloud(n) {
  const xyz = new Float64Array(3 * n);
  for (let i = 0; i < n; ++i) {
    xyz[3 * i] = 4.5e5 + Math.cos(i * 0.37) * 3.1 + i * 1e-4;
    xyz[3 * i + 1] = -2.25e6 + Math.sin(i * 0.21) * 2.7;
    xyz[3 * i + 2] = 12.5 + Math.sin(i * 0.05) * Math.cos(i * 0.11);
  }
  return xyz;
}

function sameBits(a, b) {
  assert.equal(a.length, b.length);
  assert.deepEqual(new Uint32Array(a.buffer, a.byteOffset, a.length),
    new Uint32Array(b.buffer, b.byteOffset, b.length));
}

describe('ply-points: the render worker\'s fast path', () => {
  let core;
  before(async () => {
    core = await loadCore();
  });

  // What the core worker's read reply carries for display.
  function coreDisplay(bytes) {
    return displayInput(core.readMesh(bytes, 'cloud.ply', {}).positions);
  }

  for (const [label, props] of [
    ['three doubles (typed-array view)', [['double', 'x'], ['double', 'y'], ['double', 'z']]],
    ['three floats (typed-array view)', [['float', 'x'], ['float', 'y'], ['float', 'z']]],
    ['other properties around them (DataView)',
      [['uchar', 'red'], ['float', 'z'], ['double', 'y'], ['short', 'q'], ['float', 'x'], ['int', 'w']]],
  ]) {
    test(`${label}: the core's points and box, bit for bit`, async () => {
      const bytes = binaryPly(cloud(3001), props);
      const fast = await readPlyPoints(new Blob([bytes]));
      assert.notEqual(fast, null);
      const ref = coreDisplay(bytes);
      assert.deepEqual(fast.bounds, ref.bounds);
      sameBits(fast.points, ref.points);
    });
  }

  test('files it leaves to the core give null', async () => {
    const xyz = cloud(50);
    const doubles = [['double', 'x'], ['double', 'y'], ['double', 'z']];
    const ascii = new TextEncoder().encode(
      'ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n'
      + 'property float z\nend_header\n1 2 3\n');
    const withNaN = xyz.slice();
    withNaN[7] = NaN;
    const cases = {
      ascii,
      'big endian': new TextEncoder().encode(
        'ply\nformat binary_big_endian 1.0\nelement vertex 0\nproperty float x\nend_header\n'),
      'faces follow': binaryPly(xyz, doubles,
        { extra: 'element face 0\r\nproperty list uchar int vertex_indices\r\nelement face2 1\r\n' }),
      'no z': binaryPly(xyz.subarray(0, 99), [['double', 'x'], ['double', 'y'], ['double', 'w']]),
      'trailing bytes': binaryPly(xyz, doubles, { tail: new Uint8Array([10]) }),
      'short file': binaryPly(xyz, doubles).subarray(0, 500),
      'a NaN': binaryPly(withNaN, doubles),
      'not a PLY': new TextEncoder().encode('0 0 0\n1 0 0\n0 1 0\n'),
    };
    for (const [name, bytes] of Object.entries(cases)) {
      assert.equal(await readPlyPoints(new Blob([bytes])), null, name);
    }
    // An element with no records does not make it a mesh.
    const empty = binaryPly(xyz, doubles,
      { extra: 'element face 0\r\nproperty list uchar int vertex_indices\r\n' });
    assert.notEqual(await readPlyPoints(new Blob([empty])), null);
  });

  test('plyPointCount: the header\'s vertex count for a cloud it takes, else null', async () => {
    const doubles = [['double', 'x'], ['double', 'y'], ['double', 'z']];
    assert.equal(await plyPointCount(new Blob([binaryPly(cloud(50), doubles)])), 50);
    // From the header alone: a short file still has its count (the core reports it).
    assert.equal(await plyPointCount(new Blob([binaryPly(cloud(50), doubles).subarray(0, 500)])), 50);
    const mesh = binaryPly(cloud(50), doubles,
      { extra: 'element face 2\r\nproperty list uchar int vertex_indices\r\n' });
    assert.equal(await plyPointCount(new Blob([mesh])), null);
    assert.equal(await plyPointCount(new Blob([new TextEncoder().encode('0 0 0\n')])), null);
  });

  test('plyPointLayout: where x, y, z are in a record', () => {
    const head = binaryPly(new Float64Array(0),
      [['uchar', 'a'], ['float', 'x'], ['double', 'y'], ['float', 'z']]);
    const layout = plyPointLayout(head);
    assert.deepEqual(layout, {
      dataOffset: head.length,
      count: 0,
      stride: 17,
      xyz: [{ offset: 1, type: 'Float32' }, { offset: 5, type: 'Float64' }, { offset: 13, type: 'Float32' }],
    });
  });
});
