// Starts the workers as module workers (normal build). The single-file
// build aliases this module to spawn-inline.js.
import CoreWorker from './core.worker.js?worker';
import RenderWorker from './render.worker.js?worker';

export function spawnCoreWorker() {
  return new CoreWorker({ name: 'crustfill-core' });
}

export function spawnRenderWorker() {
  return new RenderWorker({ name: 'crustfill-render' });
}
