// The page's side of the viewer: the canvas, the orbit controls and the
// compare view's labels. Drawing happens in the render worker
// (worker/render.worker.js -> render-core.js) on the canvas handed over as
// an OffscreenCanvas, so the page's main thread never waits for a frame; a
// browser without OffscreenCanvas WebGL runs render-core.js on the page.
// One camera, moved by the controls here and mirrored to the renderer, looks
// through every compare viewport: linked cameras with no syncing code.
//
// Arrays passed to setInput, setResult and setCompare are handed over
// (transferred): the caller must not use them afterwards. Each of those
// calls resolves when its frame is on screen.
import { PerspectiveCamera } from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { fitView, viewportsOf } from './layout.js';
import { transferListOf } from './worker/protocol.js';
import { spawnRenderWorker } from './worker/spawn.js';

// What the renderer needs of a run's reply.
function drawable(result) {
  return { mesh: result.mesh, loops: result.loops, poleNormals: result.poleNormals };
}

export class Viewer {
  /** @param {HTMLElement} container receives the canvas and the panel labels */
  constructor(container) {
    this.container = container;
    this.canvas = document.createElement('canvas');
    this.canvas.dataset.testid = 'viewer-canvas';
    container.appendChild(this.canvas);

    this.camera = new PerspectiveCamera(40, 1, 0.001, 1000);
    this.controls = new OrbitControls(this.camera, this.canvas);
    this.controls.enableDamping = true;
    // fit() sends its camera itself (setInput: inside the input message).
    this.fitting = false;
    this.controls.addEventListener('change', () => {
      if (!this.fitting) this.sendCamera();
    });

    this.diagonal = 1;
    this.labels = []; // compare view: one label per panel
    this.seq = 0;
    this.shown = new Map(); // seq -> resolve
    this.exports = new Map(); // id -> {resolve, reject}
    this.previews = new Map(); // token -> {resolve, saved}: see preview()
    this.startRenderer();

    this.resizeObserver = new ResizeObserver(() => this.resize());
    this.resizeObserver.observe(container);
    this.resize();
    // The controls' damping needs update() every frame, but only while the
    // camera moves: an idle page runs no frame callback at all (during a long
    // run its main thread then wakes only for progress events).
    this.frame = 0;
    const tick = () => {
      this.frame = 0;
      if (this.controls.update()) this.wake();
    };
    this.wake = () => {
      if (!this.frame) this.frame = requestAnimationFrame(tick);
    };
    this.controls.addEventListener('start', this.wake);
    this.controls.addEventListener('change', this.wake);
  }

  startRenderer() {
    const receive = (m) => this.receive(m);
    if (typeof this.canvas.transferControlToOffscreen === 'function') {
      const offscreen = this.canvas.transferControlToOffscreen();
      this.worker = spawnRenderWorker();
      this.worker.onmessage = (event) => receive(event.data);
      // A dead renderer shows nothing more, but nobody waits for it forever.
      this.worker.onerror = (event) => this.failAll(event.message || 'the render worker failed');
      this.worker.postMessage({ type: 'init', canvas: offscreen }, [offscreen]);
      this.post = (m, transfer) => this.worker.postMessage(m, transfer || []);
      return;
    }
    // No OffscreenCanvas: the same renderer on the page, loaded on demand.
    const queue = [];
    this.post = (m) => queue.push(m);
    import('./render-core.js').then(({ RenderCore, softwareWebGL }) => {
      const software = softwareWebGL(() => document.createElement('canvas'));
      const core = new RenderCore(this.canvas, { post: receive, software });
      this.post = (m) => core.handle(m);
      this.core = core;
      receive({ type: 'ready', software });
      for (const m of queue) core.handle(m);
    });
  }

  receive(m) {
    if (m.type === 'ready') {
      // For benchmarks and bug reports: software WebGL draws simpler frames.
      this.canvas.dataset.softwareWebgl = String(m.software);
    } else if (m.type === 'shown') {
      // Frames draw in order: everything sent up to seq is on screen.
      for (const [seq, resolve] of this.shown) {
        if (seq <= m.seq) {
          this.shown.delete(seq);
          resolve();
        }
      }
    } else if (m.type === 'preview-fit') {
      // The renderer framed the preview itself: the same camera here (no new frame).
      const p = this.previews.get(m.token);
      if (!p) return;
      p.saved = { diagonal: this.diagonal, position: this.camera.position.clone(),
        target: this.controls.target.clone(), near: this.camera.near, far: this.camera.far };
      this.diagonal = m.bounds.diagonal;
      this.removeLabels();
      this.fit();
    } else if (m.type === 'preview-shown' || m.type === 'preview-none') {
      const p = this.previews.get(m.token);
      if (p) p.resolve(m.type === 'preview-shown');
      if (m.type === 'preview-shown') this.canvas.dataset.preview = 'drawn';
    } else if (m.type === 'preview-kept' || m.type === 'preview-replaced') {
      // For tests and bug reports: what became of the last preview.
      this.canvas.dataset.preview = m.type.slice('preview-'.length);
    } else if (m.type === 'glb') {
      const p = this.exports.get(m.id);
      this.exports.delete(m.id);
      if (!p) return;
      if (m.error) p.reject(new Error(m.error));
      else p.resolve(m.bytes);
    }
  }

  failAll(message) {
    for (const resolve of this.shown.values()) resolve();
    this.shown.clear();
    for (const p of this.previews.values()) p.resolve(false);
    for (const p of this.exports.values()) p.reject(new Error(message));
    this.exports.clear();
  }

  // Posts a message that changes what is drawn; resolves once it is shown.
  sendData(message, transfer) {
    const seq = ++this.seq;
    return new Promise((resolve) => {
      this.shown.set(seq, resolve);
      this.post({ ...message, seq }, transfer);
    });
  }

  sendCamera() {
    this.post(this.cameraMessage());
  }

  cameraMessage() {
    const c = this.camera;
    return {
      type: 'camera',
      position: c.position.toArray(),
      quaternion: c.quaternion.toArray(),
      target: this.controls.target.toArray(),
      near: c.near,
      far: c.far,
      fov: c.fov,
    };
  }

  /** Kept for callers that changed nothing drawn: frames are drawn on demand. */
  requestRender() {}

  resize() {
    const width = Math.max(1, this.container.clientWidth);
    const height = Math.max(1, this.container.clientHeight);
    this.canvas.style.width = `${width}px`;
    this.canvas.style.height = `${height}px`;
    this.post({ type: 'resize', width, height, pixelRatio: window.devicePixelRatio || 1 });
    this.layoutLabels();
  }

  /**
   * The fast path for a dropped file the core worker reads too: the renderer
   * reads its points itself (ply-points.js) and draws them framed. Returns
   * {token, shown}, or null without a render worker: shown resolves true once all its points are on screen,
   * false if the renderer does not take the file. Pass the token to setInput
   * with the core's points for the file, or to dropPreview if the core
   * refused it (the view then goes back to what it showed).
   */
  preview(file) {
    // On the page (no render worker) the read would block the main thread.
    if (!this.worker) return null;
    const token = ++this.seq;
    const shown = new Promise((resolve) => {
      this.previews.set(token, { resolve, saved: null });
    });
    this.post({ type: 'preview', token, file });
    return { token, shown };
  }

  dropPreview(token) {
    const p = this.previews.get(token);
    if (!p) return;
    this.previews.delete(token);
    p.resolve(false);
    this.post({ type: 'drop-preview', token });
    if (p.saved) {
      this.diagonal = p.saved.diagonal;
      this.camera.position.copy(p.saved.position);
      this.controls.target.copy(p.saved.target);
      this.camera.near = p.saved.near;
      this.camera.far = p.saved.far;
      this.camera.updateProjectionMatrix();
      this.controls.update();
      this.sendCamera();
    }
  }

  /**
   * Shows a new input cloud (or mesh vertices) and frames it.
   * @param points float32 xyz shifted by bounds.center, bounds {center,
   *   diagonal}: as the core worker's read and set-input replies carry them
   * @param [token] preview()'s for this file: its frame is kept if it shows
   *   exactly these points
   */
  setInput(points, triangles, bounds, token) {
    this.diagonal = bounds.diagonal;
    if (token !== undefined) this.previews.delete(token);
    this.removeLabels();
    this.fit({ send: false });
    return this.sendData({ type: 'input', points, triangles, bounds, token, camera: this.cameraMessage() },
      transferListOf([points, triangles]));
  }

  /** Shows a result {mesh: {positions, triangles, patchOf, normals}, loops?, poleNormals?}. */
  setResult(result) {
    this.removeLabels();
    const r = drawable(result);
    return this.sendData({ type: 'result', result: r }, transferListOf(r));
  }

  /** {shading: 'flat'|'smooth', wireframe, points, loops, normals} (any subset). */
  setOptions(options) {
    return this.sendData({ type: 'options', options: { ...options } });
  }

  /**
   * Frames the whole input from a three-quarter view; `send: false` leaves
   * sending the camera to the caller (setInput).
   */
  fit({ send = true } = {}) {
    const view = fitView(this.diagonal, this.camera.fov);
    this.camera.near = view.near;
    this.camera.far = view.far;
    this.camera.position.fromArray(view.position);
    this.controls.target.fromArray(view.target);
    this.camera.updateProjectionMatrix();
    this.fitting = true;
    try {
      this.controls.update();
    } finally {
      this.fitting = false;
    }
    if (send) this.sendCamera();
  }

  /**
   * Compare view: one viewport per result, same camera.
   * @param panels [{title, lines: string[], result}]
   */
  setCompare(panels) {
    this.removeLabels();
    for (const panel of panels) {
      const label = document.createElement('div');
      label.className = 'compare-label';
      label.dataset.testid = 'compare-panel';
      const title = document.createElement('strong');
      title.textContent = panel.title;
      label.appendChild(title);
      for (const line of panel.lines) {
        const div = document.createElement('div');
        div.textContent = line;
        label.appendChild(div);
      }
      this.container.appendChild(label);
      this.labels.push(label);
    }
    this.layoutLabels();
    const results = panels.map((p) => drawable(p.result));
    return this.sendData({ type: 'compare', results }, transferListOf(results));
  }

  removeLabels() {
    for (const label of this.labels) label.remove();
    this.labels = [];
  }

  exitCompare() {
    if (this.labels.length === 0) return;
    this.removeLabels();
    this.sendData({ type: 'exit-compare' });
  }

  get comparing() {
    return this.labels.length > 0;
  }

  layoutLabels() {
    const ports = viewportsOf(this.container.clientWidth, this.container.clientHeight,
      this.labels.length);
    this.labels.forEach((label, i) => {
      label.style.left = `${ports[i].x + 8}px`;
      label.style.top = `${ports[i].y + 8}px`;
    });
  }

  /** The shown mesh as binary glTF, in the input's own coordinates. */
  exportGlb() {
    const id = ++this.seq;
    return new Promise((resolve, reject) => {
      this.exports.set(id, { resolve, reject });
      this.post({ type: 'export-glb', id });
    });
  }

  dispose() {
    if (this.frame) cancelAnimationFrame(this.frame);
    this.resizeObserver.disconnect();
    this.removeLabels();
    this.controls.dispose();
    if (this.worker) this.worker.terminate();
    if (this.core) this.core.dispose();
    this.canvas.remove();
  }
}
