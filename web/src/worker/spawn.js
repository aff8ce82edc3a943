// Starts the workers as module workers (normal build). The single-file
// build aliases this module to spawn-inline.js.
import CoreWorker from './core.worker.js?worker';
import RenderWorker from './render.worker.js?worker';
import { coreWorkerName } from './protocol.js';

// `core` ('threaded' | 'universal' | '') forces a core build (coreWorkerName).
export function spawnCoreWorker(core = '') {
  return new CoreWorker({ name: coreWorkerName(core) });
}

export function spawnRenderWorker() {
  return new RenderWorker({ name: 'crustfill-render' });
}
