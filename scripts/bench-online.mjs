#!/usr/bin/env node
// `npm run bench:online`: the cost per incoming frame of the online
// update (forward kinematics + 15-D point + `OnlineSegmenter::push_point`) at 60 Hz over a
// 30-minute stream, in WASM under Node (wasm/src/api/bench.rs `BenchTrial.run_online`, `performance.now()`
// as the clock, the heap counted by the core's allocator, the linear memory size) next to
// the native `handseg bench-online` (release build) on the same stream: the real GraspDB14
// trials in ../shared looped with small perturbations (`bench::long_trial_angles`).
//   npm run bench:online [-- --minutes 30] [-- --method handseg,paper] [-- --no-native]
import { spawnSync } from 'node:child_process';
import { existsSync, readFileSync } from 'node:fs';
import { cpus, loadavg } from 'node:os';
import { basename, dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { argv, opt } from './cli-args.mjs';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const MINUTES = Number(opt('--minutes', '30'));
const METHODS = opt('--method', 'handseg,paper').split(',');
const RATE = 60;
const REAL = join(root, '..', 'shared', 'data', 'graspdb14');
const SOURCES = ['01_11_ex03-rad-004-grasp-su04.txt', '01_ex01-rad-002-grasp-su01.txt', '04_ex01-rad-045-grasp-su03.txt',
  '10_ex01-rad-003-grasp-su04.txt', '02_i_r_ex02-rad-021-grasp-su01.txt', '00_calib-rad-su01.txt'].map((f) => join(REAL, f));
if (!SOURCES.every(existsSync)) {
  console.log(`skipped: the online benchmark streams the real trials in ${REAL}, which is absent`);
  process.exit(0);
}
const pkg = process.env.HANDSEG_PKG ?? join(root, 'web', 'src', 'wasm', 'pkg');
const profile = existsSync(join(pkg, '.profile')) ? readFileSync(join(pkg, '.profile'), 'utf8').trim() : '?';
console.log(`machine: ${cpus().length} cores, ${cpus()[0]?.model ?? '?'}; load ${loadavg().map((l) => l.toFixed(1)).join(' ')}; Node ${process.version}; WASM profile ${profile}`);
console.log(`stream: ${MINUTES} min at ${RATE} Hz = ${MINUTES * RATE * 60} frames from ${SOURCES.length} real trials`);

const { BenchTrial, initSync } = await import(join(pkg, 'handseg.js'));
const wasm = initSync({ module: readFileSync(join(pkg, 'handseg_bg.wasm')) });
const frames = MINUTES * RATE * 60;
const trial = BenchTrial.build(SOURCES.map((f) => basename(f)), SOURCES.map((f) => readFileSync(f, 'utf8')), frames);

const mb = (b) => (b / 1048576).toFixed(1);
const rows = [];
for (const method of METHODS) {
  const heap0 = wasm.memory.buffer.byteLength;
  const r = JSON.parse(trial.run_online(JSON.stringify({ method }), RATE * 60));
  const heap = r.heap_live_bytes;
  rows.push({ where: 'WASM (Node)', method, r, mem: `heap ${mb(heap[0] ?? 0)} → ${mb(heap[heap.length - 1] ?? 0)} MB (min 1 → ${heap.length}); linear memory ${mb(heap0)} → ${mb(wasm.memory.buffer.byteLength)} MB` });
  if (!argv.includes('--no-native')) {
    const out = spawnSync('cargo', ['run', '--quiet', '--release', '--features', 'tools', '--bin', 'handseg', '--', 'bench-online', ...SOURCES, '--minutes', String(MINUTES), '--rate-hz', String(RATE), '--method', method, '--json'],
      { cwd: join(root, 'wasm'), encoding: 'utf8', maxBuffer: 64 << 20 });
    if (out.status !== 0) { process.stderr.write(out.stderr); process.exit(1); }
    const n = JSON.parse(out.stdout);
    const m = n.memory;
    rows.push({ where: 'native', method, r: n.report, mem: `heap ${(m[0]?.heap_live_mb ?? 0).toFixed(1)} → ${(m[m.length - 1]?.heap_live_mb ?? 0).toFixed(1)} MB (incl. the ${mb(frames * 23 * 8)} MB input); RSS ${(m[0]?.vm_rss_mb ?? 0).toFixed(1)} → ${(m[m.length - 1]?.vm_rss_mb ?? 0).toFixed(1)} MB` });
  }
}

console.log('\n| where | method | mean µs/frame | p99 µs | max ms | frames over 16.7 ms | minute 1 → last mean µs | segments | final delay median / p90 / max (frames) | memory |');
console.log('|---|---|---|---|---|---|---|---|---|---|');
for (const { where, method, r, mem } of rows) {
  const mins = r.minutes;
  console.log(`| ${where} | \`${method}\` | ${r.cost.mean_us.toFixed(1)} | ${r.cost.p99_us.toFixed(0)} | ${(r.cost.max_us / 1000).toFixed(1)} | ${r.over_period_frames} | ${mins[0]?.cost.mean_us.toFixed(1)} → ${mins[mins.length - 1]?.cost.mean_us.toFixed(1)} | ${r.segments} | ${r.final_delay_frames.join(' / ')} | ${mem} |`);
}
console.log('\nper minute (WASM, first method): minute, mean µs, p99 µs, max µs, heap MB');
const first = rows.find((x) => x.where.startsWith('WASM'));
if (first) {
  const heap = first.r.heap_live_bytes;
  for (const [i, m] of first.r.minutes.entries()) {
    if (i % 5 === 0 || i === first.r.minutes.length - 1) console.log(`  ${m.minute}\t${m.cost.mean_us.toFixed(1)}\t${m.cost.p99_us.toFixed(0)}\t${m.cost.max_us.toFixed(0)}\t${mb(heap[i] ?? 0)}`);
  }
}
