// End-to-end tests of the built app (`dist/`) in headless Debian chromium.
import { assert, runAll, test } from './harness.mjs';

test('the app boots and its worker loads the WASM core', async ({ page, url }) => {
  await page.goto(url);
  await page.waitForFunction(() => document.getElementById('boot')?.textContent?.startsWith('handseg '));
  const text = await page.textContent('#boot');
  assert(/handseg \d+\.\d+\.\d+/.test(text ?? ''), `boot text ${text}`);
});

await runAll();
