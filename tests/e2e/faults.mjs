// End-to-end: workers that run out of memory inside the WASM core. A test
// arms the hook `__handsegExhaustMemory` in a worker's global scope; the worker's next
// request then reserves 1 GiB blocks until the core's linear memory cannot grow (4 GiB),
// the allocator fails and the instance aborts (`unreachable`) — a real failed allocation,
// untouched pages, so it takes no RAM and well under a second. Each test checks that the
// worker is replaced, the user is told which job was lost, and the app works afterwards.
import { existsSync, readdirSync } from 'node:fs';
import { resolve } from 'node:path';
import { assert, test } from './harness.mjs';
import { annotText, openApp, state, trialText } from './fixtures.mjs';

const file = (name, text) => ({ name, mimeType: 'text/plain', buffer: Buffer.from(text) });
const ARM = { chunkMib: 1024, maxChunks: 8 };
const DEMO_DIR = resolve('data', 'demo');
const NO_DEMO = existsSync(DEMO_DIR) && readdirSync(DEMO_DIR).some((n) => /_ex03-/.test(n)) ? null : 'data/demo is absent';

/** Arms the out-of-memory hook in `worker`. */
function arm(worker) {
  return worker.evaluate((a) => { self.__handsegExhaustMemory = a; }, ARM);
}

/** The newest notice's text once one matching `re` shows. */
async function noticeMatching(page, re) {
  await page.waitForFunction((src) => [...document.querySelectorAll('.notice')].some((n) => new RegExp(src).test(n.textContent ?? '')), re.source, { timeout: 30_000 });
  return page.evaluate((src) => [...document.querySelectorAll('.notice')].map((n) => n.textContent ?? '').find((t) => new RegExp(src).test(t)), re.source);
}

/** Workers started after `before` (a set of playwright Worker objects). */
function newWorkers(page, before) {
  return page.workers().filter((w) => !before.has(w));
}

test('out of memory in the workbench worker: replaced, the lost job named, segmentation works again', async ({ page, url }) => {
  await openApp(page, url);
  await page.setInputFiles('input[type=file]', [file('03_ex01-rad-001-grasp-su02.txt', trialText(90))]);
  await page.waitForFunction(() => window.__handseg.state().nFrames === 90 && window.__handseg.seg().status === 'done');
  const [worker] = page.workers();
  assert(worker, 'the compute worker runs');
  await arm(worker);
  const t0 = Date.now();
  await page.fill('input[name=radius]', '5.5');
  await page.press('input[name=radius]', 'Enter');
  await page.waitForFunction(() => window.__handseg.state().workerRestarts === 1, null, { timeout: 30_000 });
  const text = await noticeMatching(page, /compute worker stopped/);
  console.log(`    notice after ${Date.now() - t0} ms: ${text}`);
  assert(/unreachable/.test(text) && /out of memory: [\d,]+ MiB/.test(text), `names the failure: ${text}`);
  assert(/Lost: [^.]+\(open trial 03_ex01-rad-001-grasp-su02\.txt\)/.test(text), `names the lost job: ${text}`);
  // The replacement reopens the trial and segments it with the new R.
  await page.waitForFunction(() => window.__handseg.seg().status === 'done' && window.__handseg.seg().params.radiusConstMm === 5.5, null, { timeout: 30_000 });
  assert((await state(page)).nFrames === 90, 'the trial is open again');
  await page.setInputFiles('input[type=file]', [file('06_ex01-rad-002-grasp-su02.txt', trialText(40))]);
  await page.waitForFunction(() => window.__handseg.state().nFrames === 40 && window.__handseg.seg().status === 'done');
  assert(await page.locator('section.errors').isHidden(), 'no error after the restart');
});

test('out of memory in the Compare page’s worker: replaced, the lost analysis named, Recompute works', async ({ page, url }) => {
  await openApp(page, url);
  await page.setInputFiles('input[type=file]', [file('03_ex01-rad-001-grasp-su02.txt', trialText(120)), file('03_ex01-rad-001-grasp-su02_annot.txt', annotText(120))]);
  await page.waitForFunction(() => window.__handseg.state().nFrames === 120);
  const before = new Set(page.workers());
  await page.getByRole('tab', { name: 'Compare' }).click();
  await page.waitForSelector('.compare[data-status=done]', { timeout: 60_000 });
  const [analysis] = newWorkers(page, before);
  assert(analysis, 'the Compare page has a worker of its own');
  await arm(analysis);
  await page.getByRole('button', { name: 'Recompute' }).click();
  await page.waitForSelector('.compare[data-status=error]', { timeout: 30_000 });
  const text = await noticeMatching(page, /Compare page's worker stopped/);
  console.log(`    notice: ${text}`);
  assert(/Lost: analysing 03_ex01-rad-001-grasp-su02\.txt/.test(text) && /out of memory/.test(text), `names the lost job: ${text}`);
  assert((await state(page)).workerRestarts === 0, 'the workbench worker is untouched');
  await page.getByRole('button', { name: 'Recompute' }).click();
  await page.waitForSelector('.compare[data-status=done]', { timeout: 60_000 });
  assert(await page.locator('tr[data-method=handseg] button.interval').count() >= 1, 'the tracks are back');
});

test('out of memory in a clustering worker: replaced, the lost run named, the next run completes', async ({ page, url }) => {
  await openApp(page, url, { demo: true });
  await page.waitForFunction(() => window.__handseg.state().trials > 20, null, { timeout: 60_000 });
  // Before the page is shown: showing it starts the pool's first worker (it chooses the sets).
  const before = new Set(page.workers());
  await page.getByRole('tab', { name: 'Clustering' }).click();
  const run = async () => {
    await page.getByRole('button', { name: 'Cluster', exact: true }).click();
    await page.waitForFunction(() => /clustered in|failed/.test(document.querySelector('.cluster-status')?.textContent ?? ''), null, { timeout: 180_000 });
    return page.locator('.cluster-status').textContent();
  };
  assert(/clustered in/.test(await run()), 'the first run completes');
  const pool = newWorkers(page, before);
  assert(pool.length >= 1, `${pool.length} clustering workers`);
  await arm(pool[0]);
  const failed = await run();
  assert(/^failed: .*out of memory/.test(failed ?? ''), `status: ${failed}`);
  const text = await noticeMatching(page, /clustering worker stopped/);
  console.log(`    notice: ${text}`);
  assert(/Lost: clustering \d+ trials in \d+ sets?\./.test(text), `names the lost run: ${text}`);
  const again = await run();
  assert(/clustered in/.test(again ?? ''), `the next run completes: ${again}`);
  assert(await page.locator('table.cluster-matrix button.cell').count() > 0, 'the matrix is back');
}, { skip: NO_DEMO });
