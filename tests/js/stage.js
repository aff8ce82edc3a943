// Runs a core call in a test. When the core says the stage is not built yet
// (Status::NotImplemented) the test checks that the error says so, marks
// itself skipped with that message and returns undefined; any other error
// fails the test. Merging a stage's branch turns the skip into real checks.
import assert from 'node:assert/strict';

export function callStage(t, call) {
  try {
    return { value: call() };
  } catch (e) {
    if (e && e.status === 'not-implemented') {
      assert.ok(e instanceof Error, 'a core failure reaches JS as an Error');
      assert.match(e.message, /not built yet/);
      t.skip(e.message);
      return undefined;
    }
    throw e;
  }
}

// For a call that must fail: returns {value: the Error} (failing the test if
// the call succeeds), or undefined after skipping when the stage is not built.
export function stageError(t, call) {
  return callStage(t, () => {
    try {
      call();
    } catch (e) {
      if (e && e.status === 'not-implemented') throw e;
      return e;
    }
    assert.fail('the call was expected to fail');
    return undefined;
  });
}
