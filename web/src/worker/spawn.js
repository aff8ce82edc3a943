// Starts the core worker as a module worker (normal build). The single-file
// build aliases this module to spawn-inline.js.
import CoreWorker from './core.worker.js?worker';

export function spawnCoreWorker() {
  return new CoreWorker({ name: 'crustfill-core' });
}
