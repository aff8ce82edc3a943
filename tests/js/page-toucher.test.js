// The threaded core's page toucher (wasm/bindings.cpp PageToucher) writes
// each fresh heap page once with an atomic add of 0. Its first build did
// nothing: LLVM folds an idempotent relaxed read-modify-write whose result
// is unused into an atomic load, and a load maps no page for writing (in
// the browser the core thread's first-write faults stayed the same, 28k in
// a 190k-point Delaunay; docs/benchmarks.md "Browser", session 11). The
// volatile access keeps the RMW. Until session 16 it was an OR of 0, which
// V8 compiles on x64 to a load and a cmpxchg loop (x64 has no fetch-or): two
// faults a page, the load's and then the write's (106k for a 190k-point
// run's 53k pages, against 53k with the add, which is one locked xadd). So
// core-mt.wasm's code must hold `i32.const 0` followed by
// i32.atomic.rmw.add (0xFE 0x1E) with the 4-byte alignment and offset 0,
// and no OR of a constant 0. The universal build has no threads, so no
// toucher and neither instruction.
import assert from 'node:assert/strict';
import { existsSync } from 'node:fs';
import { readFile } from 'node:fs/promises';
import { test } from 'node:test';

const kWasmDir = new URL('../../web/src/wasm/', import.meta.url);

// The bytes of a module's code section (id 10).
function codeSection(bytes) {
  let at = 8; // magic and version
  const leb = () => {
    let value = 0;
    let shift = 0;
    for (;;) {
      const b = bytes[at++];
      value += (b & 0x7f) * 2 ** shift;
      shift += 7;
      if (b < 0x80) return value;
    }
  };
  while (at < bytes.length) {
    const id = bytes[at++];
    const size = leb();
    if (id === 10) return bytes.subarray(at, at + size);
    at += size;
  }
  return new Uint8Array(0);
}

function countOf(haystack, needle) {
  let n = 0;
  for (let i = haystack.indexOf(needle[0]); i >= 0; i = haystack.indexOf(needle[0], i + 1)) {
    if (needle.every((b, k) => haystack[i + k] === b)) n += 1;
  }
  return n;
}

// i32.const 0, then the RMW with align=4 offset=0.
const kAddZero = [0x41, 0x00, 0xfe, 0x1e, 0x02, 0x00]; // i32.atomic.rmw.add
const kOrZero = [0x41, 0x00, 0xfe, 0x33, 0x02, 0x00]; // i32.atomic.rmw.or

test('the page toucher\'s atomic add of 0 is not folded into a load (core-mt.wasm)', {
  skip: existsSync(new URL('core-mt.wasm', kWasmDir)) ? false : 'core-mt.wasm not built',
}, async () => {
  const code = codeSection(await readFile(new URL('core-mt.wasm', kWasmDir)));
  assert.ok(code.length > 0, 'core-mt.wasm has a code section');
  assert.ok(countOf(code, kAddZero) >= 1,
    'no atomic add of 0 in core-mt.wasm: the toucher would touch no page');
});

test('the page toucher takes one fault a page, not two (an add of 0, not an OR: core-mt.wasm)', {
  skip: existsSync(new URL('core-mt.wasm', kWasmDir)) ? false : 'core-mt.wasm not built',
}, async () => {
  const code = codeSection(await readFile(new URL('core-mt.wasm', kWasmDir)));
  assert.equal(countOf(code, kOrZero), 0,
    'an atomic OR of 0 in core-mt.wasm: V8 reads the page before it writes it');
});

test('the universal core has no toucher (no atomics)', async () => {
  const code = codeSection(await readFile(new URL('core.wasm', kWasmDir)));
  assert.ok(code.length > 0);
  assert.equal(countOf(code, kAddZero), 0);
  assert.equal(countOf(code, kOrZero), 0);
});
