import { vertexNormals } from '../../web/src/worker/protocol.js';

// The wasm module's kept base (reconstructKept, keepMesh, fillKept,
// releaseKept: wasm/crustfill.d.ts) for a stand-in core that has only
// reconstruct and fillHoles: fillKept fills what was kept through
// core.fillHoles (looked up at each call, so a test may replace it) and
// returns only what the fill appended, as the binding does, with the filled
// mesh's normals when asked (options.normals: the binding's are the bits of
// protocol.js vertexNormals, bindings.test.js).
export function withKeptBase(core) {
  let kept = null;
  return Object.assign(core, {
    reconstructKept(xyz, options) {
      kept = null;
      const { positions, ...r } = core.reconstruct(xyz, options);
      kept = { positions: Float64Array.from(positions), triangles: r.triangles.slice() };
      return r;
    },
    keepMesh(xyz, tri) {
      if (core.calls) core.calls.push(['keepMesh']);
      kept = { positions: Float64Array.from(xyz), triangles: Uint32Array.from(tri) };
    },
    releaseKept() {
      kept = null;
    },
    fillKept(options) {
      if (kept === null) throw new Error('fillKept: no kept mesh');
      const { positions, triangles, patchOf, ...r } = core.fillHoles(kept.positions, kept.triangles,
        options);
      const nv = kept.positions.length;
      const nt = kept.triangles.length;
      return {
        ...r, baseVertices: nv / 3, baseTriangles: nt / 3, addedPositions: positions.slice(nv),
        addedTriangles: triangles.slice(nt), addedPatchOf: patchOf.slice(nt / 3),
        ...(options && options.normals ? { normals: vertexNormals(positions, triangles) } : {}),
      };
    },
  });
}
