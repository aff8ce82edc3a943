// The render worker's fast path for big point clouds (render-core.js
// 'preview'): the x, y, z of a binary little-endian PLY point cloud, read
// straight from the File while the core worker reads the same file for the
// pipeline, so the points can be drawn before the core's reply arrives
// (1M points: docs/benchmarks.md "Browser", session 4). Only the simple case
// is taken: one vertex element of scalar properties holding x, y and z, and
// no other element with records (a mesh is drawn as the core reads it). Any
// other file gives null and waits for the core, whose reader and errors stay
// authoritative: the renderer keeps this only if the core's points for the
// file are bit for bit the same (duplicates merged or a bad value mean they
// are not, and the core's are drawn instead). Not three.js's PLYLoader: it
// rounds the coordinates to float32 before any shift, so a cloud far from
// the origin would not match the core's points (shifted in doubles, then
// rounded), and it parses every property of every record.
import { displayInput } from './bounds.js';

const kTypes = {
  char: [1, 'Int8'], int8: [1, 'Int8'], uchar: [1, 'Uint8'], uint8: [1, 'Uint8'],
  short: [2, 'Int16'], int16: [2, 'Int16'], ushort: [2, 'Uint16'], uint16: [2, 'Uint16'],
  int: [4, 'Int32'], int32: [4, 'Int32'], uint: [4, 'Uint32'], uint32: [4, 'Uint32'],
  float: [4, 'Float32'], float32: [4, 'Float32'], double: [8, 'Float64'], float64: [8, 'Float64'],
};
const kMaxHeaderBytes = 64 * 1024;

/**
 * The vertex layout of a PLY header, or null when the file is not a binary
 * little-endian point cloud this reader takes.
 * @param {Uint8Array} head the file's first bytes (up to kMaxHeaderBytes)
 * @returns {{dataOffset, count, stride, xyz: [{offset, type}]}|null}
 */
export function plyPointLayout(head) {
  const text = new TextDecoder('latin1').decode(head);
  const end = text.search(/end_header\r?\n/);
  if (!text.startsWith('ply') || end < 0) return null;
  const dataOffset = end + text.slice(end).indexOf('\n') + 1;
  const lines = text.slice(0, end).split(/\r?\n/).map((l) => l.trim().split(/\s+/));
  let binary = false;
  let vertex = null;
  let current = null;
  for (const [key, ...rest] of lines) {
    if (key === 'format') {
      binary = rest[0] === 'binary_little_endian' && rest[1] === '1.0';
    } else if (key === 'element') {
      current = { name: rest[0], count: Number(rest[1]), props: [] };
      if (current.name === 'vertex' && vertex === null) vertex = current;
      else if (current.count !== 0) return null; // faces or other records: not a plain cloud
    } else if (key === 'property') {
      if (current === null) return null;
      if (current !== vertex) continue; // an element with no records
      if (rest[0] === 'list' || !(rest[0] in kTypes)) return null;
      current.props.push({ type: rest[0], name: rest[1] });
    }
  }
  if (!binary || vertex === null || !Number.isSafeInteger(vertex.count)) return null;
  let stride = 0;
  const at = {};
  for (const p of vertex.props) {
    at[p.name] = { offset: stride, type: kTypes[p.type][1] };
    stride += kTypes[p.type][0];
  }
  if (!at.x || !at.y || !at.z) return null;
  return { dataOffset, count: vertex.count, stride, xyz: [at.x, at.y, at.z] };
}

// x, y, z of every record as float64; typed-array views when the records are
// exactly three floats or doubles (the buffer starts at the first record).
function coordinates(buffer, { count, stride, xyz }) {
  const [x, y, z] = xyz;
  const same = x.type === y.type && y.type === z.type;
  for (const [Type, name] of [[Float64Array, 'Float64'], [Float32Array, 'Float32']]) {
    if (same && x.type === name && stride === 3 * Type.BYTES_PER_ELEMENT
      && x.offset === 0 && y.offset === Type.BYTES_PER_ELEMENT
      && z.offset === 2 * Type.BYTES_PER_ELEMENT) {
      return new Type(buffer, 0, 3 * count);
    }
  }
  const view = new DataView(buffer);
  const out = new Float64Array(3 * count);
  const get = xyz.map((c) => DataView.prototype[`get${c.type}`]);
  for (let i = 0, at = 0; i < count; ++i, at += stride) {
    for (let k = 0; k < 3; ++k) out[3 * i + k] = get[k].call(view, at + xyz[k].offset, true);
  }
  return out;
}

function allFinite(values) {
  for (let i = 0; i < values.length; ++i) {
    if (values[i] - values[i] !== 0) return false; // NaN or an infinity
  }
  return true;
}

/**
 * The vertex count of a binary little-endian PLY point cloud this reader
 * takes, from its header alone, else null: the page asks before it hands a
 * file to the renderer (main.js loadFile).
 * @param {Blob} file
 */
export async function plyPointCount(file) {
  const layout = plyPointLayout(new Uint8Array(await file.slice(0, kMaxHeaderBytes).arrayBuffer()));
  return layout === null ? null : layout.count;
}

/**
 * The cloud as the core worker's read reply would carry it for display
 * ({points: float32 shifted by bounds.center, bounds}, bounds.js
 * displayInput), or null when the file is not one this reader takes.
 * @param {Blob} file
 */
export async function readPlyPoints(file) {
  const head = new Uint8Array(await file.slice(0, kMaxHeaderBytes).arrayBuffer());
  const layout = plyPointLayout(head);
  if (layout === null) return null;
  const bytes = layout.count * layout.stride;
  // Exactly the records: trailing bytes or a short file are the core's to report.
  if (file.size !== layout.dataOffset + bytes || layout.count === 0) return null;
  const buffer = await file.slice(layout.dataOffset).arrayBuffer();
  const positions = coordinates(buffer, layout);
  if (!allFinite(positions)) return null;
  return displayInput(positions);
}
