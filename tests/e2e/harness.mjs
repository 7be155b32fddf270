// A small end-to-end harness over playwright-core and Debian's chromium (nothing downloads a
// browser). Each test gets a fresh browser context (its own IndexedDB) and a page whose
// console errors and page errors fail the test. Ends with `N passed, N failed, N skipped`.
import { createServer } from 'node:http';
import { createReadStream, existsSync, statSync, mkdirSync } from 'node:fs';
import { extname, join, normalize, resolve } from 'node:path';
import { chromium } from 'playwright-core';

const MIME = {
  '.html': 'text/html; charset=utf-8', '.js': 'text/javascript', '.mjs': 'text/javascript',
  '.css': 'text/css', '.wasm': 'application/wasm', '.json': 'application/json',
  '.txt': 'text/plain; charset=utf-8', '.svg': 'image/svg+xml', '.png': 'image/png',
};

/** Serves `dir` on 127.0.0.1 at a free port; resolves with { url, close }. */
export function serve(dir) {
  const base = resolve(dir);
  const server = createServer((req, res) => {
    const path = decodeURIComponent(new URL(req.url ?? '/', 'http://x').pathname);
    let file = normalize(join(base, path));
    if (!file.startsWith(base)) { res.writeHead(403).end(); return; }
    if (existsSync(file) && statSync(file).isDirectory()) file = join(file, 'index.html');
    if (!existsSync(file)) { res.writeHead(404).end('not found'); return; }
    res.writeHead(200, { 'content-type': MIME[extname(file)] ?? 'application/octet-stream' });
    createReadStream(file).pipe(res);
  });
  return new Promise((ok) => server.listen(0, '127.0.0.1', () => {
    const { port } = /** @type {import('node:net').AddressInfo} */ (server.address());
    ok({ url: `http://127.0.0.1:${port}/`, close: () => server.close() });
  }));
}

const tests = [];
/** Registers a test: fn({ page, context, url, browser }). */
export function test(name, fn, { skip = null } = {}) {
  tests.push({ name, fn, skip });
}

export const ARTIFACTS = resolve('tests/e2e/artifacts');

/** Runs the registered tests against the built app in `dist/`. */
export async function runAll({ dist = 'dist' } = {}) {
  if (!existsSync(join(dist, 'index.html'))) {
    console.error(`e2e: ${dist}/index.html missing — run \`npm run build\` first`);
    console.log(`0 passed, 1 failed`);
    process.exit(1);
  }
  mkdirSync(ARTIFACTS, { recursive: true });
  const { url, close } = await serve(dist);
  const browser = await chromium.launch({
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
    headless: true,
    args: ['--no-sandbox', '--disable-background-networking', '--disable-component-update',
      '--no-first-run', '--disable-sync', '--disable-quic', '--enable-unsafe-swiftshader',
      '--use-angle=swiftshader', '--ignore-gpu-blocklist'],
  });
  let passed = 0, failed = 0, skipped = 0;
  for (const t of tests) {
    if (t.skip) { skipped++; console.log(`  - ${t.name} (skipped: ${t.skip})`); continue; }
    // bypassCSP: tests inject axe-core with addScriptTag (an inline script); the build's
    // CSP itself is tested in strict contexts of their own (security.mjs, strictPage).
    const context = await browser.newContext({ acceptDownloads: true, bypassCSP: true });
    const page = await context.newPage();
    const errors = [];
    const logs = [];
    page.on('console', (m) => {
      logs.push(`[${m.type()}] ${m.text()}`);
      if (m.type() === 'error') errors.push(m.text());
    });
    page.on('pageerror', (e) => errors.push(`pageerror: ${e.message}`));
    const t0 = Date.now();
    try {
      await t.fn({ page, context, url, browser, errors });
      if (errors.length) throw new Error(`console errors:\n    ${errors.join('\n    ')}`);
      passed++;
      console.log(`  ✓ ${t.name} (${Date.now() - t0} ms)`);
    } catch (e) {
      failed++;
      console.log(`  ✗ ${t.name}\n    ${String(e?.stack ?? e).split('\n').slice(0, 6).join('\n    ')}`);
      if (logs.length) console.log(`    page log:\n      ${logs.slice(-20).join('\n      ')}`);
      await page.screenshot({ path: join(ARTIFACTS, `${t.name.replace(/\W+/g, '_')}.png`) }).catch(() => {});
    }
    await context.close();
  }
  await browser.close();
  close();
  console.log(`${passed} passed, ${failed} failed, ${skipped} skipped`);
  process.exit(failed ? 1 : 0);
}

/**
 * A page in a context that enforces the build's Content-Security-Policy (the default test
 * contexts bypass it), with its console errors, page errors and CSP violations collected.
 */
export async function strictPage(browser) {
  const context = await browser.newContext({ acceptDownloads: true });
  const page = await context.newPage();
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(`pageerror: ${e.message}`));
  await page.addInitScript(() => {
    window.__csp = [];
    document.addEventListener('securitypolicyviolation', (e) => window.__csp.push(`${e.violatedDirective} ${e.blockedURI}`));
  });
  return { page, context, errors, close: () => context.close() };
}

/** Throws with `message` unless `cond`. */
export function assert(cond, message) {
  if (!cond) throw new Error(`assertion failed: ${message}`);
}
