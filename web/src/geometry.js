// Flat arrays <-> three.js BufferGeometry: the only conversion that knows
// three. Positions arrive as float64 from the core; they are shifted by an
// origin (the centre of the input's bounding box) in double before becoming
// float32 (bounds.js), so scans far from (0,0,0) keep their precision on
// screen. The input's points arrive already shifted.
import { BufferAttribute, BufferGeometry, Float32BufferAttribute, Sphere, Vector3 } from 'three';
import { boundsOf, shiftedFloat32 as shifted } from './bounds.js';

export { boundsOf };

// A bounding sphere from one pass over the box (three's own takes two).
function setBoundingSphere(g, positions, origin) {
  const { center, diagonal } = boundsOf(positions);
  g.boundingSphere = new Sphere(
    new Vector3(center[0] - origin[0], center[1] - origin[1], center[2] - origin[2]), diagonal / 2);
}

/**
 * A point cloud from float32 xyz already shifted to its box centre (bounds.js
 * displayInput); the array becomes the attribute (no copy).
 */
export function pointsGeometry(points, diagonal) {
  const g = new BufferGeometry();
  g.setAttribute('position', new BufferAttribute(points, 3));
  g.boundingSphere = new Sphere(new Vector3(0, 0, 0), diagonal / 2);
  return g;
}

/**
 * The position attribute of a run's mesh, whose vertices are the input's
 * points followed by the fill's new ones (protocol.js runPipeline).
 * @param inputPositions the input cloud's position attribute (float32,
 *   shifted by origin: pointsGeometry)
 * @param added float64 xyz of the vertices after them
 * @returns with nothing added, the input's own attribute, so the GPU holds
 *   the vertices once (1M points: 12 MB less to upload for the filled
 *   mesh's frame); meshGeometry marks a geometry that shares it.
 */
export function resultPositions(inputPositions, added, origin) {
  if (added.length === 0) return inputPositions;
  const base = inputPositions.array;
  const out = new Float32Array(base.length + added.length);
  out.set(base);
  out.set(shifted(added, origin), base.length);
  return new BufferAttribute(out, 3);
}

/**
 * A triangle mesh whose index lists the input faces first (group 0) and the
 * filled patches after them (group 1), so each gets its own material.
 * @param positions float64 xyz (shifted by origin here), or a position
 *   attribute already shifted (resultPositions); a geometry over another
 *   geometry's attribute has userData.sharedPosition (disposeGeometry)
 * @param patchOf #F: 0 for an input face, hole id + 1 for a patch face
 * @param normals #V*3 unit vertex normals (computed by the worker), or
 *   undefined to compute them here
 */
export function meshGeometry(positions, triangles, patchOf, origin, normals) {
  const numFaces = triangles.length / 3;
  let numPatch = 0;
  let firstPatch = numFaces; // the first patch face, if all patch faces are last
  for (let f = 0; f < patchOf.length; ++f) {
    if (patchOf[f] === 0) continue;
    if (numPatch === 0) firstPatch = f;
    ++numPatch;
  }
  // The fill appends its patches after the input faces, so the index is
  // usually the triangles as they are (1M points: no 23 MB copy on the way
  // to the frame); else the patch faces are moved after the others.
  let index = triangles;
  if (firstPatch + numPatch !== numFaces) {
    index = new Uint32Array(triangles.length);
    let base = 0;
    let patch = (numFaces - numPatch) * 3;
    for (let f = 0; f < numFaces; ++f) {
      const at = f < patchOf.length && patchOf[f] !== 0 ? (patch += 3) - 3 : (base += 3) - 3;
      index[at] = triangles[3 * f];
      index[at + 1] = triangles[3 * f + 1];
      index[at + 2] = triangles[3 * f + 2];
    }
  }
  const g = new BufferGeometry();
  const shared = positions.isBufferAttribute === true;
  const position = shared ? positions : new BufferAttribute(shifted(positions, origin), 3);
  g.setAttribute('position', position);
  g.userData.sharedPosition = shared;
  g.setIndex(new BufferAttribute(index, 1));
  g.addGroup(0, (numFaces - numPatch) * 3, 0);
  g.addGroup((numFaces - numPatch) * 3, numPatch * 3, 1);
  if (normals && normals.length === position.array.length) {
    g.setAttribute('normal', new BufferAttribute(normals, 3));
  } else {
    g.computeVertexNormals();
  }
  if (shared) setBoundingSphere(g, position.array, [0, 0, 0]);
  else setBoundingSphere(g, positions, origin);
  return g;
}

/**
 * Disposes a geometry, but not a position attribute it shares (meshGeometry
 * over resultPositions): three.js would delete that buffer on the GPU while
 * the input's points still draw from it (their vertex array object keeps
 * the deleted buffer; WebGLBindingStates compares attributes, not buffers).
 */
export function disposeGeometry(g) {
  if (g.userData.sharedPosition) g.deleteAttribute('position');
  g.dispose();
}

/**
 * Line segments along boundary loops, coloured by outcome.
 * @param loops {vertices, offsets, outcome}: loop i is
 *   vertices[offsets[i] .. offsets[i+1]), closed
 * @param colorOf outcome name -> [r, g, b] in [0, 1]
 */
export function loopsGeometry(positions, loops, origin, colorOf) {
  const numLoops = loops.offsets.length - 1;
  const numEdges = loops.vertices.length;
  const xyz = new Float32Array(numEdges * 6);
  const rgb = new Float32Array(numEdges * 6);
  let at = 0;
  for (let i = 0; i < numLoops; ++i) {
    const begin = loops.offsets[i];
    const end = loops.offsets[i + 1];
    const c = colorOf(loops.outcome[i]);
    for (let j = begin; j < end; ++j) {
      const a = loops.vertices[j];
      const b = loops.vertices[j + 1 < end ? j + 1 : begin];
      for (const v of [a, b]) {
        xyz[at] = positions[3 * v] - origin[0];
        xyz[at + 1] = positions[3 * v + 1] - origin[1];
        xyz[at + 2] = positions[3 * v + 2] - origin[2];
        rgb.set(c, at);
        at += 3;
      }
    }
  }
  const g = new BufferGeometry();
  g.setAttribute('position', new BufferAttribute(xyz, 3));
  g.setAttribute('color', new BufferAttribute(rgb, 3));
  return g;
}

/** A segment of the given length along each sample's unit pole vector. */
export function normalsGeometry(positions, poleNormals, origin, length) {
  const n = Math.min(positions.length, poleNormals.length) / 3;
  const xyz = new Float32Array(n * 6);
  for (let p = 0; p < n; ++p) {
    for (let k = 0; k < 3; ++k) {
      const x = positions[3 * p + k] - origin[k];
      xyz[6 * p + k] = x;
      xyz[6 * p + 3 + k] = x + length * poleNormals[3 * p + k];
    }
  }
  const g = new BufferGeometry();
  g.setAttribute('position', new Float32BufferAttribute(xyz, 3));
  return g;
}
