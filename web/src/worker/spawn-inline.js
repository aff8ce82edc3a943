// Starts the workers from blobs inlined in the page: the only kind of
// worker that starts from file:// (an iife, TOOLCHAIN.md). Single-file build.
import CoreWorker from './core.worker.js?worker&inline';
import RenderWorker from './render.worker.js?worker&inline';
import { coreWorkerName } from './protocol.js';

// `core` ('threaded' | 'universal' | '') forces a core build (coreWorkerName).
export function spawnCoreWorker(core = '') {
  return new CoreWorker({ name: coreWorkerName(core) });
}

export function spawnRenderWorker() {
  return new RenderWorker({ name: 'crustfill-render' });
}
