#!/usr/bin/env node
// `npm run bench:cluster:browser` (in a real browser): the Clustering page
// itself under headless chromium (playwright-core, Debian's chromium, as the e2e tests) on
// the generated controlled database — the trials added through the page's file input, then
// the page's *Cluster* button for one person's excerpt (55 trials), the excerpt of all people
// (550) and all 1 250 trials (one set per person), area and path, on the page's default pool
// (navigator.hardwareConcurrency workers). Prints the page's own status line (wall time,
// segmenting and pairs) per run. Needs the built app (`npm run build`) and the database
// (`npm run bench:cluster` generates it into wasm/target/bench-cluster-db).
//
//   node scripts/bench-cluster-browser.mjs [--db DIR] [--dist DIR] [--inputs person,excerpt,all]
import { existsSync, readdirSync } from 'node:fs';
import { cpus, loadavg } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { serve } from '../tests/e2e/harness.mjs';
import { opt } from './cli-args.mjs';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const db = opt('--db', join(root, 'wasm', 'target', 'bench-cluster-db'));
const dist = opt('--dist', join(root, 'dist'));
const inputs = opt('--inputs', 'person,excerpt,all').split(',');
if (!existsSync(join(dist, 'index.html'))) throw new Error(`${dist}/index.html missing: run \`npm run build\` first`);
const files = readdirSync(db).filter((f) => /_ex03-.*\.txt$/.test(f)).sort().map((f) => join(db, f));
if (files.length === 0) throw new Error(`no controlled trials in ${db}: run \`npm run bench:cluster\` once to generate them`);

const load = () => loadavg().map((l) => l.toFixed(1)).join(' ');
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium', headless: true,
  args: ['--no-sandbox', '--disable-background-networking', '--disable-component-update', '--no-first-run', '--disable-sync'],
});
console.log(`machine: ${cpus().length} × ${cpus()[0]?.model ?? 'cpu'}, load ${load()}; ${browser.version()} headless`);
const { url, close } = await serve(dist);
const page = await (await browser.newContext()).newPage();
page.on('pageerror', (e) => console.error(`page error: ${e.message}`));
await page.goto(`${url}?demo=off`);
await page.waitForSelector('body[data-ready="true"]', { timeout: 60_000 });
const t0 = Date.now();
await page.setInputFiles('input[aria-label="GraspDB14 files to add"]', files);
const nTrials = files.filter((f) => !f.endsWith('_annot.txt')).length;
await page.waitForFunction((n) => window.__handseg.state().trials === n, nTrials, { timeout: 900_000, polling: 500 });
console.log(`added ${nTrials} trials (${files.length} files) through the file input in ${((Date.now() - t0) / 1000).toFixed(1)} s`);
await page.getByRole('tab', { name: 'Clustering' }).click();
const form = page.locator('form.cluster-form');
const workers = await form.locator('input[name="workers"]').inputValue();
console.log(`\n| input | criterion | page status (workers: ${workers}) | wall s |\n|---|---|---|---:|`);
for (const input of inputs) {
  await form.locator('input[name="excerpt"]').setChecked(input !== 'all');
  const subject = form.locator('select[name="subject"]');
  const first = await subject.locator('option').nth(1).getAttribute('value');
  await subject.selectOption(input === 'person' ? String(first) : '');
  for (const criterion of ['area', 'path']) {
    await form.locator('select[name="criterion"]').selectOption(criterion);
    const before = await page.locator('.cluster-status').textContent();
    await page.getByRole('button', { name: 'Cluster', exact: true }).click();
    await page.waitForFunction((prev) => {
      const s = document.querySelector('.cluster-status')?.textContent ?? '';
      return s !== prev && /clustered in|failed|cancelled/.test(s);
    }, before, { timeout: 1_800_000, polling: 200 });
    const status = (await page.locator('.cluster-status').textContent()) ?? '';
    const wall = /clustered in ([\d.]+) s/.exec(status)?.[1] ?? '–';
    console.log(`| ${input} | ${criterion} | ${status} | ${wall} |`);
  }
}
console.log(`\nload at the end: ${load()}`);
await browser.close();
close();
