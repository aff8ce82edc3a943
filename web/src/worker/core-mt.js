// The threaded core (core-mt.mjs, built with -pthread in build/wasm-mt): its
// three files are emitted as plain assets, never bundled, because the
// pthreads' workers (core-mt.worker.js, classic workers) import the module
// again by URL and must get exactly it, not the core worker's chunk. The
// URLs go in through locateFile / mainScriptUrlOrBlob, since Vite renames
// the files. `no-inline`: a data: URL worker could not load them under COEP.
// The single-file build aliases this module to core-mt-none.js.
import mjsUrl from '../wasm/core-mt.mjs?url&no-inline';
import wasmUrl from '../wasm/core-mt.wasm?url&no-inline';
import workerUrl from '../wasm/core-mt.worker.js?url&no-inline';

/** Instantiates core-mt with its pthread pool (resolves once the pool has loaded). */
export async function createThreadedCore() {
  const abs = (url) => new URL(url, self.location.href).href;
  const { default: createCore } = await import(/* @vite-ignore */ abs(mjsUrl));
  return createCore({
    locateFile: (file) => {
      if (file.endsWith('.wasm')) return abs(wasmUrl);
      if (file.endsWith('.worker.js')) return abs(workerUrl);
      return file;
    },
    mainScriptUrlOrBlob: abs(mjsUrl),
  });
}
