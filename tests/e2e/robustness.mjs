// End-to-end tests of robustness: a long generated recording loads, plays,
// shows its SSSM and segments while the page stays responsive; two tabs of the app keep
// each other's library up to date.
import { assert, test } from './harness.mjs';
import { openApp, row, trialText } from './fixtures.mjs';

const file = (name, text) => ({ name, mimeType: 'text/plain', buffer: Buffer.from(text) });
/**
 * A long GraspDB14 text: `nFrames` frames at 60 Hz on a clock that rolls over minutes and
 * hours, the hand resting, closing, holding and opening again every 10 s.
 */
function longGraspText(nFrames) {
  const lines = [];
  for (let i = 0; i < nFrames; i++) {
    const t = 9.024 + i / 60;
    const stamp = `${String(8 + Math.floor(t / 3600)).padStart(2, '0')} ${String(Math.floor(t / 60) % 60).padStart(2, '0')} ${(t % 60).toFixed(5).padStart(8, '0')}`;
    const p = (i % 600) / 600;
    const ramp = (a, b) => Math.min(1, Math.max(0, (p - a) / (b - a)));
    const bend = -0.9 * (p < 0.5 ? ramp(0.15, 0.35) : 1 - ramp(0.65, 0.85));
    const angles = Array.from({ length: 23 }, (_, k) => (k === 7 || k === 20 ? 0 : bend * (k % 4 === 3 ? 0.2 : 1)));
    lines.push(`2014 09 15 ${stamp} 1 ${angles.map((a) => a.toFixed(5)).join(' ')}`);
  }
  return `${lines.join('\n')}\n`;
}

/** 10 minutes at 60 Hz (the 30-minute figures are in `npm run bench:long`; this stays well under a minute). */
const LONG_FRAMES = 36000;

test('a 10-minute recording loads, plays, draws its SSSM and segments with the page responsive', async ({ page, url }) => {
  await openApp(page, url);
  const t0 = Date.now();
  await page.setInputFiles('input[type=file]', [file('20_ex01-rad-001-grasp-su09.txt', longGraspText(LONG_FRAMES))]);
  await page.waitForFunction((n) => window.__handseg.state().nFrames === n, LONG_FRAMES, { timeout: 60000 });
  const loadedMs = Date.now() - t0;
  // While the worker segments, the page answers at once (heavy work is off the page thread).
  let worstMs = 0;
  for (let k = 0; k < 10; k++) {
    const s = Date.now();
    await page.evaluate(() => window.__handseg.state().frame);
    worstMs = Math.max(worstMs, Date.now() - s);
    await page.waitForTimeout(100);
  }
  await page.waitForFunction(() => window.__handseg.seg().segments.length > 0 && window.__handseg.seg().imagesDrawn > 0, null, { timeout: 60000 });
  const segmentedMs = Date.now() - t0;
  assert(worstMs < 1000, `page answered within ${worstMs} ms during segmentation`);
  // The O(n²) populated count is not run on a trial this long: the panel says so.
  await page.waitForFunction(() => /not counted \(over 12,000 frames\)/.test(document.body.textContent ?? ''), null, { timeout: 10000 });
  // Playback advances.
  await page.locator('body').click({ position: { x: 5, y: 200 } }).catch(() => {});
  await page.evaluate((f) => window.__handseg.seek(f), LONG_FRAMES / 2);
  await page.keyboard.press('Space');
  await page.waitForFunction((f) => window.__handseg.state().frame > f + 10, LONG_FRAMES / 2, { timeout: 10000 });
  await page.keyboard.press('Space');
  console.log(`    ${LONG_FRAMES} frames: listed and opened in ${loadedMs} ms, segmented and drawn after ${segmentedMs} ms, page worst ${worstMs} ms`);
});

test('two tabs: a trial added in one appears in the other, a deletion disappears', async ({ page, context, url }) => {
  await openApp(page, url);
  const other = await context.newPage();
  await openApp(other, url);
  const id = '05_ex01-rad-002-grasp-su01.txt';
  await page.setInputFiles('input[type=file]', [file(id, trialText(60))]);
  await row(other, id).waitFor({ timeout: 10000 });
  await other.waitForFunction(() => /changed in another tab/.test(document.body.textContent ?? ''));
  await page.locator(`tr[data-id="${id}"] button[aria-label^="Delete"], tr[data-id="${id}"] button.delete`).first().click();
  await other.waitForFunction((id) => !document.querySelector(`tr[data-id="${id}"]`), id, { timeout: 10000 });
  await other.close();
});

test('without WebGL every page tab still opens and works without errors', async ({ page, url }) => {
  await page.addInitScript(() => {
    const original = HTMLCanvasElement.prototype.getContext;
    HTMLCanvasElement.prototype.getContext = function (type, ...rest) {
      return type === 'webgl2' || type === 'webgl' ? null : original.call(this, type, ...rest);
    };
  });
  await openApp(page, url);
  await page.setInputFiles('input[type=file]', [file('03_ex01-rad-001-grasp-su02.txt', longGraspText(1200))]);
  await page.waitForFunction(() => window.__handseg.state().nFrames === 1200);
  await page.locator('.no-webgl').waitFor();
  await page.waitForFunction(() => window.__handseg.seg().segments.length > 0, null, { timeout: 30000 });
  const tabs = await page.locator('[role=tab]').all();
  for (const tab of tabs) {
    await tab.click();
    await page.waitForTimeout(300);
    const id = await tab.getAttribute('id');
    assert(await page.evaluate((id) => document.getElementById(id)?.getAttribute('aria-selected') === 'true', id), `${id} selected`);
  }
  // Harness: any console or page error fails this test.
});
