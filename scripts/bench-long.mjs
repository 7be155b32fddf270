#!/usr/bin/env node
// `npm run bench:long`: a 30-minute recording (108 000 frames at 60 Hz)
// made by the synthetic generator (its trials back to back, one continuous clock), run
// through the built WASM core under Node as the browser's worker runs it: parse, joint
// positions, segmentation in row chunks (band search), one SSSM overview image; the
// populated-cell count is timed on its largest allowed size (COUNT_MAX_FRAMES). Prints
// text size, timings and the WASM linear memory after each stage (it never shrinks, so
// the last figure is the peak).
//   npm run bench:long [-- --minutes 30] [-- --minutes 10,30,60]
import { readFileSync } from 'node:fs';
import { join, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { performance } from 'node:perf_hooks';
import { loadavg, cpus } from 'node:os';
import { opt } from './cli-args.mjs';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const pkg = process.env.HANDSEG_PKG ?? join(root, 'web', 'src', 'wasm', 'pkg');
const minutesList = opt('--minutes', '30').split(',').map(Number);
const RATE_HZ = 60;
/** The reader's limit (graspdb14::MAX_TEXT_BYTES) and the app's (MAX_FILE_BYTES in web/src/pages/workbench/file-input.ts). */
const MAX_TEXT_BYTES = 64 * 1024 * 1024;
const COUNT_MAX_FRAMES = 12000;

const { TrialHandle, SynthPlan, WristMode, initSync } = await import(join(pkg, 'handseg.js'));
const wasm = initSync({ module: readFileSync(join(pkg, 'handseg_bg.wasm')) });
const mib = (b) => `${(b / 2 ** 20).toFixed(1)} MiB`;
const memory = () => wasm.memory.buffer.byteLength;

/** A GraspDB14 text of `frames` frames: generated trials back to back, timestamps continuous. */
function longText(frames) {
  const plan = new SynthPlan(10, 'both', 1n);
  const lines = [];
  for (let i = 0; lines.length < frames && i < plan.len(); i++) {
    const [, text] = plan.generate(i);
    for (const l of text.split('\n')) {
      if (!l.trim()) continue;
      const cols = l.trim().split(/\s+/);
      const t = lines.length / RATE_HZ;
      const h = 8 + Math.floor(t / 3600), m = Math.floor(t / 60) % 60, s = t % 60;
      lines.push(`2014 09 15 ${String(h).padStart(2, '0')} ${String(m).padStart(2, '0')} ${s.toFixed(5).padStart(8, '0')} ${cols.slice(6).join(' ')}`);
      if (lines.length >= frames) break;
    }
  }
  plan.free();
  return `${lines.join('\n')}\n`;
}

function time(label, fn, rows) {
  const t0 = performance.now();
  const out = fn();
  rows.push([label, performance.now() - t0, memory()]);
  return out;
}

console.log(`machine: ${cpus().length} cores, load ${loadavg().map((l) => l.toFixed(1)).join(' ')}; Node ${process.version}`);
for (const minutes of minutesList) {
  const frames = Math.round(minutes * 60 * RATE_HZ);
  const t0 = performance.now();
  const text = longText(frames);
  const bytes = Buffer.byteLength(text);
  console.log(`\n${minutes} min = ${frames} frames, ${mib(bytes)} of text (generated in ${((performance.now() - t0) / 1000).toFixed(1)} s); reader limit ${mib(MAX_TEXT_BYTES)} ≈ ${Math.floor(MAX_TEXT_BYTES / (bytes / frames))} frames`);
  if (bytes > MAX_TEXT_BYTES) {
    console.log('  over the reader limit: the app refuses the file with "larger than 64 MiB; not read"');
    continue;
  }
  const rows = [];
  const trial = time('parse (TrialHandle.parse)', () => TrialHandle.parse('long-ex01-rad-001-grasp-su01.txt', text), rows);
  const positions = time('joint positions (Float32 frame×25×3)', () => trial.joint_positions_mm(WristMode.Full), rows);
  const job = time('segment job set-up', () => trial.segment_job('{}'), rows);
  let chunks = 0;
  const tSeg = performance.now();
  let longest = 0;
  for (;;) {
    const c0 = performance.now();
    const done = job.step(256);
    longest = Math.max(longest, performance.now() - c0);
    chunks++;
    if (done) break;
  }
  rows.push([`segmentation (${chunks} chunks of 256 rows; longest ${longest.toFixed(0)} ms)`, performance.now() - tSeg, memory()]);
  const seg = time('finish', () => job.finish(), rows);
  const summary = JSON.parse(seg.summary_json());
  const image = time('SSSM overview image 512×512', () => seg.image(0, frames, 0, frames, 512, 512, 'paper'), rows);
  console.log(`  ${'stage'.padEnd(58)} ${'ms'.padStart(9)} ${'WASM memory'.padStart(12)}`);
  for (const [label, ms, mem] of rows) console.log(`  ${label.padEnd(58)} ${ms.toFixed(0).padStart(9)} ${mib(mem).padStart(12)}`);
  console.log(`  ${summary.segments?.length ?? '?'} segments; positions ${mib(positions.byteLength)} transferred to the page; image ${image.length} bytes`);
  seg.free();
  trial.free();
}

// The populated-cell count is O(n²): timed at its limit on a trial of that length.
{
  const text = longText(COUNT_MAX_FRAMES);
  const trial = TrialHandle.parse('count-ex01-rad-001-grasp-su01.txt', text);
  const job = trial.segment_job('{}');
  while (!job.step(1 << 20));
  const seg = job.finish();
  const t0 = performance.now();
  while (!seg.count_step(1 << 20));
  console.log(`\npopulated-cell count at COUNT_MAX_FRAMES = ${COUNT_MAX_FRAMES} frames: ${(performance.now() - t0).toFixed(0)} ms (O(n²): ${((performance.now() - t0) * (108000 / COUNT_MAX_FRAMES) ** 2 / 1000).toFixed(0)} s projected for 108 000 frames, hence not counted above the limit)`);
  seg.free();
  trial.free();
}
console.log(`\nWASM linear memory at the end (peak): ${mib(memory())}`);
