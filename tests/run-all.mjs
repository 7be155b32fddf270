#!/usr/bin/env node
// Runs every test suite of handseg — Rust (cargo test), unit (vitest), end-to-end (headless
// Chromium) — after building what they need, and ends with one line
// `N passed, N failed, N skipped` summed over all suites. Exit code 1 when anything failed.
import { spawn } from 'node:child_process';
import { mkdtempSync, readFileSync, existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const totals = { passed: 0, failed: 0, skipped: 0 };
const report = [];
/** `suite: test — first line of its error`, printed again under the summary so a log cut in
 * the middle still names what failed. */
const failures = [];
/** e2e tests that failed once and passed on their second run (`tests/e2e/harness.mjs`). */
const flaky = [];
const firstLine = (text) => String(text ?? '').trim().split('\n')[0].slice(0, 300);

/** Runs a command, echoing its output, and resolves with { code, out }. */
function run(cmd, args, env = {}) {
  return new Promise((resolve) => {
    const child = spawn(cmd, args, { cwd: root, env: { ...process.env, ...env } });
    let out = '';
    const tee = (stream, sink) => stream.on('data', (d) => { out += d; sink.write(d); });
    tee(child.stdout, process.stdout);
    tee(child.stderr, process.stderr);
    child.on('error', (e) => resolve({ code: 127, out: out + String(e) }));
    child.on('close', (code) => resolve({ code: code ?? 1, out }));
  });
}

function record(suite, passed, failed, skipped, seconds, note = '') {
  totals.passed += passed;
  totals.failed += failed;
  totals.skipped += skipped;
  report.push(`${suite.padEnd(6)} ${passed} passed, ${failed} failed, ${skipped} skipped (${seconds.toFixed(0)} s)${note}`);
}

async function suite(name, fn) {
  const t0 = Date.now();
  console.log(`\n===== ${name} =====`);
  try {
    await fn((p, f, s, note) => record(name, p, f, s, (Date.now() - t0) / 1000, note));
  } catch (e) {
    console.error(e);
    record(name, 0, 1, 0, (Date.now() - t0) / 1000, ` — ${e.message}`);
    failures.push(`${name}: ${firstLine(e.message)}`);
  }
}

await suite('rust', async (done) => {
  const { code, out } = await run('cargo', ['test', '--manifest-path', 'wasm/Cargo.toml', '--', '--show-output'],
    { CARGO_TERM_COLOR: 'never' });
  let p = 0, f = 0, s = 0;
  for (const m of out.matchAll(/test result: \w+\. (\d+) passed; (\d+) failed; (\d+) ignored/g)) {
    p += +m[1]; f += +m[2]; s += +m[3];
  }
  // A test without ../shared prints `skipped: …` (shown through --show-output) and returns:
  // count it as skipped, not passed.
  const skips = (out.match(/^skipped: /gm) ?? []).length;
  p -= skips; s += skips;
  for (const m of out.matchAll(/^test (\S+) \.\.\. FAILED$/gm)) {
    const name = m[1].split('::').at(-1);
    const panic = out.match(new RegExp(`---- \\S*${name} stdout ----[\\s\\S]*?panicked at [^\\n]*\\n([^\\n]*)`));
    failures.push(`rust: ${m[1]} — ${firstLine(panic?.[1] ?? 'see its output above')}`);
  }
  if (code !== 0 && f === 0) f = 1; // did not compile, or a harness crashed
  done(p, f, s);
});

await suite('build', async (done) => {
  const wasm = await run('node', ['wasm/build-wasm.mjs']);
  if (wasm.code !== 0) throw new Error('wasm build failed');
  const vite = await run('npx', ['vite', 'build', '--config', 'web/vite.config.ts', '--logLevel', 'warn']);
  if (vite.code !== 0) throw new Error('vite build failed');
  const tsc = await run('npx', ['tsc', '-p', 'web/tsconfig.json', '--noEmit']);
  if (tsc.code !== 0) throw new Error('type check failed');
  done(1, 0, 0, ' (wasm + vite build + tsc)');
});

await suite('unit', async (done) => {
  const json = join(mkdtempSync(join(tmpdir(), 'handseg-vitest-')), 'result.json');
  const { code } = await run('npx', ['vitest', 'run', '--config', 'web/vite.config.ts',
    '--reporter=default', '--reporter=json', `--outputFile.json=${json}`]);
  if (!existsSync(json)) throw new Error(`vitest wrote no result (exit ${code})`);
  const r = JSON.parse(readFileSync(json, 'utf8'));
  const skipped = (r.numPendingTests ?? 0) + (r.numTodoTests ?? 0);
  let failed = r.numFailedTests + (r.numFailedTestSuites ?? 0);
  if (code !== 0 && failed === 0) failed = 1;
  for (const file of r.testResults ?? []) {
    const failedTests = (file.assertionResults ?? []).filter((a) => a.status === 'failed');
    for (const a of failedTests) failures.push(`unit: ${a.fullName} — ${firstLine(a.failureMessages?.[0])}`);
    if (file.status === 'failed' && !failedTests.length) failures.push(`unit: ${file.name} — ${firstLine(file.message)}`);
  }
  done(r.numPassedTests, failed, skipped);
});

await suite('e2e', async (done) => {
  const { code, out } = await run('node', ['tests/e2e/run.mjs']);
  const lines = [...out.matchAll(/^(\d+) passed, (\d+) failed(?:, (\d+) skipped)?$/gm)];
  const last = lines.at(-1);
  if (!last) throw new Error(`e2e printed no summary (exit ${code})`);
  let f = +last[2];
  if (code !== 0 && f === 0) f = 1;
  for (const m of out.matchAll(/^failed: (.*)$/gm)) failures.push(`e2e: ${m[1]}`);
  for (const m of out.matchAll(/^flaky: (.*)$/gm)) flaky.push(`e2e: ${m[1]}`);
  done(+last[1], f, +(last[3] ?? 0));
});

console.log('\n===== summary =====');
for (const line of report) console.log(line);
if (flaky.length) console.log(`passed on a second run:\n  ${flaky.join('\n  ')}`);
if (failures.length) console.log(`failed:\n  ${failures.join('\n  ')}`);
console.log(`${totals.passed} passed, ${totals.failed} failed, ${totals.skipped} skipped`);
process.exit(totals.failed ? 1 : 0);
