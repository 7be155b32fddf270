#!/usr/bin/env node
// `npm run bench:peers` (docs/benchmarks.md): handseg's methods, the baselines and the Python peers on
// the same trials and the same features, scored by the one scorer (`handseg score`).
//
//   npm run bench:peers                 the full run; writes bench/results/
//   npm run bench:peers:smoke           a few trials, no tuning, nothing written to results
//   node bench/run.mjs --out DIR        results elsewhere
//   node bench/run.mjs --all            every generated trial instead of every 4th (slow)
//
// Steps (bench/README.md): build handseg (release) → create bench/.venv from the pinned
// bench/requirements.txt (once) → generate the synthetic trials into a temp dir with fixed
// seeds → reference lines and our methods' predictions (`handseg predict`, one process per
// method and set) → the trials' features (`handseg features --json [--stacked]`) → tune the
// peers' free parameters on a separate generated tuning set (scored by `handseg score`) →
// the peers (bench/peers.py, one process per configuration and set) → one predictions file
// with a meta line → `handseg score` → table (markdown) and JSON.
import { execFileSync, spawnSync } from 'node:child_process';
import { createHash } from 'node:crypto';
import { existsSync, mkdirSync, mkdtempSync, readdirSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { cpus, loadavg, tmpdir, totalmem } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { argv, opt } from '../scripts/cli-args.mjs';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const bench = join(root, 'bench');
const smoke = argv.includes('--smoke');
const outDir = opt('--out', smoke ? null : join(bench, 'results'));
const keep = argv.includes('--keep');
const all = argv.includes('--all');

/** The data (stated in the README and in the meta line). */
/** The synthetic set: every 4th trial of the sorted 400 (100: 38 uncontrolled, 62 controlled,
 * both people) keeps a full run near 10 minutes on 2 shared cores; `--all` takes all 400. */
const SYNTH = { subjects: 2, setup: 'both', seed: 7, every: all ? 1 : 4 };
const TUNING = { subjects: 1, setup: 'both', seed: 1001, every: 10 };
const REAL_DIR = join(root, '..', 'shared', 'data', 'graspdb14');
const REAL = ['01_11_ex03-rad-004-grasp-su04.txt'];
/** Our methods, with the labels they get in the table. */
const OURS = [
  ['paper', ['--method', 'paper']],
  ['paper-nr', ['--method', 'paper-nr']],
  ['handseg', ['--method', 'handseg']],
  ['voegele', ['--method', 'voegele']],
  ['voegele-2017', ['--method', 'voegele', '--voegele-growth', 'triangle']],
  ['speed', ['--method', 'speed']],
];
/** Tuning grids (chosen by mean covering on the tuning set; ties: the first). */
const BETAS = [0.0625, 0.125, 0.25, 0.5, 1, 2, 4, 8, 16, 32];
const WINDOWS = [5, 10, 20];

const t0 = Date.now();
const log = (...a) => console.log(`[${((Date.now() - t0) / 1000).toFixed(0).padStart(4)} s]`, ...a);

function sh(cmd, args, opts = {}) {
  const r = spawnSync(cmd, args, { cwd: root, encoding: 'utf8', maxBuffer: 1 << 30, ...opts });
  if (r.status !== 0) {
    process.stderr.write(r.stderr ?? String(r.error ?? ''));
    throw new Error(`${cmd} ${args.slice(0, 6).join(' ')}… exited with ${r.status}`);
  }
  return r.stdout;
}
const tryText = (cmd, args) => { try { return execFileSync(cmd, args, { encoding: 'utf8' }).trim(); } catch { return null; } };

// --- handseg ---------------------------------------------------------------------------
log('building handseg (release)…');
sh('cargo', ['build', '--release', '--quiet', '--features', 'tools', '--manifest-path', join(root, 'wasm', 'Cargo.toml')], { stdio: ['ignore', 'inherit', 'inherit'] });
const handseg = join(root, 'wasm', 'target', 'release', 'handseg');

// --- the Python environment ------------------------------------------------------------
const venv = join(bench, '.venv');
const py = join(venv, 'bin', 'python');
const requirements = readFileSync(join(bench, 'requirements.txt'), 'utf8');
const stamp = join(venv, 'requirements.sha256');
const want = createHash('sha256').update(requirements).digest('hex');
let jitWarmupS = null;
if (!existsSync(stamp) || readFileSync(stamp, 'utf8').trim() !== want) {
  const python = process.env.PYTHON ?? 'python3';
  const version = tryText(python, ['-c', 'import sys; print("%d.%d" % sys.version_info[:2])']);
  if (!version) throw new Error(`${python} not found: the peer harness needs Python 3.10–3.13 (set PYTHON=…)`);
  log(`creating ${venv} with ${python} ${version} from bench/requirements.txt (pinned)…`);
  rmSync(venv, { recursive: true, force: true });
  sh(python, ['-m', 'venv', venv]);
  sh(py, ['-m', 'pip', 'install', '--quiet', '--disable-pip-version-check', '-r', join(bench, 'requirements.txt')],
    { stdio: ['ignore', 'inherit', 'inherit'] });
  writeFileSync(stamp, want + '\n');
}
const pyVersion = tryText(py, ['--version']);

// --- data --------------------------------------------------------------------------------
const tmp = mkdtempSync(join(tmpdir(), 'handseg-peers-'));
const trialsIn = (dir) => readdirSync(dir).filter((f) => f.endsWith('.txt') && !f.endsWith('_annot.txt')).sort().map((f) => join(dir, f));
function generate(name, g) {
  const dir = join(tmp, name);
  sh(handseg, ['generate', '--out', dir, '--subjects', String(g.subjects), '--setup', g.setup, '--seed', String(g.seed)]);
  return trialsIn(dir);
}
const sets = [];
const realFiles = REAL.map((f) => join(REAL_DIR, f)).filter(existsSync);
if (realFiles.length) sets.push({ name: 'real', files: realFiles });
else log(`the real annotated trial is absent (${REAL_DIR}): the real set is skipped`);
let synthFiles = generate('synthetic', smoke ? { subjects: 1, setup: 'controlled', seed: SYNTH.seed } : SYNTH);
const synthGenerated = synthFiles.length;
if (smoke) synthFiles = synthFiles.slice(0, 3);
else synthFiles = synthFiles.filter((_, k) => k % SYNTH.every === 0);
sets.push({ name: 'synthetic', files: synthFiles });
log(`data: ${sets.map((s) => `${s.name} ${s.files.length} trials`).join(', ')} (temp dir ${tmp})`);

const lines = [];
const repeat = smoke ? '1' : '3';
function reference(set) {
  const refFile = join(tmp, `${set.name}.reference.jsonl`);
  writeFileSync(refFile, sh(handseg, ['predict', '--reference', '--set', set.name, ...set.files]));
  return refFile;
}
function predictOurs(set) {
  const refFile = reference(set);
  const out = [readFileSync(refFile, 'utf8')];
  for (const [label, args] of OURS) {
    out.push(sh(handseg, ['predict', ...args, '--label', label, '--set', set.name, '--repeat', repeat, ...set.files]));
  }
  return { refFile, text: out.join('') };
}
function features(set) {
  const f15 = join(tmp, `${set.name}.f15.jsonl`);
  const f75 = join(tmp, `${set.name}.f75.jsonl`);
  writeFileSync(f15, sh(handseg, ['features', '--json', ...set.files]));
  writeFileSync(f75, sh(handseg, ['features', '--json', '--stacked', ...set.files]));
  return { 15: f15, 75: f75 };
}
/** The peers: one Python process per set runs every configuration in turn, each first called
 * once untimed (numba compiles claspy in every new process: paid once, not by whichever
 * configuration comes first; the cold process is timed once, below). */
function peers(configs, set, refFile, feats, { repeat: rep = repeat, memory = '10', cold = false } = {}) {
  const out = join(tmp, `${set.name}.peers.jsonl`);
  const t = Date.now();
  sh(py, [join(bench, 'peers.py'), ...configs.flatMap((c) => ['--config', c]), '--features', feats[15], '--features75', feats[75],
    '--references', refFile, '--set', set.name, '--repeat', rep, '--memory-trials', memory, '--out', out, ...(cold ? [] : ['--prewarm'])],
    { stdio: ['ignore', 'inherit', 'inherit'] });
  log(`  ${configs.length} peer configuration(s) on ${set.name}: ${((Date.now() - t) / 1000).toFixed(1)} s`);
  return readFileSync(out, 'utf8');
}

// --- one cold call: numba compiling claspy on a cold cache (measured once per venv) ---
{
  const warm = join(venv, 'jit-warmup-s');
  if (!existsSync(warm)) {
    const set = { name: 'warmup', files: synthFiles.slice(0, 1) };
    const refFile = reference(set);
    const feats = features(set);
    const t = Date.now();
    peers(['clasp-euclid-K-w10'], set, refFile, feats, { repeat: '0', memory: '0', cold: true });
    writeFileSync(warm, String((Date.now() - t) / 1000));
  }
  jitWarmupS = Number(readFileSync(warm, 'utf8'));
}

// --- tuning --------------------------------------------------------------------------------
let beta = { 15: 2, 75: 2 };
let window = 10;
const tuning = { note: smoke ? 'smoke run: no tuning, fixed beta 2 and window 10' : null };
if (!smoke) {
  const files = generate('tuning', TUNING).filter((_, k) => k % TUNING.every === 0);
  const set = { name: 'tuning', files };
  log(`tuning on ${files.length} generated trials (seed ${TUNING.seed}, every ${TUNING.every}th)…`);
  const refFile = reference(set);
  const feats = features(set);
  const text = [readFileSync(refFile, 'utf8')];
  const grid = [...[15, 75].flatMap((d) => BETAS.map((b) => `kcpd-pen${b}-${d}d`)), ...WINDOWS.map((w) => `clasp-euclid-K-w${w}`)];
  text.push(peers(grid, set, refFile, feats, { repeat: '0', memory: '0' }));
  const file = join(tmp, 'tuning.jsonl');
  writeFileSync(file, text.join(''));
  const scoreFile = join(tmp, 'tuning.scores.json');
  sh(handseg, ['score', file, '--json', scoreFile]);
  const methods = JSON.parse(readFileSync(scoreFile, 'utf8')).sets[0].methods;
  const cov = Object.fromEntries(methods.map((m) => [m.method, m.covering.mean]));
  const best = (names) => names.reduce((a, b) => (cov[b] > cov[a] ? b : a));
  for (const d of [15, 75]) beta[d] = Number(/pen([0-9.]+)-/.exec(best(BETAS.map((b) => `kcpd-pen${b}-${d}d`)))[1]);
  window = Number(/-w(\d+)$/.exec(best(WINDOWS.map((w) => `clasp-euclid-K-w${w}`)))[1]);
  Object.assign(tuning, { trials: files.length, seed: TUNING.seed, criterion: 'mean covering', covering: cov, beta, window });
  log(`tuned: beta ${beta[15]} (15-D), ${beta[75]} (75-D), ClaSP window ${window}`);
}
const PEERS = ['clasp-default', 'clasp-euclid', 'clasp-euclid-K', `clasp-euclid-K-w${window}`,
  `kcpd-pen${beta[15]}-15d`, 'kcpd-K-15d', `kcpd-pen${beta[75]}-75d`, 'kcpd-K-75d'];

// --- the comparison ----------------------------------------------------------------------
const load0 = loadavg();
for (const set of sets) {
  log(`${set.name}: handseg's methods…`);
  const { refFile, text } = predictOurs(set);
  lines.push(text);
  const feats = features(set);
  lines.push(peers(PEERS, set, refFile, feats));
}

// --- meta, score, write ------------------------------------------------------------------
const cpuinfo = existsSync('/proc/cpuinfo') ? readFileSync('/proc/cpuinfo', 'utf8') : '';
const model = /^model name\s*:\s*(.+)$/m.exec(cpuinfo)?.[1] ?? cpus()[0]?.model ?? 'unknown';
const pins = Object.fromEntries(requirements.split('\n').filter((l) => /^(claspy|ruptures|numpy|numba|scikit-learn)==/.test(l)).map((l) => l.split('==')));
const meta = {
  machine: { nproc: Number(tryText('nproc', []) ?? cpus().length), cpu: model, memory_gib: Math.round(totalmem() / 2 ** 30),
    load_average_start: load0.map((l) => +l.toFixed(2)), load_average_end: loadavg().map((l) => +l.toFixed(2)) },
  software: { rustc: tryText('rustc', ['--version']), node: process.version, python: pyVersion, packages: pins },
  commit: tryText('git', ['-C', root, 'rev-parse', '--short', 'HEAD']),
  date: new Date().toISOString().slice(0, 10),
  data: {
    real: realFiles.length ? `${REAL.join(', ')} (../shared/data/graspdb14, annotated by the database authors)` : 'absent',
    synthetic: smoke ? `smoke: first 3 trials of handseg generate --subjects 1 --setup controlled --seed ${SYNTH.seed}`
      : `handseg generate --subjects ${SYNTH.subjects} --setup ${SYNTH.setup} --seed ${SYNTH.seed} (${SYNTH.every === 1 ? 'all' : `every ${SYNTH.every}th of the sorted`} ${synthGenerated} trials: ${synthFiles.length}, annotated by the generator)`,
  },
  features: '15-D points (thumb tip + 4 DIP joints - wrist, mm, paper §4.1) from handseg features; 75-D = stacked [-6,-1,0,1,6] with clamped borders',
  timing: 'single-threaded; from the 15-D points (parsing and forward kinematics excluded); first call = the first call of the method on the trial (ours: one fresh process per method and set; peers: one process per set, every configuration called once untimed first, so the compilation of numba is not in it: see clasp_cold_process_s); warm = median of the repeats',
  memory: 'handseg: peak heap of the first call (counting allocator); Python: tracemalloc peak of one call on the first 10 trials (numba-internal allocations not seen)',
  clasp_cold_process_s: jitWarmupS,
  tuning,
};
const predictions = [JSON.stringify({ meta }) + '\n', ...lines].join('');
const dest = outDir ?? tmp;
mkdirSync(dest, { recursive: true });
const predFile = join(dest, 'predictions.jsonl');
writeFileSync(predFile, predictions);
const table = sh(handseg, ['score', predFile, '--json', join(dest, 'scores.json'), '--markdown', join(dest, 'table.md')]);
console.log(`\nmachine: ${meta.machine.nproc} cores (nproc), ${model}; load ${meta.machine.load_average_start.join(' ')} → ${meta.machine.load_average_end.join(' ')}`);
console.log(table);
log(`written: ${predFile}, scores.json, table.md`);
if (smoke) {
  // The smoke test's checks: every method scored on every trial of every set.
  const scores = JSON.parse(readFileSync(join(dest, 'scores.json'), 'utf8'));
  const expected = OURS.length + PEERS.length;
  for (const s of scores.sets) {
    if (s.methods.length !== expected) throw new Error(`smoke: ${s.set} has ${s.methods.length} methods, expected ${expected}`);
    for (const m of s.methods) if (m.trials + m.failed !== s.trials) throw new Error(`smoke: ${m.method} on ${s.set}: ${m.trials}+${m.failed} of ${s.trials}`);
  }
  console.log(`smoke: ok (${scores.sets.length} sets, ${expected} methods each)`);
}
if (!keep) rmSync(tmp, { recursive: true, force: true });
