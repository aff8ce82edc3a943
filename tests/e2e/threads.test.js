// The two core builds in the page: served with COOP/COEP (vite preview of
// dist/) the page is cross-origin isolated and the core worker runs the
// threaded core-mt on min(navigator.hardwareConcurrency, 8) threads (by
// default with 2 or more logical cores; `core=threaded` forces it); the
// single-file build from file:// cannot be isolated and runs the universal
// core.mjs on one. The same cloud must give byte-identical exported meshes
// in both (parallel.h splits every pass the same way).
import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';
import { after, before, describe, test } from 'node:test';
import { pathToFileURL } from 'node:url';
import { createServer } from 'vite';
import { fibonacciSphere, toXyz } from '../js/shapes.js';
import {
  kDist, kRepo, launchBrowser, nextRun, readError, readStats, startPreview, waitForState,
} from './harness.js';

let server;
let url;
let browser;

before(async () => {
  ({ server, url } = await startPreview());
  browser = await launchBrowser();
});

after(async () => {
  if (browser) await browser.close();
  if (server) await server.close();
});

// 40k points: every threaded pass (per point and per tetrahedron) is above
// parallel.h's kMinParallelItems, so each is really split.
const kCloud = Buffer.from(toXyz(fibonacciSphere(40000)));

// Opens `address`, runs kCloud through the file input; returns what the
// test compares: isolation, the init reply's build, the stats and the
// exported binary PLY.
async function runCloud(address) {
  const page = await browser.newPage({ viewport: { width: 1024, height: 700 }, acceptDownloads: true });
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(address);
  await waitForState(page, ['done', 'error']);
  const state = await nextRun(page, () => page.setInputFiles('input[type=file][data-testid=file-input]',
    { name: 'sphere40k.xyz', mimeType: 'text/plain', buffer: kCloud }), 120000);
  assert.equal(state, 'done', await readError(page));
  const [download] = await Promise.all([
    page.waitForEvent('download'),
    page.click('[data-testid=export-ply]'),
  ]);
  const result = {
    isolated: await page.evaluate(() => self.crossOriginIsolated),
    cores: await page.evaluate(() => navigator.hardwareConcurrency),
    core: await page.evaluate(() => document.body.dataset.coreBuild),
    stats: await readStats(page),
    ply: await readFile(await download.path()),
    errors,
  };
  await page.close();
  return result;
}

describe('threaded and universal core builds', () => {
  let threaded;
  let universal;

  test('served with COOP/COEP and core=threaded, the core worker runs core-mt on more than one thread', async (t) => {
    threaded = await runCloud(`${url}?core=threaded`);
    assert.equal(threaded.isolated, true, 'vite preview sends COOP/COEP');
    assert.equal(threaded.core, 'threaded');
    const expected = Math.min(threaded.cores, 8);
    assert.equal(threaded.stats.threads, String(expected));
    if (expected > 1) assert.ok(Number(threaded.stats.threads) > 1);
    else t.diagnostic('this browser reports one core: core-mt runs one thread');
    assert.equal(threaded.stats.points, '40000');
    assert.deepEqual(threaded.errors, []);
  });

  test('from file:// (not isolated) it falls back to the universal build, same mesh', async () => {
    universal = await runCloud(pathToFileURL(`${kDist}/crustfill.html`).href);
    assert.equal(universal.isolated, false);
    assert.equal(universal.core, 'universal');
    assert.equal(universal.stats.threads, '1');
    assert.deepEqual(universal.errors, []);
    assert.ok(threaded, 'the threaded run came first');
    assert.equal(universal.stats.triangles, threaded.stats.triangles);
    assert.ok(Number(universal.stats.triangles) > 70000, `${universal.stats.triangles} triangles`);
    assert.ok(universal.ply.equals(threaded.ply), 'the exported PLY files are byte-identical');
  });

  // Regression: core-mt was built with wasm exception handling, which with
  // -pthread never catches in this toolchain (wasm/CMakeLists.txt), so every
  // core error reached the page as "[object WebAssembly.Exception]".
  test('the threaded core reports a read error as the core\'s message, not a WebAssembly.Exception', async () => {
    const page = await browser.newPage({ viewport: { width: 800, height: 600 } });
    try {
      await page.goto(`${url}?core=threaded`);
      assert.equal(await waitForState(page, ['done', 'error']), 'done', await readError(page));
      assert.equal(await page.evaluate(() => document.body.dataset.coreBuild), 'threaded');
      const header = 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n';
      const state = await nextRun(page, () => page.setInputFiles('input[type=file][data-testid=file-input]',
        { name: 'no-y.ply', mimeType: 'application/octet-stream', buffer: Buffer.from(`${header}1\n2\n3\n`) }));
      assert.equal(state, 'error');
      const message = await readError(page);
      assert.doesNotMatch(message, /WebAssembly\.Exception/);
      assert.match(message, /no-y\.ply/);
      assert.match(message, /property 'y'/);
    } finally {
      await page.close();
    }
  });

  test('the dev server (npm start) is isolated too and serves core-mt as built', async () => {
    const dev = await createServer({
      configFile: `${kRepo}web/vite.config.js`,
      server: { port: 0, host: '127.0.0.1', strictPort: false },
      logLevel: 'silent',
    });
    await dev.listen();
    const page = await browser.newPage({ viewport: { width: 800, height: 600 } });
    try {
      const errors = [];
      page.on('pageerror', (e) => errors.push(e.message));
      const base = `http://127.0.0.1:${dev.httpServer.address().port}/`;
      await page.goto(`${base}?core=threaded`);
      let state = await waitForState(page, ['done', 'error'], 120000);
      assert.equal(state, 'done', await readError(page));
      assert.equal(await page.evaluate(() => document.body.dataset.coreBuild), 'threaded');
      // Without the parameter: threaded from 2 logical cores on, else universal
      // with a note that says why.
      await page.goto(base);
      state = await waitForState(page, ['done', 'error'], 120000);
      assert.equal(state, 'done', await readError(page));
      const chosen = await page.evaluate(() => ({
        build: document.body.dataset.coreBuild,
        note: document.body.dataset.coreNote,
        cores: navigator.hardwareConcurrency,
      }));
      assert.equal(chosen.build, chosen.cores >= 2 ? 'threaded' : 'universal');
      if (chosen.build === 'universal') assert.match(chosen.note, /logical core/);
      // core=universal wins over isolation.
      await page.goto(`${base}?core=universal`);
      state = await waitForState(page, ['done', 'error'], 120000);
      assert.equal(state, 'done', await readError(page));
      assert.equal(await page.evaluate(() => document.body.dataset.coreBuild), 'universal');
      assert.deepEqual(errors, []);
    } finally {
      await page.close();
      await dev.close();
    }
  });
});
