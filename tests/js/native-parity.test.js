// Same inputs, same outputs: the native CLI (build/native/cli/crustfill,
// built by npm test before these run) and the wasm module on the same
// generated files. Meshes are compared as the bytes of the core's PLY writer,
// which pins every coordinate and every triangle exactly. A stage that is not
// built must be not built on both sides (CLI exit 2, wasm NotImplemented).
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { after, before, describe, test } from 'node:test';
import { fileURLToPath } from 'node:url';
import { loadCore } from './load-core.js';
import { fibonacciSphere, noisySphere, openCube, randomCube, toOff, toXyz } from './shapes.js';

const kCli = fileURLToPath(new URL('../../build/native/cli/crustfill', import.meta.url));
let core;
let dir;

before(async () => {
  assert.ok(existsSync(kCli), `${kCli} is missing: run \`bash scripts/build.sh native\` first`);
  core = await loadCore();
  dir = mkdtempSync(join(tmpdir(), 'crustfill-parity-'));
});
after(() => rmSync(dir, { recursive: true, force: true }));

function cli(...args) {
  const r = spawnSync(kCli, args, { encoding: 'utf8', timeout: 60000 });
  return { code: r.status, stdout: r.stdout, stderr: r.stderr };
}

function file(name, bytes) {
  const path = join(dir, name);
  writeFileSync(path, bytes);
  return path;
}

// Runs the wasm side; returns its value, or null when it says not built, in
// which case the CLI must have said so too (exit 2) and the test is skipped.
function bothOrNeither(t, native, wasm) {
  let value;
  try {
    value = wasm();
  } catch (e) {
    if (e.status !== 'not-implemented') throw e;
    assert.equal(native.code, 2, `wasm says '${e.message}', the CLI exited ${native.code}: ${native.stderr}`);
    assert.match(native.stderr, /not built/);
    t.skip(`not built on either side: ${e.message}`);
    return null;
  }
  assert.equal(native.code, 0, `the CLI failed where wasm succeeded: ${native.stderr}`);
  return value;
}

const camelToSnake = (s) => s.replace(/[A-Z]/g, (c) => `_${c.toLowerCase()}`);

describe('native CLI and wasm give the same outputs', () => {
  // Binary formats must match byte for byte. Text formats must read back to
  // the same exact doubles: the writer prints the shortest round-trip
  // decimal where the C++ library has floating-point to_chars (g++ 12) and
  // "%.17g" where it has not (Emscripten 3.1.6's libc++), so the digits may
  // differ while the values do not.
  const kBinary = new Set(['ply', 'stl']);
  for (const format of ['ply', 'obj', 'off', 'stl']) {
    test(`convert off -> ${format}: ${kBinary.has(format) ? 'identical bytes' : 'identical values'}`, (t) => {
      const { positions, triangles } = openCube();
      const input = file('open-cube.off', toOff(positions.map((x) => x * 1.1 + 0.05), triangles));
      const out = join(dir, `open-cube-out.${format}`);
      const native = cli('convert', input, '-o', out);
      const bytes = bothOrNeither(t, native, () => {
        const m = core.readMesh(new Uint8Array(readFileSync(input)), 'open-cube.off', {});
        return core.writeMesh(m.positions, m.triangles, format, {});
      });
      if (!bytes) return;
      if (kBinary.has(format)) {
        assert.ok(Buffer.from(bytes).equals(readFileSync(out)), `${format} bytes differ`);
        return;
      }
      const mine = core.readMesh(bytes, `wasm.${format}`, {});
      const theirs = core.readMesh(new Uint8Array(readFileSync(out)), `native.${format}`, {});
      assert.deepEqual([...mine.positions], [...theirs.positions]);
      assert.deepEqual([...mine.triangles], [...theirs.triangles]);
      assert.equal(mine.positions.length, 24);
    });
  }

  test('inspect: the same report', (t) => {
    const { positions, triangles } = openCube();
    const input = file('inspect.off', toOff(positions, triangles));
    const native = cli('inspect', input);
    const report = bothOrNeither(t, native, () => core.inspectSurface(positions, triangles));
    if (!report) return;
    const json = JSON.parse(native.stdout);
    const flat = { ...json, ...(json.surface || {}) };
    let compared = 0;
    for (const [key, value] of Object.entries(report)) {
      const nativeValue = flat[key] ?? flat[camelToSnake(key)];
      if (nativeValue === undefined) continue;
      const wasmValue = ArrayBuffer.isView(value) ? [...value] : value;
      assert.deepEqual(nativeValue, wasmValue, `inspect field ${key}`);
      compared += 1;
    }
    assert.ok(compared >= 5, `only ${compared} fields in common: ${native.stdout}`);
  });

  test('delaunay: same point and tetrahedron counts, valid on both sides', (t) => {
    const pts = randomCube(2000, 3);
    const input = file('cube-2000.xyz', toXyz(pts));
    const statsPath = join(dir, 'delaunay.json');
    const native = cli('delaunay', input, '--validate', '--stats', statsPath);
    const stats = bothOrNeither(t, native, () => core.delaunay(pts, { validate: true }));
    if (!stats) return;
    const json = JSON.parse(readFileSync(statsPath, 'utf8'));
    assert.equal(json.points, stats.points);
    assert.equal(json.finite_tets, stats.finiteTets);
    assert.equal(json.valid, true);
    assert.equal(stats.valid, true, stats.validationMessage);
  });

  test('reconstruct --fill none: identical mesh', (t) => {
    const pts = fibonacciSphere(800);
    const input = file('sphere-800.xyz', toXyz(pts));
    const out = join(dir, 'sphere-recon.ply');
    const statsPath = join(dir, 'recon.json');
    const native = cli('reconstruct', input, '-o', out, '--fill', 'none', '--quiet', '--stats', statsPath);
    const rec = bothOrNeither(t, native, () => core.reconstruct(pts, {}));
    if (!rec) return;
    const json = JSON.parse(readFileSync(statsPath, 'utf8'));
    assert.equal(json.reconstruct.triangles, rec.triangles.length / 3);
    const bytes = core.writeMesh(rec.positions, rec.triangles, 'ply', {});
    assert.ok(Buffer.from(bytes).equals(readFileSync(out)), 'reconstructed meshes differ');
  });

  // Regression (session 11): the advancing front's queue ordered its entries
  // by score and facet only; the same facet proposed from two border
  // halfedges with the same score then came out in the order of the
  // library's heap, which libc++ (wasm) and libstdc++ (native) build
  // differently: the same triangles in other orders on these clouds (and
  // other triangles on sphere_20k.xyz). Three noisy spheres, all three
  // different before the fix.
  for (const [n, seed] of [[3000, 2], [3000, 3], [4000, 1]]) {
    test(`reconstruct --fill none, tied front entries (noisy sphere ${n}, seed ${seed}): identical mesh`, (t) => {
      const pts = noisySphere(n, 0.02, seed);
      const input = file(`noisy-${n}-${seed}.xyz`, toXyz(pts));
      const out = join(dir, `noisy-${n}-${seed}.ply`);
      const native = cli('reconstruct', input, '-o', out, '--fill', 'none', '--quiet');
      const rec = bothOrNeither(t, native, () => {
        const m = core.readMesh(new Uint8Array(readFileSync(input)), 'noisy.xyz', {});
        return core.reconstruct(m.positions, {});
      });
      if (!rec) return;
      const bytes = core.writeMesh(rec.positions, rec.triangles, 'ply', {});
      assert.ok(Buffer.from(bytes).equals(readFileSync(out)), 'reconstructed meshes differ');
    });
  }

  for (const strategy of ['angle', 'length', 'neighbours', 'minweight']) {
    test(`fill --fill ${strategy}: identical mesh`, (t) => {
      const { positions, triangles } = openCube();
      const input = file(`fill-${strategy}.off`, toOff(positions, triangles));
      const out = join(dir, `fill-${strategy}.ply`);
      const native = cli('fill', input, '-o', out, '--fill', strategy, '--max-hole-edges', '50');
      const fill = bothOrNeither(t, native, () => core.fillHoles(positions, triangles,
        { strategy, maxHoleEdges: 50 }));
      if (!fill) return;
      const bytes = core.writeMesh(fill.positions, fill.triangles, 'ply', {});
      assert.ok(Buffer.from(bytes).equals(readFileSync(out)), 'filled meshes differ');
    });
  }

  // Regression (session 11): the fairing's cotangent weights came from libm's
  // cos and sin (glibc natively, musl in wasm), its ring columns from a hash
  // table's order and its solver's sums from Eigen's SIMD kernels (SSE2
  // natively), so the faired vertices differed in their last bits between
  // the builds (up to 1.2e-15 on blobby_3cc.off). A sphere with holes cut
  // around six of its samples, filled, refined and faired.
  for (const weights of ['cotangent', 'uniform']) {
    test(`fill --refine --fair (${weights} weights): identical mesh`, (t) => {
      const sphere = core.reconstruct(fibonacciSphere(1500), {});
      const p = sphere.positions;
      const centres = [0, 250, 500, 750, 1000, 1250];
      const radius = [0.12, 0.16, 0.2, 0.14, 0.18, 0.22];
      const tri = [];
      for (let f = 0; f < sphere.triangles.length; f += 3) {
        const v = sphere.triangles[f];
        const cut = centres.some((c, k) =>
          Math.hypot(p[3 * v] - p[3 * c], p[3 * v + 1] - p[3 * c + 1], p[3 * v + 2] - p[3 * c + 2]) < radius[k]);
        if (!cut) tri.push(sphere.triangles[f], sphere.triangles[f + 1], sphere.triangles[f + 2]);
      }
      const input = file(`holes-${weights}.off`, toOff(p, tri));
      const out = join(dir, `holes-${weights}.ply`);
      const native = cli('fill', input, '-o', out, '--refine', '--fair', '--fair-weights', weights, '--quiet');
      const fill = bothOrNeither(t, native, () => {
        const m = core.readMesh(new Uint8Array(readFileSync(input)), 'holes.off', {});
        return core.fillHoles(m.positions, m.triangles, { refine: true, fair: true, fairWeights: weights });
      });
      if (!fill) return;
      assert.ok(fill.positions.length > p.length, 'the refinement added no vertex to fair');
      const bytes = core.writeMesh(fill.positions, fill.triangles, 'ply', {});
      assert.ok(Buffer.from(bytes).equals(readFileSync(out)), 'faired meshes differ');
    });
  }

  test('reconstruct + fill (defaults) on an undersampled sphere: identical mesh and counts', (t) => {
    // A sphere with a cap removed: reconstruction leaves a hole, filling closes it.
    const all = fibonacciSphere(1200);
    const kept = [];
    for (let i = 0; i < all.length; i += 3) if (all[i + 1] < 0.93) kept.push(all[i], all[i + 1], all[i + 2]);
    const pts = Float64Array.from(kept);
    const input = file('capped-sphere.xyz', toXyz(pts));
    const out = join(dir, 'capped-sphere.ply');
    const statsPath = join(dir, 'capped.json');
    const native = cli('reconstruct', input, '-o', out, '--quiet', '--stats', statsPath);
    const result = bothOrNeither(t, native, () => {
      const rec = core.reconstruct(pts, {});
      return core.fillHoles(rec.positions, rec.triangles, {});
    });
    if (!result) return;
    const json = JSON.parse(readFileSync(statsPath, 'utf8'));
    assert.equal(json.holes.found, result.found);
    assert.equal(json.holes.filled, result.filled);
    assert.equal(json.output.triangles, result.triangles.length / 3);
    const bytes = core.writeMesh(result.positions, result.triangles, 'ply', {});
    assert.ok(Buffer.from(bytes).equals(readFileSync(out)), 'filled meshes differ');
  });
});
