// Where the page's main thread spends its time during one browser-bench run:
// a Chrome trace (CDP Tracing) of a file dropped on the page, reduced to the
// main thread's tasks over 50 ms and, inside each, the trace events that took
// the most of it (script calls, GPU waits, paint, compositing), then every
// thread's tasks from the drop to the points on screen, from the drop to the
// core's read reply and from the run's reply to the filled mesh on screen.
// Prints text.
//   node bench/web-bench-profile.mjs [40k|200k|1m] [trace.json]
// CRUSTFILL_PROFILE_UNTIL=points stops at the points on screen (then cancels).
// CRUSTFILL_PROFILE_CATEGORIES adds trace categories (comma separated, e.g.
// v8.wasm for the wasm compile jobs on the renderer's thread pool).
// CRUSTFILL_WEB_CORE=threaded|universal forces the core build and
// CRUSTFILL_WEB_SETTLE_MS=N waits N ms between the page's done and the
// drop, as in bench/web-bench.mjs.
import { writeFileSync } from 'node:fs';
import { launchBrowser, startPreview } from '../tests/e2e/harness.js';
import { writeClouds } from './web-bench-data.mjs';

const kRepo = new URL('..', import.meta.url).pathname;
const kSizes = { '40k': 40000, '200k': 200000, '1m': 1000000 };
const label = process.argv[2] || '40k';
const tracePath = process.argv[3];

const kCategories = [
  'devtools.timeline', 'disabled-by-default-devtools.timeline', 'blink.user_timing', 'v8.execute',
  'toplevel', 'gpu', 'cc', 'viz', 'blink', 'loading', 'disabled-by-default-devtools.timeline.frame',
  ...(process.env.CRUSTFILL_PROFILE_CATEGORIES || '').split(',').filter(Boolean),
].join(',');

async function traceRun(browser, url, path) {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  page.on('console', (m) => console.error(`[page] ${m.text()}`));
  await page.goto(url);
  await page.waitForFunction(() => ['done', 'error'].includes(document.body.dataset.state),
    null, { timeout: 120000 });
  const runs = await page.evaluate(() => Number(document.body.dataset.runs));
  const settleMs = Number(process.env.CRUSTFILL_WEB_SETTLE_MS || 0);
  if (settleMs > 0) await page.waitForTimeout(settleMs);
  const cdp = await page.context().newCDPSession(page);
  const events = [];
  cdp.on('Tracing.dataCollected', (e) => events.push(...e.value));
  const complete = new Promise((resolve) => cdp.once('Tracing.tracingComplete', resolve));
  await cdp.send('Tracing.start', { categories: kCategories, transferMode: 'ReportEvents' });
  await page.setInputFiles('[data-testid=file-input]', path);
  const pointsOnly = process.env.CRUSTFILL_PROFILE_UNTIL === 'points';
  await page.waitForFunction(([n, only]) => (only
    ? performance.getEntriesByName('crustfill:points-shown').length > 0
    : Number(document.body.dataset.runs) > n
      && performance.getEntriesByName('crustfill:rendered').length > 1), [runs, pointsOnly],
  { timeout: 20 * 60000, polling: 200 });
  if (pointsOnly) await page.click('[data-testid=cancel]');
  await page.waitForTimeout(300);
  await cdp.send('Tracing.end');
  await complete;
  const marks = await page.evaluate(() => {
    const at = (name) => performance.getEntriesByName(name).at(-1).startTime;
    const start = at('crustfill:file-start');
    return {
      points: at('crustfill:points-shown') - start,
      rendered: performance.getEntriesByName('crustfill:rendered').length > 1
        ? at('crustfill:rendered') - start : NaN,
      state: document.body.dataset.state,
    };
  });
  await page.close();
  return { events, marks };
}

// One thread's complete events ('X') as its top-level tasks (events not
// contained in an earlier one), each with the events inside it.
function topLevelTasks(list) {
  list.sort((a, b) => a.ts - b.ts || b.dur - a.dur);
  const tasks = [];
  let end = -1;
  for (const e of list) {
    if (e.ts >= end) {
      tasks.push({ e, children: [] });
      end = e.ts + (e.dur || 0);
    } else {
      tasks.at(-1).children.push(e);
    }
  }
  return tasks;
}

// Complete events ('X') of one thread as a tree by time containment.
function summarize(events) {
  const threadNames = new Map();
  for (const e of events) {
    if (e.ph === 'M' && e.name === 'thread_name') threadNames.set(`${e.pid}:${e.tid}`, e.args.name);
  }
  const mainKeys = [...threadNames].filter(([, n]) => n === 'CrRendererMain').map(([k]) => k);
  const start = events.find((e) => e.name === 'crustfill:file-start');
  const t0 = start ? start.ts : 0;
  const byKey = new Map();
  for (const e of events) {
    const key = `${e.pid}:${e.tid}`;
    if (!mainKeys.includes(key) || e.ph !== 'X' || e.ts < t0) continue;
    if (!byKey.has(key)) byKey.set(key, []);
    byKey.get(key).push(e);
  }
  const lines = [];
  for (const [key, list] of byKey) {
    const tasks = topLevelTasks(list);
    const busy = tasks.reduce((s, t) => s + (t.e.dur || 0), 0) / 1000;
    const long = tasks.filter((t) => t.e.dur > 50000);
    lines.push(`thread ${key}: ${tasks.length} tasks, ${busy.toFixed(0)} ms busy, ${long.length} over 50 ms`);
    for (const t of long) {
      lines.push(`  task at +${((t.e.ts - t0) / 1000).toFixed(0)} ms: ${(t.e.dur / 1000).toFixed(1)} ms (${t.e.name})`);
      // Per event name, the total of its outermost occurrences inside the task.
      const totals = new Map();
      let innerEnd = -1;
      for (const c of t.children) {
        const name = c.name === 'FunctionCall' && c.args?.data?.functionName
          ? `FunctionCall ${c.args.data.functionName}@${c.args.data.url?.split('/').pop()}:${c.args.data.lineNumber}`
          : c.name;
        const cur = totals.get(name) || 0;
        totals.set(name, cur + (c.dur || 0));
        innerEnd = Math.max(innerEnd, c.ts + (c.dur || 0));
      }
      const top = [...totals].sort((a, b) => b[1] - a[1]).slice(0, 12);
      for (const [name, us] of top) lines.push(`      ${(us / 1000).toFixed(1).padStart(8)} ms  ${name}`);
    }
  }
  return lines.join('\n');
}

// Between two of the page's marks (the drop and the points on screen, or the
// run's reply and the filled mesh on screen), every thread's tasks over 10 ms
// (page, core and render workers, GPU process), each with the events that
// took the most of it, and the page's marks: where that interval's time goes.
function timeline(events, title, from, to) {
  const start = events.findLast((e) => e.name === from);
  const shown = events.findLast((e) => e.name === to);
  if (!start || !shown) return `no ${from} / ${to} marks in the trace`;
  const t0 = start.ts;
  const t1 = shown.ts;
  const ms = (us) => (us / 1000).toFixed(1);
  const names = new Map();
  for (const e of events) {
    if (e.ph === 'M' && e.name === 'thread_name') names.set(`${e.pid}:${e.tid}`, e.args.name);
  }
  const lines = [`${title}: ${ms(t1 - t0)} ms from ${from} to ${to}`];
  for (const e of events) {
    if (e.name.startsWith('crustfill:') && e.ts >= t0 && e.ts <= t1) {
      lines.push(`  mark +${ms(e.ts - t0)} ms ${e.name}`);
    }
  }
  const byKey = new Map();
  for (const e of events) {
    if (e.ph !== 'X' || e.ts + (e.dur || 0) < t0 || e.ts > t1) continue;
    const key = `${e.pid}:${e.tid}`;
    if (!byKey.has(key)) byKey.set(key, []);
    byKey.get(key).push(e);
  }
  for (const [key, list] of byKey) {
    const tasks = topLevelTasks(list);
    const long = tasks.filter((t) => t.e.dur > 10000);
    if (long.length === 0) continue;
    const busy = tasks.reduce((s, t) => s + (t.e.dur || 0), 0);
    lines.push(`  thread ${names.get(key) || key}: ${ms(busy)} ms busy`);
    for (const t of long) {
      // tdur: the thread's CPU time in the task, steadier than wall time on a loaded machine.
      const cpu = t.e.tdur !== undefined ? ` (CPU ${ms(t.e.tdur)} ms)` : '';
      lines.push(`    +${ms(t.e.ts - t0)} ms: ${ms(t.e.dur)} ms${cpu} ${t.e.name}`);
      const totals = new Map();
      for (const c of t.children) {
        const fn = c.args?.data?.functionName;
        const name = c.name === 'FunctionCall' && fn ? `FunctionCall ${fn}` : c.name;
        totals.set(name, (totals.get(name) || 0) + (c.dur || 0));
      }
      for (const [name, us] of [...totals].sort((a, b) => b[1] - a[1]).slice(0, 6)) {
        lines.push(`        ${ms(us).padStart(8)} ms  ${name}`);
      }
    }
  }
  return lines.join('\n');
}

const [cloud] = writeClouds(`${kRepo}bench/out/web`, [[label, kSizes[label]]]);
const { server, url } = await startPreview();
const browser = await launchBrowser();
try {
  // The same page parameters as bench/web-bench.mjs (holes of up to 400 edges filled).
  const core = process.env.CRUSTFILL_WEB_CORE ? `&core=${process.env.CRUSTFILL_WEB_CORE}` : '';
  const { events, marks } = await traceRun(browser, `${url}?maxHoleEdges=400${core}`, cloud.path);
  if (tracePath) writeFileSync(tracePath, JSON.stringify({ traceEvents: events }));
  console.log(`${label} (${cloud.points} points): state ${marks.state}, points shown at `
    + `${marks.points.toFixed(0)} ms, filled mesh shown at ${marks.rendered.toFixed(0)} ms`);
  console.log(summarize(events));
  console.log(timeline(events, 'points timeline', 'crustfill:file-start', 'crustfill:points-shown'));
  console.log(timeline(events, 'read timeline', 'crustfill:file-start', 'crustfill:read-reply'));
  console.log(timeline(events, 'result timeline', 'crustfill:run-reply', 'crustfill:rendered'));
} finally {
  await browser.close();
  await server.close();
}
