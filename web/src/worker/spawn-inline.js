// Starts the workers from blobs inlined in the page: the only kind of
// worker that starts from file:// (an iife, TOOLCHAIN.md). Single-file build.
import CoreWorker from './core.worker.js?worker&inline';
import RenderWorker from './render.worker.js?worker&inline';

// `core` ('threaded' | 'universal' | '') forces a core build (load-core.js);
// it travels in the worker's name, the one thing a worker has before its
// first message.
export function spawnCoreWorker(core = '') {
  return new CoreWorker({ name: core ? `crustfill-core core=${core}` : 'crustfill-core' });
}

export function spawnRenderWorker() {
  return new RenderWorker({ name: 'crustfill-render' });
}
