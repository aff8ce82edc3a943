// Vite config for the crustfill page (root: web/).
//   vite build --config web/vite.config.js          -> dist/ (any static server)
//   CRUSTFILL_SINGLE_FILE=1 vite build --config ... -> dist/crustfill.html (works from file://)
// The single-file build follows TOOLCHAIN.md's verified recipe: the wasm with
// -sSINGLE_FILE=1 (core-single.mjs), the worker inlined as an iife blob, and
// vite-plugin-singlefile for the page. Two import specifiers are swapped by
// alias for it: the worker spawner and the wasm module (and the threaded core
// is left out: core-mt-none.js).
//
// Dev and preview send COOP/COEP (kIsolationHeaders): the page is then
// cross-origin isolated and the core worker runs the threaded core-mt
// (web/src/worker/load-core.js). A host serving dist/ must send the same two
// headers for threads (docs/embedding.md); without them the page works as
// before, single-threaded.
import { existsSync, mkdirSync, readFileSync, renameSync, rmSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { defineConfig } from 'vite';
import { viteSingleFile } from 'vite-plugin-singlefile';

const root = fileURLToPath(new URL('.', import.meta.url));
const distDir = fileURLToPath(new URL('../dist', import.meta.url));
const singleTmpDir = fileURLToPath(new URL('../dist/.single', import.meta.url));
const singleFile = process.env.CRUSTFILL_SINGLE_FILE === '1';

export const kIsolationHeaders = {
  'Cross-Origin-Opener-Policy': 'same-origin',
  'Cross-Origin-Embedder-Policy': 'require-corp',
};

// Dev server: the threaded core's files as they are. Vite would transform
// core-mt.worker.js (a classic worker script) into a module (its import
// analysis adds an import), which a classic worker cannot run; the build
// emits them untouched anyway (web/src/worker/core-mt.js).
function rawThreadedCore() {
  const types = { '.mjs': 'text/javascript', '.js': 'text/javascript', '.wasm': 'application/wasm' };
  return {
    name: 'crustfill-raw-threaded-core',
    apply: 'serve',
    configureServer(server) {
      server.middlewares.use((req, res, next) => {
        // Not the ?url / ?import requests: those ask Vite for the URL itself.
        const match = /^\/src\/wasm\/(core-mt(\.worker\.js|\.mjs|\.wasm))(\?no-inline)?$/.exec(req.url);
        if (!match) return next();
        res.writeHead(200, { 'Content-Type': types[/\.[a-z]+$/.exec(match[1])[0]], ...kIsolationHeaders });
        res.end(readFileSync(`${root}src/wasm/${match[1]}`));
      });
    },
  };
}

// Moves the single-file build's index.html to dist/crustfill.html.
function renameSingleFile() {
  return {
    name: 'crustfill-single-file-name',
    apply: 'build',
    closeBundle() {
      const built = `${singleTmpDir}/index.html`;
      if (!existsSync(built)) return;
      mkdirSync(distDir, { recursive: true });
      renameSync(built, `${distDir}/crustfill.html`);
      rmSync(singleTmpDir, { recursive: true, force: true });
    },
  };
}

export default defineConfig({
  root,
  base: './',
  resolve: {
    alias: singleFile
      ? [
          { find: /^\.\/worker\/spawn\.js$/, replacement: `${root}src/worker/spawn-inline.js` },
          { find: /^\.\.\/wasm\/core\.mjs$/, replacement: `${root}src/wasm/core-single.mjs` },
          { find: /^\.\/core-mt\.js$/, replacement: `${root}src/worker/core-mt-none.js` },
        ]
      : [],
  },
  worker: { format: singleFile ? 'iife' : 'es' },
  plugins: singleFile ? [viteSingleFile(), renameSingleFile()] : [rawThreadedCore()],
  build: {
    outDir: singleFile ? singleTmpDir : distDir,
    emptyOutDir: true,
    chunkSizeWarningLimit: 2000,
  },
  server: {
    fs: { allow: [fileURLToPath(new URL('..', import.meta.url))] },
    headers: kIsolationHeaders,
  },
  preview: { headers: kIsolationHeaders },
});
