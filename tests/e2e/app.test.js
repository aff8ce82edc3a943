// The page end to end in headless Chromium (playwright-core) against a vite
// preview of dist/: the demo, drag and drop, re-running only the filling,
// export and re-import, errors that keep the previous mesh, cancel, drawing
// on the page when there is no OffscreenCanvas, and the single-file build
// from file://. Where a core stage is not built on this
// branch, a test checks the page's "not built yet" path instead and says so
// in a diagnostic; once the stage is merged it checks the real results.
import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';
import { after, before, describe, test } from 'node:test';
import { pathToFileURL } from 'node:url';
import { fibonacciSphere, openCube, toAsciiPly, toXyz } from '../js/shapes.js';
import {
  builtStages, dropFile, kDist, launchBrowser, nextRun, nonBackgroundFraction, readError,
  readStats, startPreview, waitForState,
} from './harness.js';

let server;
let url;
let browser;
let page;
let built;
const pageErrors = [];

before(async () => {
  built = await builtStages();
  ({ server, url } = await startPreview());
  browser = await launchBrowser();
  page = await browser.newPage({ viewport: { width: 1280, height: 800 }, acceptDownloads: true });
  page.on('pageerror', (e) => pageErrors.push(e.message));
  await page.goto(url);
});

after(async () => {
  if (browser) await browser.close();
  if (server) await server.close();
});

const pipelineBuilt = () => built.reconstruct && built.fill;

async function demoSettled() {
  return waitForState(page, ['done', 'error']);
}

describe('crustfill page', () => {
  test('the demo renders and reaches done', async (t) => {
    const state = await demoSettled();
    await page.waitForTimeout(200); // one more frame after the last geometry
    const painted = await nonBackgroundFraction(page);
    const stats = await readStats(page);
    assert.equal(stats.points, '1839');
    if (pipelineBuilt()) {
      assert.equal(state, 'done', await readError(page));
      assert.ok(Number(stats.triangles) > 1839, `triangles ${stats.triangles}`);
      assert.ok(Number(stats['holes-found']) >= 1, 'the bunny has holes');
      assert.ok(Number(stats['holes-found']) >= Number(stats['holes-filled'])
        + Number(stats['holes-partial']) + Number(stats['holes-boundary']));
      assert.ok(Number(stats['total-ms']) > 0);
      assert.ok(painted > 0.05, `the mesh covers ${painted} of the canvas`);
    } else {
      t.diagnostic('reconstruction or filling not built: checking the error path');
      assert.equal(state, 'error');
      assert.match(await readError(page), /not built yet/);
      assert.ok(painted > 0.002, `the demo points cover ${painted} of the canvas`);
    }
    assert.deepEqual(pageErrors, []);
  });

  test('dragging on the view orbits the camera drawn by the render worker', async () => {
    await demoSettled();
    const snapshot = () => page.$eval('[data-testid=viewer-canvas]', (src) => {
      const c = document.createElement('canvas');
      c.width = src.width;
      c.height = src.height;
      c.getContext('2d').drawImage(src, 0, 0);
      return c.toDataURL();
    });
    const before = await snapshot();
    const box = await page.$eval('[data-testid=viewer-canvas]', (c) => {
      const r = c.getBoundingClientRect();
      return { x: r.x + r.width / 2, y: r.y + r.height / 2 };
    });
    await page.mouse.move(box.x, box.y);
    await page.mouse.down();
    await page.mouse.move(box.x + 200, box.y + 40, { steps: 8 });
    await page.mouse.up();
    await page.waitForTimeout(600); // the damped motion settles, its frames drawn
    assert.notEqual(await snapshot(), before, 'the picture changed');
  });

  test('dropping an XYZ cloud and a PLY mesh reaches done with the right stats', async (t) => {
    await demoSettled();
    const sphere = fibonacciSphere(1500);
    const xyzState = await nextRun(page, () => dropFile(page, 'sphere.xyz', toXyz(sphere)));
    if (!built.read) {
      t.diagnostic('readers not built: checking the error path');
      assert.equal(xyzState, 'error');
      assert.match(await readError(page), /not built yet/);
      assert.equal((await readStats(page)).points, '1839', 'the previous input is kept');
      return;
    }
    let stats = await readStats(page);
    assert.equal(stats.points, '1500');
    if (pipelineBuilt()) {
      assert.equal(xyzState, 'done', await readError(page));
      assert.ok(Number(stats.triangles) >= 2 * 1500 - 4 - 20, `triangles ${stats.triangles}`);
    }
    const { positions, triangles } = openCube();
    const plyState = await nextRun(page, () => dropFile(page, 'open-cube.ply', toAsciiPly(positions, triangles)));
    stats = await readStats(page);
    assert.equal(stats.points, '8');
    if (built.fill) {
      assert.equal(plyState, 'done', await readError(page));
      assert.equal(stats['holes-found'], '1');
      assert.equal(stats['holes-filled'], '1');
      assert.equal(stats.triangles, '12');
      assert.equal(stats.stages, 'fill', 'a mesh is filled, not reconstructed');
    } else {
      assert.equal(plyState, 'error');
      assert.match(await readError(page), /hole filling is not built yet/);
    }
  });

  test('a big binary PLY: the renderer draws its points first, kept only if they are the core\'s', async (t) => {
    if (!built.read) {
      t.diagnostic('readers not built: no preview to keep');
      return;
    }
    await demoSettled();
    // 260k doubles (6.2 MB, over the page's 4 MB preview size, and more
    // points than the page waits for before a run, below which the core
    // reads the file at once); the second file repeats every point once, so
    // the core merges them and its points are not the renderer's.
    const plyOf = (xyz) => {
      const n = xyz.length / 3;
      const header = Buffer.from('ply\nformat binary_little_endian 1.0\n'
        + `element vertex ${n}\nproperty double x\nproperty double y\nproperty double z\nend_header\n`);
      return Buffer.concat([header, Buffer.from(xyz.buffer, xyz.byteOffset, xyz.byteLength)]);
    };
    const sphere = fibonacciSphere(260000);
    const twice = new Float64Array(2 * sphere.length);
    twice.set(sphere);
    twice.set(sphere, sphere.length);
    for (const [name, xyz, points, fate] of [
      ['big-sphere.ply', sphere, '260000', 'kept'],
      ['twice.ply', twice, '260000', 'replaced'],
    ]) {
      await page.evaluate(() => performance.clearMarks());
      await page.setInputFiles('[data-testid=file-input]',
        { name, mimeType: 'application/octet-stream', buffer: plyOf(xyz) });
      await page.waitForFunction((want) => document.querySelector('[data-testid=viewer-canvas]')
        .dataset.preview === want && document.querySelector('[data-stat=points]').textContent !== '',
      fate, { timeout: 60000, polling: 50 });
      assert.equal((await readStats(page)).points, points, name);
      // The preview's frame came before the core's read reply.
      const marks = await page.evaluate(() => ['points-shown', 'read-reply']
        .map((m) => performance.getEntriesByName(`crustfill:${m}`).length
          && performance.getEntriesByName(`crustfill:${m}`)[0].startTime));
      assert.ok(marks[0] > 0 && marks[1] > 0 && marks[0] < marks[1], `${name}: ${marks}`);
      assert.ok(await nonBackgroundFraction(page) > 0.01, `${name}: points on the canvas`);
      await waitForState(page, ['running', 'ready', 'done', 'error']);
      await page.click('[data-testid=cancel]');
      await waitForState(page, ['ready', 'done'], 10000);
    }
  });

  test('a strategy change re-runs only the filling', async (t) => {
    await page.goto(url);
    await demoSettled();
    const before = await readStats(page);
    const state = await nextRun(page, () => page.selectOption('[data-testid=strategy]', 'angle'));
    const after = await readStats(page);
    if (pipelineBuilt()) {
      assert.equal(state, 'done', await readError(page));
      assert.equal(after.stages, 'fill');
      assert.equal(after['delaunay-ms'], before['delaunay-ms'], 'the reconstruction was reused');
      assert.equal(after['holes-found'], before['holes-found'], 'the same holes');
      // Typing then leaving the field fires one change, as a user's edit does.
      const edges = await nextRun(page, () => page.fill('[data-testid=max-hole-edges]', '8')
        .then(() => page.press('[data-testid=max-hole-edges]', 'Tab')));
      assert.equal(edges, 'done');
      assert.equal((await readStats(page)).stages, 'fill');
    } else {
      t.diagnostic('reconstruction not built: the change re-runs and reports it again');
      assert.equal(state, 'error');
      assert.match(await readError(page), /not built yet/);
      assert.equal(after.points, '1839');
    }
  });

  test('an exported PLY re-imports with the same counts', async (t) => {
    await demoSettled();
    const before = await readStats(page);
    if (!(pipelineBuilt() && built.write && built.read)) {
      t.diagnostic('writers or the pipeline not built: export reports the error');
      await page.click('[data-testid=export-ply]');
      await page.waitForFunction(() => !document.querySelector('[data-testid=error]').hidden);
      assert.match(await readError(page), /not built yet|nothing to export/);
      return;
    }
    const [download] = await Promise.all([
      page.waitForEvent('download'),
      page.click('[data-testid=export-ply]'),
    ]);
    assert.match(download.suggestedFilename(), /\.ply$/);
    const bytes = await readFile(await download.path());
    const state = await nextRun(page, () => dropFile(page, 'exported.ply', bytes));
    assert.equal(state, 'done', await readError(page));
    const after = await readStats(page);
    assert.equal(after.points, before.points);
    assert.equal(after.triangles, before.triangles);
    const [glb] = await Promise.all([
      page.waitForEvent('download'),
      page.click('[data-testid=export-glb]'),
    ]);
    const glbBytes = await readFile(await glb.path());
    assert.equal(glbBytes.subarray(0, 4).toString('latin1'), 'glTF');
  });

  test('a garbage file shows an error and keeps the previous mesh', async () => {
    await page.goto(url);
    await demoSettled();
    const before = await readStats(page);
    const paintedBefore = await nonBackgroundFraction(page);
    const garbage = Uint8Array.from({ length: 4096 }, (_, i) => (i * 2654435761) >>> 24);
    const state = await nextRun(page, () => dropFile(page, 'garbage.ply', garbage));
    assert.equal(state, 'error');
    const message = await readError(page);
    assert.ok(message.length > 0);
    if (built.read) assert.match(message, /garbage\.ply/);
    assert.deepEqual(await readStats(page), before, 'the previous stats are kept');
    await page.waitForTimeout(150);
    const paintedAfter = await nonBackgroundFraction(page);
    assert.ok(Math.abs(paintedAfter - paintedBefore) < 0.01, 'the previous mesh is still shown');
  });

  // The failure: a cancel pressed while a big file's points were being drawn
  // (the page 'running', the core's read answered) restarted the worker,
  // and then the run started anyway, on the fresh worker, for its full length.
  test('cancel while a big file\'s points are drawn starts no run', async (t) => {
    if (!built.read || !pipelineBuilt()) {
      t.diagnostic('readers or reconstruction not built: no run to keep from starting');
      return;
    }
    await page.goto(url);
    await demoSettled();
    const runs = await page.evaluate(() => Number(document.body.dataset.runs));
    // Cancel as soon as the core's read reply is marked: the page is then
    // waiting for the renderer's frame of the points (over 250k of them).
    await page.evaluate(() => {
      new PerformanceObserver((list) => {
        if (list.getEntries().some((e) => e.name === 'crustfill:read-reply')) {
          document.querySelector('[data-testid=cancel]').click();
        }
      }).observe({ type: 'mark' });
    });
    const xyz = fibonacciSphere(260000);
    const header = Buffer.from('ply\nformat binary_little_endian 1.0\n'
      + `element vertex ${xyz.length / 3}\nproperty double x\nproperty double y\nproperty double z\nend_header\n`);
    await page.setInputFiles('[data-testid=file-input]', {
      name: 'cancelled.ply', mimeType: 'application/octet-stream',
      buffer: Buffer.concat([header, Buffer.from(xyz.buffer, xyz.byteOffset, xyz.byteLength)]),
    });
    await page.waitForFunction(() => performance.getEntriesByName('crustfill:read-reply').length > 0);
    const state = await waitForState(page, ['ready', 'done'], 5000);
    assert.match(await readError(page), /Cancelled/);
    await page.waitForTimeout(1000);
    assert.equal(await page.evaluate(() => document.body.dataset.state), state, 'no run started since');
    assert.equal(await page.evaluate(() => Number(document.body.dataset.runs)), runs);
    assert.equal((await readStats(page)).points, '260000', 'the input stays');
  });

  test('cancel stops a large run and the page stays usable', async (t) => {
    await page.goto(url);
    await demoSettled();
    assert.equal(await page.isDisabled('[data-testid=cancel]'), true, 'nothing to cancel when idle');
    // 400k points on a sphere: several seconds of reconstruction.
    await page.evaluate(() => {
      const n = 400000;
      const xyz = new Float64Array(3 * n);
      const golden = Math.PI * (3 - Math.sqrt(5));
      for (let i = 0; i < n; ++i) {
        const y = 1 - (2 * (i + 0.5)) / n;
        const r = Math.sqrt(1 - y * y);
        xyz.set([r * Math.cos(golden * i), y, r * Math.sin(golden * i)], 3 * i);
      }
      window.postMessage({ type: 'crustfill:load-points', positions: xyz, name: 'big sphere' }, '*');
    });
    if (pipelineBuilt()) {
      await waitForState(page, ['running']);
      await page.waitForTimeout(300);
      const t0 = Date.now();
      await page.click('[data-testid=cancel]');
      const state = await waitForState(page, ['ready', 'done'], 5000);
      assert.ok(Date.now() - t0 < 5000);
      assert.match(await readError(page), /Cancelled/);
      assert.notEqual(state, 'running');
    } else {
      t.diagnostic('reconstruction not built: the run fails at once, nothing to cancel');
      await page.waitForFunction(() => document.querySelector('[data-stat=points]').textContent === '400000');
      await waitForState(page, ['error']);
      assert.equal(await page.isDisabled('[data-testid=cancel]'), true);
    }
    // Usable: a new small input runs to the end.
    const state = await nextRun(page, () => page.evaluate(() => window.postMessage({
      type: 'crustfill:load-points', positions: [0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1], name: 'five',
    }, '*')));
    assert.ok(['done', 'error'].includes(state));
    assert.equal((await readStats(page)).points, '5');
  });

  test('embedded in an iframe: URL parameters, and points in / result out by postMessage', async (t) => {
    const host = await browser.newPage({ viewport: { width: 900, height: 600 } });
    await host.setContent('<!doctype html><title>host</title><body></body>');
    await host.evaluate((src) => {
      window.received = [];
      window.addEventListener('message', (e) => window.received.push(e.data));
      const frame = document.createElement('iframe');
      frame.src = src;
      frame.width = 800;
      frame.height = 500;
      document.body.appendChild(frame);
    }, `${url}?embed=1&strategy=angle&maxHoleEdges=30`);
    await host.waitForFunction(() => window.received.some((m) => m.type === 'crustfill:ready'),
      null, { timeout: 60000 });
    const frame = host.frames().find((f) => f.url().includes('embed=1'));
    assert.equal(await frame.$eval('[data-testid=strategy]', (e) => e.value), 'angle');
    assert.equal(await frame.$eval('[data-testid=max-hole-edges]', (e) => e.value), '30');
    assert.equal(await frame.$eval('.panel', (e) => getComputedStyle(e).display), 'none',
      'embed=1 shows the viewer only');
    const sphere = [...fibonacciSphere(500)];
    await host.evaluate((positions) => {
      window.received = [];
      document.querySelector('iframe').contentWindow.postMessage(
        { type: 'crustfill:load-points', positions, name: 'from host' }, '*');
    }, sphere);
    const reply = await host.waitForFunction(
      () => window.received.find((m) => m.type === 'crustfill:result' || m.type === 'crustfill:error'),
      null, { timeout: 60000 }).then((h) => h.jsonValue());
    if (!pipelineBuilt()) {
      t.diagnostic('pipeline not built: the host receives the error');
      assert.equal(reply.type, 'crustfill:error');
      assert.match(reply.message, /not built yet/);
    } else {
      assert.equal(reply.type, 'crustfill:result', reply.message);
      assert.equal(reply.stats.points, 500);
      assert.equal(reply.stats.strategy, 'angle');
      assert.ok(reply.triangles.length / 3 >= 2 * 500 - 4 - 10, `${reply.triangles.length / 3} triangles`);
    }
    await host.close();
  });

  test('the views work on the page too, where a browser cannot draw from a worker', async (t) => {
    const plain = await browser.newPage({ viewport: { width: 1024, height: 700 } });
    const errors = [];
    plain.on('pageerror', (e) => errors.push(e.message));
    await plain.addInitScript(() => {
      delete HTMLCanvasElement.prototype.transferControlToOffscreen;
    });
    await plain.goto(url);
    const state = await waitForState(plain, ['done', 'error']);
    await plain.waitForTimeout(200);
    const painted = await nonBackgroundFraction(plain);
    if (pipelineBuilt()) {
      assert.equal(state, 'done', await readError(plain));
      assert.ok(painted > 0.05, `the mesh covers ${painted} of the canvas`);
    } else {
      t.diagnostic('reconstruction not built: the points are drawn on the page');
      assert.ok(painted > 0.002);
    }
    // The software renderer was detected on the page as well.
    assert.equal(await plain.$eval('[data-testid=viewer-canvas]', (c) => c.dataset.softwareWebgl), 'true');
    assert.deepEqual(errors, []);
    await plain.close();
  });

  test('the single-file build opened from file:// reconstructs the demo', async (t) => {
    const single = await browser.newPage({ viewport: { width: 1024, height: 700 } });
    const errors = [];
    single.on('pageerror', (e) => errors.push(e.message));
    await single.goto(pathToFileURL(`${kDist}/crustfill.html`).href);
    const state = await waitForState(single, ['done', 'error']);
    await single.waitForTimeout(200);
    const painted = await nonBackgroundFraction(single);
    const stats = await readStats(single);
    assert.equal(stats.points, '1839');
    if (pipelineBuilt()) {
      assert.equal(state, 'done', await readError(single));
      assert.ok(Number(stats.triangles) > 1839);
      assert.ok(painted > 0.05);
    } else {
      t.diagnostic('reconstruction not built: the wasm answered from file:// with the not-built error');
      assert.equal(state, 'error');
      assert.match(await readError(single), /not built yet/);
      assert.ok(painted > 0.002);
    }
    assert.deepEqual(errors, []);
    await single.close();
  });
});
