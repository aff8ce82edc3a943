// The one worker that runs the core: instantiates the wasm module once and
// answers requests through protocol.js. Requests are handled one at a time
// (each is a synchronous wasm call); progress events go out while it runs.
import createCore from '../wasm/core.mjs';
import { createState, handleMessage, Reply } from './protocol.js';

const state = createState();
const corePromise = createCore();

self.onmessage = async (event) => {
  let core;
  try {
    core = await corePromise;
  } catch (e) {
    self.postMessage({
      type: Reply.Error,
      id: event.data && event.data.id,
      message: `the WebAssembly core could not start: ${e && e.message ? e.message : e}`,
      status: 'internal-error',
    });
    return;
  }
  const { message, transfer } = handleMessage(core, state, event.data, (m) => self.postMessage(m));
  self.postMessage(message, transfer);
};
