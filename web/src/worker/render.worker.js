// The render worker: owns the page's canvas (an OffscreenCanvas handed over
// by viewer.js) and draws it with render-core.js, so a slow frame (software
// WebGL) never blocks the page's main thread. The first message is
// {type: 'init', canvas}; every later one goes to RenderCore.handle.
import { RenderCore, softwareWebGL } from '../render-core.js';

let core = null;

self.onmessage = (event) => {
  const msg = event.data;
  if (msg.type === 'init') {
    const software = softwareWebGL(() => new OffscreenCanvas(1, 1));
    core = new RenderCore(msg.canvas, {
      post: (m, transfer) => self.postMessage(m, transfer || []),
      software,
    });
    self.postMessage({ type: 'ready', software });
    return;
  }
  if (core) core.handle(msg);
};
