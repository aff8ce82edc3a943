// Promise API over the core worker: request ids, transfer lists, progress
// callbacks, a running guard for the long requests, and cancel (terminate
// the worker and start a fresh one: the only way to stop a wasm call).
import { Reply, Request } from './protocol.js';

const kLongRequests = new Set([Request.Run, Request.Compare, Request.Read]);

export class CoreError extends Error {
  constructor(message, status, partial) {
    super(message);
    this.name = 'CoreError';
    this.status = status;
    this.partial = partial;
  }
}

export class CoreClient {
  /**
   * @param {() => Worker} spawn starts a worker speaking protocol.js
   *   (injected so tests can pass an in-process fake)
   * @param {{restore?: () => Array<[string, object]>}} [options] restore lists
   *   the requests that rebuild the worker's state (its input) after cancel;
   *   they are posted right after init, before any later request.
   */
  constructor(spawn, { restore } = {}) {
    this.spawn_ = spawn;
    this.restore_ = restore;
    this.nextId_ = 1;
    this.pending_ = new Map(); // id -> {resolve, reject, onProgress, long}
    this.running = false; // a long request is in flight
    this.start_();
  }

  start_() {
    this.worker_ = this.spawn_();
    this.worker_.onmessage = (event) => this.receive_(event.data);
    this.worker_.onerror = (event) => {
      const message = `the core worker failed: ${event.message || 'unknown error'}`;
      this.failAll_(new CoreError(message, 'internal-error'));
    };
    this.ready = this.request(Request.Init);
    // Awaiting ready still sees a failure; nobody awaiting it is no error.
    this.ready.catch(() => {});
  }

  restart_() {
    this.start_();
    // Posted now, so the worker handles them before anything sent later.
    // They do not count as a run: a request made meanwhile queues behind them.
    for (const [type, payload] of this.restore_ ? this.restore_() : []) {
      this.request(type, payload, { restore: true }).catch(() => {});
    }
  }

  receive_(msg) {
    const p = this.pending_.get(msg.id);
    if (!p) return; // a reply to a request cancelled since
    if (msg.type === Reply.Progress) {
      if (p.onProgress) p.onProgress(msg.stage, msg.fraction);
      return;
    }
    this.pending_.delete(msg.id);
    if (p.long) this.running = false;
    if (msg.type === Reply.Error) {
      p.reject(new CoreError(msg.message, msg.status, msg.partial));
    } else {
      p.resolve(msg);
    }
  }

  failAll_(error) {
    for (const p of this.pending_.values()) p.reject(error);
    this.pending_.clear();
    this.running = false;
  }

  /**
   * Sends `{type, id, ...payload}`; resolves with the result reply, rejects
   * with a CoreError carrying the core's message and status.
   * @param {object} [opts] {transfer: Transferable[], onProgress(stage, fraction),
   *   restore: true for the requests that rebuild a fresh worker's state (never busy)}
   */
  request(type, payload = {}, { transfer = [], onProgress, restore = false } = {}) {
    const long = kLongRequests.has(type) && !restore;
    if (long && this.running) {
      return Promise.reject(new CoreError('crustfill: a run is already in progress', 'busy'));
    }
    const id = this.nextId_++;
    if (long) this.running = true;
    return new Promise((resolve, reject) => {
      this.pending_.set(id, { resolve, reject, onProgress, long });
      this.worker_.postMessage({ ...payload, type, id }, transfer);
    });
  }

  /** Stops whatever runs: the worker is terminated and a fresh one started. */
  cancel() {
    this.worker_.terminate();
    this.failAll_(new CoreError('cancelled', 'cancelled'));
    this.restart_();
    return this.ready;
  }

  dispose() {
    this.worker_.terminate();
    this.failAll_(new CoreError('the core client was disposed', 'cancelled'));
  }
}
