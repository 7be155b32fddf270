#!/usr/bin/env node
// `npm run bench`: the segmentation pipeline timed stage by stage, natively
// (`handseg bench --json`, release build) and in WASM under Node (the same `bench::bench_run`
// through wasm/src/api/bench.rs `BenchTrial.run`, with `performance.now()` as its clock; one fresh Node
// process per row, scripts/bench-wasm.mjs). Long trials are the real GraspDB14 trials in
// ../shared concatenated (`bench::long_trial_angles`). Prints the machine, one table and the
// performance goals with what was reached.
//
//   npm run bench [-- --quick] [-- --frames 300,1000 --search band] [-- --compare [earlier|fixed-radius|short-off]]
// --compare: also a variant of the `handseg` preset on the band search, measured in turn with the
// default in the same run, and the ratio of their times: `earlier` (the default) without border
// candidates, border refinement, the agreed and the short still parts (docs/method.md §8); `fixed-radius` with R
// as given instead of adapted to the trial (docs/method.md §4); `short-off` without the short still
// parts (docs/method.md §4 step 4).
// Each row is the fastest of K runs (K falls with the trial length) after a warm-up: V8
// compiles WASM in tiers, so the first calls of a new instance are slower than later ones.
import { execFileSync, spawnSync } from 'node:child_process';
import { existsSync, readFileSync } from 'node:fs';
import { cpus, loadavg, totalmem } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { argv, opt } from './cli-args.mjs';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const crate = join(root, 'wasm');
const quick = argv.includes('--quick');
const FRAMES = opt('--frames', quick ? '300,1000,10000' : '300,1000,2000,10000,20000,50000,100000').split(',').map(Number);
const SEARCHES = opt('--search', 'band,kd-tree,brute-force').split(',');
/** Full neighbour lists are O(n²) in time and memory: not beyond this length. */
const MAX_FULL = Number(opt('--max-full-frames', quick ? '2000' : '10000'));
/** The variants `--compare` can measure: as the CLI's options (native) and as `Params` JSON (WASM). */
const VARIANTS = {
  earlier: {
    what: 'the earlier preset (border candidates, refinement, agreed and short still parts off)',
    args: ['--border-candidates', 'off', '--refine', '0', '--keep-agreed', '0', '--short-agreed', '0'],
    params: '{"border_candidates":false,"refine_frames":0,"keep_agreed_frames":0,"short_agreed_frames":0}',
  },
  'fixed-radius': {
    what: 'R fixed at 4.25 mm (not adapted to the trial)',
    args: ['--radius-adapt', '0'],
    params: '{"radius_adapt_gain":0}',
  },
  'short-off': {
    what: 'without the short still parts',
    args: ['--short-agreed', '0'],
    params: '{"short_agreed_frames":0}',
  },
};
const compareArg = opt('--compare', undefined);
/** The variant `--compare` names (`earlier` when it names none), or null without `--compare`. */
const compareName = !argv.includes('--compare') ? null : compareArg && !compareArg.startsWith('--') ? compareArg : 'earlier';
const VARIANT = compareName === null ? null : VARIANTS[compareName];
if (compareName !== null && !VARIANT) {
  console.error(`--compare: unknown variant '${compareName}' (${Object.keys(VARIANTS).join(', ')})`);
  process.exit(2);
}

const REAL = join(root, '..', 'shared', 'data', 'graspdb14');
const SOURCES = ['01_11_ex03-rad-004-grasp-su04.txt', '01_ex01-rad-002-grasp-su01.txt', '04_ex01-rad-045-grasp-su03.txt',
  '10_ex01-rad-003-grasp-su04.txt'].map((f) => join(REAL, f));
if (!SOURCES.every(existsSync)) {
  console.log(`skipped: the benchmark builds its long trials from the real trials in ${REAL}, which is absent`);
  process.exit(0);
}

function repeats(frames, search) {
  if (search !== 'band') return frames >= 10000 ? 1 : frames >= 2000 ? 3 : 10;
  return frames >= 50000 ? 3 : frames >= 10000 ? 5 : 20;
}

function sh(cmd, args, opts = {}) {
  const r = spawnSync(cmd, args, { cwd: root, encoding: 'utf8', maxBuffer: 64 << 20, ...opts });
  if (r.status !== 0) {
    process.stderr.write(r.stderr ?? '');
    throw new Error(`${cmd} ${args.join(' ')} exited with ${r.status}`);
  }
  return r.stdout;
}

// --- the machine -------------------------------------------------------------------------
const cpuinfo = existsSync('/proc/cpuinfo') ? readFileSync('/proc/cpuinfo', 'utf8') : '';
const model = /^model name\s*:\s*(.+)$/m.exec(cpuinfo)?.[1] ?? cpus()[0]?.model ?? 'unknown';
const nproc = (() => { try { return execFileSync('nproc', { encoding: 'utf8' }).trim(); } catch { return String(cpus().length); } })();
const rustc = (() => { try { return execFileSync('rustc', ['--version'], { encoding: 'utf8' }).trim(); } catch { return 'rustc ?'; } })();
console.log(`machine: ${nproc} cores (nproc), ${model}, ${(totalmem() / 2 ** 30).toFixed(0)} GiB; load ${loadavg().map((l) => l.toFixed(1)).join(' ')}`);
console.log(`native: ${rustc}, release (lto); WASM: Node ${process.version} (V8 ${process.versions.v8}), wasm32-unknown-unknown release`);

// --- builds --------------------------------------------------------------------------------
console.log('building: cargo build --release --features tools --bin handseg; node wasm/build-wasm.mjs');
sh('cargo', ['build', '--release', '--features', 'tools', '--bin', 'handseg', '--quiet'], { cwd: crate, stdio: ['ignore', 'inherit', 'inherit'] });
sh('node', ['wasm/build-wasm.mjs'], { stdio: ['ignore', 'ignore', 'inherit'] });
const bin = join(crate, 'target', 'release', 'handseg');

// --- measurements --------------------------------------------------------------------------
/** One row natively and in WASM; `variant` one of VARIANTS, or null for the default parameters. */
function measure(frames, search, k, variant) {
  const native = JSON.parse(sh(bin, ['bench', '--json', '--frames', String(frames), '--search', search,
    '--repeat', String(k), '--max-full-frames', String(frames), ...(variant?.args ?? []), ...SOURCES]))[0];
  const wasm = JSON.parse(sh('node', [join(root, 'scripts', 'bench-wasm.mjs'), '--frames', String(frames),
    '--search', search, '--repeat', String(k), ...(variant ? ['--params', variant.params] : []), ...SOURCES]).trim().split('\n').at(-1));
  if (native.segments !== wasm.segments) throw new Error(`${frames} ${search}: native ${native.segments} segments, WASM ${wasm.segments}`);
  return { native, wasm };
}
const rows = [];
const compared = [];
for (const frames of FRAMES) {
  for (const search of SEARCHES) {
    if (search !== 'band' && frames > MAX_FULL) continue;
    const k = repeats(frames, search);
    const { native, wasm } = measure(frames, search, k, null);
    rows.push({ frames, search, k, native, wasm });
    process.stderr.write(`  ${frames} ${search}: native ${native.total_ms.toFixed(1)} ms, WASM ${wasm.total_ms.toFixed(1)} ms\n`);
    if (VARIANT && search === 'band') {
      const other = measure(frames, search, k, VARIANT);
      compared.push({ frames, k, now: { native, wasm }, other });
      process.stderr.write(`  ${frames} ${search}, ${compareName}: native ${other.native.total_ms.toFixed(1)} ms, WASM ${other.wasm.total_ms.toFixed(1)} ms\n`);
    }
  }
}

// --- the table -----------------------------------------------------------------------------
const ms = (v) => (v >= 100 ? v.toFixed(0) : v >= 10 ? v.toFixed(1) : v.toFixed(2));
const mb = (b) => (b / 1e6).toFixed(1);
const pair = (n, w) => `${ms(n)} / ${ms(w)}`;
/** Growth of the time per doubling of frames from the previous row of the same search. */
const growth = (r, which) => {
  const prev = rows.filter((p) => p.search === r.search && p.frames < r.frames).at(-1);
  if (!prev) return '–';
  return (r[which].total_ms / prev[which].total_ms) ** (1 / Math.log2(r.frames / prev.frames));
};
const head = ['frames', 'search', 'runs', 'features ms N / W', 'neighbours ms N / W', 'row runs ms N / W', 'segments ms N / W',
  'total ms N', 'total ms W', 'W / N', '×/doubling N', '×/doubling W', 'peak MB N', 'peak MB W', 'segs'];
const body = rows.map((r) => [r.frames.toLocaleString('en-US').replace(/,/g, ' '), r.search, String(r.k),
  pair(r.native.features_ms, r.wasm.features_ms), pair(r.native.neighbours_ms, r.wasm.neighbours_ms),
  pair(r.native.runs_ms, r.wasm.runs_ms), pair(r.native.segments_ms, r.wasm.segments_ms),
  ms(r.native.total_ms), ms(r.wasm.total_ms), (r.wasm.total_ms / r.native.total_ms).toFixed(2),
  typeof growth(r, 'native') === 'number' ? growth(r, 'native').toFixed(2) : growth(r, 'native'),
  typeof growth(r, 'wasm') === 'number' ? growth(r, 'wasm').toFixed(2) : growth(r, 'wasm'),
  mb(r.native.peak_bytes), mb(r.wasm.peak_bytes), String(r.native.segments)]);
const widths = head.map((h, c) => Math.max(h.length, ...body.map((b) => b[c].length)));
const line = (cells) => `| ${cells.map((c, i) => (i < 2 ? c.padEnd(widths[i]) : c.padStart(widths[i]))).join(' | ')} |`;
console.log('');
console.log(line(head));
console.log(`|${widths.map((w, i) => (i < 2 ? ':' + '-'.repeat(w + 1) : '-'.repeat(w + 1) + ':')).join('|')}|`);
for (const b of body) console.log(line(b));
console.log('');
console.log('N = native, W = WASM under Node. ×/doubling: (t / t_prev)^(1 / log2(n / n_prev)) against the previous');
console.log('length of the same search. Peak = heap high-water mark during the run above what was live before');
console.log('(counting allocator, natively and in WASM); WASM linear memory after the run in the notes below.');

// --- goals --------------------------------------------------------------------------------
const band = rows.filter((r) => r.search === 'band');
const at = (n) => band.find((r) => r.frames === n);
const notes = [];
const r1k = at(1000);
if (r1k) notes.push(`1 000 frames end to end in WASM: ${ms(r1k.wasm.total_ms)} ms (goal: well under 16.7 ms, one 60 Hz frame)`);
const ratios = band.map((r) => r.wasm.total_ms / r.native.total_ms);
if (ratios.length) notes.push(`WASM / native (band): ${Math.min(...ratios).toFixed(2)}–${Math.max(...ratios).toFixed(2)} (goal: within 2)`);
const doublings = band.map((r) => growth(r, 'wasm')).filter((g) => typeof g === 'number');
if (doublings.length) notes.push(`time per doubling of frames (band, WASM): ${Math.min(...doublings).toFixed(2)}–${Math.max(...doublings).toFixed(2)} (goal: at most about 2.2)`);
const r100k = at(100000);
if (r100k) notes.push(`peak memory at 100 000 frames: native ${mb(r100k.native.peak_bytes)} MB, WASM ${mb(r100k.wasm.peak_bytes)} MB heap, ${mb(r100k.wasm.memory_bytes)} MB linear memory (goal: under 512 MB)`);
const full = rows.filter((r) => r.search !== 'band' && r.frames === Math.max(...rows.filter((q) => q.search !== 'band').map((q) => q.frames)));
for (const f of full) {
  const b = at(f.frames);
  if (b) notes.push(`${f.frames} frames: ${f.search} ${ms(f.native.total_ms)} ms native vs band ${ms(b.native.total_ms)} ms (${(f.native.total_ms / b.native.total_ms).toFixed(0)}× slower), same ${b.native.segments} segments`);
}
for (const n of notes) console.log(`- ${n}`);

// --- the default against a variant (--compare) ------------------------------------------------
if (compared.length) {
  console.log('');
  console.log(`\`handseg\` against ${VARIANT.what}, band search, total ms:`);
  console.log('');
  console.log('| frames | runs | default N | variant N | ratio N | default W | variant W | ratio W | segs default / variant |');
  console.log('|---:|---:|---:|---:|---:|---:|---:|---:|---:|');
  for (const c of compared) {
    const rn = c.now.native.total_ms / c.other.native.total_ms;
    const rw = c.now.wasm.total_ms / c.other.wasm.total_ms;
    console.log(`| ${c.frames.toLocaleString('en-US').replace(/,/g, ' ')} | ${c.k} | ${ms(c.now.native.total_ms)} | ${ms(c.other.native.total_ms)} | ${rn.toFixed(2)} | `
      + `${ms(c.now.wasm.total_ms)} | ${ms(c.other.wasm.total_ms)} | ${rw.toFixed(2)} | ${c.now.native.segments} / ${c.other.native.segments} |`);
  }
}
