// End-to-end: the reference read from a file is protected (an edit goes to the copy
// "reference (edited)", the user is told once) and one "Score against" choice drives every
// view — the Workbench's reference lane and measures, Compare, Evaluate, Sweep — the same way
// after a reload; and the smaller points a new user meets: Esc and Tab in every dialog,
// readable trial names, the number keys' labels, colour keys, the SSSM hover marker, status
// messages that expire, the speed before a trial, first-start hints and the tour.
import { assert, assertAxeClean, test } from './harness.mjs';
import { annotText, graspTrialText, openApp } from './fixtures.mjs';

const ID = '01_11_ex03-rad-121-grasp-su01.txt';
const ID2 = '01_11_ex03-rad-004-grasp-su04.txt';
const N = 240;
const file = (name, text) => ({ name, mimeType: 'text/plain', buffer: Buffer.from(text) });
const annot = (page) => page.evaluate(() => window.__handseg.annotations());
const seg = (page) => page.evaluate(() => window.__handseg.seg());
const EDITED = 'reference (edited)';

async function goTo(page, target) {
  for (let guard = 0; guard < 80; guard++) {
    const f = (await page.evaluate(() => window.__handseg.state())).frame;
    const d = target - f;
    if (d === 0) return;
    await page.keyboard.press(`${Math.abs(d) >= 10 ? 'Shift+' : ''}${d > 0 ? 'ArrowRight' : 'ArrowLeft'}`);
  }
  throw new Error(`could not reach frame ${target}`);
}

/** Waits until the workbench shows measures against set `name` and answers them. */
async function scoresAgainst(page, name) {
  await page.waitForFunction((n) => { const s = window.__handseg.seg(); return s.status === 'done' && s.scoreAgainst === n && s.scores !== null
    && document.querySelector(`table.measures[data-against="${n}"]`); }, name, { timeout: 60000 });
  return (await seg(page)).scores;
}

async function addAnnotated(page, ids = [ID]) {
  await page.setInputFiles('input[aria-label="GraspDB14 files to add"]', ids.flatMap((id) => [file(id, graspTrialText(N)), file(id.replace('.txt', '_annot.txt'), annotText(N))]));
  await page.waitForFunction((id) => window.__handseg.annotations().trialId === id && window.__handseg.annotations().sets.length === 1, ids[0]);
}

test('the reference is read-only: an edit starts "reference (edited)"; one Score against choice drives every view, also after a reload', async ({ page, url }) => {
  await openApp(page, url);
  await addAnnotated(page);
  const original = await scoresAgainst(page, 'reference');
  const fileRows = JSON.stringify((await annot(page)).sets[0].intervals);
  assert((await annot(page)).sets[0].readOnly, 'the paired annotation is read-only');

  // An edit (a boundary inside the grasp: one more reference cut) goes to a copy; the reference stays.
  await page.evaluate(() => document.activeElement instanceof HTMLElement && document.activeElement.blur());
  await goTo(page, 100);
  await page.keyboard.press('Enter');
  await page.waitForFunction((n) => window.__handseg.annotations().sets.some((s) => s.name === n) && window.__handseg.annotations().pendingWrites === 0, EDITED);
  let a = await annot(page);
  const copy = a.sets.find((s) => s.name === EDITED);
  assert(a.activeId === copy.id && !copy.readOnly && copy.intervals.some((iv) => iv.startFrame === 100), `copy active ${JSON.stringify(a.sets.map((s) => s.name))}`);
  assert(JSON.stringify(a.sets.find((s) => s.name === 'reference').intervals) === fileRows, 'the reference is unchanged');
  assert(await page.isVisible('.annot-notice') && /read from a file/.test(await page.textContent('.annot-notice')), 'the user is told');
  assert(await page.isVisible('.annot-readonly') === false, 'the copy is not marked read-only');
  await page.getByRole('button', { name: 'Got it' }).click();
  assert(!(await page.isVisible('.annot-notice')), 'the notice is dismissed');
  // Still scored against the reference: the measures did not move.
  assert(JSON.stringify(await scoresAgainst(page, 'reference')) === JSON.stringify(original), 'measures unchanged by the edit');

  // Score against the copy from the workbench: lane, measures, Compare, Evaluate and Sweep all follow.
  await page.selectOption('#workbench-score', EDITED);
  const edited = await scoresAgainst(page, EDITED);
  assert(edited.referenceNumberOfCuts === original.referenceNumberOfCuts + 1, `the copy has one more cut: ${edited.referenceNumberOfCuts}`);
  assert((await page.textContent('.timeline .lane-label.ref')) === EDITED, 'the reference lane shows the copy');
  const ou = edited.overlapUnionMean.toFixed(3);

  await page.getByRole('tab', { name: 'Compare' }).click();
  await page.waitForSelector('.compare[data-status=done]', { timeout: 60000 });
  assert(await page.inputValue('#compare-ref') === EDITED, 'Compare scores against the copy');
  let cells = await page.locator('tr[data-method=handseg] td.num').allTextContents();
  assert(cells[0] === ou && cells[3] === `${edited.numberOfCuts} / ${edited.referenceNumberOfCuts}`, `Compare ${cells} vs workbench ${ou}`);
  assert(await page.locator('.compare-legend .key-item').count() >= 3, 'Compare has a colour key');

  await page.getByRole('tab', { name: 'Evaluate' }).click();
  await page.waitForFunction((n) => document.querySelector('#evaluate-set')?.value === n, EDITED);
  await page.locator('.evaluate button.primary').click();
  await page.waitForFunction(() => document.querySelector('.evaluate')?.getAttribute('data-status') === 'done', null, { timeout: 60000 });
  const row = await page.locator('table.table2:not(.peers) tr[data-method=handseg] td').allTextContents();
  assert(row[0] === '1' && row[1].startsWith(`${ou} ±`), `Evaluate ${row} vs ${ou}`);

  await page.getByRole('tab', { name: 'Sweep' }).click();
  await page.waitForFunction((n) => document.querySelector('#sweep-set')?.value === n, EDITED);
  for (const [id, v] of [['#sweep-r0', '4.25'], ['#sweep-r1', '4.25'], ['#sweep-b0', '4'], ['#sweep-b1', '4']]) await page.fill(id, v);
  await page.getByRole('button', { name: 'Run sweep' }).click();
  await page.waitForSelector('.sweep[data-status=done]', { timeout: 60000 });
  const cell = page.locator('figure.sweep-map[data-measure=overlapUnion] button.cell[data-radius="4.25"][data-ignoreband="4"][data-reproject=on]');
  const sweepOu = Number(await cell.getAttribute('data-ou'));
  assert(/worst/.test(await page.textContent('.sweep-key')), 'the sweep has a colour key');
  assert(Math.abs(sweepOu - edited.overlapUnionMean) < 1e-9, `Sweep ${sweepOu} vs workbench ${edited.overlapUnionMean}`);

  // After a reload every view still scores against the copy, with the same numbers.
  await page.reload();
  await page.waitForSelector('body[data-ready="true"]');
  const again = await scoresAgainst(page, EDITED);
  assert(JSON.stringify(again) === JSON.stringify(edited), 'the same measures after the reload');
  assert((await page.textContent('.timeline .lane-label.ref')) === EDITED, 'the lane after the reload');
  await page.getByRole('tab', { name: 'Compare' }).click();
  await page.waitForSelector('.compare[data-status=done]', { timeout: 60000 });
  cells = await page.locator('tr[data-method=handseg] td.num').allTextContents();
  assert(await page.inputValue('#compare-ref') === EDITED && cells[0] === ou, `Compare after the reload ${cells}`);
  await page.getByRole('tab', { name: 'Evaluate' }).click();
  await page.waitForFunction((n) => document.querySelector('#evaluate-set')?.value === n, EDITED);
  await page.getByRole('tab', { name: 'Workbench' }).click();

  // Another edit of the reference goes to the same copy, told briefly (the notice was dismissed once).
  await page.selectOption('select[aria-label="Annotation set"]', { label: 'reference' });
  assert(await page.isVisible('.annot-readonly'), 'the reference is marked read-only');
  assert(await page.isDisabled('button[aria-label="Rename the annotation set…"]'), 'the reference cannot be renamed');
  await page.evaluate(() => document.activeElement instanceof HTMLElement && document.activeElement.blur());
  await goTo(page, 20);
  await page.keyboard.press('Enter');
  await page.waitForFunction(() => window.__handseg.annotations().pendingWrites === 0);
  a = await annot(page);
  assert(a.sets.length === 2 && a.sets.find((s) => s.id === a.activeId).name === EDITED, `one copy ${JSON.stringify(a.sets.map((s) => s.name))}`);
  assert(!(await page.isVisible('.annot-notice')), 'the notice is not shown again');
  assert(JSON.stringify(a.sets.find((s) => s.name === 'reference').intervals) === fileRows, 'the reference is still the file');
  await assertAxeClean(page, 'workbench with a read-only reference');
});

test('a new user: hints, tour, Esc and Tab in dialogs, names, key labels, colour keys, SSSM hover, status and counts', async ({ page, url }) => {
  await page.setViewportSize({ width: 1024, height: 700 });
  await openApp(page, url);
  // Before a trial: a hint per page, the speed at real time (disabled).
  assert(await page.isVisible('.page-hint') && /Click a trial/.test(await page.textContent('.page-hint')), 'workbench hint');
  const speed = 'select[aria-label="Playback speed (− / + / 0)"]';
  assert(await page.inputValue(speed) === '1' && await page.isDisabled(speed), 'speed 1× and disabled without a trial');
  await page.getByRole('tab', { name: 'Compare' }).click();
  assert(/Score against/.test(await page.textContent('.page-hint')), 'compare hint');
  await page.getByRole('tab', { name: 'Workbench' }).click();
  // The tour (from docs/workbench.md): steps, Esc closes it.
  await page.getByRole('button', { name: 'Take the tour' }).first().click();
  await page.locator('dialog.tour[open]').waitFor();
  assert(await page.locator('dialog.tour li').count() >= 6, 'tour steps');
  await assertAxeClean(page, 'tour');
  await page.keyboard.press('Escape');
  assert(!(await page.isVisible('dialog.tour')), 'Esc closes the tour');

  // Every dialog: Esc from its ✕ (where focus lands) closes it; Tab never leaves it.
  const dialogs = [
    ['Generate…', 'dialog.generate', async () => page.getByRole('button', { name: 'Generate…' }).click()],
    ['help', 'dialog.help', async () => page.getByRole('button', { name: 'Keyboard shortcuts (?)' }).click()],
  ];
  for (const [name, sel, open] of dialogs) {
    await open();
    await page.locator(`${sel}[open]`).waitFor();
    await page.locator(`${sel} header button`).focus();
    for (let k = 0; k < 12; k++) {
      await page.keyboard.press(k % 3 === 2 ? 'Shift+Tab' : 'Tab');
      assert(await page.evaluate((s) => document.querySelector(s)?.contains(document.activeElement), sel), `${name}: focus stays inside after ${k + 1} Tabs`);
    }
    await page.locator(`${sel} header button`).focus();
    await page.keyboard.press('Escape');
    await page.waitForFunction((s) => !document.querySelector(s)?.open, sel);
  }

  // Two trials whose names share a long prefix: both readable in full, the full name on hover.
  await addAnnotated(page, [ID, ID2]);
  for (const id of [ID, ID2]) {
    const b = page.locator(`tr[data-id="${id}"] button.open`);
    assert(await b.getAttribute('title') === id, `${id} title`);
    const [sw, cw, text] = await b.evaluate((el) => [el.scrollWidth, el.clientWidth, el.textContent]);
    assert(sw <= cw + 1 && text === id.replace(/\.txt$/, ''), `${id} shown in full: ${text} (${sw} > ${cw})`);
  }
  // The status line says what was added, then goes back to the core's version; the header's buttons stay on one line.
  assert(/^added 2 trials/.test(await page.textContent('header .status')), 'status says what was added');
  // At 1024 × 700 the message is read whole: in its place or dropped below the header, in the window.
  const st = await page.locator('header .status').evaluate((el) => {
    const r = el.getBoundingClientRect();
    return { cut: el.scrollWidth > el.clientWidth + 1 || el.scrollHeight > el.clientHeight + 1, left: r.left, right: r.right, w: innerWidth, spill: el.classList.contains('spill') };
  });
  assert(!st.cut && st.left >= 0 && st.right <= st.w, `the status message is shown whole at 1024 px: ${JSON.stringify(st)}`);
  const tops = await page.locator('header.top .actions button').evaluateAll((bs) => bs.map((b) => Math.round(b.getBoundingClientRect().height)));
  assert(tops.every((hgt) => hgt < 40), `header buttons on one line: heights ${tops}`);
  await page.waitForFunction(() => /^core /.test(document.querySelector('header .status')?.textContent ?? ''), null, { timeout: 15000 });

  // The number keys' labels are the data's (shown beside the lane); key 2 sets it.
  await page.waitForFunction(() => window.__handseg.seg().status === 'done', null, { timeout: 60000 });
  const keys = await page.textContent('.annot-keys');
  assert(/reach-closing/.test(keys) && /retract-opening/.test(keys), `key labels ${keys}`);
  await page.evaluate(() => document.activeElement instanceof HTMLElement && document.activeElement.blur());
  await goTo(page, 10);
  await page.keyboard.press('2');
  await page.waitForFunction(() => window.__handseg.annotations().pendingWrites === 0);
  const a = await annot(page);
  assert(a.sets.find((s) => s.id === a.activeId).intervals[0].label === 'reach-closing', 'key 2 sets the data’s label');

  // Segment numbers sit on a dark label of their own: white text on near-black, whatever the fill.
  const labels = await page.evaluate(() => {
    const c = document.querySelector('.timeline canvas.track-canvas'), s = window.__handseg.seg(), n = window.__handseg.state().nFrames;
    const dpr = c.width / c.getBoundingClientRect().width, y = Math.round(60 * dpr);
    return s.segments.map((g) => {
      const x0 = Math.round((g.startFrame / n) * c.width);
      const d = c.getContext('2d').getImageData(x0 + Math.round(2 * dpr), y - Math.round(3 * dpr), Math.round(10 * dpr), Math.round(6 * dpr)).data;
      let dark = 0, white = 0;
      for (let k = 0; k < d.length; k += 4) {
        const l = 0.2126 * d[k] + 0.7152 * d[k + 1] + 0.0722 * d[k + 2];
        if (l < 70) dark++; else if (l > 200) white++;
      }
      return { wide: (g.endFrame - g.startFrame) / n * c.width > 20 * dpr, dark, white };
    });
  });
  assert(labels.filter((l) => l.wide).every((l) => l.dark > 10 && l.white > 2), `segment number labels ${JSON.stringify(labels)}`);

  // Colour keys and explained counts.
  assert(/Computed segments/.test(await page.textContent('.segment-key')), 'segment colour key');
  assert(/Cuts:/.test(await page.getAttribute('.seg-result .cuts', 'title')), 'cuts explained');
  assert(/has \d+/.test(await page.textContent('table.measures')), 'reference cuts named');

  // Hovering the SSSM marks the cell (at 1440 × 900, where the matrix is on screen).
  await page.setViewportSize({ width: 1440, height: 900 });
  await page.waitForTimeout(300);
  const canvas = page.locator('canvas.sssm-canvas');
  const box = await canvas.boundingBox();
  const px = (x, y) => canvas.evaluate((c, [x, y]) => {
    const r = c.getBoundingClientRect(), s = c.width / r.width;
    return [...c.getContext('2d').getImageData(Math.round((x - r.left) * s) - 12, Math.round((y - r.top) * s) - 12, 24, 24).data];
  }, [x, y]);
  const x = box.x + box.width * 0.7, y = box.y + box.height * 0.3;
  await page.mouse.move(box.x - 20, box.y - 20);
  await page.waitForTimeout(100);
  const before = await px(x, y);
  await page.mouse.move(x, y);
  await page.waitForFunction(() => window.__handseg.sssmView().hover !== null);
  await page.waitForTimeout(150);
  const after = await px(x, y);
  const changed = before.filter((v, k) => v !== after[k]).length;
  assert(changed > 20, `the hovered cell is marked (${changed} channel values changed)`);

  // Hiding the hints is remembered.
  await page.getByRole('button', { name: /^Hide the hints/ }).click();
  assert(!(await page.isVisible('.page-hint')), 'hints hidden');
  await page.waitForTimeout(500); // the setting's write (not awaited by the click) lands
  await page.reload();
  await page.waitForSelector('body[data-ready="true"]');
  assert(!(await page.isVisible('.page-hint')), 'hints stay hidden after a reload');
  await assertAxeClean(page, 'workbench at 1024 × 700');
});

test('the header\'s status message stays whole when the window narrows', async ({ page, url }) => {
  await page.setViewportSize({ width: 1440, height: 900 });
  await openApp(page, url, { demo: true });
  await page.waitForFunction(() => /^added \d+ trials/.test(document.querySelector('header .status')?.textContent ?? ''), null, { timeout: 30000 });
  // Shown in its place at 1440 px; then the window narrows to 1024 px while it is shown.
  await page.setViewportSize({ width: 1024, height: 700 });
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  const st = await page.locator('header .status').evaluate((el) => {
    const r = el.getBoundingClientRect();
    return { text: el.textContent, cut: el.scrollWidth > el.clientWidth + 1 || el.scrollHeight > el.clientHeight + 1, left: r.left, right: r.right, w: innerWidth };
  });
  assert(/^added \d+ trials/.test(st.text), `still the message: ${st.text}`);
  assert(!st.cut && st.left >= 0 && st.right <= st.w, `the status message is shown whole after the window narrowed: ${JSON.stringify(st)}`);
});
