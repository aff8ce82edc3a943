// Browser benchmark: time from dropping a file on the page to the filled mesh
// on screen, in headless Chromium (software WebGL), against the native CLI's
// `reconstruct` on the same file; plus the page's main-thread long tasks
// (PerformanceObserver 'longtask') during the run. Prints a Markdown table,
// one row per run; CRUSTFILL_WEB_REPEAT=N runs each size N times, native and
// browser alternating, so both see the same load. The native column is wall
// time with the CPU time (user + sys, /usr/bin/time) in brackets; the
// browser's CPU time is that of all its processes (page, workers, GPU process
// with the software rasterizer, browser) from the drop to the page's 'done',
// read from /proc: on a loaded machine the CPU ratio is the steadier one.
// "core" is the build the core worker ran and its threads (under vite
// preview's COOP/COEP the threaded core-mt from 2 logical cores on, else the
// universal build; CRUSTFILL_WEB_CORE=threaded|universal passes the page's
// core= parameter to force one); CRUSTFILL_WEB_PAGE=single opens
// dist/crustfill.html from file:// instead, which runs the universal
// single-threaded build (for an A/B of the two builds in one session).
// Both sides fill holes of up to kMaxHoleEdges edges (the CLI flag and the
// page's URL parameter): the three removed patches have 78-82 border edges
// at 200k points and more at 1M, above the default 50, and the measured task
// is the filled mesh. A second table gives each stage's time, native (the
// CLI's --stats) against the page's (its stats panel), see stageTimes.
// CRUSTFILL_WEB_THREAD_CPU=1 prints, for each run, every browser thread's CPU
// seconds and minor page faults per stage (browserThreads below).
//   node bench/web-bench.mjs [40k,200k,1m]
import { spawnSync } from 'node:child_process';
import { existsSync, readdirSync, readFileSync } from 'node:fs';
import { loadavg } from 'node:os';
import { pathToFileURL } from 'node:url';
import { launchBrowser, startPreview } from '../tests/e2e/harness.js';
import { writeClouds } from './web-bench-data.mjs';

const kRepo = new URL('..', import.meta.url).pathname;
const kCli = `${kRepo}build/native/cli/crustfill`;
const kMaxHoleEdges = 400;
const kSizes = { '40k': 40000, '200k': 200000, '1m': 1000000 };
const labels = (process.argv[2] || '40k,200k,1m').split(',');

function nativeRun(path) {
  const times = `${path}.time`;
  const t0 = process.hrtime.bigint();
  const statsPath = `${path}.stats.json`;
  const r = spawnSync('/usr/bin/time', ['-o', times, '-f', '%U %S', kCli, 'reconstruct', path,
    '-o', `${path}.native.ply`, '--max-hole-edges', String(kMaxHoleEdges), '--quiet',
    '--stats', statsPath],
  { encoding: 'utf8' });
  const ms = Number(process.hrtime.bigint() - t0) / 1e6;
  if (r.status !== 0) throw new Error(`native reconstruct failed: ${r.stderr}`);
  const [user, sys] = readFileSync(times, 'utf8').trim().split(/\s+/).map(Number);
  const st = JSON.parse(readFileSync(statsPath, 'utf8'));
  const stages = stageTimes({
    delaunay: st.delaunay.ms, poles: st.reconstruct.ms_poles, cocone: st.reconstruct.ms_cocone,
    manifold: st.reconstruct.ms_manifold, reconstruct: st.reconstruct.ms, fill: st.holes.ms,
    total: ms,
  });
  return { ms, cpuMs: (user + sys) * 1000, stages };
}

// One run's stage times (ms) in the rows of the stage table: "rest of the
// reconstruction" is its total less the named stages (boundary filtering and
// the result's assembly: the CLI's stats have no boundary time of their
// own); "outside" is the run's wall time less the reconstruction and the
// fill (native: reading and writing the files and the process start; the
// page: the file's read, the replies and the frames).
function stageTimes(t) {
  const rest = t.reconstruct - t.delaunay - t.poles - t.cocone - t.manifold;
  return {
    delaunay: t.delaunay, poles: t.poles, cocone: t.cocone, manifold: t.manifold, rest,
    fill: t.fill, outside: t.total - t.reconstruct - t.fill,
  };
}
const kStageNames = ['delaunay', 'poles', 'cocone', 'manifold', 'rest', 'fill', 'outside'];

// The fields of a /proc stat line after the command name (f[1]: the parent
// pid, f[11] + f[12]: user + sys ticks).
function statFields(stat) {
  return stat.slice(stat.lastIndexOf(')') + 2).split(' ');
}

// pid -> user + sys ticks of every live process below `root` (Linux /proc);
// here the browser playwright started, whose processes are this one's children.
function processesBelow(root) {
  const parent = new Map();
  const ticks = new Map();
  for (const pid of readdirSync('/proc').filter((d) => /^\d+$/.test(d))) {
    try {
      const f = statFields(readFileSync(`/proc/${pid}/stat`, 'utf8'));
      parent.set(Number(pid), Number(f[1]));
      ticks.set(Number(pid), Number(f[11]) + Number(f[12]));
    } catch {
      // the process ended meanwhile
    }
  }
  const below = new Map();
  for (const [pid, t] of ticks) {
    for (let p = parent.get(pid) ?? 0; p > 1; p = parent.get(p) ?? 0) {
      if (p === root) {
        below.set(pid, t);
        break;
      }
    }
  }
  return below;
}

// user + sys seconds of every live process below `root`.
function treeCpuSeconds(root) {
  let total = 0;
  for (const t of processesBelow(root).values()) total += t;
  return total / 100; // USER_HZ
}

// CRUSTFILL_WEB_THREAD_CPU=1: the browser's CPU seconds per thread and per
// stage. Every thread of the browser's processes, as `type:name` (the
// process's --type, the thread's comm; Chromium names every worker thread
// "DedicatedWorker", so they are told apart by their CPU), is sampled from
// /proc when the page's progress line names a new stage (polled every
// 100 ms: a tiny script on the page's main thread, which the other rows do
// not run), and the samples' differences are printed per stage. What it
// shows that the wall times cannot on the loaded machine: how much CPU the
// core worker's thread and the threaded core's pool worker spend in each
// stage, and what the page, the render worker and the GPU process take meanwhile.
const kThreadCpu = process.env.CRUSTFILL_WEB_THREAD_CPU === '1';

// CRUSTFILL_WEB_SETTLE_MS=N: wait N ms after the page is done (the demo on
// screen) before the drop; a diagnosis of what the page's start leaves
// running at the drop (V8's background tier-up of the demo's and warm-ups'
// code). 0 by default: the drop comes right after the page is done, as in
// every session's figures.
const kSettleMs = Number(process.env.CRUSTFILL_WEB_SETTLE_MS || 0);

function browserThreads(root) {
  const out = new Map(); // "pid/tid" -> {name, ticks}
  for (const pid of processesBelow(root).keys()) {
    try {
      const type = (/--type=([\w-]+)/.exec(readFileSync(`/proc/${pid}/cmdline`, 'utf8')) || [0, 'browser'])[1];
      for (const tid of readdirSync(`/proc/${pid}/task`)) {
        const st = readFileSync(`/proc/${pid}/task/${tid}/stat`, 'utf8');
        const name = st.slice(st.indexOf('(') + 1, st.lastIndexOf(')'));
        const f = statFields(st);
        out.set(`${pid}/${tid}`, {
          name: `${type}:${name}`, ticks: Number(f[11]) + Number(f[12]), sys: Number(f[12]),
          faults: Number(f[7]),
        });
      }
    } catch {
      // the process or thread ended meanwhile
    }
  }
  return out;
}

// Samples browserThreads at every stage change until `done` resolves.
function sampleStages(page, done) {
  const samples = [{ stage: 'drop', t: performance.now(), threads: browserThreads(process.pid) }];
  let finished = false;
  done.then(() => {
    finished = true;
  }, () => {
    finished = true;
  });
  const loop = (async () => {
    let last = 'drop';
    while (!finished) {
      let stage = last;
      try {
        stage = await page.evaluate(() => {
          const text = document.querySelector('.progress .stage')?.textContent || '';
          return text.replace(/ \d+%$/, '').replace(/^reading .*/, 'reading');
        });
      } catch {
        break;
      }
      if (stage !== last) {
        samples.push({ stage, t: performance.now(), threads: browserThreads(process.pid) });
        last = stage;
      }
      await new Promise((r) => setTimeout(r, 100));
    }
  })();
  return async () => {
    await loop;
    samples.push({ stage: 'end', t: performance.now(), threads: browserThreads(process.pid) });
    return samples;
  };
}

// Per stage: wall s, then the threads' CPU s (those over 0.05 s in the run),
// their minor page faults (stat field 10: in the core worker nearly all are
// first writes of fresh wasm pages, one kernel trap per 4 KiB page) and
// their system CPU s (field 15, the kernel's share: mostly those traps).
function printStageThreads(samples) {
  const first = samples[0].threads;
  const last = samples.at(-1).threads;
  const total = new Map();
  for (const [k, v] of last) total.set(k, v.ticks - (first.get(k)?.ticks ?? 0));
  const keys = [...total].filter(([, t]) => t >= 5).sort((a, b) => b[1] - a[1]).map(([k]) => k);
  const label = (k) => `${last.get(k).name}#${k.split('/')[1]}`;
  console.error(`  thread CPU s per stage (wall s first): ${keys.map(label).join(', ')}`);
  for (let i = 0; i + 1 < samples.length; ++i) {
    const a = samples[i];
    const b = samples[i + 1];
    const cells = keys.map((k) => (((b.threads.get(k)?.ticks ?? 0) - (a.threads.get(k)?.ticks ?? 0)) / 100).toFixed(2));
    const faults = keys.map((k) => (b.threads.get(k)?.faults ?? 0) - (a.threads.get(k)?.faults ?? 0));
    const sys = keys.map((k) => (((b.threads.get(k)?.sys ?? 0) - (a.threads.get(k)?.sys ?? 0)) / 100).toFixed(2));
    console.error(`    ${a.stage}: ${((b.t - a.t) / 1000).toFixed(2)} | ${cells.join(' ')} | faults ${faults.join(' ')}`
      + ` | sys ${sys.join(' ')}`);
  }
  console.error(`    all: ${((samples.at(-1).t - samples[0].t) / 1000).toFixed(2)} | ${keys.map((k) => (total.get(k) / 100).toFixed(2)).join(' ')}`);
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
  if (kSettleMs > 0) await page.waitForTimeout(kSettleMs);
  const cpu0 = treeCpuSeconds(process.pid);
  await page.setInputFiles('[data-testid=file-input]', path);
  const finished = page.waitForFunction((n) => Number(document.body.dataset.runs) > n
    && performance.getEntriesByName('crustfill:rendered').length > 1, runs,
  { timeout: 20 * 60000, polling: 200 });
  const stageSamples = kThreadCpu ? sampleStages(page, finished) : null;
  await finished;
  const cpuSeconds = treeCpuSeconds(process.pid) - cpu0;
  if (stageSamples) printStageThreads(await stageSamples());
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
      dropToReadReply: at('crustfill:read-reply') - start,
      dropToRunReply: at('crustfill:run-reply') - start,
      workerMs: Number(stat('total-ms')),
      delaunayMs: Number(stat('delaunay-ms')),
      reconstructMs: Number(stat('reconstruct-ms')),
      core: `${document.body.dataset.coreBuild} ${stat('threads')}`,
      triangles: Number(stat('triangles')),
      holes: `${stat('holes-filled')}/${stat('holes-found')}`,
      longTasks: tasks.length,
      longTasksOver100: tasks.filter((t) => t.ms > 100).length,
      longestTask: tasks.reduce((m, t) => Math.max(m, t.ms), 0),
      software: document.querySelector('[data-testid=viewer-canvas]').dataset.softwareWebgl,
      stageMs: Object.fromEntries(['poles', 'cocone', 'manifold', 'fill']
        .map((k) => [k, Number(stat(`${k}-ms`))])),
    };
  });
  await page.close();
  const stages = stageTimes({
    ...r.stageMs, delaunay: r.delaunayMs, reconstruct: r.reconstructMs, total: r.dropToRendered,
  });
  return { ...r, cpuMs: cpuSeconds * 1000, stages };
}

if (!existsSync(kCli)) throw new Error('build the CLI first: bash scripts/build.sh native');
const clouds = writeClouds(`${kRepo}bench/out/web`, labels.map((l) => [l, kSizes[l]]));
const single = process.env.CRUSTFILL_WEB_PAGE === 'single';
const { server, url } = single
  ? { server: { close: async () => {} }, url: pathToFileURL(`${kRepo}dist/crustfill.html`).href }
  : await startPreview();
const forceCore = process.env.CRUSTFILL_WEB_CORE ? `&core=${process.env.CRUSTFILL_WEB_CORE}` : '';
const pageUrl = `${url}${url.includes('?') ? '&' : '?'}maxHoleEdges=${kMaxHoleEdges}${forceCore}`;
const browser = await launchBrowser();
const repeat = Number(process.env.CRUSTFILL_WEB_REPEAT || 1);
const rows = [];
const stageRows = [];
const s = (ms) => (ms / 1000).toFixed(2);
try {
  for (const c of clouds) {
    for (let k = 0; k < repeat; ++k) {
      const load = loadavg()[0].toFixed(1);
      const native = nativeRun(c.path);
      const b = await browserRun(browser, pageUrl, c.path);
      if (b.state !== 'done') throw new Error(`${c.label}: the page ended in ${b.state}: ${b.error}`);
      rows.push(`| ${c.points} | ${s(native.ms)} (${s(native.cpuMs)}) | ${s(b.dropToPoints)} | `
        + `${s(b.dropToRendered)} (${s(b.cpuMs)}) | ${s(b.workerMs)} | `
        + `${(b.dropToRendered / native.ms).toFixed(2)} (${(b.cpuMs / native.cpuMs).toFixed(2)}) | `
        + `${b.triangles} | ${b.holes} | ${b.longTasks} / ${b.longTasksOver100} / `
        + `${Math.round(b.longestTask)} | ${b.software} | ${b.core} | ${load} |`);
      stageRows.push(`| ${c.points} | ${kStageNames.map((k) => `${s(native.stages[k])} / `
        + `${s(b.stages[k])} (${(b.stages[k] / native.stages[k]).toFixed(2)})`).join(' | ')} | `
        + `${b.core} |`);
      console.error(rows.at(-1));
      console.error(stageRows.at(-1));
      console.error(`  drop -> read reply ${b.dropToReadReply.toFixed(0)} ms, -> run reply `
        + `${b.dropToRunReply.toFixed(0)} ms (worker compute ${b.workerMs.toFixed(0)} ms: Delaunay `
        + `${b.delaunayMs.toFixed(0)}, reconstruct ${b.reconstructMs.toFixed(0)}), `
        + `run reply -> shown ${(b.dropToRendered - b.dropToRunReply).toFixed(0)} ms`);
    }
  }
} finally {
  await browser.close();
  await server.close();
}
console.log('| points | native CLI s (CPU s) | drop -> points shown s | drop -> filled mesh shown s (browser CPU s) | worker compute s | browser / native: wall (CPU) | triangles | holes filled/found | long tasks: all / >100 ms / longest ms | software WebGL | core: build threads | load avg |');
console.log('|---|---|---|---|---|---|---|---|---|---|---|---|');
for (const r of rows) console.log(r);
console.log('');
console.log('Stage times, native / browser s (browser/native):');
console.log(`| points | ${kStageNames.join(' | ')} | core: build threads |`);
console.log(`|---|${kStageNames.map(() => '---|').join('')}---|`);
for (const r of stageRows) console.log(r);
