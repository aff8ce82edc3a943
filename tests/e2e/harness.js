// Shared set-up of the browser tests: a vite preview of dist/ on port 0 and
// Debian's Chromium through playwright-core (flags from TOOLCHAIN.md), plus
// small helpers that read the page's stable test hooks.
import { existsSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { preview } from 'vite';

export const kRepo = fileURLToPath(new URL('../../', import.meta.url));
export const kDist = `${kRepo}dist`;

export const kChromiumArgs = [
  '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync',
];

/** Serves dist/ (built by `scripts/build.sh web`) on a free port. */
export async function startPreview() {
  if (!existsSync(`${kDist}/index.html`)) {
    throw new Error('dist/ is missing: run `bash scripts/build.sh web` first');
  }
  const server = await preview({
    configFile: `${kRepo}web/vite.config.js`,
    preview: { port: 0, host: '127.0.0.1', strictPort: false },
    logLevel: 'silent',
  });
  const address = server.httpServer.address();
  return { server, url: `http://127.0.0.1:${address.port}/` };
}

// CRUSTFILL_CHROMIUM_FLAGS adds flags for a diagnosis run of the benchmarks
// (space separated, e.g. `--js-flags=--no-liftoff` to compile the wasm with
// TurboFan up front, docs/benchmarks.md "Browser", session 6); the tests
// never set it.
export function launchBrowser() {
  const extra = (process.env.CRUSTFILL_CHROMIUM_FLAGS || '').split(' ').filter(Boolean);
  return chromium.launch({ executablePath: '/usr/bin/chromium', args: [...kChromiumArgs, ...extra] });
}

/** Waits until body[data-state] is one of `states`; returns it. */
export async function waitForState(page, states, timeout = 60000) {
  const handle = await page.waitForFunction(
    (wanted) => wanted.includes(document.body.dataset.state) && document.body.dataset.state,
    states, { timeout, polling: 50 });
  return handle.jsonValue();
}

/** The stats panel as {name: text}. */
export function readStats(page) {
  return page.$$eval('[data-testid=stats] [data-stat]',
    (cells) => Object.fromEntries(cells.map((c) => [c.dataset.stat, c.textContent])));
}

/** The error line's text, or '' when hidden. */
export function readError(page) {
  return page.$eval('[data-testid=error]', (e) => (e.hidden ? '' : e.textContent));
}

/**
 * Fraction of canvas pixels that differ from the top-left (background) pixel,
 * read through a 2D canvas (the renderer keeps its drawing buffer).
 */
export function nonBackgroundFraction(page) {
  return page.evaluate(() => {
    const src = document.querySelector('[data-testid=viewer-canvas]');
    const c = document.createElement('canvas');
    c.width = src.width;
    c.height = src.height;
    const ctx = c.getContext('2d');
    ctx.drawImage(src, 0, 0);
    const { data } = ctx.getImageData(0, 0, c.width, c.height);
    const [r0, g0, b0] = [data[0], data[1], data[2]];
    let differ = 0;
    for (let i = 0; i < data.length; i += 4) {
      if (Math.abs(data[i] - r0) + Math.abs(data[i + 1] - g0) + Math.abs(data[i + 2] - b0) > 24) {
        differ += 1;
      }
    }
    return differ / (data.length / 4);
  });
}

/** Drops a file on the page the way a user's drag and drop does. */
export async function dropFile(page, name, bytes) {
  const dt = await page.evaluateHandle(({ name, data }) => {
    const d = new DataTransfer();
    d.items.add(new File([new Uint8Array(data)], name));
    return d;
  }, { name, data: [...bytes] });
  await page.dispatchEvent('body', 'drop', { dataTransfer: dt });
}

/** Clicks/acts, then waits for the next finished run; returns its state. */
export async function nextRun(page, action, timeout = 60000) {
  const runs = await page.evaluate(() => Number(document.body.dataset.runs || 0));
  await action();
  await page.waitForFunction((n) => Number(document.body.dataset.runs || 0) > n, runs,
    { timeout, polling: 50 });
  return page.evaluate(() => document.body.dataset.state);
}

/**
 * Which core stages the wasm module has (probed in Node on tiny inputs), so
 * a test checks real results where a stage is built and the "not built yet"
 * error path where it is not.
 */
export async function builtStages() {
  const { loadCore } = await import('../js/load-core.js');
  const { fibonacciSphere, openCube, toXyz } = await import('../js/shapes.js');
  const core = await loadCore();
  const probe = (call) => {
    try {
      call();
      return true;
    } catch (e) {
      return e.status !== 'not-implemented';
    }
  };
  const { positions, triangles } = openCube();
  return {
    read: probe(() => core.readMesh(toXyz(positions), 'probe.xyz', {})),
    write: probe(() => core.writeMesh(positions, triangles, 'ply', {})),
    reconstruct: probe(() => core.reconstruct(fibonacciSphere(100), {})),
    fill: probe(() => core.fillHoles(positions, triangles, {})),
  };
}
