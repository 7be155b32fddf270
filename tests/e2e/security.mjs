// End-to-end tests of the app's confinement: the Content-Security-Policy of the build holds
// (no violation while a trial is read, shown and segmented in its worker's WASM), no
// eval in the bundle, no request leaves the app's origin, file names and labels from files
// are shown as text, and a blocked .wasm gives a readable message.
import { readFileSync, readdirSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { assert, strictPage, test } from './harness.mjs';
import { annotText, graspTrialText, openApp, row, trialText } from './fixtures.mjs';

const DIST = resolve('dist');
const file = (name, text) => ({ name, mimeType: 'text/plain', buffer: Buffer.from(text) });

test('the build carries a strict CSP and runs under it: read, show, segment', async ({ browser, url }) => {
  const html = readFileSync(join(DIST, 'index.html'), 'utf8');
  const meta = (/<meta http-equiv="Content-Security-Policy" content="([^"]+)"/.exec(html)?.[1] ?? '').replace(/&#39;/g, "'");
  for (const d of ["default-src 'self'", "script-src 'self' 'wasm-unsafe-eval'", "object-src 'none'", "style-src 'self'"]) {
    assert(meta.includes(d), `CSP has ${d}: ${meta}`);
  }
  assert(!/unsafe-inline|unsafe-eval'|\*/.test(meta.replace("'wasm-unsafe-eval'", '')), `no loosening: ${meta}`);
  const { page, errors, close } = await strictPage(browser);
  await openApp(page, url);
  const n = 600;
  await page.setInputFiles('input[type=file]', [file('03_ex01-rad-001-grasp-su02.txt', graspTrialText(n)),
    file('03_ex01-rad-001-grasp-su02_annot.txt', annotText(n))]);
  await page.waitForFunction((n) => window.__handseg.state().nFrames === n, n);
  // The worker segments the open trial in WASM and the SSSM image is drawn.
  await page.waitForFunction(() => window.__handseg.seg().segments.length > 0 && window.__handseg.seg().imagesDrawn > 0, null, { timeout: 30000 });
  const status = await page.textContent('header .status');
  assert(/core \d+\.\d+\.\d+|added/.test(status ?? ''), `status ${status}`);
  // Every page tab renders under the policy too.
  for (const tab of await page.locator('[role=tab]').all()) {
    await tab.click();
    await page.waitForTimeout(300);
  }
  const violations = await page.evaluate(() => window.__csp);
  assert(violations.length === 0, `CSP violations: ${violations.join(', ')}`);
  assert(errors.length === 0, `console errors under the CSP: ${errors.join(' | ')}`);
  await close();
});

test('the bundle holds no eval or new Function', async () => {
  const assets = join(DIST, 'assets');
  const js = readdirSync(assets).filter((f) => f.endsWith('.js'));
  assert(js.length >= 2, `bundled scripts: ${js.join(', ')}`);
  for (const f of js) {
    const text = readFileSync(join(assets, f), 'utf8');
    const hit = /\beval\s*\(|new\s+Function\s*\(|\bFunction\s*\(\s*["'`]|setTimeout\s*\(\s*["'`]/.exec(text);
    assert(!hit, `${f}: ${hit?.[0]} at ${hit?.index}`);
  }
});

test('every request stays on the app origin (demo, worker, WASM)', async ({ page, url }) => {
  const origin = new URL(url).origin;
  const foreign = [];
  const seen = [];
  page.on('request', (r) => {
    const u = r.url();
    seen.push(u);
    if (!u.startsWith(origin) && !u.startsWith('data:') && !u.startsWith('blob:')) foreign.push(u);
  });
  page.context().on('request', (r) => {
    const u = r.url();
    if (!u.startsWith(origin) && !u.startsWith('data:') && !u.startsWith('blob:')) foreign.push(u);
  });
  await openApp(page, url, { demo: true });
  await page.waitForFunction(() => window.__handseg.state().selectedId !== null, null, { timeout: 30000 });
  assert(seen.some((u) => u.endsWith('.wasm')), `the WASM was fetched: ${seen.filter((u) => !u.endsWith('.txt')).join(', ')}`);
  assert(foreign.length === 0, `requests to other origins: ${foreign.join(', ')}`);
});

test('hostile file names and labels are shown as text, never as HTML', async ({ browser, url }) => {
  const { page, errors, close } = await strictPage(browser);
  await openApp(page, url);
  const evil = '<img src=x onerror=window.__pwned=1>';
  const name = `${evil}.txt`;
  const label = '<img_src=x_onerror=window.__pwned=2>';
  const n = 120;
  const annot = `1 40 .rest\n41 80 ${label}\n81 ${n} .rest\n`;
  await page.setInputFiles('input[type=file]', [
    file(name, trialText(n)),
    file(`${evil}_annot.txt`, annot),
    file('<b onmouseover=alert(1)>broken.txt', trialText(20, { broken: 3 })),
  ]);
  await row(page, name).waitFor({ timeout: 15000 });
  await page.waitForFunction((n) => window.__handseg.state().nFrames === n, n);
  const rowText = await row(page, name).innerText();
  assert(rowText.includes(evil), `the name is shown literally: ${rowText}`);
  // The label is on the timeline's readout at a frame inside it.
  await page.evaluate(() => window.__handseg.seek(60));
  await page.waitForFunction((l) => document.querySelector('[role=slider]')?.getAttribute('aria-valuetext')?.includes(l), label, { timeout: 5000 });
  // The broken file's error names it as text.
  await page.waitForFunction(() => document.querySelector('section.errors')?.textContent?.includes('<b onmouseover=alert(1)>broken.txt'));
  const injected = await page.evaluate(() => ({
    imgs: [...document.querySelectorAll('#app img, #app b')].map((e) => e.outerHTML),
    pwned: window.__pwned ?? null,
  }));
  assert(injected.imgs.length === 0, `markup from a file became elements: ${injected.imgs.join(' ')}`);
  assert(injected.pwned === null, 'a handler from a file name ran');
  assert((await page.evaluate(() => window.__csp)).length === 0, 'no CSP violation either');
  assert(errors.length === 0, `console errors: ${errors.join(' | ')}`);
  await close();
});

test('a blocked .wasm gives a readable message instead of a blank page', async ({ page, url, errors }) => {
  await page.route('**/*.wasm', (r) => r.abort());
  await page.goto(`${url}?demo=off`);
  await page.waitForSelector('body[data-ready="failed"]', { timeout: 20000 });
  const text = await page.textContent('[role=alert]');
  assert(/could not start/.test(text ?? '') && /WASM core .*could not be loaded/.test(text ?? '') && /Reload/.test(text ?? ''), `message: ${text}`);
  // The failed fetch and the start failure are expected console errors here.
  assert(errors.every((e) => /could not|Failed to load|wasm|WASM|fetch/i.test(e)), `unexpected errors: ${errors.join(' | ')}`);
  errors.length = 0;
});
