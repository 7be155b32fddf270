// End-to-end tests of recordings other than GraspDB14 text: a MATLAB file dropped on the page
// (NinaPro session → one trial with its labels), the mapping dialog for a CSV log with its own
// header (remembered per header), a CSV the core reads by itself, and a 17-minute NinaPro
// session that opens, plays and segments without freezing the page.
import { existsSync, readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { assert, test } from './harness.mjs';
import { openApp, row, state } from './fixtures.mjs';

const FIX = resolve('tests', 'fixtures', 'recordings');
const S1 = resolve('..', 'shared', 'data', 'ninapro-db1', 'raw', 'S1_A1_E1.mat');
const NO_S1 = existsSync(S1) ? null : `${S1} is absent`;
const WEST = resolve('..', 'shared', 'data', 'west-r2g', 'raw');
const NO_WEST = existsSync(resolve(WEST, 't_R2G_SUBJECTbyOBJECT_raw.mat')) ? null : `${WEST} is absent`;

/** Drops the files `paths` on the page as a real drag and drop does (DataTransfer with File objects). */
async function drop(page, paths) {
  const files = paths.map((p) => ({ name: p.split('/').pop(), b64: readFileSync(p).toString('base64') }));
  await page.evaluate((files) => {
    const dt = new DataTransfer();
    for (const f of files) {
      const bin = atob(f.b64);
      const bytes = new Uint8Array(bin.length);
      for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
      dt.items.add(new File([bytes], f.name));
    }
    window.dispatchEvent(new DragEvent('dragenter', { dataTransfer: dt }));
    window.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, cancelable: true }));
  }, files);
}

test('a NinaPro MAT file dropped on the page opens as one trial with its labels', async ({ page, url }) => {
  await openApp(page, url);
  await drop(page, [resolve(FIX, 'ninapro-small.mat')]);
  const dialog = page.locator('dialog.recording');
  await dialog.waitFor({ state: 'visible' });
  assert(/NinaPro session/.test(await dialog.innerText()), 'the dialog says what the file is');
  // The calibration is shown and editable: the default gain of I-MCPJ.
  assert(await page.inputValue('input[aria-label="gain of I-MCPJ"]') === '-0.0155', 'gain shown');
  await dialog.locator('button.primary').click();
  const r = row(page, 'ninapro-small.mat');
  await r.waitFor();
  const cells = await r.locator('td').allInnerTexts();
  assert(cells[1] === 'NinaPro 100 Hz', `source cell ${cells[1]}`);
  assert(cells[5] === '900', `frames ${cells[5]}`);
  assert(cells[7] === 'yes', `annotated ${cells[7]}`);
  await page.waitForFunction(() => window.__handseg.state().selectedId === 'ninapro-small.mat' && window.__handseg.state().nFrames === 900);
  await page.waitForFunction(() => window.__handseg.annotations().sets.length > 0);
  const a = await page.evaluate(() => window.__handseg.annotations().sets[0].intervals.map((i) => i.label));
  assert(a?.[1] === 'move-index-flexion-r01', `labels ${JSON.stringify(a)}`);
  // Split into repetitions: three trials.
  await drop(page, [resolve(FIX, 'ninapro-small.mat')]);
  await dialog.waitFor({ state: 'visible' });
  await page.check('#rec-split');
  await dialog.locator('button.primary').click();
  await row(page, 'ninapro-small_m03_r01.mat').waitFor();
  assert((await state(page)).trials === 4, `trials ${(await state(page)).trials}`);
});

test('a CSV log with its own header goes through the mapping dialog, remembered per header', async ({ page, url }) => {
  await openApp(page, url);
  await page.setInputFiles('input[aria-label="GraspDB14 files to add"]', resolve(FIX, 'glove-log.csv'));
  const dialog = page.locator('dialog.recording');
  await dialog.waitFor({ state: 'visible' });
  // Nothing is guessed for this header: importing without a sensor is refused.
  await dialog.locator('button.primary').click();
  assert(/at least one column/.test(await dialog.locator('.rec-message').innerText()), 'empty mapping refused');
  for (const [col, sensor] of [['index_mcp', '4'], ['index_pip', '5'], ['middle_mcp', '8'], ['middle_pip', '9'], ['thumb_mcp', '1']]) {
    await page.selectOption(`select[aria-label="sensor of column ${col}"]`, sensor);
    await page.check(`input[aria-label="flip the sign of column ${col}"]`);
  }
  await page.selectOption('#rec-units', 'degrees');
  await dialog.locator('button.primary').click();
  const r = row(page, 'glove-log.csv');
  await r.waitFor();
  const cells = await r.locator('td').allInnerTexts();
  assert(/^CSV (59|60|61|62|63) Hz$/.test(cells[1]), `source cell ${cells[1]}`);
  await page.waitForFunction(() => window.__handseg.state().selectedId === 'glove-log.csv' && window.__handseg.state().nFrames === 307);
  // The same header again: the dialog comes back filled in with the mapping it was given.
  await page.setInputFiles('input[aria-label="GraspDB14 files to add"]', resolve(FIX, 'glove-log.csv'));
  await dialog.waitFor({ state: 'visible' });
  assert(await page.inputValue('select[aria-label="sensor of column middle_pip"]') === '9', 'mapping remembered');
  assert(await page.isChecked('input[aria-label="flip the sign of column middle_pip"]'), 'sign remembered');
  assert(await page.inputValue('#rec-units') === 'degrees', 'unit remembered');
  await dialog.locator('button', { hasText: 'Cancel' }).click();
  // A CSV in GraspDB14's names needs no question.
  await page.setInputFiles('input[aria-label="GraspDB14 files to add"]', resolve(FIX, 'demo-trial.csv'));
  await row(page, 'demo-trial.csv').waitFor();
  assert(!(await dialog.isVisible()), 'no dialog for GraspDB14 names');
});

test('the MAT picker opens one cell or every cell, each at its own rate', async ({ page, url }) => {
  await openApp(page, url);
  await drop(page, [resolve(FIX, 'cells.mat')]);
  const dialog = page.locator('dialog.recording');
  await dialog.waitFor({ state: 'visible' });
  assert(await page.inputValue('#rec-variable') === 'X_takes', 'the recording variable is preselected');
  await page.selectOption('#rec-cell', '2');
  await dialog.locator('button.primary').click();
  const r = row(page, 'cells.mat{1,2}');
  await r.waitFor();
  const cells = await r.locator('td').allInnerTexts();
  assert(/^MAT 1(69|70|71) Hz$/.test(cells[1]) && cells[5] === '500', `row ${cells.join(' | ')}`);
  assert((await state(page)).trials === 1, 'one cell');
  await drop(page, [resolve(FIX, 'cells.mat')]);
  await dialog.waitFor({ state: 'visible' });
  await dialog.locator('button.primary').click();
  await page.waitForFunction(() => window.__handseg.state().trials === 4);
});

test('the West export and its times file, dropped together, open as 35 trials', async ({ page, url }) => {
  await openApp(page, url);
  await drop(page, [resolve(WEST, 'X_R2G_SUBJECTbyOBJECT_raw.mat'), resolve(WEST, 't_R2G_SUBJECTbyOBJECT_raw.mat')]);
  const dialog = page.locator('dialog.recording');
  await dialog.waitFor({ state: 'visible', timeout: 30000 });
  await dialog.locator('button.primary').click();
  await page.waitForFunction(() => window.__handseg.state().trials === 35, null, { timeout: 120000 });
  const rates = await page.locator('tbody tr td.source').allInnerTexts();
  assert(rates.some((t) => /^MAT 3\d Hz$/.test(t)) && rates.some((t) => /^MAT 1[67]\d Hz$/.test(t)), `rates ${rates.join(', ')}`);
}, { skip: NO_WEST });

test('a bad MAT file is refused with file, variable and problem, and nothing is stored', async ({ page, url }) => {
  await openApp(page, url);
  await drop(page, [resolve(FIX, 'ninapro-short-labels.mat'), resolve(FIX, 'v73.mat')]);
  await page.waitForFunction(() => document.body.innerText.includes('restimulus: 899 labels for the 900 frames') && document.body.innerText.includes("save(f, '-v7')"));
  assert((await state(page)).trials === 0, 'nothing stored');
});

test('a 17-minute NinaPro session opens, plays and segments without freezing the page', async ({ page, url }) => {
  await openApp(page, url);
  // The main thread's long tasks (over 50 ms) while the session is imported, opened, segmented and played.
  await page.evaluate(() => {
    window.__long = [];
    new PerformanceObserver((l) => { for (const e of l.getEntries()) window.__long.push(e.duration); }).observe({ type: 'longtask', buffered: true });
  });
  await page.setInputFiles('input[aria-label="GraspDB14 files to add"]', S1);
  const dialog = page.locator('dialog.recording');
  await dialog.waitFor({ state: 'visible', timeout: 30000 });
  await dialog.locator('button.primary').click();
  await page.waitForFunction(() => window.__handseg.state().selectedId === 'S1_A1_E1.mat' && window.__handseg.state().nFrames === 101014, null, { timeout: 120000 });
  const cells = await row(page, 'S1_A1_E1.mat').locator('td').allInnerTexts();
  assert(cells[1] === 'NinaPro 100 Hz' && cells[7] === 'yes', `row ${cells.join(' | ')}`);
  await page.waitForFunction(() => window.__handseg.seg().status === 'done', null, { timeout: 180000 });
  const seg = await page.evaluate(() => window.__handseg.seg());
  assert(seg.segments.length > 100, `${seg.segments.length} segments`);
  await page.keyboard.press('Space');
  await page.waitForFunction(() => window.__handseg.state().frame >= 100, null, { timeout: 20000 });
  // Seeking to the end answers at once (the page is live; playback may go on from there).
  await page.evaluate(() => window.__handseg.seek(100000));
  await page.waitForFunction(() => window.__handseg.state().frame >= 100000, null, { timeout: 5000 });
  // The machine the tests run on may be shared: a long task is allowed, a frozen page is not.
  const longest = await page.evaluate(() => Math.max(0, ...window.__long));
  console.log(`    longest main-thread task ${longest.toFixed(0)} ms`);
  assert(longest < 2000, `the main thread was blocked for ${longest.toFixed(0)} ms`);
}, { skip: NO_S1 });
