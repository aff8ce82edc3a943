// Wiring: the worker client, the viewer and the panel. The page opens on the
// bundled demo (or ?src=URL), reconstructs and fills it, and re-runs on every
// option change; the worker keeps the last reconstruction, so a fill option
// change re-runs only the filling. Host pages talk to it with postMessage
// (docs/embedding.md).
import './style.css';
import { demoPoints, kDemoName } from './demo.js';
import { plyPointCount } from './ply-points.js';
import { createChrome, createUi, kStrategies } from './ui.js';
import { Viewer } from './viewer.js';
import { CoreClient } from './worker/client.js';
import { Request } from './worker/protocol.js';
import { spawnCoreWorker } from './worker/spawn.js';

const params = new URLSearchParams(window.location.search);
const embedded = params.get('embed') === '1';
if (embedded) document.body.classList.add('embed');

const chrome = createChrome(document);
const viewer = new Viewer(document.getElementById('view'));
const sourceLine = document.querySelector('[data-role=source]');
// After a cancel the worker is new: the client gives it the input back
// before anything else (the file again, or the points).
// `core=threaded|universal` forces the core build (load-core.js); anything
// else leaves the choice to the worker.
const coreParam = ['threaded', 'universal'].includes(params.get('core')) ? params.get('core') : '';
const client = new CoreClient(() => spawnCoreWorker(coreParam), {
  restore: () => (input ? [input.blob
    ? [Request.Read, { blob: input.blob, name: input.name }]
    : [Request.SetInput, input]] : []),
});

// What the worker holds: {blob, name} for a file (read in the worker), or
// {positions, triangles, name} for points from the demo or a host page.
let input = null;
let lastResult = null; // the last run's reply (its arrays now belong to the viewer)
let cancels = 0; // cancel presses so far (loadFile checks it)
let rerunQueued = false;

const ui = createUi(document.querySelector('.panel'), {
  onFillChange: () => scheduleRun(),
  onReconstructChange: () => scheduleRun(),
  onViewChange: (options) => viewer.setOptions(options),
});
viewer.setOptions(ui.viewOptions());

if (embedded) {
  // The panel is hidden: keep the message line visible over the view.
  const message = document.querySelector('[data-testid=error]');
  message.classList.add('embed-message');
  document.getElementById('view').appendChild(message);
}

const legend = document.createElement('div');
legend.className = 'legend';
legend.innerHTML =
  '<span><i style="background:#c9ced8"></i>surface</span>' +
  '<span><i style="background:#e8663d"></i>filled patch</span>' +
  '<span><i style="background:#ffd933"></i>boundary loop</span>';
document.getElementById('view').appendChild(legend);

// ---------------------------------------------------------------------------
// Host page messages (docs/embedding.md)
// ---------------------------------------------------------------------------

const hosts = new Set(); // windows that talked to us, told about results
if (window.parent !== window) hosts.add(window.parent);

function tellHosts(message, transfer) {
  for (const w of hosts) {
    try {
      w.postMessage(message, '*', transfer ? transfer.map((b) => b.slice(0)) : undefined);
    } catch {
      hosts.delete(w);
    }
  }
}

// postMessage copies the arrays, so the reply can still go to the viewer.
function resultForHost(stats, mesh) {
  return {
    type: 'crustfill:result', stats, positions: mesh.positions, triangles: mesh.triangles,
  };
}

// Resolves with what `shown` does, or with undefined at once in a hidden
// tab (which draws no frames until it is visible again).
function whenShown(shown) {
  if (document.hidden) return Promise.resolve();
  return new Promise((resolve) => {
    const hidden = () => {
      if (document.hidden) resolve();
    };
    document.addEventListener('visibilitychange', hidden);
    shown.then((value) => {
      document.removeEventListener('visibilitychange', hidden);
      resolve(value);
    });
  });
}

// ---------------------------------------------------------------------------
// Runs
// ---------------------------------------------------------------------------

function describe(name, points, triangles) {
  sourceLine.textContent = triangles > 0
    ? `${name}: ${points} vertices, ${triangles} triangles`
    : `${name}: ${points} points`;
}

function fail(error) {
  chrome.showError(error.message || String(error));
  chrome.setState('error');
  tellHosts({ type: 'crustfill:error', message: error.message, status: error.status });
}

async function run() {
  if (!input) return;
  if (client.running) {
    rerunQueued = true;
    return;
  }
  let reconstruct;
  let fill;
  try {
    reconstruct = ui.reconstructOptions();
    fill = ui.fillOptions();
  } catch (e) {
    fail(e);
    return;
  }
  viewer.exitCompare();
  chrome.clearMessage();
  chrome.setState('running');
  try {
    const reply = await client.request(Request.Run, { reconstruct, fill }, {
      onProgress: (stage, fraction) => chrome.setProgress(stage, fraction),
    });
    performance.mark('crustfill:run-reply');
    lastResult = { stats: reply.stats };
    // The reply's mesh has no positions (the renderer has the input's): a
    // host gets the whole mesh, copied by the worker right after the run.
    if (hosts.size > 0) {
      client.request(Request.Mesh).then((mesh) => tellHosts(resultForHost(reply.stats, mesh)),
        (e) => tellHosts({ type: 'crustfill:error', message: e.message, status: e.status }));
    }
    const shown = viewer.setResult(reply);
    ui.setStats(reply.stats);
    // 'done' once the filled mesh is on screen (bench/web-bench.mjs reads the mark).
    await whenShown(shown);
    performance.mark('crustfill:rendered');
    chrome.setState('done');
  } catch (e) {
    if (e.status === 'cancelled') {
      chrome.showNotice(lastResult ? 'Cancelled: the previous result is kept.' : 'Cancelled.');
      chrome.setState(lastResult ? 'done' : 'ready');
    } else {
      if (e.partial) viewer.setResult({ mesh: e.partial });
      fail(e);
    }
  }
  if (rerunQueued) {
    rerunQueued = false;
    run();
  }
}

function scheduleRun() {
  if (input) run();
}

// Shows a new input from the worker's read or set-input reply (its arrays
// are handed to the viewer). Resolves when its points are on screen.
// `previewToken`: the viewer's preview of the same file (loadFile).
function useInput(next, { points, triangles, bounds }, previewToken) {
  input = next;
  lastResult = null;
  ui.setStats(null);
  describe(next.name, points.length / 3, triangles.length / 3);
  ui.setStat('points', points.length / 3);
  return viewer.setInput(points, triangles, bounds, previewToken);
}

async function loadPoints(positions, name, triangles = new Uint32Array(0)) {
  const reply = await client.request(Request.SetInput, { positions, triangles, name });
  useInput({ positions, triangles, name }, reply);
  chrome.setState('ready');
}

// Clouds with more points than this are on screen before their run starts.
const kWaitForPointsAbove = 250000;

// Files above this size are read by the render worker first, which draws
// their points (viewer.preview); the core worker's parse starts once that
// frame is on screen (or the renderer did not take the file), so software
// WebGL's frame does not share the two cores with the core's parse, and the
// run, which for a big cloud waits for that frame anyway, starts about as
// soon as before (docs/benchmarks.md, "Browser", session 4). Below this size
// the core's reply comes soon enough and a second read is not worth it;
// above the upper bound the renderer's copy would add too much to the tab's
// memory peak. Only clouds whose run waits for the points (more than
// kWaitForPointsAbove, from the PLY header) take this path: for a smaller
// one the wait for the renderer's frame delayed the run itself (200k
// points, 4.6 MB: the core's read started 0.55 s after the drop instead of
// at once, loaded; docs/benchmarks.md "Browser", session 6), and the core's
// own reply puts its points on screen about as early.
const kPreviewBytes = [4 * 2 ** 20, 256 * 2 ** 20];

// Whether the renderer should draw this file's points before the core reads it.
async function takesPreview(blob) {
  if (blob.size <= kPreviewBytes[0] || blob.size > kPreviewBytes[1]) return false;
  try {
    const count = await plyPointCount(blob);
    return count !== null && count > kWaitForPointsAbove;
  } catch {
    return false; // unreadable here: the core's read reports it
  }
}

// Reads a file (a File or Blob) in the worker and shows its points.
async function loadFile(blob, name) {
  chrome.clearMessage();
  chrome.setState('running');
  chrome.setProgress(`reading ${name}`, 0);
  // The first frame with all the points, from either path, sets the mark.
  let marked = false;
  const markShown = () => {
    if (!marked) performance.mark('crustfill:points-shown');
    marked = true;
  };
  const preview = (await takesPreview(blob)) ? viewer.preview(blob) : null;
  try {
    // With a preview the core worker streams the file into its heap while
    // the renderer reads and draws it, and parses it once that frame is on
    // screen (the go on `parseAfter`): the parse does not share the cores
    // with software WebGL's frame, and the read reply comes a stream sooner
    // (docs/benchmarks.md, "Browser", session 7).
    const go = preview ? new MessageChannel() : null;
    const read = go
      ? client.request(Request.Read, { blob, name, parseAfter: go.port2 }, { transfer: [go.port2] })
      : client.request(Request.Read, { blob, name });
    read.catch(() => {}); // awaited below, after the preview
    if (preview) {
      try {
        if ((await whenShown(preview.shown)) === true) markShown();
      } finally {
        go.port1.postMessage('parse'); // the worker closes the channel
      }
    }
    const reply = await read;
    performance.mark('crustfill:read-reply');
    // For a big cloud the caller's run starts once the points are on screen:
    // without a GPU that frame is rasterized on the CPU the run would share
    // (1M points: on screen 1.1-1.8 s after the read instead of 2.2-4.5 s, for
    // about a second more of a run of minutes). For a small one the frame is
    // short and the wait would be a tenth of the run (0.35-0.7 s of 4-6 s at
    // 40k), so it runs at once (docs/benchmarks.md, "Browser").
    const count = reply.points.length / 3; // before the viewer takes the array
    const cancelsBefore = cancels;
    const shown = whenShown(useInput({ blob, name }, reply, preview ? preview.token : undefined))
      .then(markShown);
    if (count > kWaitForPointsAbove) await shown;
    if (cancels !== cancelsBefore) {
      // Cancel pressed while the points were drawn: the run it would stop
      // does not start (the input stays, Run starts it).
      chrome.showNotice('Cancelled.');
      chrome.setState('ready');
      return false;
    }
    chrome.setState('ready');
  } catch (e) {
    // The core's verdict on the file stands: its points leave the view.
    if (preview) viewer.dropPreview(preview.token);
    if (e.status === 'cancelled') {
      chrome.showNotice('Cancelled.');
      chrome.setState(lastResult ? 'done' : 'ready');
    } else {
      fail(e);
    }
    return false;
  }
  return true;
}

// Performance marks for bench/web-bench.mjs: drop (file-start) -> points on
// screen (points-shown) -> filled mesh on screen (rendered), each mark set
// when the renderer reports the frame that drew it; read-reply and run-reply
// when the core worker's replies arrive.
async function openFile(file) {
  performance.mark('crustfill:file-start');
  if (await loadFile(file, file.name)) await run();
}

async function exportMesh(format) {
  try {
    let bytes;
    if (format === 'glb') {
      bytes = new Uint8Array(await viewer.exportGlb());
    } else {
      bytes = (await client.request(Request.Export, { format })).bytes;
    }
    const base = (input ? input.name : 'mesh').replace(/\.[^.]*$/, '').replace(/[^\w.-]+/g, '_');
    const url = URL.createObjectURL(new Blob([bytes], { type: 'application/octet-stream' }));
    const a = document.createElement('a');
    a.href = url;
    a.download = `${base}-crustfill.${format}`;
    document.body.appendChild(a);
    a.click();
    a.remove();
    setTimeout(() => URL.revokeObjectURL(url), 10000);
  } catch (e) {
    chrome.showError(`export ${format.toUpperCase()}: ${e.message}`);
  }
}

async function compare() {
  if (!input || client.running) return;
  let fill;
  try {
    fill = ui.fillOptions();
  } catch (e) {
    fail(e);
    return;
  }
  chrome.clearMessage();
  chrome.setState('running');
  try {
    const reply = await client.request(Request.Compare, {
      reconstruct: ui.reconstructOptions(), fill, strategies: kStrategies,
    }, { onProgress: (stage, fraction) => chrome.setProgress(stage, fraction) });
    viewer.setCompare(reply.results.map((r) => ({
      title: r.stats.strategy,
      result: r,
      lines: [
        `filled ${r.stats.holesFilled} of ${r.stats.holesFound}, partial ${r.stats.holesPartial}`,
        `${r.stats.triangles} triangles, fill ${Math.round(r.stats.fillMs * 10) / 10} ms`,
      ],
    })));
    chrome.setState('done');
  } catch (e) {
    if (e.status === 'cancelled') {
      chrome.setState(lastResult ? 'done' : 'ready');
    } else {
      fail(e);
    }
  }
}

// ---------------------------------------------------------------------------
// Events
// ---------------------------------------------------------------------------

const q = (sel) => document.querySelector(sel);
q('[data-testid=run]').addEventListener('click', () => run());
q('[data-testid=cancel]').addEventListener('click', () => {
  cancels += 1;
  client.cancel();
});
q('[data-action=compare]').addEventListener('click', () => compare());
q('[data-action=fit]').addEventListener('click', () => viewer.fit());
for (const format of ['ply', 'obj', 'stl', 'glb']) {
  q(`[data-testid=export-${format}]`).addEventListener('click', () => exportMesh(format));
}
q('[data-testid=file-input]').addEventListener('change', (e) => {
  const file = e.target.files && e.target.files[0];
  e.target.value = '';
  if (file) openFile(file);
});

let dragDepth = 0;
window.addEventListener('dragenter', (e) => {
  e.preventDefault();
  dragDepth += 1;
  document.body.classList.add('dragging');
});
window.addEventListener('dragleave', () => {
  dragDepth = Math.max(0, dragDepth - 1);
  if (dragDepth === 0) document.body.classList.remove('dragging');
});
window.addEventListener('dragover', (e) => e.preventDefault());
document.body.addEventListener('drop', (e) => {
  e.preventDefault();
  dragDepth = 0;
  document.body.classList.remove('dragging');
  const file = e.dataTransfer && e.dataTransfer.files && e.dataTransfer.files[0];
  if (file) openFile(file);
});

window.addEventListener('message', async (event) => {
  const m = event.data;
  if (!m || typeof m !== 'object' || typeof m.type !== 'string' || !m.type.startsWith('crustfill:')) {
    return;
  }
  // What we send ourselves (to hosts) is not a request.
  if (['crustfill:result', 'crustfill:error', 'crustfill:ready'].includes(m.type)) return;
  if (event.source && event.source !== window) hosts.add(event.source);
  try {
    if (m.type === 'crustfill:load-points') {
      await loadPoints(Float64Array.from(m.positions), m.name || 'points from host',
        m.triangles ? Uint32Array.from(m.triangles) : undefined);
      await run();
    } else if (m.type === 'crustfill:load-file') {
      if (await loadFile(new Blob([m.bytes]), m.name)) await run();
    } else if (m.type === 'crustfill:set-options') {
      for (const [k, v] of Object.entries(m.fill || {})) ui.setFillValue(k, v);
      await run();
    } else if (m.type === 'crustfill:get-result') {
      if (lastResult) tellHosts(resultForHost(lastResult.stats, await client.request(Request.Mesh)));
    } else {
      throw new Error(`unknown message type '${m.type}'`);
    }
  } catch (e) {
    fail(e);
  }
});

// ---------------------------------------------------------------------------
// Start
// ---------------------------------------------------------------------------

async function start() {
  chrome.setState('loading');
  try {
    const init = await client.ready;
    // Which core runs (load-core.js): data-core-build is 'threaded' or
    // 'universal', data-core-threads its thread count, data-core-note why
    // the universal build runs ('' for the threaded one).
    document.body.dataset.coreBuild = init.build;
    document.body.dataset.coreThreads = String(init.threads);
    document.body.dataset.coreNote = init.buildNote;
  } catch (e) {
    fail(e);
    return;
  }
  try {
    if (params.has('strategy')) ui.setFillValue('strategy', params.get('strategy'));
    if (params.has('maxHoleEdges')) ui.setFillValue('maxHoleEdges', params.get('maxHoleEdges'));
    if (params.has('core') && !coreParam) {
      throw new Error(`core must be threaded or universal, not "${params.get('core')}"`);
    }
  } catch (e) {
    chrome.showError(`URL parameter: ${e.message}`);
  }
  await loadPoints(demoPoints(), kDemoName);
  const src = params.get('src');
  if (src) {
    try {
      const response = await fetch(src);
      if (!response.ok) throw new Error(`${response.status} ${response.statusText}`);
      const name = new URL(src, window.location.href).pathname.split('/').pop() || 'download';
      if (await loadFile(await response.blob(), name)) await run();
    } catch (e) {
      fail(new Error(`could not load src=${src}: ${e.message}`));
    }
  } else {
    await run();
  }
  tellHosts({ type: 'crustfill:ready' });
}

start();
