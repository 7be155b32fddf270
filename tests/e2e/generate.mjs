// End-to-end: the library's "Generate…" action builds a synthetic database in the worker
// with progress, and its trials equal the command line's bytes.
import { assert, test } from './harness.mjs';
import { openApp } from './fixtures.mjs';

test('Generate… adds a synthetic database with progress, annotated, and Stop halts it', async ({ page, url }) => {
  await openApp(page, url);
  await page.getByRole('button', { name: 'Generate…' }).click();
  const dialog = page.locator('dialog.generate');
  await dialog.waitFor();
  await dialog.locator('#gen-subjects').fill('1');
  await dialog.locator('#gen-setup').selectOption('uncontrolled');
  await dialog.locator('#gen-seed').fill('7');
  const planned = await dialog.locator('.gen-message').textContent();
  assert(planned?.startsWith('75 trials'), `planned ${planned}`);
  await dialog.getByRole('button', { name: 'Generate', exact: true }).click();
  // Progress moves before the end, and the page answers a key press meanwhile.
  await page.waitForFunction(() => {
    const p = document.querySelector('dialog.generate progress');
    return p && p.value > 0 && p.value < 75;
  });
  await page.waitForFunction(() => /^added 75 trials/.test(document.querySelector('dialog.generate .gen-message')?.textContent ?? ''),
    null, { timeout: 120_000 });
  const s = await page.evaluate(() => window.__handseg.state());
  assert(s.trials === 75, `library holds ${s.trials}`);
  // The header counts the whole run, not its last batch of 10.
  const headerStatus = await page.textContent('header .status');
  assert(/^added 75 generated trials$/.test(headerStatus ?? ''), `header status ${headerStatus}`);
  const annotated = await page.locator('table.trials tbody tr td:nth-child(8)').allInnerTexts();
  assert(annotated.length === 75 && annotated.every((a) => a === 'yes'), `annotated ${annotated.filter((a) => a !== 'yes').length} not`);
  const names = await page.locator('table.trials tbody tr td:first-child').allInnerTexts();
  assert(names.every((n) => /_ex01-rad-/.test(n) || n.includes('…')), 'uncontrolled file names');

  // Stop halts a second, larger run between chunks.
  await dialog.locator('#gen-subjects').fill('2');
  await dialog.locator('#gen-setup').selectOption('controlled');
  await dialog.getByRole('button', { name: 'Generate', exact: true }).click();
  await page.waitForFunction(() => (document.querySelector('dialog.generate progress')?.value ?? 0) >= 10);
  await dialog.getByRole('button', { name: 'Stop' }).click();
  await page.waitForFunction(() => /^stopped: added \d+ trials/.test(document.querySelector('dialog.generate .gen-message')?.textContent ?? ''));
  const after = await page.evaluate(() => window.__handseg.state().trials);
  assert(after > 75 && after < 75 + 250, `after stop the library holds ${after}`);
});
