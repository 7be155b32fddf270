// End-to-end tests of the SSSM view, the parameter panel and segmentation in the worker.
import { existsSync, readFileSync } from 'node:fs';
import { assert, test } from './harness.mjs';
import { annotText, graspTrialText, NO_REAL, openApp, REAL_ANNOT, REAL_TRIAL, state, variedTrialText } from './fixtures.mjs';

const file = (name, text) => ({ name, mimeType: 'text/plain', buffer: Buffer.from(text) });
const seg = (page) => page.evaluate(() => window.__handseg.seg());

/** Opens the real annotated trial, or a generated annotated one where ../shared is absent. */
async function openAnnotated(page, url) {
  await openApp(page, url);
  if (!NO_REAL) {
    await page.setInputFiles('input[type=file]', [REAL_TRIAL, REAL_ANNOT]);
    return { id: '01_11_ex03-rad-004-grasp-su04.txt', n: 282, real: true };
  }
  const id = '03_ex01-rad-001-grasp-su02.txt';
  await page.setInputFiles('input[type=file]', [file(id, graspTrialText(240)), file('03_ex01-rad-001-grasp-su02_annot.txt', annotText(240))]);
  return { id, n: 240, real: false };
}

/** Waits until the open trial is segmented and its matrix image drawn. */
async function segmented(page, n) {
  await page.waitForFunction((frames) => {
    const s = window.__handseg.seg();
    return window.__handseg.state().nFrames === frames && s.status === 'done' && s.imagesDrawn > 0;
  }, n, { timeout: 30000 });
}

/** Css position of the centre of cell (i, j) on the page. */
async function cellPoint(page, i, j) {
  const box = await page.locator('canvas.sssm-canvas').boundingBox();
  const v = await page.evaluate(() => window.__handseg.sssmView());
  return { x: box.x + (j + 0.5 - v.left) * v.scale, y: box.y + (i + 0.5 - v.top) * v.scale };
}

test('the SSSM of the annotated trial: paper colours, hover readout, click seeks, segments track', async ({ page, url }) => {
  const t = await openAnnotated(page, url);
  await segmented(page, t.n);
  const s = await seg(page);
  assert(s.method === 'handseg' && s.segments.length >= 2, `segments ${JSON.stringify(s.segments)}`);
  // 14.8 % as `handseg segment --search kd-tree` prints for the handseg preset (±8 stacking,
  // R adapted to this calm trial: its floor, 0.9 × 4.25 mm).
  if (t.real) assert(s.cuts.length === 4 && Math.abs(s.populatedFraction - 0.1480) < 0.001, `real trial: ${s.cuts} cuts, populated ${s.populatedFraction}`);
  // Non-uniform pixels: empty cells blue and populated cells grey both present.
  await page.waitForTimeout(150);
  const px = await page.evaluate(() => window.__handseg.sssmPixels());
  assert(px.blue > 0.2 * px.total && px.grey > 0.03 * px.total, `pixels ${JSON.stringify(px)}`);
  // Hover reads (i, j, distance, in radius), 1-based like the rest of the UI.
  const p = await cellPoint(page, 20, 150);
  await page.mouse.move(p.x, p.y);
  await page.waitForFunction(() => /^row i 21 · column j 151 · d = [\d.]+ mm · (within|outside) r = [\d.]+ mm$/.test(document.querySelector('.sssm-readout')?.textContent ?? ''));
  // The segmentation's own r: R adapted to the real trial is its floor, 0.9 × 4.25 mm, r = R·√75.
  if (t.real) assert(/r = 33\.1 mm$/.test(await page.locator('.sssm-readout').innerText()), 'readout r of the adapted R');
  if (t.real) assert((await page.locator('.seg-result .radius').innerText()) === 'R = 3.83 mm, r = 33.1 mm', 'the result names the R it used');
  const diag = await cellPoint(page, 100, 101);
  await page.mouse.move(diag.x, diag.y);
  await page.waitForFunction(() => /^row i 101 · column j 102 · d = [\d.]+ mm · within r/.test(document.querySelector('.sssm-readout')?.textContent ?? ''));
  // A click seeks the playhead to row i and shows frame j as the ghost hand.
  const c = await cellPoint(page, 120, 30);
  await page.mouse.click(c.x, c.y);
  await page.waitForFunction(() => window.__handseg.state().frame === 120 && window.__handseg.state().ghost === 30);
  await page.waitForFunction(() => document.querySelector('[role=slider]')?.getAttribute('aria-valuetext')?.startsWith('frame 121,'));
  // The segments track sits under the reference, labelled with the method.
  assert((await page.locator('.lane-label.seg').innerText()) === 'handseg', 'segments lane label');
  // The measures of paper §6.2 for the current result.
  const measures = await page.locator('table.measures').innerText();
  assert(/overlap union\s+0\.\d{3} ± 0\.\d{3}/.test(measures) && /number of cuts\s+\d/.test(measures), `measures ${measures}`);
  // As `handseg evaluate` prints for the real annotated trial (handseg preset: ±8 stacking,
  // border candidates and refinement, docs/method.md §8).
  if (t.real) assert(/overlap union\s+0\.902 ± 0\.088/.test(measures), `real-trial measures ${measures}`);
  await page.keyboard.press('Escape');
  assert((await state(page)).ghost === null, 'Escape clears the ghost');
  await page.screenshot({ path: 'tests/e2e/artifacts/sssm-real-trial.png' });
});

test('zoom (wheel, keys, buttons) and pan (drag) re-render the window; reset zoom', async ({ page, url }) => {
  const t = await openAnnotated(page, url);
  await segmented(page, t.n);
  const view = () => page.evaluate(() => window.__handseg.sssmView());
  const fit = await view();
  const drawn = (await seg(page)).imagesDrawn;
  const mid = await cellPoint(page, t.n / 2, t.n / 2);
  await page.mouse.move(mid.x, mid.y);
  for (let k = 0; k < 4; k++) await page.mouse.wheel(0, -240);
  await page.waitForFunction((s) => window.__handseg.sssmView().scale > 2 * s, fit.scale);
  assert(!(await page.locator('button.reset-zoom').isDisabled()), 'Reset zoom enabled when zoomed');
  await page.waitForFunction((d) => window.__handseg.seg().imagesDrawn > d, drawn); // debounced re-render
  const z = await view();
  await page.mouse.down();
  await page.mouse.move(mid.x + 60, mid.y + 30, { steps: 4 });
  await page.mouse.up();
  const panned = await view();
  assert(panned.left < z.left && panned.top < z.top, `drag pans ${JSON.stringify([z, panned])}`);
  assert((await state(page)).ghost === null, 'a drag is not a click');
  await page.focus('canvas.sssm-canvas');
  await page.keyboard.press('+');
  assert((await view()).scale > panned.scale, '+ zooms in');
  const before = (await state(page)).frame;
  await page.keyboard.press('ArrowRight'); // pans the matrix while it has focus, not the playhead
  assert((await state(page)).frame === before, 'arrows pan the focused matrix');
  await page.click('button.reset-zoom');
  const back = await view();
  assert(Math.abs(back.scale - fit.scale) < 1e-9 && (await page.locator('button.reset-zoom').isDisabled()), 'reset zoom');
  await page.click('button[aria-label="Zoom in (+)"]');
  assert((await view()).scale > fit.scale, 'zoom button');
  // The colour-blind-safe palette re-renders with its own colours.
  const n0 = (await seg(page)).imagesDrawn;
  await page.selectOption('select[aria-label="Colour palette"]', 'safe');
  await page.waitForFunction((d) => window.__handseg.seg().imagesDrawn > d, n0);
  await page.screenshot({ path: 'tests/e2e/artifacts/sssm-zoomed-safe.png' });
});

test('changing R recomputes in the worker with progress; bad offsets are explained; results are cached', async ({ page, url }) => {
  const t = await openAnnotated(page, url);
  await segmented(page, t.n);
  const first = await seg(page);
  await page.fill('input[name=radius]', '5.5');
  await page.press('input[name=radius]', 'Enter');
  await page.waitForFunction((k) => window.__handseg.seg().status === 'done' && window.__handseg.seg().key !== k, first.key);
  const wide = await seg(page);
  assert(wide.params.radiusConstMm === 5.5, 'R applied');
  assert(wide.progressEvents > 0, 'progress was reported');
  assert(wide.populatedFraction > first.populatedFraction, `populated ${first.populatedFraction} → ${wide.populatedFraction}`);
  assert(/populated \d+\.\d %/.test(await page.locator('.seg-result').innerText()), 'populated fraction shown');
  assert(/r = R·√N = 42\.9–83\.4 mm by the trial \(N = 75\)/.test(await page.locator('.seg-panel .note').innerText()), 'r = R·√N range shown');
  // A bad offset list says what is wrong and does not recompute.
  await page.fill('input[name=offsets]', '-6,-1,,1');
  await page.locator('.field-errors li').waitFor();
  assert((await page.locator('.field-errors').innerText()) === 'Offsets: an offset is missing between two commas', 'offsets message');
  assert((await page.getAttribute('input[name=offsets]', 'aria-invalid')) === 'true', 'field marked');
  await page.waitForTimeout(700);
  assert((await seg(page)).key === wide.key, 'no recompute on invalid input');
  await page.fill('input[name=offsets]', '-8,-1,0,1,8');
  await page.locator('.field-errors').waitFor({ state: 'hidden' });
  // Back to R = 4.25: cached, no new computation.
  const computed = (await seg(page)).computed;
  await page.fill('input[name=radius]', '4.25');
  await page.press('input[name=radius]', 'Enter');
  await page.waitForFunction((k) => window.__handseg.seg().key === k, first.key);
  assert((await seg(page)).computed === computed, 'the earlier result came from the cache');
  // Method paper-nr turns reprojection off.
  await page.selectOption('select[name=method]', 'paper-nr');
  await page.waitForFunction(() => window.__handseg.seg().method === 'paper-nr' && window.__handseg.seg().status === 'done');
  assert(!(await page.isChecked('input[name=reprojection]')), 'paper-nr: reprojection off');
  assert(!(await page.isChecked('input[name=adapt-radius]')), 'paper-nr: R as given');
  assert(/r = R·√N = 36\.8 mm \(N = 75\)/.test(await page.locator('.seg-panel .note').innerText()), 'paper-nr: one r shown');
  assert((await page.locator('.lane-label.seg').innerText()) === 'paper-nr', 'lane labelled with the method');
});

test('Cancel during a long job: the page stays responsive and the worker is replaced', async ({ page, url }) => {
  await openApp(page, url);
  const id = '05_ex01-rad-009-grasp-su03.txt';
  // 15 000 frames: the band segments it in a moment (the populated fraction is not counted
  // at this length); full brute-force lists take half a minute or more.
  await page.setInputFiles('input[type=file]', [file(id, variedTrialText(15000))]);
  await segmented(page, 15000);
  const band = await seg(page);
  assert(band.populatedFraction === null, 'not counted beyond the limit');
  await page.selectOption('select[name=search]', 'brute-force');
  await page.waitForFunction(() => window.__handseg.seg().status === 'running' && window.__handseg.seg().progressEvents >= 2);
  await page.locator('.seg-status progress').waitFor();
  // The main thread is free: keys move the playhead while the job runs.
  await page.locator('body').click({ position: { x: 5, y: 300 } }).catch(() => {});
  const f0 = (await state(page)).frame;
  await page.keyboard.press('ArrowRight');
  await page.keyboard.press('Shift+ArrowRight');
  const mid = await seg(page);
  assert((await state(page)).frame === f0 + 11 && mid.status === 'running', `keys during the job: ${JSON.stringify(mid.status)}`);
  await page.click('.seg-status button.cancel');
  await page.waitForFunction(() => window.__handseg.seg().cancels === 1);
  const after = await seg(page);
  assert(after.params.search === 'band', 'parameters back to the last finished result');
  // The replaced worker holds the trial again and serves the band result.
  await page.waitForFunction((k) => window.__handseg.seg().status === 'done' && window.__handseg.seg().key === k, band.key, { timeout: 30000 });
  assert(!(await seg(page)).key.includes('brute-force'), 'the cancelled job never finished');
  await page.keyboard.press('Home');
  assert((await state(page)).frame === 0, 'keys still work');
  assert((await state(page)).workerRestarts === 0, 'a cancel is not a crash');
  assert(await page.locator('.notice.warn').count() === 0, 'no crash notice');
});
