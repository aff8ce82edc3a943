import { test } from 'node:test';
import assert from 'node:assert/strict';
import { loadCore } from './load-core.js';

test('the wasm module loads in Node and answers', async () => {
  const core = await loadCore();
  assert.match(core.version(), /^\d+\.\d+\.\d+$/);
});
