// A small end-to-end harness over playwright-core and Debian's chromium (nothing downloads a
// browser). Each test gets a fresh browser context (its own IndexedDB) and a page whose
// console errors, page errors and Content-Security-Policy violations fail the test: the app
// is served with the build's own CSP (its meta tag, and the same policy as a header so the
// workers run under it too) and no context bypasses it; axe-core is evaluated through the
// DevTools protocol (`injectAxe`), which the policy does not govern. Ends with
// `N passed, N failed, N skipped`.
import { createServer } from 'node:http';
import { createReadStream, existsSync, statSync, mkdirSync, readFileSync } from 'node:fs';
import { extname, join, normalize, resolve } from 'node:path';
import { chromium } from 'playwright-core';

const MIME = {
  '.html': 'text/html; charset=utf-8', '.js': 'text/javascript', '.mjs': 'text/javascript',
  '.css': 'text/css', '.wasm': 'application/wasm', '.json': 'application/json',
  '.txt': 'text/plain; charset=utf-8', '.svg': 'image/svg+xml', '.png': 'image/png',
};

/** The Content-Security-Policy of the built `index.html` in `dir` (its meta tag), or null. */
export function buildCsp(dir) {
  const index = join(resolve(dir), 'index.html');
  if (!existsSync(index)) return null;
  const m = /<meta http-equiv="Content-Security-Policy" content="([^"]+)"/.exec(readFileSync(index, 'utf8'));
  return m ? m[1].replace(/&#39;/g, "'").replace(/&quot;/g, '"') : null;
}

/** Serves `dir` on 127.0.0.1 at a free port, every response under the build's CSP; resolves with { url, close }. */
export function serve(dir) {
  const base = resolve(dir);
  const policy = buildCsp(dir);
  const server = createServer((req, res) => {
    const path = decodeURIComponent(new URL(req.url ?? '/', 'http://x').pathname);
    let file = normalize(join(base, path));
    if (!file.startsWith(base)) { res.writeHead(403).end(); return; }
    if (existsSync(file) && statSync(file).isDirectory()) file = join(file, 'index.html');
    if (!existsSync(file)) { res.writeHead(404).end('not found'); return; }
    res.writeHead(200, { 'content-type': MIME[extname(file)] ?? 'application/octet-stream', ...(policy ? { 'content-security-policy': policy } : {}) });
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
  const launch = () => chromium.launch({
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
    headless: true,
    args: ['--no-sandbox', '--disable-background-networking', '--disable-component-update',
      '--no-first-run', '--disable-sync', '--disable-quic', '--enable-unsafe-swiftshader',
      '--use-angle=swiftshader', '--ignore-gpu-blocklist'],
  });
  let browser = await launch();
  let passed = 0, failed = 0, skipped = 0;
  // One line per failed test, and per test that failed once and passed when run again,
  // repeated after the run so a truncated log still names them.
  const failures = [];
  const flaky = [];
  // E2E_ONLY=<regular expression> runs only the tests whose names match (while iterating).
  const only = process.env.E2E_ONLY ? new RegExp(process.env.E2E_ONLY) : null;
  for (const t of tests) {
    if (only && !only.test(t.name)) continue;
    if (t.skip) { skipped++; console.log(`  - ${t.name} (skipped: ${t.skip})`); continue; }
    if (!browser.isConnected()) {
      console.log('  (the browser had gone: started again)');
      browser = await launch();
    }
    // A test that fails is run once more in a fresh context: it passes only if that run
    // passes, and it is then reported as flaky with its first error.
    const first = await runOne(t, browser, url);
    const result = first.ok ? first : await runOne(t, browser, url, 'second run');
    if (result.ok) {
      passed++;
      if (!first.ok) flaky.push(`flaky: ${t.name} — failed once: ${first.message}`);
    } else {
      failed++;
      failures.push(`failed: ${t.name} — ${result.message}`);
    }
  }
  await browser.close();
  close();
  for (const line of [...flaky, ...failures]) console.log(line);
  console.log(`${passed} passed, ${failed} failed, ${skipped} skipped`);
  process.exit(failed ? 1 : 0);
}

/**
 * Runs one test in a fresh browser context and resolves with `{ ok, message }` (the first
 * line of its error). A failure prints its stack, the page's last log lines and a screenshot
 * in `tests/e2e/artifacts/`.
 */
async function runOne(t, browser, url, attempt = '') {
  const label = attempt ? `${t.name} (${attempt})` : t.name;
  let context;
  try {
    context = await browser.newContext({ acceptDownloads: true });
  } catch (e) {
    console.log(`  ✗ ${label}\n    no browser context: ${e?.message ?? e}`);
    return { ok: false, message: `no browser context: ${String(e?.message ?? e).split('\n')[0]}` };
  }
  const csp = await reportCsp(context);
  const page = await context.newPage();
  const errors = [];
  const logs = [];
  page.on('console', (m) => {
    logs.push(`[${m.type()}] ${m.text()}`);
    if (m.type() === 'error') errors.push(m.text());
  });
  page.on('pageerror', (e) => errors.push(`pageerror: ${e.message}`));
  const t0 = Date.now();
  let result;
  try {
    await t.fn({ page, context, url, browser, errors });
    if (csp.length) throw new Error(`Content-Security-Policy violations:\n    ${csp.join('\n    ')}`);
    if (errors.length) throw new Error(`console errors:\n    ${errors.join('\n    ')}`);
    console.log(`  ✓ ${label} (${Date.now() - t0} ms)`);
    result = { ok: true, message: '' };
  } catch (e) {
    console.log(`  ✗ ${label}\n    ${String(e?.stack ?? e).split('\n').slice(0, 6).join('\n    ')}`);
    if (logs.length) console.log(`    page log:\n      ${logs.slice(-20).join('\n      ')}`);
    await page.screenshot({ path: join(ARTIFACTS, `${t.name.replace(/\W+/g, '_')}.png`) }).catch(() => {});
    result = { ok: false, message: String(e?.message ?? e).split('\n').filter(Boolean)[0] ?? '' };
  }
  await context.close().catch(() => {});
  return result;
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

/**
 * Collects the CSP violations of every page of `context` (document `securitypolicyviolation`
 * events, and the browser's "Refused to …" reports of the pages and their workers).
 */
async function reportCsp(context) {
  const found = [];
  await context.exposeBinding('__e2eCspViolation', (_source, text) => { found.push(text); });
  await context.addInitScript(() => {
    document.addEventListener('securitypolicyviolation', (e) => {
      window.__e2eCspViolation(`${e.violatedDirective} blocked ${e.blockedURI || '(inline)'} at ${e.sourceFile}:${e.lineNumber}`);
    });
  });
  context.on('console', (m) => {
    if (/Content Security Policy/i.test(m.text())) found.push(m.text());
  });
  return found;
}

const AXE = resolve('node_modules', 'axe-core', 'axe.min.js');

/**
 * Makes axe-core available in `page` (once per document): evaluated over the DevTools
 * protocol, so the page's CSP stays in force and is not loosened for the check.
 */
export async function injectAxe(page) {
  if (await page.evaluate(() => 'axe' in window)) return;
  await page.evaluate(readFileSync(AXE, 'utf8'));
}

/** The current document's serious and critical axe-core findings, one line each. */
export async function axeFindings(page) {
  await injectAxe(page);
  return page.evaluate(async () => {
    const r = await window.axe.run(document, { resultTypes: ['violations'] });
    return r.violations.filter((v) => v.impact === 'serious' || v.impact === 'critical')
      .map((v) => `${v.impact} ${v.id}: ${v.nodes.slice(0, 3).map((n) => n.target.join(' ')).join(', ')}`);
  });
}

/** Fails, naming `where`, on any serious or critical axe-core finding in the current document. */
export async function assertAxeClean(page, where) {
  const res = await axeFindings(page);
  assert(res.length === 0, `${where}:\n      ${res.join('\n      ')}`);
}

/** Throws with `message` unless `cond`. */
export function assert(cond, message) {
  if (!cond) throw new Error(`assertion failed: ${message}`);
}
