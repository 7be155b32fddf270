// End-to-end tests of the built app (`dist/`) in headless Debian chromium.
import { assert, runAll, test } from './harness.mjs';
import './workbench.mjs';
import './hand.mjs';
import './layout.mjs';
import './generate.mjs';
import './sssm.mjs';
import './evaluate.mjs';
import './cluster.mjs';
import './security.mjs';
import './robustness.mjs';
import './accessibility.mjs';
import './annotate.mjs';
import './reference.mjs';
import './live.mjs';
import './faults.mjs';
import './recordings.mjs';

test('the app boots and its worker loads the WASM core', async ({ page, url }) => {
  await page.goto(url);
  await page.waitForSelector('body[data-ready="true"]');
  const text = await page.textContent('header .status');
  assert(/core \d+\.\d+\.\d+|added|reading/.test(text ?? ''), `status text ${text}`);
});

await runAll();
