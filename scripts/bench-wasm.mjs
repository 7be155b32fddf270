#!/usr/bin/env node
// One WASM benchmark measurement (called by scripts/bench.mjs, one fresh process per row so
// linear memory starts empty): loads the built core under Node, builds the long trial from
// the given GraspDB14 trials and runs `tools::bench::bench_run` through wasm/src/api/bench.rs `BenchTrial.run`.
// Prints one JSON line: the fastest of --repeat runs, its heap peak (largest of the runs)
// and the WASM linear memory size after the runs.
//   node scripts/bench-wasm.mjs --frames N --search band|kd-tree|brute-force [--repeat K]
//        [--params JSON] TRIAL.txt…
import { readFileSync } from 'node:fs';
import { basename, dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const pkg = process.env.HANDSEG_PKG ?? join(root, 'web', 'src', 'wasm', 'pkg');
const { BenchTrial, initSync } = await import(join(pkg, 'handseg.js'));

const args = process.argv.slice(2);
const opt = (name, fallback) => {
  const k = args.indexOf(name);
  if (k < 0) return fallback;
  const v = args[k + 1];
  args.splice(k, 2);
  return v;
};
const frames = Number(opt('--frames', '1000'));
const search = opt('--search', 'band');
const repeat = Math.max(1, Number(opt('--repeat', '1')));
const params = opt('--params', '{}');
const files = args;

const exports = initSync({ module: readFileSync(join(pkg, 'handseg_bg.wasm')) });
const trial = BenchTrial.build(files.map((f) => basename(f)), files.map((f) => readFileSync(f, 'utf8')), frames);
let best = null;
let peak = 0;
for (let k = 0; k < repeat; k++) {
  const row = JSON.parse(trial.run(search, params));
  peak = Math.max(peak, row.peak_bytes);
  if (!best || row.total_ms < best.total_ms) best = row;
}
best.peak_bytes = peak;
best.memory_bytes = exports.memory.buffer.byteLength;
console.log(JSON.stringify(best));
