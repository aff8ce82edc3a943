// The one worker that runs the core: instantiates the wasm module once and
// answers requests through protocol.js, one at a time and in the order they
// came (each is a synchronous wasm call; progress events go out while it
// runs). A read may carry the file itself (`blob`, a File or Blob): its bytes
// are read here, so a big file never passes through the page's main thread.
import createCore from '../wasm/core.mjs';
import { createState, handleMessage, Reply } from './protocol.js';

const state = createState();
const corePromise = createCore();
let queue = Promise.resolve();

async function handle(msg) {
  let core;
  try {
    core = await corePromise;
  } catch (e) {
    self.postMessage({
      type: Reply.Error,
      id: msg && msg.id,
      message: `the WebAssembly core could not start: ${e && e.message ? e.message : e}`,
      status: 'internal-error',
    });
    return;
  }
  let request = msg;
  if (msg && typeof msg === 'object' && msg.blob instanceof Blob) {
    const { blob, ...rest } = msg;
    try {
      request = { ...rest, bytes: await blob.arrayBuffer() };
    } catch (e) {
      self.postMessage({
        type: Reply.Error, id: msg.id, request: msg.type,
        message: `${msg.name || 'file'}: could not be read: ${e && e.message ? e.message : e}`,
        status: 'io-error',
      });
      return;
    }
  }
  const { message, transfer } = handleMessage(core, state, request, (m) => self.postMessage(m));
  self.postMessage(message, transfer);
}

self.onmessage = (event) => {
  queue = queue.then(() => handle(event.data));
};
