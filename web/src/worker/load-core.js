// Chooses the core build for the core worker. The threaded core-mt needs
// SharedArrayBuffer, which only a cross-origin isolated page has (the page
// sent COOP: same-origin and COEP: require-corp, docs/embedding.md); anywhere
// else (file://, static servers without those headers, iframes of hosts that
// are not isolated) the universal single-threaded core.mjs runs. Both give
// the same triangles: parallel.h splits every pass the same way.
import createCore from '../wasm/core.mjs';
import { createThreadedCore } from './core-mt.js';

//
// With one logical core the universal build runs even when the page is
// isolated: a second wasm thread would only take turns with the first. From
// two on the threaded build runs, as the native CLI does on the same
// machine (two threads on the 2-vCPU bench VM): its second thread takes the
// poles' and the cocone's second halves (200k points: 0.7 s of the core
// thread's CPU, loaded), and a pool worker of its own writes the run's
// fresh heap pages ahead of the core thread (wasm/bindings.cpp
// PageToucher), which took the core thread's first-write faults of a
// 190k-point run's Delaunay and poles stage from ~50k to ~2.5k
// (docs/benchmarks.md "Browser", session 11). Until session 11 the
// threshold was 3 logical cores: without the toucher, in the quiet runs of
// sessions 5 and 6, the threaded build was the slower one at 1M points on
// that VM (worker compute 52.0-58.9 s against 47.5-53.3 s; 200k a tie).
// `force` ('threaded' | 'universal', the page's `core=` URL parameter)
// overrides that choice; threaded still needs isolation.
const kMinCoresForThreads = 2;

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
    note = `${cores} logical core: a second thread would only take turns with the first`;
  } else if (isolated) {
    try {
      return { core: await createThreadedCore(), build: 'threaded', note: '' };
    } catch (e) {
      note = `the threaded core did not start (${e && e.message ? e.message : e})`;
    }
  }
  return { core: await createCore(), build: 'universal', note };
}
