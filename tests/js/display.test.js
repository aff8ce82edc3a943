// The page's pure helpers: the input prepared for display by the core worker
// (bounds, float32 shifted by the box centre) and the compare view's grid.
import assert from 'node:assert/strict';
import { describe, test } from 'node:test';
import { boundsOf, displayInput } from '../../web/src/bounds.js';
import { meshGeometry } from '../../web/src/geometry.js';
import { viewportsOf } from '../../web/src/layout.js';
import { pointSize } from '../../web/src/point-size.js';

describe('display helpers', () => {
  test('displayInput: the box, and float32 points relative to its centre', () => {
    // Far from the origin: float32 of the raw coordinates would lose the 1e-3 offsets.
    const xyz = Float64Array.from([1e6, 2e6, -3e6, 1e6 + 2, 2e6 + 4, -3e6 + 0.002]);
    const { bounds, points } = displayInput(xyz);
    assert.deepEqual(bounds.center, [1e6 + 1, 2e6 + 2, -3e6 + 0.001]);
    assert.ok(Math.abs(bounds.diagonal - Math.hypot(2, 4, 0.002)) < 1e-9);
    assert.ok(points instanceof Float32Array);
    assert.deepEqual([...points].map((v) => Math.round(v * 1e6) / 1e6), [-1, -2, -0.001, 1, 2, 0.001]);
    assert.deepEqual(boundsOf(new Float64Array(0)), { center: [0, 0, 0], diagonal: 1 });
  });
  test('pointSize: a fixed share of the diagonal for small clouds, about the spacing for dense ones', () => {
    assert.equal(pointSize(9, 1839, false), 9 / 90);
    assert.equal(pointSize(22, 1839, true), 22 / 220);
    // 1M points: 1.5 sqrt(N) = 1500, so d/1500, whether over a mesh or not.
    assert.equal(pointSize(3, 1e6, false), 3 / 1500);
    assert.equal(pointSize(3, 1e6, true), 3 / 1500);
    // Never larger for more points.
    let last = Infinity;
    for (const n of [10, 1e3, 1e4, 1e5, 1e6, 1e7]) {
      const s = pointSize(1, n, false);
      assert.ok(s <= last, `n=${n}`);
      last = s;
    }
  });
  test('meshGeometry: patch faces after the input faces, the index copied only to get them there', () => {
    const positions = Float64Array.from({ length: 15 }, (_, i) => i);
    const triangles = Uint32Array.from([0, 1, 2, 1, 2, 3, 2, 3, 4]);
    // Patches already last (what the fill gives): the triangles are the index.
    const last = meshGeometry(positions, triangles, Uint32Array.from([0, 0, 1]), [0, 0, 0]);
    assert.equal(last.index.array, triangles);
    assert.deepEqual(last.groups.map((g) => [g.start, g.count, g.materialIndex]), [[0, 6, 0], [6, 3, 1]]);
    const none = meshGeometry(positions, triangles, new Uint32Array(3), [0, 0, 0]);
    assert.equal(none.index.array, triangles);
    // A patch face in the middle moves after the others, in order.
    const middle = meshGeometry(positions, triangles, Uint32Array.from([0, 2, 0]), [0, 0, 0]);
    assert.notEqual(middle.index.array, triangles);
    assert.deepEqual([...middle.index.array], [0, 1, 2, 2, 3, 4, 1, 2, 3]);
    assert.deepEqual(middle.groups.map((g) => [g.start, g.count]), [[0, 6], [6, 3]]);
  });
  test('viewportsOf tiles the view without gaps or overlaps', () => {
    assert.deepEqual(viewportsOf(801, 500, 0), [{ x: 0, y: 0, width: 801, height: 500 }]);
    for (const n of [1, 2, 3, 4, 5]) {
      const ports = viewportsOf(801, 501, n);
      assert.equal(ports.length, n);
      const area = ports.reduce((a, p) => a + p.width * p.height, 0);
      const cols = n <= 1 ? 1 : n <= 2 ? 2 : Math.ceil(Math.sqrt(n));
      const cells = cols * Math.ceil(n / cols);
      // n cells of a full grid of `cells`: their area is at most the view's.
      assert.ok(area <= 801 * 501 && area >= (801 * 501 * n) / cells - 2 * 801 - 2 * 501, `n=${n}`);
      for (let i = 0; i < n; ++i) {
        for (let j = i + 1; j < n; ++j) {
          const a = ports[i];
          const b = ports[j];
          const apart = a.x + a.width <= b.x || b.x + b.width <= a.x
            || a.y + a.height <= b.y || b.y + b.height <= a.y;
          assert.ok(apart, `panels ${i} and ${j} of ${n} overlap`);
        }
      }
    }
  });
});
