// End-to-end tests of the analysis pages on the demo database: the evaluation view's
// Table 2 (equal to `handseg evaluate` on the same trials), its CSV and PNG downloads and
// the peer table; the comparison page's tracks and click-to-seek; the sweep's heatmaps, a
// cell click applying its parameters, and Cancel. axe-core and keyboard on each page.
import { execFileSync } from 'node:child_process';
import { existsSync, readdirSync, readFileSync, statSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { assert, assertAxeClean, test } from './harness.mjs';
import { openApp, state } from './fixtures.mjs';

const DEMO = resolve('data', 'demo');
const demoTrials = existsSync(DEMO) ? readdirSync(DEMO).filter((n) => n.endsWith('.txt') && !n.endsWith('_annot.txt')).sort() : [];
const NO_DEMO = demoTrials.length ? null : 'data/demo is empty';
const seg = (page) => page.evaluate(() => window.__handseg.seg());

/** The newest native `handseg` binary, or null. */
function nativeCli() {
  const bins = ['debug', 'release'].map((p) => resolve('wasm', 'target', p, 'handseg')).filter((p) => existsSync(p));
  bins.sort((a, b) => statSync(b).mtimeMs - statSync(a).mtimeMs);
  return bins[0] ?? null;
}

/** Opens the library column (folded on the pages other than the Workbench) when it is folded. */
async function openLibrary(page) {
  if (!(await page.locator('aside.side').isVisible())) await page.getByRole('button', { name: 'Library', exact: true }).click();
}

/** Opens the app with the demo library and waits until every demo trial is listed. */
async function openDemo(page, url) {
  await openApp(page, url, { demo: true });
  await page.waitForFunction((n) => window.__handseg.state().trials === n, demoTrials.length, { timeout: 60000 });
}

/** Moves to page tab `label` by keyboard alone (arrow keys in the tab bar). */
async function tabTo(page, label) {
  await page.locator('[role=tab][aria-selected=true]').focus();
  for (let k = 0; k < 8; k++) {
    const on = await page.locator('[role=tab][aria-selected=true]').textContent();
    if (on === label) return;
    await page.keyboard.press('ArrowRight');
  }
  throw new Error(`tab ${label} not reached`);
}

/** Presses Tab until the focused element matches `selector` (at most `max` times). */
async function tabUntil(page, selector, max = 60) {
  for (let k = 0; k < max; k++) {
    await page.keyboard.press('Tab');
    if (await page.evaluate((s) => document.activeElement?.matches(s) ?? false, selector)) return;
  }
  throw new Error(`${selector} not reached by Tab`);
}

/** `0.788 ± 0.159` → [0.788, 0.159]. */
const parsePm = (s) => s.split('±').map((x) => Number(x.trim()));

test('evaluation view: Table 2 of the demo database equals the CLI; CSV, PNG and the peer table', async ({ page, url }) => {
  await openDemo(page, url);
  await tabTo(page, 'Evaluate');
  await tabUntil(page, '.evaluate button.primary');
  await page.keyboard.press('Enter');
  await page.waitForSelector('.evaluate[data-status=running]', { timeout: 10000 });
  await page.waitForSelector('.evaluate[data-status=done]', { timeout: 240000 });
  const ms = Number(await page.getAttribute('.evaluate', 'data-elapsed-ms'));
  const trials = Number(await page.getAttribute('.evaluate', 'data-trials'));
  console.log(`    evaluation: ${trials} trials × 5 methods in ${ms} ms`);
  assert(trials === demoTrials.length, `${trials} trials evaluated`);
  const rows = await page.$$eval('table.table2:not(.peers) tbody tr', (trs) => trs.map((tr) => ({
    method: tr.getAttribute('data-method'), cells: [...tr.querySelectorAll('td')].map((td) => td.textContent ?? '') })));
  assert(rows.map((r) => r.method).join() === 'paper,paper-nr,handseg,voegele,speed', `methods ${rows.map((r) => r.method)}`);
  const cli = nativeCli();
  if (cli) {
    const files = demoTrials.map((n) => join(DEMO, n));
    for (const r of rows) {
      const ev = JSON.parse(execFileSync(cli, ['evaluate', ...files, '--method', r.method, '--json'], { encoding: 'utf8' }));
      const want = [ev.summary.overlap_union, ev.summary.cut_localisation, ev.summary.number_of_cuts];
      const got = [parsePm(r.cells[1]), parsePm(r.cells[3]), parsePm(r.cells[4])];
      assert(Number(r.cells[0]) === ev.trials.length, `${r.method}: ${r.cells[0]} trials, CLI ${ev.trials.length}`);
      want.forEach((w, k) => {
        const [mean, std] = got[k];
        assert(Math.abs(mean - w.mean) <= 0.0005 + 1e-9 && Math.abs(std - w.std) <= 0.0005 + 1e-9, `${r.method} column ${k}: ${got[k]} vs CLI ${w.mean} ± ${w.std}`);
      });
    }
  } else console.log('    (no native handseg binary: the CLI comparison was skipped)');
  // CSV download: a header and one row per method, full precision.
  const [csvDl] = await Promise.all([page.waitForEvent('download'), page.getByRole('button', { name: 'Download CSV' }).click()]);
  const csv = readFileSync(await csvDl.path(), 'utf8').trimEnd().split('\n');
  assert(csvDl.suggestedFilename() === 'handseg-table2.csv', csvDl.suggestedFilename());
  assert(csv.length === 6 && csv[0].startsWith('method,trials,overlap_union_mean'), `csv ${csv.slice(0, 2)}`);
  const hs = csv.find((l) => l.startsWith('handseg,'))?.split(',') ?? [];
  const shown = parsePm(rows.find((r) => r.method === 'handseg').cells[1]);
  assert(Number(hs[1]) === demoTrials.length && Math.abs(Number(hs[2]) - shown[0]) < 0.0005, `csv handseg ${hs}`);
  // PNG download of Fig. 6.
  const [pngDl] = await Promise.all([page.waitForEvent('download'), page.getByRole('button', { name: 'Download PNG' }).click()]);
  const png = readFileSync(await pngDl.path());
  assert(png.subarray(1, 4).toString() === 'PNG' && png.length > 2000, `png ${png.length} bytes`);
  // A peer table (the scorer's JSON shape) shown beside ours.
  const ms2 = (mean, std) => ({ mean, std });
  const peer = { format: 'handseg-peer-scores/1', meta: { machine: 'test box' }, sets: [{ set: 'demo', trials: 2, reference: {}, methods: [
    { method: 'claspy-default', trials: 2, failed: 0, overlap_union: ms2(0.61, 0.2), overlap_union_literal: ms2(0.5, 0.2), cut_localisation_frames: ms2(12, 9),
      number_of_cuts: ms2(3, 1), covering: { mean: 0.7, std: 0, median: 0.7 }, f1_5_frames: { mean: 0.4, std: 0, median: 0.4 }, f1_1_percent: { mean: 0.3, std: 0, median: 0.3 },
      hausdorff_frames: { mean: 20, std: 0, median: 20 }, hausdorff_undefined: 0, first_call_max_s: 1, warm_median_s: 0.05, peak_heap_max_bytes: null, per_trial: [] }] }] };
  await page.setInputFiles('.evaluate input[type=file]', { name: 'scores.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(peer)) });
  await page.waitForSelector('table.peers[data-set=demo] tbody tr');
  const peerText = await page.textContent('table.peers tbody tr');
  assert(/claspy-default/.test(peerText) && /0\.610 ± 0\.200/.test(peerText), `peer row ${peerText}`);
  // The committed peer run, when present: every set as a table beside ours.
  const scores = resolve('bench', 'results', 'scores.json');
  if (existsSync(scores)) {
    await page.setInputFiles('.evaluate input[type=file]', scores);
    const sets = JSON.parse(readFileSync(scores, 'utf8')).sets;
    await page.waitForSelector(`table.peers[data-set="${sets[0].set}"]`);
    for (const s of sets) assert(await page.locator(`table.peers[data-set="${s.set}"] tbody tr`).count() === s.methods.length, `peer set ${s.set}`);
  }
  await assertAxeClean(page, 'evaluate page');
  // Only the trials the library filter shows.
  const su01 = demoTrials.filter((n) => n.includes('-su01')).length;
  await openLibrary(page); // folded on the pages other than the Workbench
  await page.fill('input[type=search]', 'su01');
  await page.selectOption('#evaluate-scope', 'filter');
  await page.locator('.evaluate button.primary').click();
  await page.waitForFunction((n) => document.querySelector('.evaluate')?.getAttribute('data-status') === 'done'
    && document.querySelector('.evaluate')?.getAttribute('data-trials') === String(n), su01, { timeout: 120000 });
  assert(su01 > 0 && su01 < demoTrials.length, `${su01} su01 trials`);
  assert((await page.textContent('table.table2:not(.peers) tbody tr[data-method=handseg] td')) === String(su01), 'handseg row counts the filtered trials');
  // Cancel while it runs: the page says so and the button works again.
  await page.selectOption('#evaluate-scope', 'all');
  // (Start and Cancel in one turn of the page's event loop: the run cannot finish first.)
  await page.evaluate(() => {
    document.querySelector('.evaluate button.primary')?.click();
    document.querySelector('.evaluate .progress-line button')?.click();
  });
  await page.waitForSelector('.evaluate[data-status=cancelled]');
  assert(await page.locator('.evaluate button.primary').isEnabled(), 'Evaluate enabled after Cancel');
  assert((await state(page)).workerRestarts === 0 && (await seg(page)).cancels === 0, 'workbench worker untouched');
}, { skip: NO_DEMO });

test('compare page: a track per method and reference on the open trial; clicking an interval seeks', async ({ page, url }) => {
  await openDemo(page, url);
  const first = (await state(page)).selectedId;
  assert(first === demoTrials[0], `open trial ${first}`);
  await tabTo(page, 'Compare');
  await page.waitForSelector('.compare[data-status=done]', { timeout: 60000 });
  for (const m of ['paper', 'paper-nr', 'handseg', 'voegele', 'speed']) {
    const n = await page.locator(`tr[data-method="${m}"] button.interval`).count();
    assert(n >= 1, `${m}: ${n} intervals`);
    const cells = await page.locator(`tr[data-method="${m}"] td.num`).allTextContents();
    assert(/^\d\.\d{3}$/.test(cells[0]) && /^\d+ \/ 4$/.test(cells[3]), `${m} measures ${cells}`);
  }
  assert(await page.locator('tr.reference[data-reference=reference] button.interval').count() === 5, 'five reference intervals');
  // The handseg intervals take the colours of reference intervals (best match).
  const matches = await page.$$eval('tr[data-method=handseg] button.interval', (bs) => bs.map((b) => Number(b.dataset.match)));
  assert(matches.filter((k) => k >= 0).length >= 3, `matches ${matches}`);
  // Keyboard: Tab to the third handseg interval and press Enter → the playhead moves there.
  const target = page.locator('tr[data-method=handseg] button.interval').nth(2);
  const start = Number(await target.getAttribute('data-start'));
  await target.focus();
  await page.keyboard.press('Enter');
  await page.waitForFunction((f) => window.__handseg.state().frame === f, start);
  // Pointer works too.
  const ref = page.locator('tr.reference button.interval').nth(1);
  const refStart = Number(await ref.getAttribute('data-start'));
  await ref.click();
  await page.waitForFunction((f) => window.__handseg.state().frame === f, refStart);
  await assertAxeClean(page, 'compare page');
  // Another trial opened in the workbench is compared in turn.
  await openLibrary(page);
  await page.locator(`tr[data-id="${demoTrials[1]}"] button.open`).click();
  await tabTo(page, 'Compare');
  await page.waitForFunction((id) => document.querySelector('.compare h2')?.textContent?.includes(id.slice(0, 12)) && document.querySelector('.compare')?.getAttribute('data-status') === 'done', demoTrials[1], { timeout: 60000 });
  // A second annotator's set, stored as the annotation editor stores it (every inner
  // boundary 3 frames later): its own track, its agreement with the reference, a choice of
  // the set to score against, and the evaluation against that set.
  await page.evaluate(async (trialId) => {
    const db = await new Promise((ok, no) => { const r = indexedDB.open('handseg'); r.onsuccess = () => ok(r.result); r.onerror = () => no(r.error); });
    const tx = db.transaction('annotations', 'readwrite');
    const st = tx.objectStore('annotations');
    const sets = await new Promise((ok) => { const r = st.index('trialId').getAll(trialId); r.onsuccess = () => ok(r.result); });
    const ref = sets.find((x) => x.name === 'reference');
    const last = ref.intervals.length - 1;
    const intervals = ref.intervals.map((x, i) => ({ ...x, startFrame: i === 0 ? 0 : x.startFrame + 3, endFrame: i === last ? x.endFrame : x.endFrame + 3 }));
    st.put({ id: 'e2e-second', trialId, name: 'annotator-2', intervals, updatedAt: Date.now() });
    await new Promise((ok) => { tx.oncomplete = ok; });
    db.close();
  }, demoTrials[1]);
  await tabTo(page, 'Workbench');
  await tabTo(page, 'Compare');
  const second = page.locator('tr.reference[data-reference=annotator-2]');
  await second.waitFor({ timeout: 60000 });
  await page.waitForSelector('.compare[data-status=done]');
  const agree = await second.locator('td.num').allTextContents();
  assert(agree[2] === '3.00' && agree[3] === '4 / 4', `agreement ${agree}`);
  assert(await page.locator('#compare-ref').isVisible(), 'set choice shown');
  await page.selectOption('#compare-ref', 'annotator-2');
  const back = await page.locator('tr.reference[data-reference=reference] td.num').allTextContents();
  assert(back[2] === '3.00', `reference against annotator-2 ${back}`);
  await tabTo(page, 'Evaluate');
  await page.waitForFunction(() => [...document.querySelectorAll('#evaluate-set option')].some((o) => o.value === 'annotator-2'));
  await page.selectOption('#evaluate-set', 'annotator-2');
  await page.locator('.evaluate button.primary').click();
  await page.waitForFunction(() => document.querySelector('.evaluate')?.getAttribute('data-status') === 'done'
    && document.querySelector('.evaluate')?.getAttribute('data-trials') === '1', null, { timeout: 60000 });
  await assertAxeClean(page, 'compare and evaluate with two sets');
}, { skip: NO_DEMO });

test('sweep: heatmaps over R × B with and without reprojection; a cell click applies its parameters; Cancel', async ({ page, url }) => {
  await openDemo(page, url);
  await tabTo(page, 'Sweep');
  // The default grid (paper Fig. 3) over the demo database, timed; then cancel a rerun.
  await page.getByRole('button', { name: 'Run sweep' }).click();
  await page.waitForSelector('.sweep[data-status=done]', { timeout: 300000 });
  console.log(`    sweep: 90 cells over ${await page.getAttribute('.sweep', 'data-trials')} trials in ${await page.getAttribute('.sweep', 'data-elapsed-ms')} ms`);
  assert(await page.locator('figure.sweep-map').count() === 4, 'four maps');
  assert(await page.locator('figure.sweep-map[data-measure=overlapUnion][data-reproject=on] button.cell').count() === 45, '9 × 5 cells');
  const cli = nativeCli();
  if (cli) {
    // Two cells against `handseg sweep` on the same trials.
    const out = JSON.parse(execFileSync(cli, ['sweep', DEMO, '--radii', '4.25', '--ignorebands', '4', '--json'], { encoding: 'utf8', stdio: ['ignore', 'pipe', 'ignore'] }));
    for (const c of out.cells) {
      const b = page.locator(`figure.sweep-map[data-measure=overlapUnion] button.cell[data-radius="4.25"][data-ignoreband="4"][data-reproject=${c.reproject ? 'on' : 'off'}]`);
      const ou = Number(await b.getAttribute('data-ou')), cl = Number(await b.getAttribute('data-cl'));
      assert(Math.abs(ou - c.overlap_union) < 1e-9 && Math.abs(cl - c.cut_localisation) < 1e-9, `cell ${JSON.stringify(c)} vs ${ou}, ${cl}`);
    }
  }
  await assertAxeClean(page, 'sweep page');
  // Keyboard: Tab to a cell (R 4.5, B 3, reprojection off) and press Enter.
  const cell = 'figure.sweep-map[data-measure=cutLocalisation] button.cell[data-radius="4.5"][data-ignoreband="3"][data-reproject=off]';
  await page.locator('figure.sweep-map button.cell').first().focus();
  await tabUntil(page, cell, 200);
  await page.keyboard.press('Enter');
  await page.waitForFunction(() => { const p = window.__handseg.seg().params; return p.radiusConstMm === 4.5 && p.ignorebandFrames === 3 && p.reprojection === false; });
  assert(await page.locator(`${cell}.applied`).count() === 1, 'applied cell marked');
  // Pointer: R 5, B 5, reprojection on; the workbench re-segments with it.
  await page.locator('figure.sweep-map[data-measure=overlapUnion] button.cell[data-radius="5"][data-ignoreband="5"][data-reproject=on]').click();
  await page.waitForFunction(() => { const p = window.__handseg.seg().params; return p.radiusConstMm === 5 && p.ignorebandFrames === 5 && p.reprojection === true; });
  await page.waitForFunction(() => window.__handseg.seg().status === 'done' && window.__handseg.seg().key?.includes('"radius_const_mm":5,'), null, { timeout: 30000 });
  // Cancel a running sweep: the maps keep what was done, a new run works.
  await page.fill('#sweep-r1', '4');
  // (Start and Cancel in one turn of the page's event loop: the run cannot finish first.)
  await page.evaluate(() => {
    document.querySelector('.sweep button.primary')?.click();
    document.querySelector('.sweep .progress-line button')?.click();
  });
  await page.waitForSelector('.sweep[data-status=cancelled]');
  await page.getByRole('button', { name: 'Run sweep' }).click();
  await page.waitForSelector('.sweep[data-status=done]', { timeout: 120000 });
  assert(await page.locator('figure.sweep-map[data-measure=overlapUnion][data-reproject=off] button.cell').count() === 3 * 5, '3 × 5 cells after the rerun');
  // The workbench was never disturbed: no worker restarts there.
  assert((await state(page)).workerRestarts === 0 && (await seg(page)).cancels === 0, 'workbench worker untouched');
}, { skip: NO_DEMO });
