// The three.js side of the viewer: the one WebGL renderer, the scenes, and
// the geometry built from the core's flat arrays. It runs where the canvas
// is: in the render worker on an OffscreenCanvas (worker/render.worker.js),
// or on the page when the browser cannot hand a WebGL canvas to a worker.
// Why a worker: without a GPU (SwiftShader, as in this project's headless
// tests) one frame of a 76k-triangle mesh takes 150-400 ms, and of 2M
// triangles 1.4-5 s, and the page's compositor waits for it on the main
// thread (Commit -> ReadPixels in a Chrome trace); in a worker the wait is
// the worker's (docs/benchmarks.md, "Browser").
//
// It is driven by messages (viewer.js sends them), so the same code serves
// both places:
//   {type: 'resize', width, height, pixelRatio}        CSS pixels
//   {type: 'camera', position, quaternion, target, near, far, fov}
//   {type: 'options', options}                         see Viewer.setOptions
//   {type: 'preview', token, file}                     a File the core worker reads
//       too: its points drawn at once if ply-points.js takes it (fast path)
//   {type: 'drop-preview', token}                      the core refused the file
//   {type: 'input', seq, points, triangles, bounds, token?, camera?}  a new
//       cloud (or mesh): points float32, shifted by bounds.center (bounds.js
//       displayInput); with the preview's token, the preview is kept (no new
//       frame) when its points are these, bit for bit; camera: as a 'camera'
//       message's fields, taken before the input
//   {type: 'result', seq, result}                      {mesh, loops?, poleNormals?}
//   {type: 'compare', seq, results}                    one viewport per result
//   {type: 'exit-compare'}
//   {type: 'export-glb', id}
// and answers through `post`:
//   {type: 'shown', seq}          the frame holding data message `seq` is on screen
//   {type: 'preview-fit', token, bounds}   the preview is in and the camera
//       framed it (layout.js fitView); {type: 'preview-shown', token} once its
//       frame is on screen, or {type: 'preview-none', token} if not taken;
//       {type: 'preview-kept' | 'preview-replaced', token} when the core's
//       input for it came
//   {type: 'glb', id, bytes}      or {type: 'glb', id, error}
// The scenes keep only three.js objects; the arrays sent in are owned here.
// Geometries and materials are disposed whenever they are replaced.
// preserveDrawingBuffer lets tests and screenshots read the canvas pixels.
import {
  AmbientLight,
  Color,
  DirectionalLight,
  DoubleSide,
  FrontSide,
  HemisphereLight,
  LineBasicMaterial,
  LineSegments,
  Mesh,
  MeshBasicMaterial,
  MeshLambertMaterial,
  MeshStandardMaterial,
  PerspectiveCamera,
  Points,
  PointsMaterial,
  Scene,
  Vector3,
  WebGLRenderer,
} from 'three';
import { GLTFExporter } from 'three/examples/jsm/exporters/GLTFExporter.js';
import {
  disposeGeometry, loopsGeometry, meshGeometry, normalsGeometry, pointsGeometry, resultPositions,
} from './geometry.js';
import { fitView, viewportsOf } from './layout.js';
import { readPlyPoints } from './ply-points.js';
import { pointSize } from './point-size.js';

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

// Disposes what `object` owns: not a geometry marked shared (the input's
// points, drawn by every scene until the input changes); every material set
// an object switches between (userData.materialSets, the surface's sides).
function disposeObject(object) {
  object.traverse((o) => {
    if (o.geometry && !o.userData.sharedGeometry) disposeGeometry(o.geometry);
    for (const m of o.userData.materialSets || [o.material]) {
      if (Array.isArray(m)) m.forEach((x) => x.dispose());
      else if (m) m.dispose();
    }
  });
}

/**
 * Whether WebGL here is a software rasterizer (SwiftShader, llvmpipe), asked
 * of a throwaway context. There a frame costs what the CPU can rasterize, so
 * the renderer asks for no multisampling (2.2-3x a frame's time measured with
 * SwiftShader) and shades surfaces with Lambert instead of the physically
 * based material (about 1.5x), both only there.
 */
export function softwareWebGL(makeCanvas) {
  try {
    const gl = makeCanvas().getContext('webgl2');
    if (!gl) return false;
    const info = gl.getExtension('WEBGL_debug_renderer_info');
    const name = String(gl.getParameter(info ? info.UNMASKED_RENDERER_WEBGL : gl.RENDERER));
    const lose = gl.getExtension('WEBGL_lose_context');
    if (lose) lose.loseContext();
    return /swiftshader|llvmpipe|softpipe|software/i.test(name);
  } catch {
    return false;
  }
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
    this.result = null; // what it shows, to rebuild it on an option change
    // The surface's materials: both sides drawn, and front faces only for
    // a closed mesh facing outwards seen from outside (render() picks).
    this.doubleSided = null;
    this.frontOnly = null;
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
    this.result = null;
    this.doubleSided = null;
    this.frontOnly = null;
  }

  // The surface's materials for this frame: front faces only when that
  // draws the same picture: the mesh is closed and faces outwards
  // (RenderCore.fillScene), and the camera, its near plane included, is
  // outside the surface's bounding sphere (inside it, or with the near plane
  // cutting the surface open, back faces can be seen).
  chooseSides(camera) {
    const surface = this.parts.surface;
    if (!surface || !this.frontOnly) return;
    const sphere = surface.geometry.boundingSphere;
    const outside = camera.position.distanceTo(sphere.center) > sphere.radius + 2 * camera.near;
    surface.material = outside ? this.frontOnly : this.doubleSided;
  }
}

export class RenderCore {
  /**
   * @param canvas an OffscreenCanvas or HTMLCanvasElement
   * @param {{post: (message: object, transfer?: Transferable[]) => void, software: boolean}} env
   *   software: WebGL is a software rasterizer (softwareWebGL)
   */
  constructor(canvas, { post, software }) {
    this.post = post;
    this.software = software;
    this.renderer = new WebGLRenderer({
      canvas, antialias: !software, preserveDrawingBuffer: true,
    });
    this.renderer.setClearColor(kBackground);
    this.renderer.setScissorTest(true);
    this.camera = new PerspectiveCamera(40, 1, 0.001, 1000);
    this.target = new Vector3();
    this.size = { width: 1, height: 1 };
    this.origin = [0, 0, 0];
    this.diagonal = 1;
    this.options = { shading: 'smooth', wireframe: false, points: false, loops: true, normals: false };
    this.single = new ResultScene();
    this.panels = []; // compare view: ResultScene per strategy
    this.input = null; // {positions, points: BufferGeometry}: the cloud on screen
    this.pendingSeqs = []; // data messages not on screen yet
    this.pendingPosts = []; // messages to post once the next frame is on screen
    this.previewToken = null; // the preview being read
    this.preview = null; // {token, scene, positions, points, bounds}: drawn instead of the rest
    this.frameRequested = false;
    this.keepPrograms();
  }

  handle(msg) {
    switch (msg.type) {
      case 'resize':
        this.size = { width: Math.max(1, msg.width), height: Math.max(1, msg.height) };
        this.renderer.setPixelRatio(Math.min(msg.pixelRatio || 1, 2));
        this.renderer.setSize(this.size.width, this.size.height, false);
        break;
      case 'camera':
        // The same camera again (fit after a preview framed it): no frame.
        if (!this.setCamera(msg)) return;
        break;
      case 'options':
        this.setOptions(msg.options);
        break;
      case 'preview':
        this.startPreview(msg.token, msg.file);
        return;
      case 'drop-preview':
        if (this.previewToken !== msg.token) return;
        this.previewToken = null;
        if (!this.preview) return;
        this.clearPreview();
        break; // draws what was there before
      case 'input': {
        // The camera that frames the new input comes with it: as a message
        // of its own it got a frame of the old scene between the two (the
        // worker's animation frame ran between the messages), one whole
        // software-rasterized frame more per input, on the cores the run
        // uses (40k points: 0.37 s of the render worker's wall time, loaded;
        // docs/benchmarks.md "Browser", session 8).
        const moved = msg.camera !== undefined && this.setCamera(msg.camera);
        if (this.adoptPreview(msg)) {
          if (moved) this.requestFrame();
          return;
        }
        this.setInput(msg.points, msg.triangles, msg.bounds);
        break;
      }
      case 'result':
        this.exitCompare();
        if (this.input) this.fillScene(this.single, msg.result);
        break;
      case 'compare':
        this.exitCompare();
        this.panels = msg.results.map((r) => {
          const s = new ResultScene();
          this.fillScene(s, r);
          return s;
        });
        break;
      case 'exit-compare':
        this.exitCompare();
        break;
      case 'export-glb':
        this.exportGlb().then(
          (bytes) => this.post({ type: 'glb', id: msg.id, bytes }, [bytes]),
          (e) => this.post({ type: 'glb', id: msg.id, error: e.message || String(e) }));
        return;
      default:
        return;
    }
    if (msg.seq !== undefined) this.pendingSeqs.push(msg.seq);
    this.requestFrame();
  }

  // Takes the camera of a 'camera' message (or an input's); false if it is
  // the one in use already.
  setCamera(msg) {
    if (this.sameCamera(msg)) return false;
    this.camera.position.fromArray(msg.position);
    this.camera.quaternion.fromArray(msg.quaternion);
    this.target.fromArray(msg.target);
    this.camera.near = msg.near;
    this.camera.far = msg.far;
    this.camera.fov = msg.fov;
    return true;
  }

  sameCamera(msg) {
    const c = this.camera;
    const near = (a, b) => Math.abs(a - b) <= 1e-9 * (1 + Math.abs(a) + Math.abs(b));
    const same = (xs, ys) => xs.every((x, i) => near(x, ys[i]));
    return same(msg.position, c.position.toArray()) && same(msg.target, this.target.toArray())
      && same(msg.quaternion, c.quaternion.toArray())
      && same([msg.near, msg.far, msg.fov], [c.near, c.far, c.fov]);
  }

  // Reads `file` with ply-points.js and draws its points, framed, in a scene
  // of their own until the core's input for it arrives (adoptPreview) or the
  // core refuses the file (drop-preview). A later preview or input makes
  // this one stale.
  async startPreview(token, file) {
    this.previewToken = token;
    if (this.preview) this.clearPreview();
    let read = null;
    try {
      read = await readPlyPoints(file);
    } catch {
      read = null; // unreadable here: the core's read reports it
    }
    if (this.previewToken !== token) return;
    if (read === null) {
      this.previewToken = null;
      this.post({ type: 'preview-none', token });
      return;
    }
    const { points, bounds } = read;
    const scene = new ResultScene();
    const geometry = pointsGeometry(points, bounds.diagonal);
    scene.replace('points', this.pointsObject(geometry, bounds.diagonal, points.length / 3, false));
    this.preview = { token, scene, positions: points, points: geometry, bounds };
    const view = fitView(bounds.diagonal, this.camera.fov);
    this.camera.position.fromArray(view.position);
    this.target.fromArray(view.target);
    this.camera.near = view.near;
    this.camera.far = view.far;
    this.camera.lookAt(this.target);
    this.post({ type: 'preview-fit', token, bounds });
    this.pendingPosts.push({ type: 'preview-shown', token });
    this.requestFrame();
  }

  clearPreview() {
    this.preview.scene.clear();
    this.preview.points.dispose();
    this.preview = null;
  }

  // The core's input for the previewed file: if its points are the
  // preview's, bit for bit, the preview becomes the input without a new
  // frame; else (or for a mesh) the caller draws the core's.
  adoptPreview(msg) {
    const p = this.preview;
    const token = this.previewToken;
    this.previewToken = null;
    if (!p || msg.token === undefined || msg.token !== token) {
      if (p) this.clearPreview();
      return false;
    }
    const replaced = () => {
      this.clearPreview();
      this.post({ type: 'preview-replaced', token });
      return false;
    };
    const same = (msg.triangles ? msg.triangles.length === 0 : true)
      && msg.bounds.diagonal === p.bounds.diagonal
      && msg.bounds.center.every((v, i) => v === p.bounds.center[i])
      && sameBits(msg.points, p.positions);
    if (!same) return replaced();
    this.origin = msg.bounds.center;
    this.diagonal = msg.bounds.diagonal;
    this.exitCompare();
    this.single.clear();
    if (this.input) this.input.points.dispose();
    p.scene.replace('points', null); // the object, not the geometry (shared)
    this.input = { positions: msg.points, points: p.points };
    this.preview = null;
    this.fillScene(this.single, null); // the same picture as the preview's
    this.post({ type: 'preview-kept', token });
    // On screen already, or in the frame that is coming.
    if (this.frameRequested || this.pendingPosts.length > 0) this.pendingSeqs.push(msg.seq);
    else this.post({ type: 'shown', seq: msg.seq });
    return true;
  }

  setInput(points, triangles, bounds) {
    this.origin = bounds.center;
    this.diagonal = bounds.diagonal;
    this.exitCompare();
    this.single.clear();
    if (this.input) this.input.points.dispose();
    this.input = { positions: points, points: pointsGeometry(points, this.diagonal) };
    this.fillScene(this.single, triangles && triangles.length > 0
      ? { mesh: { positions: points, triangles, patchOf: new Uint32Array(0) }, shifted: true }
      : null);
  }

  exitCompare() {
    for (const s of this.panels) s.clear();
    this.panels = [];
  }

  fillScene(target, result) {
    const o = this.options;
    const positions = this.input.positions; // float32, shifted by this.origin
    target.result = result;
    target.doubleSided = null;
    target.frontOnly = null;
    const points = this.pointsObject(this.input.points, this.diagonal, positions.length / 3,
      Boolean(result));
    points.visible = o.points || !result;
    target.replace('points', points);
    if (!result) {
      for (const name of ['surface', 'wireframe', 'loops', 'normals']) target.replace(name, null);
      return;
    }
    // A run's mesh has no positions: its vertices are the input's points
    // (drawn from this.input, already shifted) and then addedPositions
    // (protocol.js runPipeline). A partial result's positions are the core's
    // float64; a mesh input's are the points.
    const origin = result.shifted ? [0, 0, 0] : this.origin;
    const mesh = result.mesh;
    const ofInput = mesh.positions === undefined;
    const positionsIn = ofInput
      ? resultPositions(this.input.points.getAttribute('position'), mesh.addedPositions, origin)
      : mesh.positions;
    const geometry = meshGeometry(positionsIn, mesh.triangles, mesh.patchOf, origin, mesh.normals);
    const loopPositions = ofInput ? geometry.getAttribute('position').array : mesh.positions;
    const loopOrigin = ofInput ? [0, 0, 0] : origin;
    const flat = o.shading === 'flat';
    const sided = (side) => [
      this.surfaceMaterial(kSurfaceColor, flat, side), this.surfaceMaterial(kPatchColor, flat, side),
    ];
    const surface = new Mesh(geometry, sided(DoubleSide));
    surface.userData.materialSets = [surface.material];
    target.replace('surface', surface);
    target.doubleSided = surface.material;
    // Front faces only for a closed mesh whose every part faces outwards
    // (protocol.js `closedOutward`): seen from outside, every ray enters
    // each part through a front face before it can meet a back face, so
    // the picture is the one both sides give (but for a few silhouette
    // pixels where a back face won the depth tie: 92 of 745k at 40k
    // points), at 55-60% of the frame's cost under software WebGL, which
    // rasterizes back faces too and drops their pixels in the depth test
    // (docs/benchmarks.md "Browser", session 12).
    if (mesh.closedOutward === true) {
      target.frontOnly = sided(FrontSide);
      surface.userData.materialSets.push(target.frontOnly);
    }
    // The wireframe shares the surface's geometry (both are replaced together).
    const wire = new Mesh(geometry, wireMaterial());
    wire.visible = o.wireframe;
    target.replace('wireframe', wire);
    if (result.loops && result.loops.offsets.length > 1) {
      const lines = new LineSegments(
        loopsGeometry(loopPositions, result.loops, loopOrigin,
          (outcome) => kLoopColors[outcome] || kLoopColors.boundary),
        loopsMaterial(),
      );
      lines.renderOrder = 2;
      lines.visible = o.loops;
      target.replace('loops', lines);
    } else {
      target.replace('loops', null);
    }
    if (o.normals && result.poleNormals && result.poleNormals.length > 0) {
      target.replace('normals', new LineSegments(
        normalsGeometry(positions, result.poleNormals, [0, 0, 0], this.diagonal / 60),
        new LineBasicMaterial({ color: kNormalColor }),
      ));
    } else {
      target.replace('normals', null);
    }
  }

  surfaceMaterial(color, flatShading, side = DoubleSide) {
    const common = {
      side, flatShading, polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1,
    };
    return this.software
      ? new MeshLambertMaterial({ ...common, color })
      : new MeshStandardMaterial({ ...common, color, roughness: 0.65, metalness: 0.05 });
  }

  // three.js deletes a shader program when the last material using it is
  // disposed, and every new input and result replaces its materials, so
  // each new cloud's first frame compiled and linked the points program
  // again (1M points on the loaded machine: a 53-247 ms GetProgramiv wait
  // in the render worker in each of 4 traces without this, in 1 of 7 with
  // it; docs/benchmarks.md "Browser", session 4). This scene's materials,
  // one per program the scenes use with the default view options, are never
  // disposed and are compiled here, before any input. The boundary loops'
  // program too: every result with a loop draws it, and before session 11
  // the first result of each new input linked it again. And the surface's
  // front-faces-only program (ResultScene.chooseSides): each side setting
  // is a program of its own.
  keepPrograms() {
    const s = new ResultScene();
    const xyz = new Float32Array([0, 0, 0, 1, 0, 0, 0, 1, 0]);
    s.scene.add(this.pointsObject(pointsGeometry(xyz, 1), 1, 3, false));
    const mesh = meshGeometry(xyz, new Uint32Array([0, 1, 2]), new Uint32Array(1), [0, 0, 0]);
    s.scene.add(new Mesh(mesh, [this.surfaceMaterial(kSurfaceColor, false)]));
    s.scene.add(new Mesh(mesh, [this.surfaceMaterial(kSurfaceColor, false, FrontSide)]));
    s.scene.add(new Mesh(mesh, wireMaterial()));
    const loops = { vertices: new Uint32Array([0, 1, 2]), offsets: new Uint32Array([0, 3]), outcome: ['boundary'] };
    s.scene.add(new LineSegments(loopsGeometry(xyz, loops, [0, 0, 0], () => kLoopColors.boundary),
      loopsMaterial()));
    this.renderer.compile(s.scene, this.camera);
    this.keeper = s;
    // Drawn once, in the first frame (render): see drawKeeper.
    this.keeperDrawn = false;
  }

  // Draws the kept programs' objects once into the canvas's corner pixel,
  // just before the first frame's scenes overwrite it (their viewports clear
  // it), so that the picture is that frame's. Compiling a program links it
  // in GL only; a software rasterizer builds its machine code for a
  // program and pipeline state (the side setting among them) at the first
  // draw call that uses them: without this the first closed result, whose
  // front-faces-only program no earlier frame had drawn (the demo's bunny is
  // open), paid for that code in its own frame (40k points: run reply ->
  // filled mesh on screen 232-373 ms for a page's first dropped cloud,
  // 136-166 ms for the same cloud dropped again, loaded; docs/benchmarks.md
  // "Browser", session 13).
  drawKeeper() {
    if (this.keeperDrawn) return;
    this.keeperDrawn = true;
    const camera = new PerspectiveCamera(40, 1, 0.1, 10);
    camera.position.set(1 / 3, 1 / 3, 2); // the triangle's centroid in the middle of the pixel
    camera.lookAt(1 / 3, 1 / 3, 0);
    camera.updateMatrixWorld();
    this.renderer.setViewport(0, 0, 1, 1);
    this.renderer.setScissor(0, 0, 1, 1);
    this.renderer.render(this.keeper.scene, camera);
  }

  // The cloud's Points over a geometry shared with other scenes.
  pointsObject(geometry, diagonal, count, overMesh) {
    const points = new Points(geometry, new PointsMaterial({
      color: kPointColor, size: pointSize(diagonal, count, overMesh), sizeAttenuation: true,
    }));
    points.userData.sharedGeometry = true;
    return points;
  }

  setOptions(options) {
    const before = { ...this.options };
    Object.assign(this.options, options);
    const o = this.options;
    const rebuild = before.shading !== o.shading || before.normals !== o.normals;
    for (const scene of this.panels.length > 0 ? this.panels : [this.single]) {
      if (rebuild && this.input) {
        this.fillScene(scene, scene.result);
        continue;
      }
      const p = scene.parts;
      if (p.wireframe) p.wireframe.visible = o.wireframe;
      if (p.loops) p.loops.visible = o.loops;
      if (p.points) p.points.visible = o.points || !p.surface;
    }
  }

  // One frame for everything that changed since the last; the frame after it
  // reports the data messages it drew as shown.
  requestFrame() {
    if (this.frameRequested) return;
    this.frameRequested = true;
    requestAnimationFrame(() => {
      this.frameRequested = false;
      this.render();
      const posts = [...this.pendingPosts, ...this.pendingSeqs.map((seq) => ({ type: 'shown', seq }))];
      this.pendingSeqs = [];
      this.pendingPosts = [];
      if (posts.length > 0) {
        requestAnimationFrame(() => {
          for (const m of posts) this.post(m);
        });
      }
    });
  }

  render() {
    const { width, height } = this.size;
    let scenes = this.panels.length > 0 ? this.panels : [this.single];
    if (this.preview) scenes = [this.preview.scene];
    const ports = viewportsOf(width, height, scenes === this.panels ? this.panels.length : 1);
    this.drawKeeper();
    scenes.forEach((s, i) => {
      const v = ports[i];
      this.camera.aspect = v.width / Math.max(1, v.height);
      this.camera.updateProjectionMatrix();
      s.chooseSides(this.camera);
      // Headlight: the key light follows the camera.
      s.light.position.copy(this.camera.position);
      s.light.target.position.copy(this.target);
      const y = height - v.y - v.height; // WebGL's origin is the bottom left
      this.renderer.setViewport(v.x, y, v.width, v.height);
      this.renderer.setScissor(v.x, y, v.width, v.height);
      // Alternate panels get a slightly lighter background to separate them.
      this.renderer.setClearColor(new Color(kBackground).offsetHSL(0, 0, i % 2 ? 0.02 : 0));
      this.renderer.render(s.scene, this.camera);
    });
  }

  /** The shown mesh as binary glTF (an ArrayBuffer), in the input's own coordinates. */
  async exportGlb() {
    const surface = this.single.parts.surface;
    if (!surface) throw new Error('nothing to export yet: run the reconstruction first');
    // Both sides, as drawn from anywhere (glTF's doubleSided).
    const mesh = surface.clone();
    mesh.material = this.single.doubleSided;
    mesh.position.set(this.origin[0], this.origin[1], this.origin[2]);
    mesh.updateMatrixWorld(true);
    return new GLTFExporter().parseAsync(mesh, { binary: true });
  }

  dispose() {
    if (this.preview) this.clearPreview();
    this.exitCompare();
    this.single.clear();
    if (this.input) this.input.points.dispose();
    this.renderer.dispose();
  }
}

function loopsMaterial() {
  return new LineBasicMaterial({ vertexColors: true, depthTest: false, transparent: true });
}

function wireMaterial() {
  return new MeshBasicMaterial({ color: 0x20242c, wireframe: true, transparent: true, opacity: 0.35 });
}

// Whether two float32 arrays hold the same bits (so -0 and 0 differ, as the
// core's duplicate merge has them).
function sameBits(a, b) {
  if (!a || a.length !== b.length) return false;
  const x = new Uint32Array(a.buffer, a.byteOffset, a.length);
  const y = new Uint32Array(b.buffer, b.byteOffset, b.length);
  for (let i = 0; i < x.length; ++i) if (x[i] !== y[i]) return false;
  return true;
}
