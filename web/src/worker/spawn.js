// Starts the workers as module workers (normal build). The single-file
// build aliases this module to spawn-inline.js.
import CoreWorker from './core.worker.js?worker';
import RenderWorker from './render.worker.js?worker';

// `core` ('threaded' | 'universal' | '') forces a core build (load-core.js);
// it travels in the worker's name, the one thing a worker has before its
// first message.
export function spawnCoreWorker(core = '') {
  return new CoreWorker({ name: core ? `crustfill-core core=${core}` : 'crustfill-core' });
}

export function spawnRenderWorker() {
  return new RenderWorker({ name: 'crustfill-render' });
}
