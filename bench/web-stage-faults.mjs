// First-run costs of the wasm reconstruction, stage by stage, in Node: for
// each stage of reconstructKept (a stage runs from its first progress event
// to the next stage's first), the minor page faults of the process
// (/proc/self/stat field 10: in a fresh instance nearly all are first writes
// of fresh wasm pages, one kernel trap per 4 KiB page), the CPU time of the
// thread that runs the core (/proc/thread-self/stat, user + sys), and the
// allocator's break at the stage's end (memoryInfo().breakBytes, the heap's
// high-water mark). Then fillKept, and an md5 of the reconstruction's
// triangles with the fill's added positions, triangles and patch ids, to
// compare builds. Every run is a fresh Node process (a second run in one
// instance reuses the pages of the first); with several core directories
// the runs alternate between them (A, B, A, B, ...), so both see the same
// load.
//   node bench/web-stage-faults.mjs FILE.ply [RUNS] [COREDIR ...]
// COREDIR holds core.mjs and core.wasm (default web/src/wasm). Prints a
// Markdown table, one row per run. CRUSTFILL_TWICE=1 reconstructs once before
// the measured run, in the same instance.
import { spawnSync } from 'node:child_process';
import { createHash } from 'node:crypto';
import { readFileSync } from 'node:fs';
import { basename, resolve } from 'node:path';
import { pathToFileURL } from 'node:url';

const kStages = ['delaunay', 'poles', 'cocone', 'boundary', 'manifold'];

function procStat(path) {
  // Fields after the command name, which is in parentheses and may hold spaces.
  const s = readFileSync(path, 'utf8');
  return s.slice(s.lastIndexOf(')') + 2).split(' ');
}
// Field n of stat(5) (1-based) is rest[n - 3].
const minorFaults = () => Number(procStat('/proc/self/stat')[10 - 3]);
const kTicksMs = 10;  // USER_HZ = 100 on Linux
function threadCpuMs() {
  const f = procStat('/proc/thread-self/stat');
  return (Number(f[14 - 3]) + Number(f[15 - 3])) * kTicksMs;
}

async function child(file, coreDir) {
  const { default: createCore } = await import(pathToFileURL(resolve(coreDir, 'core.mjs')).href);
  const core = await createCore({ wasmBinary: readFileSync(resolve(coreDir, 'core.wasm')) });
  const bytes = new Uint8Array(readFileSync(file));
  const marks = [];
  const mark = (name) => {
    const m = core.memoryInfo();
    marks.push({ name, faults: minorFaults(), cpuMs: threadCpuMs(), wallMs: performance.now(),
      breakBytes: m.breakBytes, freeBytes: m.freeBytes });
  };
  mark('read');
  const mesh = core.readMesh(bytes, basename(file), {});
  let stage = '';
  const progress = (name) => {
    if (name !== stage) {
      stage = name;
      mark(name);
    }
    return true;
  };
  if (process.env.CRUSTFILL_TWICE === '1') {
    // The figures of a second run in the same instance (its pages written once).
    core.reconstructKept(mesh.positions, {});
    marks.length = 0;
  }
  const recon = core.reconstructKept(mesh.positions, { progress });
  mark('fill');
  const fill = core.fillKept({ maxHoleEdges: 400 });
  mark('end');
  const hash = createHash('md5');
  for (const a of [recon.triangles, fill.addedPositions, fill.addedTriangles, fill.addedPatchOf]) {
    hash.update(new Uint8Array(a.buffer, a.byteOffset, a.byteLength));
  }
  process.stdout.write(JSON.stringify({
    marks, triangles: recon.triangles.length / 3, added: fill.addedTriangles.length / 3,
    md5: hash.digest('hex'),
  }));
}

function parent(file, runs, coreDirs) {
  const cols = [...kStages, 'fill'];
  console.log(`${basename(file)}: per stage, minor faults / thread CPU ms / break MB at its end`);
  console.log(`| run | core | ${cols.join(' | ')} | total faults / CPU ms | triangles | md5 |`);
  console.log(`|${'---|'.repeat(cols.length + 5)}`);
  for (let r = 0; r < runs; ++r) {
    for (const dir of coreDirs) {
      const out = spawnSync(process.execPath, [new URL(import.meta.url).pathname, '--child', file,
        dir], { encoding: 'utf8', maxBuffer: 1 << 26 });
      if (out.status !== 0) throw new Error(`run failed: ${out.stderr}`);
      const res = JSON.parse(out.stdout);
      const at = Object.fromEntries(res.marks.map((m, i) => [m.name, i]));
      const cell = (name) => {
        const i = at[name];
        if (i === undefined) return '-';
        const a = res.marks[i], b = res.marks[i + 1];
        return `${b.faults - a.faults} / ${b.cpuMs - a.cpuMs} / ${(b.breakBytes / 2 ** 20).toFixed(0)}`;
      };
      const first = res.marks[at.delaunay], last = res.marks[res.marks.length - 1];
      console.log(`| ${r + 1} | ${dir} | ${cols.map(cell).join(' | ')} | `
        + `${last.faults - first.faults} / ${last.cpuMs - first.cpuMs} | `
        + `${res.triangles} + ${res.added} | ${res.md5} |`);
    }
  }
}

if (process.argv[2] === '--child') {
  await child(process.argv[3], process.argv[4]);
} else {
  const [file, runs = '1', ...dirs] = process.argv.slice(2);
  if (!file) {
    console.error('usage: node bench/web-stage-faults.mjs FILE.ply [RUNS] [COREDIR ...]');
    process.exit(2);
  }
  parent(file, Number(runs), dirs.length > 0 ? dirs : ['web/src/wasm']);
}
