// End-to-end: the clustering page clusters the demo database on the worker pool,
// shows the Fig. 7 matrix and Table 3's measures, a cell lists its trials, one opens in the
// workbench by keyboard alone, and the timeline's segments lane shows the cluster colours.
import { existsSync, readdirSync } from 'node:fs';
import { resolve } from 'node:path';
import { assert, assertAxeClean, test } from './harness.mjs';
import { openApp, state } from './fixtures.mjs';

const DEMO_DIR = resolve('data', 'demo');
const demoTrials = existsSync(DEMO_DIR) ? readdirSync(DEMO_DIR).filter((n) => n.endsWith('.txt') && !/_annot-?\.txt$/.test(n)) : [];
/** The page starts on the controlled-transport trials (the paper's). */
const controlled = demoTrials.filter((n) => /_ex03-/.test(n));
/** web/src/model/palette.ts: the segment-cluster colours of the paper and the colour-blind-safe palette. */
const CLUSTER_COLOURS = ['#332288', '#88CCEE', '#44AA99', '#117733', '#999933', '#DDCC77', '#CC6677', '#882255', '#AA4499'];
const SAFE_CLUSTER_COLOURS = ['#0072B2', '#E69F00', '#009E73', '#CC79A7', '#56B4E9', '#D55E00', '#F0E442', '#000000'];
/** web/src/model/palette.ts: the safe palette's reference-phase colours. */
const SAFE_PHASE_COLOURS = ['#56B4E9', '#E69F00', '#0072B2', '#F0E442'];
const rgbList = (list) => list.map((c) => [1, 3, 5].map((i) => parseInt(c.slice(i, i + 2), 16)));

/** Waits until a row of the timeline canvas (css px `yCss`) holds a pixel of one of `colours`. */
async function timelineShows(page, yCss, colours, timeout = 60_000) {
  await page.waitForFunction(([y0, palette]) => {
    const c = document.querySelector('.track-canvas');
    const ctx = c?.getContext('2d');
    if (!c || !ctx) return false;
    const y = Math.round(y0 * (c.height / 74));
    const row = ctx.getImageData(0, y, c.width, 1).data;
    for (let x = 0; x < c.width; x++) {
      const [r, g, b] = [row[4 * x], row[4 * x + 1], row[4 * x + 2]];
      if (palette.some(([pr, pg, pb]) => Math.abs(pr - r) + Math.abs(pg - g) + Math.abs(pb - b) < 6)) return true;
    }
    return false;
  }, [yCss, rgbList(colours)], { timeout });
}

/** The segments lane's and the reference lane's middle rows (css px; timeline.ts RULER 18, LANE 30). */
const SEG_LANE_Y = 18 + 30 + 2 + 8, REF_LANE_Y = 18 + 15;

test('clustering page: the demo database clusters on the pool; matrix, measures, a cell opens a trial, cluster colours on the timeline',
  async ({ page, url }) => {
    await openApp(page, url, { demo: true });
    await page.waitForFunction((n) => window.__handseg.state().trials === n, demoTrials.length);
    await page.getByRole('tab', { name: 'Clustering' }).click();
    // The core chooses the sets on a pool worker (started when the page is first shown).
    await page.waitForFunction(() => /trials in/.test(document.querySelector('.cluster-chosen')?.textContent ?? ''), null, { timeout: 30_000 });
    const chosen = await page.locator('.cluster-chosen').textContent();
    assert(new RegExp(`^${controlled.length} trials in 2 sets`).test(chosen ?? ''), `chosen: ${chosen}`);
    await assertAxeClean(page, 'clustering page before a run');

    // Cancel stops a run; a second run completes.
    await page.getByRole('button', { name: 'Cluster', exact: true }).click();
    await page.getByRole('button', { name: 'Cancel' }).click();
    await page.waitForFunction(() => /^cancelled|clustered in/.test(document.querySelector('.cluster-status')?.textContent ?? ''));
    await page.getByRole('button', { name: 'Cluster', exact: true }).click();
    await page.waitForFunction(() => /clustered in/.test(document.querySelector('.cluster-status')?.textContent ?? ''), null, { timeout: 180_000 });
    const status = await page.locator('.cluster-status').textContent();
    console.log(`    clustering: ${status}`);
    assert(new RegExp(`^${controlled.length} trials in 2 sets clustered in [\\d.]+ s on \\d+ workers?`).test(status ?? ''), `status: ${status}`);

    // The matrix and the measures.
    const cells = page.locator('table.cluster-matrix button.cell');
    assert(await cells.count() > 0, 'the matrix has cells');
    const measures = await page.locator('table.cluster-measures tbody tr').allInnerTexts();
    assert(measures.length === 13 && measures.some((r) => /^F1\s/.test(r)), `measures rows ${measures.length}`);
    const trialsRow = measures.find((r) => /^# trials/.test(r)) ?? '';
    assert(trialsRow.trim().endsWith(String(controlled.length)), `# trials row: ${trialsRow}`);
    // The demo has several repetitions of several grasps per person: the paper's defaults find
    // clusters (Fig. 7 has columns besides "alone") that hold one object each.
    const total = (label) => Number((measures.find((r) => r.startsWith(label)) ?? '').trim().split(/\s+/).pop());
    console.log(`    demo clustering: ${total('# clusters')} clusters, purity ${total('purity')}, F1 ${total('F1')}`);
    assert(total('# clusters') >= 3 && total('purity') > 0.9 && total('F1') > 0.6, `the demo clusters: ${measures.join(' | ')}`);
    assert(await page.locator('table.cluster-matrix thead th').count() > 2, 'Fig. 7 has cluster columns');
    const bg = await cells.first().evaluate((b) => getComputedStyle(b).backgroundColor);
    assert(/^rgb/.test(bg) && bg !== 'rgba(0, 0, 0, 0)', `cell colour ${bg}`);
    await assertAxeClean(page, 'clustering page with results');

    // Keyboard only: Tab to the first matrix cell, Enter lists its trials, Enter opens the first.
    await page.getByRole('tab', { name: 'Clustering' }).focus();
    let reached = false;
    for (let k = 0; k < 120 && !reached; k++) {
      await page.keyboard.press('Tab');
      reached = await page.evaluate(() => document.activeElement?.matches('table.cluster-matrix button.cell') ?? false);
    }
    assert(reached, 'a matrix cell is reachable by Tab');
    const label = await page.evaluate(() => document.activeElement?.getAttribute('aria-label'));
    const m = /^(\d+)\/\d+ trials of /.exec(label ?? '');
    assert(m, `cell label ${label}`);
    await page.keyboard.press('Enter');
    const listed = page.locator('.cluster-cell button.open-trial');
    await listed.first().waitFor();
    assert(await listed.count() === Number(m[1]), `the cell lists ${await listed.count()} trials, its label says ${m[1]}`);
    const name = await listed.first().textContent();
    assert(await page.evaluate(() => document.activeElement?.classList.contains('open-trial')), 'focus moves to the list');
    await page.keyboard.press('Enter');
    await page.waitForFunction((id) => window.__handseg.state().selectedId === id && window.__handseg.state().nFrames > 0, name);
    assert(await page.getByRole('tab', { name: 'Workbench' }).getAttribute('aria-selected') === 'true', 'the workbench is shown');
    const s = await state(page);
    assert(s.selectedId === name, `opened ${s.selectedId}`);

    // The segments lane shows cluster colours once the segmentation is drawn.
    await timelineShows(page, SEG_LANE_Y, CLUSTER_COLOURS);
    // The timeline's colour key names the clusters of the open trial's segments.
    const key = await page.textContent('.segment-key');
    assert(/segment cluster/.test(key ?? '') && /cluster \d+ \(\d+ segments\)|not clustered/.test(key ?? '') && /similar to no other segment/.test(key ?? ''), `segment key ${key}`);

    // The colour-blind-safe palette, chosen by keyboard in the header, applies at once to the
    // timeline (clusters and phases) and the Fig. 7 matrix, and is remembered.
    await page.locator('header button').first().focus();
    let onSelect = false;
    for (let k = 0; k < 20 && !onSelect; k++) {
      await page.keyboard.press('Tab');
      onSelect = await page.evaluate(() => document.activeElement?.matches('select[aria-label="Colour palette"]') ?? false);
    }
    assert(onSelect, 'the palette setting is reachable by Tab');
    await page.keyboard.press('ArrowDown');
    await page.waitForFunction(() => document.querySelector('select[aria-label="Colour palette"]')?.value === 'safe');
    await timelineShows(page, SEG_LANE_Y, SAFE_CLUSTER_COLOURS, 10_000);
    await timelineShows(page, REF_LANE_Y, SAFE_PHASE_COLOURS, 10_000);
    await assertAxeClean(page, 'workbench, colour-blind-safe palette');
    await page.getByRole('tab', { name: 'Clustering' }).click();
    const safeBg = await cells.first().evaluate((b) => getComputedStyle(b).backgroundColor);
    assert(safeBg !== bg && /^rgb\(/.test(safeBg), `the matrix cell changes colour: ${bg} → ${safeBg}`);
    const legend = await page.locator('.cluster-legend').textContent();
    assert(/dark blue/.test(legend ?? '') && !/green/.test(legend ?? ''), `legend: ${legend}`);
    await assertAxeClean(page, 'clustering page, colour-blind-safe palette');
    await page.reload();
    await page.waitForSelector('body[data-ready="true"]', { timeout: 20000 });
    assert(await page.locator('select[aria-label="Colour palette"]').inputValue() === 'safe', 'the palette is remembered');
    await timelineShows(page, REF_LANE_Y, SAFE_PHASE_COLOURS);
  });
