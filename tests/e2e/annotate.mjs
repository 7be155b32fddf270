// End-to-end tests of the annotation editor: annotate a trial
// by keyboard alone, reload and find it, export `.eaf` and `_annot.txt`, delete the set,
// re-import each and find the same annotation; a malformed import shows its file:line and
// changes nothing; axe-core on the editor.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { ARTIFACTS, assert, assertAxeClean, test } from './harness.mjs';
import { annotText, graspTrialText, openApp } from './fixtures.mjs';

const ID = '03_ex01-rad-001-grasp-su02.txt';
const N = 240;
const file = (name, text) => ({ name, mimeType: 'text/plain', buffer: Buffer.from(text) });
const annot = (page) => page.evaluate(() => window.__handseg.annotations());
const frame = async (page) => (await page.evaluate(() => window.__handseg.state())).frame;
/** The expected five phases: boundaries at 36, 84, 156, 204 (0-based), labels by keys 1–5. */
const EXPECTED = [[0, 36, '.rest'], [36, 84, 'reaching'], [84, 156, '.grasp'], [156, 204, 'retraction'], [204, 240, '.rest']];
const flat = (sets, name) => sets.find((s) => s.name === name)?.intervals.map((iv) => [iv.startFrame, iv.endFrame, iv.label]);

/** Moves the playhead to `target` with ←/→ and Shift+←/→ only. */
async function goTo(page, target) {
  for (let guard = 0; guard < 80; guard++) {
    const f = await frame(page);
    const d = target - f;
    if (d === 0) return;
    const big = Math.abs(d) >= 10;
    await page.keyboard.press(`${big ? 'Shift+' : ''}${d > 0 ? 'ArrowRight' : 'ArrowLeft'}`);
  }
  throw new Error(`could not reach frame ${target}`);
}

const saved = (page) => page.waitForFunction(() => window.__handseg.annotations().pendingWrites === 0);

async function download(page, format) {
  await page.selectOption('select[aria-label="Export format"]', format);
  const [dl] = await Promise.all([page.waitForEvent('download'), page.click('button[aria-label="Export annotations"]')]);
  const path = join(ARTIFACTS, dl.suggestedFilename());
  await dl.saveAs(path);
  return { name: dl.suggestedFilename(), path, text: readFileSync(path, 'utf8') };
}

async function deleteSet(page) {
  await page.click('button[aria-label="Delete the annotation set"]');
  await page.waitForFunction(() => window.__handseg.annotations().sets.length === 0);
  await saved(page);
}

test('annotate by keyboard alone, reload, export .eaf and _annot.txt, delete, re-import', async ({ page, url }) => {
  await openApp(page, url);
  await page.setInputFiles('input[aria-label="GraspDB14 files to add"]', [file(ID, graspTrialText(N))]);
  await page.waitForFunction((id) => window.__handseg.state().selectedId === id && window.__handseg.state().nFrames === 240
    && window.__handseg.annotations().trialId === id, ID);
  await page.evaluate(() => document.activeElement instanceof HTMLElement && document.activeElement.blur());
  assert((await annot(page)).sets.length === 0, 'no sets before annotating');

  // Boundaries at the playhead by Enter: the first one starts the set "annotator-1".
  await page.keyboard.press('Home');
  for (const f of [36, 84, 156, 204]) { await goTo(page, f); await page.keyboard.press('Enter'); }
  // Labels by number keys at a frame inside each segment.
  for (const [f, key] of [[10, '1'], [50, '2'], [100, '3'], [180, '4'], [220, '5']]) { await goTo(page, f); await page.keyboard.press(key); }
  await saved(page);
  let a = await annot(page);
  assert(a.sets.length === 1 && a.sets[0].name === 'annotator-1', `one set ${JSON.stringify(a.sets.map((s) => s.name))}`);
  assert(JSON.stringify(flat(a.sets, 'annotator-1')) === JSON.stringify(EXPECTED), `five phases ${JSON.stringify(flat(a.sets, 'annotator-1'))}`);

  // Select the boundary after segment 2 (N: segment at the playhead, N: its right boundary), nudge, undo, redo.
  await goTo(page, 60);
  await page.keyboard.press('Escape');
  await page.keyboard.press('n');
  await page.keyboard.press('n');
  a = await annot(page);
  assert(a.selection?.kind === 'boundary' && a.selection.index === 2, `boundary 2 selected ${JSON.stringify(a.selection)}`);
  await page.keyboard.press('.');
  await page.keyboard.press('Shift+.');
  a = await annot(page);
  assert(a.sets[0].intervals[2].startFrame === 95, `nudged by 1 and 10 → 95: ${a.sets[0].intervals[2].startFrame}`);
  await page.keyboard.press('Control+z');
  await page.keyboard.press('Control+z');
  a = await annot(page);
  assert(a.sets[0].intervals[2].startFrame === 84, `undone → 84: ${a.sets[0].intervals[2].startFrame}`);
  await page.keyboard.press('Control+Shift+z');
  assert((await annot(page)).sets[0].intervals[2].startFrame === 85, 'redo → 85');
  await page.keyboard.press('Control+z');
  // Split (X) and delete the new boundary (Backspace), merge (M) and undo.
  await page.keyboard.press('Escape');
  await page.keyboard.press('x');
  assert((await annot(page)).sets[0].intervals.length === 6, 'split makes 6');
  await page.keyboard.press('Backspace');
  assert((await annot(page)).sets[0].intervals.length === 5, 'delete the split boundary: 5');
  await page.keyboard.press('m');
  assert((await annot(page)).sets[0].intervals.length === 4, 'merge: 4');
  await page.keyboard.press('Control+z');
  // A boundary while playing, then undone.
  await page.keyboard.press('Home');
  await page.keyboard.press('Space');
  await page.waitForFunction(() => window.__handseg.state().frame >= 8);
  await page.keyboard.press('Enter');
  await page.keyboard.press('Space');
  a = await annot(page);
  assert(a.sets[0].intervals.length === 6 && a.sets[0].intervals[1].startFrame >= 8 && a.sets[0].intervals[1].startFrame < 36,
    `boundary while playing ${JSON.stringify(a.sets[0].intervals.slice(0, 2))}`);
  await page.click('button[aria-label="Undo"]');
  await saved(page);
  assert(JSON.stringify(flat((await annot(page)).sets, 'annotator-1')) === JSON.stringify(EXPECTED), 'back to the five phases');

  // Reload: the set is there (written at once).
  await page.reload();
  await page.waitForSelector('body[data-ready="true"]');
  await page.waitForFunction((id) => window.__handseg.annotations().trialId === id && window.__handseg.annotations().sets.length === 1, ID);
  a = await annot(page);
  assert(JSON.stringify(flat(a.sets, 'annotator-1')) === JSON.stringify(EXPECTED), `after reload ${JSON.stringify(flat(a.sets, 'annotator-1'))}`);

  // Export .eaf and _annot.txt.
  const eaf = await download(page, 'eaf');
  assert(eaf.name === '03_ex01-rad-001-grasp-su02.eaf', `eaf name ${eaf.name}`);
  assert(eaf.text.includes('TIER_ID="annotator-1"') && (eaf.text.match(/<ALIGNABLE_ANNOTATION /g) ?? []).length === 5, 'eaf has the tier and 5 annotations');
  assert(eaf.text.includes('TIME_VALUE="600"'), 'boundary 36 at 60 Hz is 600 ms');
  const txt = await download(page, 'graspdb14');
  assert(txt.name === '03_ex01-rad-001-grasp-su02@annotator-1_annot.txt', `annot name ${txt.name}`);
  const rows = txt.text.split('\n').filter((l) => l && !l.startsWith('#')).map((l) => l.trim().split(/\s+/));
  assert(JSON.stringify(rows) === JSON.stringify(EXPECTED.map(([s, e, l]) => [String(s + 1), String(e), l])), `annot rows ${JSON.stringify(rows)}`);

  // Delete, re-import each, find the same annotation.
  for (const f of [eaf, txt]) {
    await deleteSet(page);
    await page.setInputFiles('input[aria-label="Annotation files to import"]', f.path);
    await page.waitForFunction(() => window.__handseg.annotations().sets.length === 1);
    a = await annot(page);
    assert(JSON.stringify(flat(a.sets, 'annotator-1')) === JSON.stringify(EXPECTED), `re-imported ${f.name}: ${JSON.stringify(flat(a.sets, 'annotator-1'))}`);
  }

  // A malformed import names file:line and changes nothing.
  const before = JSON.stringify((await annot(page)).sets);
  const badName = '03_ex01-rad-001-grasp-su02@annotator-1_annot.txt';
  await page.setInputFiles('input[aria-label="Annotation files to import"]', [file(badName, '# interval annotation\n1 36 .rest\n37 oops .grasp\n')]);
  const err = page.locator('section.errors li code', { hasText: badName });
  await err.first().waitFor();
  const message = await err.first().textContent();
  assert(new RegExp(`^${badName.replace(/[.@]/g, '\\$&')}:3: `).test(message ?? ''), `error names file:line: ${message}`);
  await page.waitForTimeout(200);
  assert(JSON.stringify((await annot(page)).sets) === before, 'malformed import changed nothing');
  // A malformed .eaf dropped with a good file: nothing of the batch is taken.
  await page.setInputFiles('input[aria-label="Annotation files to import"]', [
    file('03_ex01-rad-001-grasp-su02.eaf', eaf.text.replace('</TIER>', '')), file('x@other_annot.txt', '1 240 .rest\n')]);
  await page.locator('section.errors li code', { hasText: '03_ex01-rad-001-grasp-su02.eaf:' }).first().waitFor();
  assert(JSON.stringify((await annot(page)).sets) === before, 'malformed batch changed nothing');
  await page.screenshot({ path: join(ARTIFACTS, 'annotate.png') });
});

test('a paired _annot.txt becomes the set "reference"; sets are renamed, duplicated and exported as JSON/CSV', async ({ page, url }) => {
  await openApp(page, url);
  await page.setInputFiles('input[aria-label="GraspDB14 files to add"]', [file(ID, graspTrialText(N)), file(ID.replace('.txt', '_annot.txt'), annotText(N))]);
  await page.waitForFunction(() => window.__handseg.annotations().sets.length === 1);
  let a = await annot(page);
  assert(a.sets[0].name === 'reference', `reference set ${a.sets[0].name}`);
  assert(JSON.stringify(flat(a.sets, 'reference')) === JSON.stringify(EXPECTED.map(([s, e], k) => [s, e, ['.rest', 'reach-closing', '.grasp', 'retract-opening', '.rest'][k]])),
    `reference intervals ${JSON.stringify(flat(a.sets, 'reference'))}`);
  // Duplicate, then rename the copy through the prompt (keyboard: type and Enter).
  await page.click('button[aria-label="Duplicate the annotation set"]');
  await page.waitForFunction(() => window.__handseg.annotations().sets.length === 2);
  await page.click('button[aria-label="Rename the annotation set…"]');
  await page.locator('dialog.ask input').fill('anna');
  await page.keyboard.press('Enter');
  await page.waitForFunction(() => window.__handseg.annotations().sets.some((s) => s.name === 'anna'));
  await saved(page);
  const json = await download(page, 'json');
  const doc = JSON.parse(json.text);
  assert(doc.format === 'handseg-annotations/1' && doc.sets.map((s) => s.annotator).join() === 'reference,anna', `json sets ${json.text.slice(0, 300)}`);
  const csv = await download(page, 'csv');
  assert(csv.text.includes('trial_id,annotator,source,label,start_frame,end_frame,start_s,end_s') && csv.text.includes(',anna,manual,.grasp,85,156,'), 'csv rows');
  // The library as _annot.txt: two files in a stored ZIP.
  await page.selectOption('select[aria-label="Export what"]', 'library');
  const zip = await download(page, 'graspdb14');
  assert(zip.name === 'handseg-annotations-annot.zip', `zip name ${zip.name}`);
  const names = [...zip.text.matchAll(/03_ex01[^\n]*?_annot\.txt/g)].map((m) => m[0]);
  assert(names.includes('03_ex01-rad-001-grasp-su02_annot.txt') && names.includes('03_ex01-rad-001-grasp-su02@anna_annot.txt'), `zip entries ${names}`);
  // JSON re-import replaces the sets of the same names (same ids) and changes nothing else.
  const ids = (await annot(page)).sets.map((s) => s.id).join();
  await page.setInputFiles('input[aria-label="Annotation files to import"]', json.path);
  await page.waitForFunction(() => window.__handseg.annotations().imports === 1 && window.__handseg.annotations().pendingWrites === 0);
  a = await annot(page);
  assert(a.sets.map((s) => s.id).join() === ids, 'same ids after re-import');
});

test('axe-core finds no serious or critical problem in the annotation editor', async ({ page, url }) => {
  await openApp(page, url);
  await page.setInputFiles('input[aria-label="GraspDB14 files to add"]', [file(ID, graspTrialText(N)), file(ID.replace('.txt', '_annot.txt'), annotText(N))]);
  await page.waitForFunction(() => window.__handseg.annotations().sets.length === 1);
  await page.evaluate(() => document.activeElement instanceof HTMLElement && document.activeElement.blur());
  await page.keyboard.press('n');
  await page.click('details.annot-details summary');
  const check = (where) => assertAxeClean(page, where);
  await check('editor');
  await page.keyboard.press('l');
  await page.locator('dialog.ask').waitFor();
  await check('label prompt');
  await page.keyboard.press('Escape');
  await page.keyboard.press('?');
  await page.locator('dialog.help').waitFor();
  const help = await page.textContent('dialog.help');
  assert(/Annotating/.test(help ?? '') && /boundary at the playhead/.test(help ?? '') && /Ctrl\+Z/.test(help ?? ''), 'help lists the annotation keys');
  await check('help overlay');
});

/** The intervals of set `name` as [start, end, label] rows, in both tabs' terms. */
const rowsOf = (a, name) => JSON.stringify(flat(a.sets, name));
/** True when every set tiles [0, n) (no set corrupted). */
const tiles = (a, n) => a.sets.every((s) => s.intervals.every((iv, i) => iv.startFrame === (i === 0 ? 0 : s.intervals[i - 1].endFrame) && iv.endFrame > iv.startFrame && iv.label)
  && s.intervals[s.intervals.length - 1]?.endFrame === n);

test('two tabs edit the same trial’s sets: live updates, a stale write re-applied on top, a clashing one kept as a copy', async ({ page, context, url }) => {
  // The edits of the read-only reference go to its copy "reference (edited)", which both tabs then edit.
  await openApp(page, url);
  await page.setInputFiles('input[aria-label="GraspDB14 files to add"]', [file(ID, graspTrialText(N)), file(ID.replace('.txt', '_annot.txt'), annotText(N))]);
  await page.waitForFunction((id) => window.__handseg.annotations().trialId === id && window.__handseg.annotations().sets.length === 1, ID);
  // The second tab can be made deaf to the first one's change notices (a tab that missed them: its next write is stale).
  const other = await context.newPage();
  const otherErrors = [];
  other.on('pageerror', (e) => otherErrors.push(e.message));
  other.on('console', (m) => { if (m.type() === 'error') otherErrors.push(m.text()); });
  await other.addInitScript(() => {
    window.__deaf = false;
    const Native = window.BroadcastChannel;
    window.BroadcastChannel = class extends Native {
      set onmessage(fn) { super.onmessage = fn && ((ev) => { if (!window.__deaf) fn.call(this, ev); }); }
      get onmessage() { return super.onmessage; }
    };
  });
  await openApp(other, url);
  await other.waitForFunction((id) => window.__handseg.annotations().trialId === id && window.__handseg.annotations().sets.length === 1, ID);
  for (const p of [page, other]) await p.evaluate(() => document.activeElement instanceof HTMLElement && document.activeElement.blur());
  const EDITED = 'reference (edited)';
  const starts = (a) => a.sets.find((s) => s.name === EDITED)?.intervals.map((iv) => iv.startFrame).join();
  const fileRows = rowsOf(await annot(page), 'reference');

  // Live: a boundary in each tab shows up in the other without a reload.
  await goTo(page, 20);
  await page.keyboard.press('Enter');
  await saved(page);
  await other.waitForFunction((n) => window.__handseg.annotations().sets.find((s) => s.name === n)?.intervals.some((iv) => iv.startFrame === 20), EDITED);
  await goTo(other, 120);
  await other.keyboard.press('Enter');
  await saved(other);
  await page.waitForFunction((n) => window.__handseg.annotations().sets.find((s) => s.name === n)?.intervals.some((iv) => iv.startFrame === 120), EDITED);
  assert(starts(await annot(page)) === '0,20,36,84,120,156,204', `live ${starts(await annot(page))}`);

  // Stale, not touching: the deaf tab's boundary is re-applied on top of the other tab's.
  await other.evaluate(() => { window.__deaf = true; });
  await goTo(page, 60);
  await page.keyboard.press('Enter');
  await saved(page);
  await goTo(other, 180);
  await other.keyboard.press('Enter');
  await saved(other);
  let b = await annot(other);
  assert(b.conflicts.merged === 1 && b.conflicts.copied === 0, `merged ${JSON.stringify(b.conflicts)}`);
  assert(starts(b) === '0,20,36,60,84,120,156,180,204', `merged in the stale tab ${starts(b)}`);
  await page.waitForFunction((n) => window.__handseg.annotations().sets.find((s) => s.name === n)?.intervals.some((iv) => iv.startFrame === 180), EDITED);

  // Stale and touching: both label the segment 60–84; the first write wins, the stale one becomes a copy.
  await goTo(page, 70);
  await page.keyboard.press('3');
  await saved(page);
  await goTo(other, 70);
  await other.keyboard.press('4');
  await saved(other);
  b = await annot(other);
  assert(b.conflicts.copied === 1, `copied ${JSON.stringify(b.conflicts)}`);
  const copy = b.sets.find((s) => /^reference \(edited\) \(conflict \d\d:\d\d:\d\d\)$/.test(s.name));
  // Key 4 sets the trial's own retraction label (its reference's `retract-opening`).
  assert(copy && copy.intervals.find((iv) => iv.startFrame === 60)?.label === 'retract-opening', `copy ${JSON.stringify(b.sets.map((s) => s.name))}`);
  assert(b.sets.find((s) => s.name === EDITED).intervals.find((iv) => iv.startFrame === 60)?.label === '.grasp', 'the stale tab shows the stored version');
  await page.waitForFunction(() => window.__handseg.annotations().sets.length === 3);

  // Reload both: both tabs' edits are there, the same in each, and every set tiles the trial.
  for (const p of [page, other]) {
    await p.reload();
    await p.waitForSelector('body[data-ready="true"]');
    await p.waitForFunction((id) => window.__handseg.annotations().trialId === id && window.__handseg.annotations().sets.length === 3, ID);
  }
  const [x, y] = [await annot(page), await annot(other)];
  assert(starts(x) === '0,20,36,60,84,120,156,180,204', `after reload ${starts(x)}`);
  assert(JSON.stringify(x.sets) === JSON.stringify(y.sets), 'both tabs show the same sets');
  assert(tiles(x, N) && tiles(y, N), 'no set corrupted');
  assert(rowsOf(x, copy.name) === JSON.stringify(copy.intervals.map((iv) => [iv.startFrame, iv.endFrame, iv.label])), 'the copy is stored');
  assert(rowsOf(x, 'reference') === fileRows && rowsOf(y, 'reference') === fileRows, 'the reference read from the file is unchanged in both tabs');
  assert(otherErrors.length === 0, `second tab errors: ${otherErrors.join('; ')}`);
  await other.close();
});

test('drag a boundary with the mouse: snaps to an automatic cut within 6 px and to whole frames; undo; persisted', async ({ page, url }) => {
  await openApp(page, url);
  await page.setInputFiles('input[aria-label="GraspDB14 files to add"]', [file(ID, graspTrialText(N)), file(ID.replace('.txt', '_annot.txt'), annotText(N))]);
  await page.waitForFunction((id) => window.__handseg.annotations().trialId === id && window.__handseg.annotations().sets.length === 1, ID);
  await page.waitForFunction(() => window.__handseg.seg().status === 'done' && window.__handseg.seg().cuts.length > 0, null, { timeout: 60000 });
  const cuts = (await page.evaluate(() => window.__handseg.seg())).cuts;
  await page.locator('.annot-lane').scrollIntoViewIfNeeded();
  const lane = await page.locator('.annot-lane').boundingBox();
  assert(lane && lane.width > 0, 'lane drawn');
  const pxPerFrame = lane.width / N;
  const xOf = (f) => lane.x + (f / N) * lane.width;
  // The lane can move down when a notice opens above it (the first edit of the reference):
  // each drag measures where it is now (the page scrolls rather than squeezing the views).
  let y = lane.y + lane.height / 2;
  const drag = async (fromFrame, toX) => {
    await page.locator('.annot-lane').scrollIntoViewIfNeeded();
    const box = await page.locator('.annot-lane').boundingBox();
    if (box) y = box.y + box.height / 2;
    await page.mouse.move(xOf(fromFrame), y);
    await page.mouse.down();
    await page.mouse.move((xOf(fromFrame) + toX) / 2, y, { steps: 3 });
    await page.mouse.move(toX, y, { steps: 3 });
    await page.mouse.up();
    await saved(page);
  };
  // The active set: the read-only reference until the first drag, then its copy "reference (edited)".
  const ref = async () => { const a = await annot(page); return a.sets.find((s) => s.id === a.activeId).intervals; };
  const before = await ref();

  // 1. To 4 px right of a cut (more than half a frame, so rounding alone would miss it): lands on the cut.
  const offsetPx = 4;
  assert(offsetPx / pxPerFrame > 0.5, `4 px is over half a frame (${pxPerFrame.toFixed(2)} px/frame)`);
  const k = before.findIndex((iv, i) => i > 0 && cuts.some((c) => c > before[i - 1].startFrame + 1 && c < iv.endFrame - 2 && c !== iv.startFrame));
  assert(k > 0, `a boundary with a cut in its range (cuts ${cuts})`);
  const cut = cuts.find((c) => c > before[k - 1].startFrame + 1 && c < before[k].endFrame - 2 && c !== before[k].startFrame);
  await drag(before[k].startFrame, xOf(cut) + offsetPx);
  let now = await ref();
  assert(now[k].startFrame === cut && now[k - 1].endFrame === cut, `boundary ${k} snapped to the cut ${cut}: ${now[k].startFrame}`);

  // 2. Another boundary to a point 0.3 frame past frame t, far from every cut: lands on frame t.
  const j = now.findIndex((iv, i) => i > 0 && i !== k && iv.endFrame - now[i - 1].startFrame > 12);
  const lo = now[j - 1].startFrame + 2, hi = now[j].endFrame - 2;
  let t = -1;
  for (let f = lo; f <= hi; f++) if (f !== now[j].startFrame && cuts.every((c) => Math.abs(c - (f + 0.3)) * pxPerFrame > 6)) { t = f; break; }
  assert(t >= 0, 'a frame away from the cuts');
  const was = now[j].startFrame;
  await drag(was, xOf(t + 0.3));
  now = await ref();
  assert(now[j].startFrame === t && Number.isInteger(now[j].startFrame), `boundary ${j} on the whole frame ${t}: ${now[j].startFrame}`);

  // 3. Undo brings the second drag back; reload keeps the first.
  await page.keyboard.press('Control+z');
  await saved(page);
  now = await ref();
  assert(now[j].startFrame === was && now[k].startFrame === cut, `undo: ${now[j].startFrame} (was ${was}), ${now[k].startFrame}`);
  await page.reload();
  await page.waitForSelector('body[data-ready="true"]');
  await page.waitForFunction((id) => window.__handseg.annotations().trialId === id && window.__handseg.annotations().sets.length === 2, ID);
  now = await ref();
  assert(now[k].startFrame === cut && now[j].startFrame === was, `after reload ${JSON.stringify(now.map((iv) => iv.startFrame))}`);

  // 4. The undo history survived the reload: redo re-applies the second drag; undo twice goes back to before both.
  await page.evaluate(() => document.activeElement instanceof HTMLElement && document.activeElement.blur());
  assert(await page.isEnabled('button[aria-label="Redo"]') && await page.isEnabled('button[aria-label="Undo"]'), 'undo and redo enabled after the reload');
  await page.keyboard.press('Control+Shift+z');
  now = await ref();
  assert(now[j].startFrame === t, `redo after reload: ${now[j].startFrame}`);
  await page.keyboard.press('Control+z');
  await page.keyboard.press('Control+z');
  await saved(page);
  assert(JSON.stringify(await ref()) === JSON.stringify(before), `two undos after reload give the imported reference: ${JSON.stringify((await ref()).map((iv) => iv.startFrame))}`);
});
