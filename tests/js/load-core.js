// Loads the wasm module in Node the way TOOLCHAIN.md prescribes for Emscripten
// 3.1.6: pass wasmBinary, since Node's global fetch cannot load a file path.
import { readFile } from 'node:fs/promises';

export async function loadCore() {
  const { default: createCore } = await import('../../web/src/wasm/core.mjs');
  const wasmBinary = await readFile(new URL('../../web/src/wasm/core.wasm', import.meta.url));
  return createCore({ wasmBinary });
}
