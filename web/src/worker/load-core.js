// Chooses the core build for the core worker. The threaded core-mt needs
// SharedArrayBuffer, which only a cross-origin isolated page has (the page
// sent COOP: same-origin and COEP: require-corp, docs/embedding.md); anywhere
// else (file://, static servers without those headers, iframes of hosts that
// are not isolated) the universal single-threaded core.mjs runs. Both give
// the same triangles: parallel.h splits every pass the same way.
import createCore from '../wasm/core.mjs';
import { createThreadedCore } from './core-mt.js';

/**
 * @returns {Promise<{core, build: 'threaded'|'universal', note: string}>}
 *   note says why the universal build runs ('' for the threaded one)
 */
export async function loadCore(isolated = self.crossOriginIsolated === true) {
  let note = 'the page is not cross-origin isolated (no COOP/COEP headers)';
  if (!createThreadedCore) {
    note = 'this build has no threaded core';
  } else if (isolated) {
    try {
      return { core: await createThreadedCore(), build: 'threaded', note: '' };
    } catch (e) {
      note = `the threaded core did not start (${e && e.message ? e.message : e})`;
    }
  }
  return { core: await createCore(), build: 'universal', note };
}
