// Wiring: the worker client, the viewer and the panel. The page opens on the
// bundled demo (or ?src=URL), reconstructs and fills it, and re-runs on every
// option change; the worker keeps the last reconstruction, so a fill option
// change re-runs only the filling. Host pages talk to it with postMessage
// (docs/embedding.md).
import './style.css';
import { demoPoints, kDemoName } from './demo.js';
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
// before anything else.
const client = new CoreClient(spawnCoreWorker, {
  restore: () => (input ? [[Request.SetInput, input]] : []),
});

let input = null; // {positions, triangles, name}: what the worker holds
let lastResult = null; // the last run's reply (shown on screen)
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

function resultForHost(reply) {
  return {
    type: 'crustfill:result',
    stats: reply.stats,
    positions: reply.mesh.positions.slice(),
    triangles: reply.mesh.triangles.slice(),
  };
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
    lastResult = reply;
    viewer.setResult(reply);
    ui.setStats(reply.stats);
    markAfterFrame('crustfill:rendered');
    chrome.setState('done');
    tellHosts(resultForHost(reply));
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

async function useInput(next, shownName) {
  input = next;
  lastResult = null;
  ui.setStats(null);
  viewer.setInput(next.positions, next.triangles);
  describe(shownName, next.positions.length / 3, next.triangles.length / 3);
  ui.setStat('points', next.positions.length / 3);
}

async function loadPoints(positions, name, triangles = new Uint32Array(0)) {
  await client.request(Request.SetInput, { positions, triangles, name });
  await useInput({ positions, triangles, name }, name);
  chrome.setState('ready');
}

async function loadBytes(bytes, name) {
  chrome.clearMessage();
  chrome.setState('running');
  chrome.setProgress(`reading ${name}`, 0);
  try {
    const reply = await client.request(Request.Read, { bytes, name }, { transfer: [bytes] });
    await useInput({ positions: reply.positions, triangles: reply.triangles, name }, name);
    chrome.setState('ready');
  } catch (e) {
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

// Performance marks for bench/web-bench.mjs: drop -> points on screen ->
// filled mesh on screen (marked after the frame that drew it).
function markAfterFrame(name) {
  requestAnimationFrame(() => requestAnimationFrame(() => performance.mark(name)));
}

async function openFile(file) {
  performance.mark('crustfill:file-start');
  if (await loadBytes(await file.arrayBuffer(), file.name)) {
    markAfterFrame('crustfill:points-shown');
    await run();
  }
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
q('[data-testid=cancel]').addEventListener('click', () => client.cancel());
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
      if (await loadBytes(m.bytes instanceof ArrayBuffer ? m.bytes : m.bytes.buffer, m.name)) await run();
    } else if (m.type === 'crustfill:set-options') {
      for (const [k, v] of Object.entries(m.fill || {})) ui.setFillValue(k, v);
      await run();
    } else if (m.type === 'crustfill:get-result') {
      if (lastResult) tellHosts(resultForHost(lastResult));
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
    await client.ready;
  } catch (e) {
    fail(e);
    return;
  }
  try {
    if (params.has('strategy')) ui.setFillValue('strategy', params.get('strategy'));
    if (params.has('maxHoleEdges')) ui.setFillValue('maxHoleEdges', params.get('maxHoleEdges'));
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
      if (await loadBytes(await response.arrayBuffer(), name)) await run();
    } catch (e) {
      fail(new Error(`could not load src=${src}: ${e.message}`));
    }
  } else {
    await run();
  }
  tellHosts({ type: 'crustfill:ready' });
}

start();
