// Accessibility: axe-core on every page tab (no serious or critical findings) and a
// keyboard-only workflow: add a trial through the button's file chooser, play, wait for
// the segmentation, switch pages by the tab bar, export the library.
import { readFileSync } from 'node:fs';
import { assert, axeFindings, test } from './harness.mjs';
import { annotText, graspTrialText, openApp } from './fixtures.mjs';

const file = (name, text) => ({ name, mimeType: 'text/plain', buffer: Buffer.from(text) });

/** Presses Tab until the focused element matches `pred` (at most `max` presses). */
async function tabTo(page, pred, what, max = 60) {
  for (let k = 0; k < max; k++) {
    await page.keyboard.press('Tab');
    if (await page.evaluate(pred)) return;
  }
  throw new Error(`could not reach ${what} with Tab`);
}

test('axe-core: no serious or critical finding on any page tab', async ({ page, url }) => {
  await openApp(page, url);
  const n = 600;
  await page.setInputFiles('input[type=file]', [file('03_ex01-rad-001-grasp-su02.txt', graspTrialText(n)),
    file('03_ex01-rad-001-grasp-su02_annot.txt', annotText(n))]);
  await page.waitForFunction((n) => window.__handseg.state().nFrames === n, n);
  await page.waitForFunction(() => window.__handseg.seg().segments.length > 0, null, { timeout: 30000 });
  const tabs = await page.locator('[role=tab]').all();
  assert(tabs.length >= 1, 'a tab bar');
  const problems = [];
  for (const tab of tabs) {
    const name = (await tab.textContent())?.trim() ?? '?';
    await tab.click();
    await page.waitForTimeout(400);
    for (const f of await axeFindings(page)) problems.push(`${name}: ${f}`);
  }
  assert(problems.length === 0, `axe:\n      ${problems.join('\n      ')}`);
});

test('keyboard only: add, play, segment, switch pages, export', async ({ page, url }) => {
  await openApp(page, url);
  // Add trials… opens the file chooser from the keyboard.
  const onAdd = () => document.activeElement?.textContent?.trim() === 'Add trials…';
  let chooser = null;
  for (let attempt = 0; attempt < 3 && !chooser; attempt++) {
    if (!(await page.evaluate(onAdd))) await tabTo(page, onAdd, 'Add trials…');
    // Under load the first key press can land before the page takes input: try again.
    [chooser] = await Promise.all([page.waitForEvent('filechooser', { timeout: 8000 }).catch(() => null), page.keyboard.press('Enter')]);
  }
  assert(chooser, 'Enter on Add trials… opened the file chooser');
  const n = 600;
  await chooser.setFiles([file('03_ex01-rad-001-grasp-su02.txt', graspTrialText(n)), file('03_ex01-rad-001-grasp-su02_annot.txt', annotText(n))]);
  await page.waitForFunction((n) => window.__handseg.state().nFrames === n, n);
  await page.waitForFunction(() => window.__handseg.seg().segments.length > 0, null, { timeout: 30000 });
  // Play and pause with Space (focus off the buttons, on the page).
  await page.evaluate(() => (document.activeElement instanceof HTMLElement ? document.activeElement.blur() : undefined));
  await page.keyboard.press('Space');
  await page.waitForFunction(() => window.__handseg.state().frame > 5, null, { timeout: 10000 });
  await page.keyboard.press('Space');
  assert(!(await page.evaluate(() => window.__handseg.state().playing)), 'paused');
  // Every page tab is reachable and selectable by keyboard.
  const tabCount = await page.locator('[role=tab]').count();
  if (tabCount > 1) {
    await page.focus('[role=tab][aria-selected=true]');
    await page.keyboard.press('ArrowRight');
    await page.keyboard.press('Enter');
    await page.waitForFunction(() => document.querySelector('[role=tab][aria-selected=true]')?.id !== 'tab-workbench', null, { timeout: 5000 });
    await page.focus('[role=tab][aria-selected=true]');
    await page.keyboard.press('Home');
    await page.keyboard.press('Enter');
    await page.waitForFunction(() => document.querySelector('[role=tab][aria-selected=true]')?.id === 'tab-workbench', null, { timeout: 5000 });
  }
  // Export the library by keyboard.
  await tabTo(page, () => document.activeElement?.textContent?.trim() === 'Export library', 'Export library');
  const [download] = await Promise.all([page.waitForEvent('download', { timeout: 20000 }), page.keyboard.press('Enter')]);
  const text = readFileSync(await download.path(), 'utf8');
  const doc = JSON.parse(text);
  assert(doc.format === 'handseg-library/1' && doc.stores.trials.records.length === 1, `exported ${text.slice(0, 120)}`);
});
