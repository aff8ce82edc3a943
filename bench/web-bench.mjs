// Browser benchmark: time from dropping a file on the page to the filled mesh
// on screen, in headless Chromium (software WebGL), against the native CLI's
// `reconstruct` on the same file; plus the page's main-thread long tasks
// (PerformanceObserver 'longtask') during the run. Prints a Markdown table.
//   node bench/web-bench.mjs [40k,200k,1m]
import { spawnSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import { launchBrowser, startPreview } from '../tests/e2e/harness.js';
import { writeClouds } from './web-bench-data.mjs';

const kRepo = new URL('..', import.meta.url).pathname;
const kCli = `${kRepo}build/native/cli/crustfill`;
const kSizes = { '40k': 40000, '200k': 200000, '1m': 1000000 };
const labels = (process.argv[2] || '40k,200k,1m').split(',');

function nativeRun(path) {
  const t0 = process.hrtime.bigint();
  const r = spawnSync(kCli, ['reconstruct', path, '-o', `${path}.native.ply`, '--quiet'],
    { encoding: 'utf8' });
  const ms = Number(process.hrtime.bigint() - t0) / 1e6;
  if (r.status !== 0) throw new Error(`native reconstruct failed: ${r.stderr}`);
  return ms;
}

async function browserRun(browser, url, path) {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  await page.addInitScript(() => {
    window.__longTasks = [];
    new PerformanceObserver((list) => {
      for (const e of list.getEntries()) window.__longTasks.push({ start: e.startTime, ms: e.duration });
    }).observe({ type: 'longtask', buffered: true });
  });
  await page.goto(url);
  await page.waitForFunction(() => ['done', 'error'].includes(document.body.dataset.state),
    null, { timeout: 120000 });
  const runs = await page.evaluate(() => Number(document.body.dataset.runs));
  await page.setInputFiles('[data-testid=file-input]', path);
  await page.waitForFunction((n) => Number(document.body.dataset.runs) > n
    && performance.getEntriesByName('crustfill:rendered').length > 1, runs,
  { timeout: 20 * 60000, polling: 200 });
  const r = await page.evaluate(() => {
    const at = (name) => performance.getEntriesByName(name).at(-1).startTime;
    const start = at('crustfill:file-start');
    const end = at('crustfill:rendered');
    const tasks = window.__longTasks.filter((t) => t.start >= start && t.start <= end);
    const stat = (k) => document.querySelector(`[data-stat=${k}]`).textContent;
    return {
      state: document.body.dataset.state,
      error: document.querySelector('[data-testid=error]').textContent,
      dropToRendered: end - start,
      dropToPoints: at('crustfill:points-shown') - start,
      workerMs: Number(stat('total-ms')),
      triangles: Number(stat('triangles')),
      holes: `${stat('holes-filled')}/${stat('holes-found')}`,
      longTasks: tasks.length,
      longTasksOver100: tasks.filter((t) => t.ms > 100).length,
      longestTask: tasks.reduce((m, t) => Math.max(m, t.ms), 0),
    };
  });
  await page.close();
  return r;
}

if (!existsSync(kCli)) throw new Error('build the CLI first: bash scripts/build.sh native');
const clouds = writeClouds(`${kRepo}bench/out/web`, labels.map((l) => [l, kSizes[l]]));
const { server, url } = await startPreview();
const browser = await launchBrowser();
const rows = [];
try {
  for (const c of clouds) {
    const nativeMs = nativeRun(c.path);
    const b = await browserRun(browser, url, c.path);
    if (b.state !== 'done') throw new Error(`${c.label}: the page ended in ${b.state}: ${b.error}`);
    rows.push(`| ${c.points} | ${(nativeMs / 1000).toFixed(2)} | ${(b.dropToPoints / 1000).toFixed(2)} | `
      + `${(b.dropToRendered / 1000).toFixed(2)} | ${(b.workerMs / 1000).toFixed(2)} | `
      + `${(b.dropToRendered / nativeMs).toFixed(2)} | ${b.triangles} | ${b.holes} | `
      + `${b.longTasks} / ${b.longTasksOver100} / ${Math.round(b.longestTask)} |`);
    console.error(`done ${c.label}`);
  }
} finally {
  await browser.close();
  await server.close();
}
console.log('| points | native CLI s | drop -> points shown s | drop -> filled mesh shown s | worker compute s | browser / native | triangles | holes filled/found | long tasks: all / >100 ms / longest ms |');
console.log('|---|---|---|---|---|---|---|---|---|');
for (const r of rows) console.log(r);
