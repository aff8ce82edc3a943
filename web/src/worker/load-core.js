// Chooses the core build for the core worker. The threaded core-mt needs
// SharedArrayBuffer, which only a cross-origin isolated page has (the page
// sent COOP: same-origin and COEP: require-corp, docs/embedding.md); anywhere
// else (file://, static servers without those headers, iframes of hosts that
// are not isolated) the universal single-threaded core.mjs runs. Both give
// the same triangles: parallel.h splits every pass the same way.
import createCore from '../wasm/core.mjs';
import { createThreadedCore } from './core-mt.js';

//
// With two logical cores or fewer the universal build runs even when the
// page is isolated: a second wasm thread then competes with the page, the
// render worker and the GPU process for the same two cores. On the 2-vCPU
// bench machine, quiet runs of sessions 5 and 6, worker compute: 1M points
// threaded 52.0-58.9 s (mean 56.0, five runs) against universal 47.5-53.3 s
// (mean 50.7, three), 200k a tie (means 7.8 / 7.6 s), and the threaded
// runs used more CPU (1M: 64.9 against 58.4 s in one A/B pair);
// docs/benchmarks.md "Browser". Per thread (session 8, loaded), the threaded
// build's one-thread stages cost no more CPU than the universal build's,
// and its second thread takes 4.5-5 s of CPU off the core thread at 1M
// (poles and cocone only): a gain only when a core is free for it. `force` ('threaded' | 'universal', the page's `core=` URL
// parameter) overrides that choice; threaded still needs isolation.
const kMinCoresForThreads = 3;

/**
 * @param {{isolated?: boolean, cores?: number, force?: string}} [options]
 * @returns {Promise<{core, build: 'threaded'|'universal', note: string}>}
 *   note says why the universal build runs ('' for the threaded one)
 */
export async function loadCore({
  isolated = self.crossOriginIsolated === true,
  cores = self.navigator?.hardwareConcurrency || 1,
  force = '',
} = {}) {
  let note = 'the page is not cross-origin isolated (no COOP/COEP headers)';
  if (!createThreadedCore) {
    note = 'this build has no threaded core';
  } else if (force === 'universal') {
    note = 'the page asked for it (core=universal)';
  } else if (isolated && force !== 'threaded' && cores < kMinCoresForThreads) {
    note = `${cores} logical cores: a second thread would compete with the page and its rendering`;
  } else if (isolated) {
    try {
      return { core: await createThreadedCore(), build: 'threaded', note: '' };
    } catch (e) {
      note = `the threaded core did not start (${e && e.message ? e.message : e})`;
    }
  }
  return { core: await createCore(), build: 'universal', note };
}
