// Generates the point clouds of the browser benchmark: a torus (R = 1,
// r = 0.4) sampled on a jittered grid of its parameter domain, with three
// patches left out, so reconstruction leaves holes for the filling. Written
// as binary little-endian PLY with double x y z.
import { mkdirSync, writeFileSync } from 'node:fs';

function lcg(seed) {
  let s = seed >>> 0;
  return () => {
    s = (Math.imul(s, 1664525) + 1013904223) >>> 0;
    return s / 4294967296;
  };
}

export function torusCloud(n, seed = 1) {
  const rnd = lcg(seed);
  const R = 1;
  const r = 0.4;
  // Grid cells proportional to the surface: u around the ring, v around the tube.
  const nv = Math.max(8, Math.round(Math.sqrt((n * r) / R)));
  const nu = Math.max(8, Math.round(n / nv));
  const holes = [[0.5, 0.25], [2.5, 1.5], [4.5, 3.5]]; // (u, v) centres of removed patches
  const holeRadius = 0.3;
  const out = [];
  for (let i = 0; i < nu; ++i) {
    for (let j = 0; j < nv; ++j) {
      const u = ((i + 0.25 + 0.5 * rnd()) / nu) * 2 * Math.PI;
      const v = ((j + 0.25 + 0.5 * rnd()) / nv) * 2 * Math.PI;
      if (holes.some(([hu, hv]) => Math.hypot(u - hu, (v - hv) * (r / R)) < holeRadius)) continue;
      const c = R + r * Math.cos(v);
      out.push(c * Math.cos(u), c * Math.sin(u), r * Math.sin(v));
    }
  }
  return Float64Array.from(out);
}

export function binaryPly(xyz) {
  const n = xyz.length / 3;
  const header = `ply\nformat binary_little_endian 1.0\nelement vertex ${n}\n` +
    'property double x\nproperty double y\nproperty double z\nend_header\n';
  const head = new TextEncoder().encode(header);
  const bytes = new Uint8Array(head.length + xyz.byteLength);
  bytes.set(head, 0);
  bytes.set(new Uint8Array(xyz.buffer, xyz.byteOffset, xyz.byteLength), head.length);
  return bytes;
}

export function writeClouds(dir, sizes) {
  mkdirSync(dir, { recursive: true });
  return sizes.map(([label, n]) => {
    const xyz = torusCloud(n);
    const path = `${dir}/torus-${label}.ply`;
    writeFileSync(path, binaryPly(xyz));
    return { label, path, points: xyz.length / 3 };
  });
}
