// The three.js view: the only module that builds scenes. One WebGL renderer
// draws either the single view or the compare view (one scissored viewport
// per strategy, all looking through the same camera, so orbiting one orbits
// all: linked cameras with no syncing code). Geometries and materials are
// disposed whenever they are replaced. preserveDrawingBuffer lets tests and
// screenshots read the canvas pixels.
import {
  AmbientLight,
  Color,
  DirectionalLight,
  DoubleSide,
  HemisphereLight,
  LineBasicMaterial,
  LineSegments,
  Mesh,
  MeshBasicMaterial,
  MeshStandardMaterial,
  PerspectiveCamera,
  Points,
  PointsMaterial,
  Scene,
  Vector3,
  WebGLRenderer,
} from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { GLTFExporter } from 'three/examples/jsm/exporters/GLTFExporter.js';
import {
  boundsOf,
  loopsGeometry,
  meshGeometry,
  normalsGeometry,
  pointsGeometry,
} from './geometry.js';

const kBackground = 0x161a21;
const kSurfaceColor = 0xc9ced8;
const kPatchColor = 0xe8663d; // filled patches, as the paper's Figs 4.1/4.2
const kPointColor = 0x7fb2ff;
const kNormalColor = 0x74d99f;
const kLoopColors = {
  filled: [0.95, 0.45, 0.2],
  partial: [1.0, 0.78, 0.1],
  boundary: [1.0, 0.85, 0.2],
  failed: [1.0, 0.25, 0.3],
  skipped: [1.0, 0.85, 0.2],
};

function disposeObject(object) {
  object.traverse((o) => {
    if (o.geometry) o.geometry.dispose();
    const m = o.material;
    if (Array.isArray(m)) m.forEach((x) => x.dispose());
    else if (m) m.dispose();
  });
}

// Everything drawn for one result: points, surface, patches, loops, normals.
class ResultScene {
  constructor() {
    this.scene = new Scene();
    this.scene.add(new HemisphereLight(0xffffff, 0x404652, 1.4));
    this.scene.add(new AmbientLight(0xffffff, 0.25));
    this.light = new DirectionalLight(0xffffff, 1.6);
    this.scene.add(this.light);
    this.scene.add(this.light.target);
    this.parts = {}; // name -> Object3D
  }

  replace(name, object) {
    if (this.parts[name]) {
      this.scene.remove(this.parts[name]);
      disposeObject(this.parts[name]);
    }
    if (object) this.scene.add(object);
    this.parts[name] = object || null;
  }

  clear() {
    for (const name of Object.keys(this.parts)) this.replace(name, null);
  }
}

export class Viewer {
  /** @param {HTMLElement} container receives the canvas and the panel labels */
  constructor(container) {
    this.container = container;
    this.renderer = new WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    this.renderer.setClearColor(kBackground);
    this.renderer.setScissorTest(true);
    this.renderer.domElement.dataset.testid = 'viewer-canvas';
    container.appendChild(this.renderer.domElement);

    this.camera = new PerspectiveCamera(40, 1, 0.001, 1000);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.enableDamping = true;
    this.controls.addEventListener('change', () => this.requestRender());

    this.origin = [0, 0, 0];
    this.diagonal = 1;
    this.options = { shading: 'smooth', wireframe: false, points: true, loops: true, normals: false };
    this.single = new ResultScene();
    this.panels = []; // compare view: [{scene: ResultScene, label: HTMLElement}]
    this.data = null; // what single shows: {points, result}

    this.resizeObserver = new ResizeObserver(() => this.resize());
    this.resizeObserver.observe(container);
    this.resize();
    this.dirty = true;
    this.renderer.setAnimationLoop(() => {
      const moved = this.controls.update();
      if (moved || this.dirty) this.render();
    });
  }

  requestRender() {
    this.dirty = true;
  }

  resize() {
    const w = Math.max(1, this.container.clientWidth);
    const h = Math.max(1, this.container.clientHeight);
    this.renderer.setSize(w, h, false);
    this.renderer.domElement.style.width = `${w}px`;
    this.renderer.domElement.style.height = `${h}px`;
    this.layoutLabels();
    this.requestRender();
  }

  /** Shows a new input cloud (or mesh vertices) and frames it. */
  setInput(positions, triangles) {
    const b = boundsOf(positions);
    this.origin = b.center;
    this.diagonal = b.diagonal;
    this.data = { positions, result: null };
    this.exitCompare();
    this.single.clear();
    this.fillScene(this.single, positions, triangles && triangles.length > 0
      ? { mesh: { positions, triangles, patchOf: new Uint32Array(0) } }
      : null);
    this.fit();
  }

  /** Shows a result {mesh: {positions, triangles, patchOf}, loops?, poleNormals?}. */
  setResult(result) {
    if (!this.data) this.setInput(result.mesh.positions);
    this.data.result = result;
    this.exitCompare();
    this.fillScene(this.single, this.data.positions, result);
  }

  fillScene(target, positions, result) {
    const o = this.options;
    const points = new Points(
      pointsGeometry(positions, this.origin),
      new PointsMaterial({
        color: kPointColor,
        size: this.diagonal / (result ? 220 : 90),
        sizeAttenuation: true,
      }),
    );
    points.visible = o.points || !result;
    target.replace('points', points);
    if (!result) {
      for (const name of ['surface', 'wireframe', 'loops', 'normals']) target.replace(name, null);
      this.requestRender();
      return;
    }
    const geometry = meshGeometry(result.mesh.positions, result.mesh.triangles,
      result.mesh.patchOf, this.origin, result.mesh.normals);
    const flat = o.shading === 'flat';
    const common = {
      side: DoubleSide,
      flatShading: flat,
      roughness: 0.65,
      metalness: 0.05,
      polygonOffset: true,
      polygonOffsetFactor: 1,
      polygonOffsetUnits: 1,
    };
    const surface = new Mesh(geometry, [
      new MeshStandardMaterial({ ...common, color: kSurfaceColor }),
      new MeshStandardMaterial({ ...common, color: kPatchColor }),
    ]);
    target.replace('surface', surface);
    // The wireframe shares the surface's geometry (both are replaced together).
    const wire = new Mesh(geometry, new MeshBasicMaterial({
      color: 0x20242c, wireframe: true, transparent: true, opacity: 0.35,
    }));
    wire.visible = o.wireframe;
    target.replace('wireframe', wire);
    if (result.loops && result.loops.offsets.length > 1) {
      const lines = new LineSegments(
        loopsGeometry(result.mesh.positions, result.loops, this.origin,
          (outcome) => kLoopColors[outcome] || kLoopColors.boundary),
        new LineBasicMaterial({ vertexColors: true, depthTest: false, transparent: true }),
      );
      lines.renderOrder = 2;
      lines.visible = o.loops;
      target.replace('loops', lines);
    } else {
      target.replace('loops', null);
    }
    if (o.normals && result.poleNormals && result.poleNormals.length > 0) {
      target.replace('normals', new LineSegments(
        normalsGeometry(positions, result.poleNormals, this.origin, this.diagonal / 60),
        new LineBasicMaterial({ color: kNormalColor }),
      ));
    } else {
      target.replace('normals', null);
    }
    this.requestRender();
  }

  /** {shading: 'flat'|'smooth', wireframe, points, loops, normals} (any subset). */
  setOptions(options) {
    const before = { ...this.options };
    Object.assign(this.options, options);
    const o = this.options;
    const rebuild = before.shading !== o.shading || before.normals !== o.normals;
    const scenes = this.panels.length > 0 ? this.panels : [{ scene: this.single }];
    for (const { scene, result } of scenes) {
      if (rebuild && this.data) {
        this.fillScene(scene, this.data.positions, result || this.data.result);
        continue;
      }
      const p = scene.parts;
      if (p.wireframe) p.wireframe.visible = o.wireframe;
      if (p.loops) p.loops.visible = o.loops;
      if (p.points) p.points.visible = o.points || !p.surface;
    }
    this.requestRender();
  }

  /** Frames the whole input from a three-quarter view. */
  fit() {
    const r = this.diagonal / 2;
    const distance = r / Math.sin((this.camera.fov * Math.PI) / 360);
    const dir = new Vector3(0.55, 0.4, 1).normalize();
    this.camera.near = distance / 100;
    this.camera.far = distance * 10;
    // The box's half diagonal overestimates the bounding sphere: frame a bit tighter.
    this.camera.position.copy(dir.multiplyScalar(distance * 0.85));
    this.controls.target.set(0, 0, 0);
    this.camera.updateProjectionMatrix();
    this.controls.update();
    this.requestRender();
  }

  /**
   * Compare view: one viewport per result, same camera.
   * @param panels [{title, lines: string[], result}]
   */
  setCompare(panels) {
    this.exitCompare();
    for (const panel of panels) {
      const scene = new ResultScene();
      this.fillScene(scene, this.data.positions, panel.result);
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
      this.panels.push({ scene, label, result: panel.result });
    }
    this.layoutLabels();
    this.requestRender();
  }

  exitCompare() {
    for (const p of this.panels) {
      p.scene.clear();
      p.label.remove();
    }
    this.panels = [];
    this.requestRender();
  }

  get comparing() {
    return this.panels.length > 0;
  }

  // Grid of viewports in CSS pixels, row-major from the top left.
  viewports() {
    const w = this.container.clientWidth;
    const h = this.container.clientHeight;
    const n = Math.max(1, this.panels.length);
    const cols = n <= 1 ? 1 : n <= 2 ? 2 : Math.ceil(Math.sqrt(n));
    const rows = Math.ceil(n / cols);
    const out = [];
    for (let i = 0; i < n; ++i) {
      const c = i % cols;
      const r = Math.floor(i / cols);
      const x0 = Math.round((c * w) / cols);
      const x1 = Math.round(((c + 1) * w) / cols);
      const y0 = Math.round((r * h) / rows);
      const y1 = Math.round(((r + 1) * h) / rows);
      out.push({ x: x0, y: y0, width: x1 - x0, height: y1 - y0 });
    }
    return out;
  }

  layoutLabels() {
    if (!this.panels) return;
    this.viewports().forEach((v, i) => {
      if (!this.panels[i]) return;
      const s = this.panels[i].label.style;
      s.left = `${v.x + 8}px`;
      s.top = `${v.y + 8}px`;
    });
  }

  render() {
    this.dirty = false;
    const h = this.container.clientHeight;
    const scenes = this.panels.length > 0 ? this.panels.map((p) => p.scene) : [this.single];
    const ports = this.viewports();
    scenes.forEach((s, i) => {
      const v = ports[i];
      this.camera.aspect = v.width / Math.max(1, v.height);
      this.camera.updateProjectionMatrix();
      // Headlight: the key light follows the camera.
      s.light.position.copy(this.camera.position);
      s.light.target.position.copy(this.controls.target);
      const y = h - v.y - v.height; // WebGL's origin is the bottom left
      this.renderer.setViewport(v.x, y, v.width, v.height);
      this.renderer.setScissor(v.x, y, v.width, v.height);
      // Alternate panels get a slightly lighter background to separate them.
      this.renderer.setClearColor(new Color(kBackground).offsetHSL(0, 0, i % 2 ? 0.02 : 0));
      this.renderer.render(s.scene, this.camera);
    });
  }

  /** The shown mesh as binary glTF, in the input's own coordinates. */
  async exportGlb() {
    const surface = this.single.parts.surface;
    if (!surface) throw new Error('nothing to export yet: run the reconstruction first');
    const mesh = surface.clone();
    mesh.position.set(this.origin[0], this.origin[1], this.origin[2]);
    mesh.updateMatrixWorld(true);
    const exporter = new GLTFExporter();
    return exporter.parseAsync(mesh, { binary: true });
  }

  dispose() {
    this.renderer.setAnimationLoop(null);
    this.resizeObserver.disconnect();
    this.exitCompare();
    this.single.clear();
    this.controls.dispose();
    this.renderer.dispose();
    this.renderer.domElement.remove();
  }
}
