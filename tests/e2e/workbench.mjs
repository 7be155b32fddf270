// End-to-end tests of the workbench: library, 3D hand, timeline, demo, errors.
import { readFileSync, readdirSync, existsSync } from 'node:fs';
import { resolve } from 'node:path';
import { assert, assertAxeClean, test } from './harness.mjs';
import { annotText, NO_REAL, openApp, REAL_ANNOT, REAL_TRIAL, row, state, trialText } from './fixtures.mjs';

const REAL_ID = '01_11_ex03-rad-004-grasp-su04.txt';
const DEMO_DIR = resolve('data', 'demo');
const demoTrials = existsSync(DEMO_DIR) ? readdirSync(DEMO_DIR).filter((n) => n.endsWith('.txt') && !/_annot-?\.txt$/.test(n)) : [];
const file = (name, text) => ({ name, mimeType: 'text/plain', buffer: Buffer.from(text) });

test('uploading the real annotated trial lists its parsed metadata', async ({ page, url }) => {
  await openApp(page, url);
  await page.setInputFiles('input[type=file]', [REAL_TRIAL, REAL_ANNOT]);
  const r = row(page, REAL_ID);
  await r.waitFor();
  const cells = await r.locator('td').allInnerTexts();
  // name, set-up, subject, object, grasp, frames, duration, annotated
  assert(cells[1] === 'controlled', `set-up ${cells[1]}`);
  assert(cells[2] === '4', `subject ${cells[2]}`);
  assert(cells[3] === 'ball', `object ${cells[3]}`);
  assert(cells[4] === '11 power sphere', `grasp ${cells[4]}`);
  assert(cells[5] === '282', `frames ${cells[5]}`);
  assert(Number(cells[6]) > 4 && Number(cells[6]) < 5, `duration ${cells[6]}`);
  assert(cells[7] === 'yes', `annotated ${cells[7]}`);
  await page.waitForFunction((id) => window.__handseg.state().selectedId === id && window.__handseg.state().nFrames === 282, REAL_ID);
  // The annotation is on the timeline: frame 100 (0-based 99) is in the grasp (82–164).
  await page.evaluate(() => window.__handseg.seek(99));
  await page.waitForFunction(() => document.querySelector('[role=slider]')?.getAttribute('aria-valuetext')?.endsWith(', grasp'));
  const text = await page.getAttribute('[role=slider]', 'aria-valuetext');
  assert(/^frame 100, 1\.\d\d s, grasp$/.test(text ?? ''), `valuetext ${text}`);
  await page.screenshot({ path: 'tests/e2e/artifacts/real-trial.png' });
}, { skip: NO_REAL });

test('the WebGL canvas exists and draws the hand', async ({ page, url }) => {
  await openApp(page, url);
  await page.setInputFiles('input[type=file]', [file('03_ex01-rad-001-grasp-su02.txt', trialText(90))]);
  await page.waitForFunction(() => window.__handseg.state().selectedId === '03_ex01-rad-001-grasp-su02.txt' && window.__handseg.state().nFrames === 90);
  const gl = await page.evaluate(() => {
    const c = document.querySelector('canvas.hand-canvas');
    const ctx = c?.getContext('webgl2');
    return { exists: !!c, role: c?.getAttribute('role'), label: c?.getAttribute('aria-label'), context: !!ctx, lost: ctx?.isContextLost() ?? true,
      renderer: ctx ? String(ctx.getParameter(ctx.RENDERER)) : null };
  });
  assert(gl.exists && gl.context && !gl.lost, `webgl2 context ${JSON.stringify(gl)}`);
  assert(gl.role === 'img' && /3D hand/.test(gl.label ?? ''), `canvas a11y ${JSON.stringify(gl)}`);
  const s = await page.evaluate(() => window.__handseg.sample());
  assert(s && !s.contextLost, 'sample');
  assert(s.nonBackground > 0.01 * s.total, `non-background pixels ${s.nonBackground}/${s.total}`);
  assert(s.featurePixels > 30, `feature-point pixels ${s.featurePixels}`);
});

test('Space plays and the frame advances; keys step, jump and change speed', async ({ page, url }) => {
  await openApp(page, url);
  await page.setInputFiles('input[type=file]', [file('03_ex01-rad-001-grasp-su02.txt', trialText(240))]);
  await page.waitForFunction(() => window.__handseg.state().nFrames === 240);
  await page.locator('body').click({ position: { x: 5, y: 200 } }).catch(() => {});
  await page.keyboard.press('Space');
  await page.waitForFunction(() => window.__handseg.state().frame >= 15, null, { timeout: 5000 });
  let s = await state(page);
  assert(s.playing, 'playing after Space');
  await page.keyboard.press('Space');
  s = await state(page);
  assert(!s.playing, 'paused after second Space');
  await page.keyboard.press('Home');
  await page.keyboard.press('ArrowRight');
  assert((await state(page)).frame === 1, 'ArrowRight steps one frame');
  await page.keyboard.press('Shift+ArrowRight');
  assert((await state(page)).frame === 11, 'Shift+ArrowRight steps ten');
  await page.keyboard.press('End');
  assert((await state(page)).frame === 239, 'End goes to the last frame');
  await page.keyboard.press('+');
  assert((await state(page)).speed === 1.5, 'plus is faster');
  await page.keyboard.press('0');
  assert((await state(page)).speed === 1, 'zero resets speed');
  await page.waitForFunction(() => document.querySelector('.readout')?.textContent?.startsWith('Frame 240 / 240'));
  // Keys are ignored while typing in the filter.
  await page.fill('input[type=search]', '');
  await page.focus('input[type=search]');
  await page.keyboard.press('Home');
  await page.keyboard.type(' 03');
  s = await state(page);
  assert(!s.playing && s.frame === 239, `typing does not drive playback ${JSON.stringify(s)}`);
  assert((await page.inputValue('input[type=search]')) === ' 03', 'the field got the text');
});

test('scrubbing the timeline with the pointer seeks', async ({ page, url }) => {
  await openApp(page, url);
  await page.setInputFiles('input[type=file]', [file('03_ex01-rad-001-grasp-su02.txt', trialText(200))]);
  await page.waitForFunction(() => window.__handseg.state().nFrames === 200);
  const box = await page.locator('[role=slider]').boundingBox();
  assert(box, 'track box');
  await page.mouse.move(box.x + box.width * 0.25, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width * 0.75, box.y + box.height / 2, { steps: 5 });
  await page.mouse.up();
  await page.waitForFunction(() => Math.abs(window.__handseg.state().frame - 150) <= 1);
});

test('a reload keeps the library and the open trial', async ({ page, url }) => {
  await openApp(page, url);
  await page.setInputFiles('input[type=file]', [file('03_ex01-rad-001-grasp-su02.txt', trialText(60)),
    file('03_ex01-rad-001-grasp-su02_annot.txt', annotText(60))]);
  await row(page, '03_ex01-rad-001-grasp-su02.txt').waitFor();
  await page.waitForFunction(() => window.__handseg.state().selectedId === '03_ex01-rad-001-grasp-su02.txt');
  const before = (await state(page)).trials;
  await page.reload();
  await page.waitForSelector('body[data-ready="true"]');
  const s = await state(page);
  assert(s.trials === before, `trials after reload ${s.trials} vs ${before}`);
  assert(s.selectedId === '03_ex01-rad-001-grasp-su02.txt' && s.nFrames === 60, `open trial after reload ${JSON.stringify(s)}`);
  const ann = await row(page, '03_ex01-rad-001-grasp-su02.txt').locator('td.ann').innerText();
  assert(ann === 'yes', 'annotation kept');
});

test('a broken file shows an error naming file and line; the good file of the batch loads', async ({ page, url }) => {
  await openApp(page, url);
  await page.setInputFiles('input[type=file]', [
    file('05_ex01-rad-007-grasp-su01.txt', trialText(40, { broken: 3 })),
    file('06_ex01-rad-008-grasp-su01.txt', trialText(50)),
  ]);
  await row(page, '06_ex01-rad-008-grasp-su01.txt').waitFor();
  const errors = page.locator('section.errors li');
  await errors.first().waitFor();
  const text = await errors.allInnerTexts();
  assert(text.length === 1 && text[0].startsWith('05_ex01-rad-007-grasp-su01.txt:3:'), `errors ${JSON.stringify(text)}`);
  assert(await row(page, '05_ex01-rad-007-grasp-su01.txt').count() === 0, 'broken trial not listed');
  await page.screenshot({ path: 'tests/e2e/artifacts/broken-file.png' });
  await page.click('section.errors li button');
  assert(await page.locator('section.errors').isHidden(), 'error list dismissible');
});

test('drag and drop of several files adds them, pairing the annotation', async ({ page, url }) => {
  await openApp(page, url);
  const files = [
    { name: '07_ex01-rad-010-grasp-su05.txt', text: trialText(70) },
    { name: '07_ex01-rad-010-grasp-su05_annot.txt', text: annotText(70) },
    { name: '08_ex01-rad-011-grasp-su05.txt', text: trialText(80, { phase: 1 }) },
  ];
  const dt = await page.evaluateHandle((fs) => {
    const d = new DataTransfer();
    for (const f of fs) d.items.add(new File([f.text], f.name, { type: 'text/plain' }));
    return d;
  }, files);
  for (const type of ['dragenter', 'dragover', 'drop']) await page.dispatchEvent('main', type, { dataTransfer: dt });
  await row(page, '07_ex01-rad-010-grasp-su05.txt').waitFor();
  await row(page, '08_ex01-rad-011-grasp-su05.txt').waitFor();
  assert(await row(page, '07_ex01-rad-010-grasp-su05.txt').locator('td.ann').innerText() === 'yes', 'annotation paired');
  assert(await row(page, '08_ex01-rad-011-grasp-su05.txt').locator('td.ann').innerText() === 'no', 'other trial unannotated');
  assert(await page.locator('.drop-overlay').isHidden(), 'overlay hidden after drop');
  // An annotation arriving later is paired with the stored trial.
  await page.setInputFiles('input[type=file]', [file('08_ex01-rad-011-grasp-su05_annot.txt', annotText(80))]);
  await page.waitForFunction(() => document.querySelector('tr[data-id="08_ex01-rad-011-grasp-su05.txt"] td.ann')?.textContent === 'yes');
});

test('filter, sort and delete with undo', async ({ page, url }) => {
  await openApp(page, url);
  await page.setInputFiles('input[type=file]', [
    file('01_ex01-rad-001-grasp-su81.txt', trialText(30)),
    file('04_ex01-rad-002-grasp-su82.txt', trialText(90)),
  ]);
  await row(page, '04_ex01-rad-002-grasp-su82.txt').waitFor();
  await page.fill('input[type=search]', 'mug su82');
  await page.waitForFunction(() => document.querySelectorAll('table.trials tbody tr').length === 1);
  assert(await row(page, '04_ex01-rad-002-grasp-su82.txt').count() === 1, 'filter by text');
  await page.fill('input[type=search]', 'grasp-su8');
  await page.click('th button:has-text("Frames")');
  await page.click('th button:has-text("Frames")');
  const ids = await page.locator('table.trials tbody tr').evaluateAll((rs) => rs.map((r) => r.getAttribute('data-id')));
  assert(ids[0] === '04_ex01-rad-002-grasp-su82.txt' && ids.at(-1) === '01_ex01-rad-001-grasp-su81.txt', `sorted desc ${ids}`);
  assert(await page.getAttribute('th:has(button:has-text("Frames"))', 'aria-sort') === 'descending', 'aria-sort');
  await page.click('button[aria-label="Delete 04_ex01-rad-002-grasp-su82.txt"]');
  await page.waitForFunction(() => !document.querySelector('tr[data-id="04_ex01-rad-002-grasp-su82.txt"]'));
  await page.click('.notices button:has-text("Undo")');
  await row(page, '04_ex01-rad-002-grasp-su82.txt').waitFor();
  await page.click('button[aria-label="Delete 01_ex01-rad-001-grasp-su81.txt"]');
  await page.waitForFunction(() => !document.querySelector('tr[data-id="01_ex01-rad-001-grasp-su81.txt"]'));
  await page.reload();
  await page.waitForSelector('body[data-ready="true"]');
  assert(await row(page, '01_ex01-rad-001-grasp-su81.txt').count() === 0, 'deletion survives a reload');
  assert(await row(page, '04_ex01-rad-002-grasp-su82.txt').count() === 1, 'undone deletion survives a reload');
});

test('notices stack: two deletions keep both Undo buttons; closing one leaves the other', async ({ page, url }) => {
  await openApp(page, url);
  const names = ['01_ex01-rad-001-grasp-su91.txt', '01_ex01-rad-002-grasp-su92.txt'];
  await page.setInputFiles('input[type=file]', names.map((n, i) => file(n, trialText(40 + 10 * i))));
  for (const n of names) await row(page, n).waitFor();
  for (const n of names) {
    await page.click(`button[aria-label="Delete ${n}"]`);
    await page.waitForFunction((id) => !document.querySelector(`tr[data-id="${id}"]`), n);
  }
  const undo = page.locator('.notice', { hasText: 'Deleted' });
  assert(await undo.count() === 2, `two deletion notices, ${await undo.count()} shown`);
  // The first deletion's Undo still works after the second deletion's notice arrived.
  await undo.filter({ hasText: names[0] }).getByRole('button', { name: 'Undo' }).click();
  await row(page, names[0]).waitFor();
  assert(await row(page, names[1]).count() === 0, 'only the first deletion is undone');
  await page.locator('.notice', { hasText: names[1] }).getByRole('button', { name: 'Close this notice' }).click();
  assert(await page.locator('.notice').count() === 0, 'no notice left');
});

test('the demo library is loaded on first start', async ({ page, url }) => {
  await openApp(page, url, { demo: true });
  const s = await state(page);
  assert(s.trials === demoTrials.length, `demo trials ${s.trials}, expected ${demoTrials.length}`);
  for (const id of demoTrials) assert(await row(page, id).count() === 1, `demo trial ${id} listed`);
  assert(s.selectedId !== null && s.nFrames > 0, 'a demo trial is open');
  const px = await page.evaluate(() => window.__handseg.sample());
  assert(px && px.featurePixels > 30, 'the demo hand is drawn');
  await page.screenshot({ path: 'tests/e2e/artifacts/demo-first-start.png' });
  // Deleting everything and reloading does not bring the demo back; "Reload demo" does.
  for (const id of demoTrials) await page.click(`button[aria-label="Delete ${id}"]`);
  await page.waitForFunction(() => document.querySelectorAll('table.trials tbody tr').length === 0);
  await page.reload();
  await page.waitForSelector('body[data-ready="true"]');
  assert((await state(page)).trials === 0, 'demo not re-added after the user removed it');
  await page.click('button:has-text("Reload demo")');
  await page.waitForFunction((n) => window.__handseg.state().trials === n, demoTrials.length);
}, { skip: demoTrials.length === 0 ? 'data/demo/ holds no trials' : null });

test('without WebGL the app says so and the library still works', async ({ page, url }) => {
  await page.addInitScript(() => {
    const orig = HTMLCanvasElement.prototype.getContext;
    HTMLCanvasElement.prototype.getContext = function (type, ...rest) {
      return /webgl/.test(String(type)) ? null : orig.call(this, type, ...rest);
    };
  });
  await openApp(page, url);
  await page.locator('.no-webgl').waitFor();
  assert(/WebGL2/.test(await page.locator('.no-webgl').innerText()), 'message names WebGL');
  await page.setInputFiles('input[type=file]', [file('03_ex01-rad-001-grasp-su02.txt', trialText(30))]);
  await row(page, '03_ex01-rad-001-grasp-su02.txt').waitFor();
  await page.waitForFunction(() => window.__handseg.state().nFrames === 30);
  await page.keyboard.press('End');
  assert((await state(page)).frame === 29, 'timeline works without WebGL');
});

test('the help overlay lists the shortcuts', async ({ page, url }) => {
  await openApp(page, url);
  await page.keyboard.press('?');
  await page.locator('dialog.help').waitFor();
  const rows = await page.locator('dialog.help tr').count();
  assert(rows >= 10, `help rows ${rows}`);
  await page.keyboard.press('Escape');
  await page.waitForFunction(() => !document.querySelector('dialog.help')?.open);
});

test('a crashed compute worker is replaced, the user is told, and the trial reopens', async ({ page, url, errors }) => {
  await openApp(page, url);
  await page.setInputFiles('input[type=file]', [file('03_ex01-rad-001-grasp-su02.txt', trialText(50))]);
  await page.waitForFunction(() => window.__handseg.state().nFrames === 50);
  const [worker] = page.workers();
  assert(worker, 'a worker runs');
  await worker.evaluate(() => { setTimeout(() => { throw new Error('simulated crash'); }); });
  await page.waitForFunction(() => window.__handseg.state().workerRestarts === 1);
  await page.locator('.notice.warn').waitFor();
  assert(/restarted/.test(await page.locator('.notice.warn').innerText()), 'the user is told');
  // The new worker holds the re-sent trial (a wrist-mode change needs it) and parses new files.
  // The app re-opens the trial in the new worker asynchronously (and seeks to frame 0 when it
  // has), so each attempt seeks mid-trial, where the wrist is bent, then toggles the mode.
  let answered = false;
  for (const mode of ['Fixed root', 'Full wrist', 'Fixed root']) {
    // Seek again while the reopened trial is not there yet (a seek then clamps to frame 0).
    await page.waitForFunction(() => {
      if (window.__handseg.state().frame !== 25) window.__handseg.seek(25);
      return window.__handseg.state().frame === 25;
    }, null, { timeout: 30_000 });
    const before = await page.evaluate(() => window.__handseg.sample().featurePixels);
    await page.click(`button:has-text("${mode}")`);
    answered = await page.waitForFunction((b) => window.__handseg.state().frame === 25 && window.__handseg.sample().featurePixels !== b, before, { timeout: 15_000 })
      .then(() => true, () => false);
    if (answered) break;
  }
  assert(answered, 'the new worker answers a wrist-mode change');
  assert(await page.locator('section.errors').isHidden(), 'no error after the restart');
  await page.setInputFiles('input[type=file]', [file('06_ex01-rad-002-grasp-su02.txt', trialText(20))]);
  await row(page, '06_ex01-rad-002-grasp-su02.txt').waitFor();
  await page.waitForFunction(() => window.__handseg.state().nFrames === 20);
  // The simulated crash itself is the only console error allowed here.
  const unexpected = errors.filter((e) => !/simulated crash/.test(e));
  errors.length = 0;
  errors.push(...unexpected);
});

test('axe-core finds no serious or critical accessibility problem', async ({ page, url }) => {
  await openApp(page, url);
  await page.setInputFiles('input[type=file]', [file('03_ex01-rad-001-grasp-su02.txt', trialText(60)),
    file('03_ex01-rad-001-grasp-su02_annot.txt', annotText(60)), file('09_ex01-rad-001-grasp-su02.txt', trialText(5, { broken: 2 }))]);
  await page.locator('section.errors li').first().waitFor();
  const check = (where) => assertAxeClean(page, where);
  await check('main screen');
  // axe reports an aria-label on a plain element only while the element is empty; every such
  // element of the page (hidden or not) gets a role that may be named.
  const unnamed = await page.evaluate(() => [...document.querySelectorAll('p[aria-label], span[aria-label], div[aria-label]')]
    .filter((el) => !el.hasAttribute('role')).map((el) => `${el.tagName.toLowerCase()}.${el.className}`));
  assert(unnamed.length === 0, `aria-label without a role on ${unnamed.join(', ')}`);
  await page.keyboard.press('?');
  await page.locator('dialog.help').waitFor();
  await check('help overlay');
});
