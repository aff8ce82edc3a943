// Makes docs/screenshot.png: the app on the default demo, after the
// reconstruction and filling, in headless Chromium at 1440x900.
//   bash scripts/build.sh web && node web/tools/screenshot.mjs
import { launchBrowser, startPreview, waitForState } from '../../tests/e2e/harness.js';

const out = new URL('../../docs/screenshot.png', import.meta.url).pathname;
const { server, url } = await startPreview();
const browser = await launchBrowser();
try {
  const page = await browser.newPage({ viewport: { width: 1440, height: 900 } });
  await page.goto(url);
  const state = await waitForState(page, ['done', 'error'], 120000);
  if (state !== 'done') throw new Error(`the demo ended in '${state}'`);
  await page.waitForTimeout(500);
  await page.screenshot({ path: out });
  console.log(`wrote ${out}`);
} finally {
  await browser.close();
  await server.close();
}
