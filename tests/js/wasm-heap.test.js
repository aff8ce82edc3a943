// The wasm heap of the Delaunay stage on an input with many tetrahedra per
// point: the browser bench's torus (bench/web-bench-data.mjs), 17.6 per point
// at this size against the 7 reserved up front for uniform points. The heap
// of a wasm module never shrinks, so an array outgrown late leaves a hole
// beside its larger copy; the builder's probe (delaunay3d.cpp, growArrays)
// reserves the final arrays after the first 1/32 of the points instead
// (inputs of 65,536 points and more). The allocations are deterministic, so
// the heap's size after the call is too: before the probe this call grew the
// heap by 1.27x what it needs (below), with it by 0.90x.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { torusCloud } from '../../bench/web-bench-data.mjs';
import { loadCore } from './load-core.js';

test('the Delaunay of a 76k-point torus grows the wasm heap by little more than its output', async () => {
  const core = await loadCore(); // a fresh module: its heap holds nothing else yet
  const pts = torusCloud(80000);
  const before = core.memoryInfo().heapBytes;
  const s = core.delaunay(pts, {});
  const after = core.memoryInfo().heapBytes;
  assert.ok(s.points >= 65536, `${s.points} points: below the probe's minimum`);
  const tets = s.finiteTets + s.infiniteTets;
  assert.ok(tets > 15 * s.points, `${tets} tetrahedra for ${s.points} points: not the torus regime`);
  // What the call needs at its peak: the tetrahedra's vertex and neighbour
  // arrays (32 bytes each) and the copies of the points (input and sorted,
  // 24 bytes each per point). The heap grows in steps of up to 20% of its
  // size (Emscripten's overgrowth), hence a factor above 1.
  const needed = 32 * tets + 48 * s.points;
  assert.ok(after - before <= 1.15 * needed,
    `heap grew by ${after - before} bytes for ${needed} needed (${(after - before) / needed}x)`);
});
