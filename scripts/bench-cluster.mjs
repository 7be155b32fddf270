#!/usr/bin/env node
// `npm run bench:cluster`: clustering timed in WASM under Node through the
// browser's own pool scheduler (web/src/worker/cluster-pool.ts, bundled with esbuild) on
// worker_threads, each with its own WASM core — one worker against a pool of one worker per
// core — next to the native `handseg bench-cluster` (release). Inputs from the generated
// controlled database (seed 1, 10 people × 25 grasps × 5 = 1 250 trials; generated into
// wasm/target/bench-cluster-db when absent): one person's excerpt (55 trials), the excerpt of
// all people (550, Table 3's size) and all 1 250 trials (one set per person), area against
// path coverage. Each WASM row runs in a fresh Node process: its wall time (segmenting
// included, and the pairs + merge alone), peak RSS of the process (all threads), and the
// largest WASM heap peak and linear memory of a worker. Finally Table 3 on the excerpt next
// to the paper's. The WASM result must equal the native one (F1 checked per row).
//
//   npm run bench:cluster [-- --quick] [-- --db DIR] [-- --workers N]
import { execFileSync, spawnSync } from 'node:child_process';
import { createHash } from 'node:crypto';
import { existsSync, mkdirSync, readdirSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { cpus, loadavg, totalmem } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { Worker } from 'node:worker_threads';
import { argv, opt } from './cli-args.mjs';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const crate = join(root, 'wasm');
const bundleDir = join(crate, 'target', 'bench-cluster-bundle');

/** Bundles the pool scheduler and the worker's functions (the browser's code) for Node. */
async function bundle() {
  const esbuild = await import('esbuild');
  mkdirSync(bundleDir, { recursive: true });
  await esbuild.build({
    entryPoints: { pool: join(root, 'web/src/worker/cluster-pool.ts'), exec: join(root, 'web/src/worker/cluster-exec.ts'),
      view: join(root, 'web/src/model/cluster-view.ts'), seg: join(root, 'web/src/model/seg-params.ts'), presets: join(root, 'web/src/model/presets.ts') },
    // Split: seg.js and presets.js share the one presets holder that row() installs.
    bundle: true, splitting: true, format: 'esm', platform: 'node', outdir: bundleDir, logLevel: 'error',
  });
}

/** Trial meta from a GraspDB14 controlled file name (`OO_GG_ex03-rad-TTT-grasp-suSS.txt`). */
function metaOf(name) {
  const m = /^(\d+)_(\d+)_ex03-.*-su(\d+)\.txt$/.exec(name);
  return m ? { objectId: Number(m[1]), graspId: Number(m[2]), subject: Number(m[3]) } : null;
}

/** The sets of an input, as `handseg cluster [--excerpt]` forms them. */
function sets(db, input) {
  let names = readdirSync(db).filter((f) => f.endsWith('.txt') && !f.endsWith('_annot.txt') && metaOf(f)).sort();
  if (input !== 'all') {
    const first = new Map();
    for (const n of names) {
      const m = metaOf(n), k = `${m.subject}/${m.objectId}`;
      first.set(k, Math.min(first.get(k) ?? Infinity, m.graspId));
    }
    names = names.filter((n) => { const m = metaOf(n); return first.get(`${m.subject}/${m.objectId}`) === m.graspId; });
  }
  const by = new Map();
  for (const n of names) {
    const s = metaOf(n).subject;
    if (input === 'person' && s !== Math.min(...names.map((x) => metaOf(x).subject))) continue;
    by.set(s, [...(by.get(s) ?? []), n]);
  }
  return [...by.entries()].sort(([a], [b]) => a - b).map(([s, list]) => ({
    key: `su${s}`, label: `set ${String(s).padStart(2, '0')}`, classes: list.map((n) => metaOf(n).objectId),
    trials: list.map((n) => {
      const annot = join(db, n.replace(/\.txt$/, '_annot.txt'));
      return { name: n, text: readFileSync(join(db, n), 'utf8'), annotation: existsSync(annot) ? { name: n.replace(/\.txt$/, '_annot.txt'), text: readFileSync(annot, 'utf8') } : null };
    }),
  }));
}

/** One WASM row in this process: `--row {"db","input","criterion","workers"}`. */
async function row(spec) {
  const { runClustering, PortExecutor } = await import(pathToFileURL(join(bundleDir, 'pool.js')).href);
  const { defaultParams, coreParamsJson } = await import(pathToFileURL(join(bundleDir, 'seg.js')).href);
  const { installPresets, parseMethodPresets } = await import(pathToFileURL(join(bundleDir, 'presets.js')).href);
  const pkg = process.env.HANDSEG_PKG ?? join(root, 'web', 'src', 'wasm', 'pkg');
  // The panel's defaults come from the core's presets, as in the app.
  const glue = await import(pathToFileURL(join(pkg, 'handseg.js')).href);
  glue.initSync({ module: readFileSync(join(pkg, 'handseg_bg.wasm')) });
  installPresets(parseMethodPresets(glue.method_presets_json()));
  const source = `
    import { parentPort } from 'node:worker_threads';
    import { readFileSync } from 'node:fs';
    const x = await import(${JSON.stringify(pathToFileURL(join(bundleDir, 'exec.js')).href)});
    x.loadCoreSync(readFileSync(${JSON.stringify(join(pkg, 'handseg_bg.wasm'))}));
    parentPort.on('message', async (req) => {
      try {
        let result;
        // As cluster.worker.ts: progress without yielding, results' arrays transferred.
        let transfer = [];
        if (req.kind === 'part') {
          result = await x.runPart(req, (done, total) => parentPort.postMessage({ id: req.id, kind: 'progress', done, total }));
          transfer = [result.edgePairs.buffer, result.edgeAreas.buffer, result.edgePaths.buffer];
        } else {
          result = x[req.kind](req);
          if (req.kind === 'prepare') transfer = result.flatMap((t) => [t.pointsMm.buffer, t.segments.buffer]);
        }
        parentPort.postMessage({ id: req.id, kind: 'result', result }, transfer);
      } catch (e) {
        parentPort.postMessage({ id: req.id, kind: 'error', error: { file: 'bench worker', line: null, message: String(e?.message ?? e) } });
      }
    });`;
  const workers = Array.from({ length: spec.workers }, () => {
    const w = new Worker(new URL(`data:text/javascript,${encodeURIComponent(source)}`));
    const ex = new PortExecutor((msg) => w.postMessage(msg));
    w.on('message', (m) => ex.receive(m));
    w.on('error', (e) => ex.fail(String(e)));
    return { w, ex };
  });
  const input = sets(spec.db, spec.input);
  // As the Clustering page with the default segmentation panel (the core's default preset),
  // which is also what the native `handseg bench-cluster` uses.
  const seg = defaultParams();
  const job = { sets: input, segParamsJson: coreParamsJson(seg), offsets: [...seg.offsets], source: 'computed', paramsJson: JSON.stringify({ criterion: spec.criterion }) };
  for (const { ex } of workers) await ex.call('heap', { reset: true });
  const cpu0 = process.cpuUsage();
  const run = await runClustering(workers.map((w) => w.ex), job);
  const cpu = process.cpuUsage(cpu0);
  const heaps = [];
  for (const { ex } of workers) heaps.push(await ex.call('heap', { reset: false }));
  for (const { w } of workers) await w.terminate();
  const pairs = run.sets.reduce((n, s) => n + s.result.pairs_compared, 0);
  process.stdout.write(`${JSON.stringify({
    ...spec, db: undefined, trials: run.sets.reduce((n, s) => n + s.names.length, 0), sets: run.sets.length, pairs, parts: run.partsPerSet,
    totalS: run.timing.totalMs / 1000, cpuS: (cpu.user + cpu.system) / 1e6, prepareS: run.timing.prepareMs / 1000, clusterS: (run.timing.clusterMs + run.timing.mergeMs) / 1000,
    maxRssMb: process.resourceUsage().maxRSS / 1024, heapPeakMb: Math.max(...heaps.map((h) => h.peak)) / 1e6,
    memoryMb: Math.max(...heaps.map((h) => h.memoryBytes)) / 1e6, summary: run.summary,
  })}\n`);
}

if (argv[0] === '--row') {
  await row(JSON.parse(argv[1]));
  process.exit(0);
}

const quick = argv.includes('--quick');
const db = opt('--db', join(crate, 'target', 'bench-cluster-db'));
const pool = Number(opt('--workers', String(cpus().length)));
const load = () => loadavg().map((l) => l.toFixed(1)).join(' ');
console.log(`machine: ${cpus().length} × ${cpus()[0]?.model ?? 'cpu'}, ${(totalmem() / 2 ** 30).toFixed(1)} GiB, load ${load()} at the start`);
if (loadavg()[0] >= cpus().length) console.log(`warning: the machine is busy (load ${loadavg()[0].toFixed(1)} on ${cpus().length} cores): wall times and the pool's speed-up are pessimistic`);
console.log(`WASM: Node ${process.version} (V8 ${process.versions.v8}) worker_threads, the browser's pool scheduler; native: handseg bench-cluster, release`);
console.log('building: cargo build --release --features tools --bin handseg; node wasm/build-wasm.mjs; esbuild bundle of the pool');
execFileSync('cargo', ['build', '--release', '--features', 'tools', '--bin', 'handseg', '--quiet'], { cwd: crate, stdio: ['ignore', 'inherit', 'inherit'] });
execFileSync('node', [join(crate, 'build-wasm.mjs')], { stdio: ['ignore', 'ignore', 'inherit'] });
await bundle();
const bin = join(crate, 'target', 'release', 'handseg');
// The default database is regenerated whenever the generator's source changed since it was
// made (a stamp of wasm/src/synth beside the trials), so the figures always come from the
// generator on this commit; a database given with --db is only generated when absent.
const GENERATE = ['generate', '--out', db, '--setup', 'controlled', '--seed', '1'];
const stamp = (() => {
  const h = createHash('sha256').update(GENERATE.slice(3).join(' '));
  const walk = (dir) => readdirSync(dir, { withFileTypes: true }).sort((a, b) => (a.name < b.name ? -1 : 1)).forEach((e) => {
    const f = join(dir, e.name);
    if (e.isDirectory()) walk(f);
    else h.update(e.name).update(readFileSync(f));
  });
  walk(join(crate, 'src', 'synth'));
  return h.digest('hex');
})();
const stampFile = join(db, '.generator-stamp');
const ownDb = !argv.includes('--db');
if (ownDb ? !existsSync(stampFile) || readFileSync(stampFile, 'utf8') !== stamp : !existsSync(db)) {
  console.log(`generating the controlled database into ${db} (seed 1; none there, or made by another generator) …`);
  if (ownDb) rmSync(db, { recursive: true, force: true });
  execFileSync(bin, GENERATE, { stdio: ['ignore', 'ignore', 'inherit'] });
  writeFileSync(stampFile, stamp);
}

// Native rows: `bench-cluster --excerpt` gives one person and the excerpt; without it, all trials.
const native = new Map();
for (const [flag, inputs] of [[['--excerpt'], ['person', 'excerpt']], [[], [null, 'all']]]) {
  if (quick && flag.length === 0) continue;
  const out = execFileSync(bin, ['bench-cluster', ...flag, db], { encoding: 'utf8', stdio: ['ignore', 'pipe', 'ignore'] });
  for (const line of out.split('\n')) {
    const m = /^(area|path)\s+(set \d+|all \d+ sets)\s+(\d+)\s+(\d+)\s+(\d+)\s+([\d.]+)\s+([\d.]+)\s+([\d.]+)\s+([\d.]+)\s+([\d.]+)/.exec(line);
    if (!m) continue;
    const input = m[2].startsWith('set') ? inputs[0] : inputs[1];
    if (input) native.set(`${input}/${m[1]}`, { trials: Number(m[3]), pairs: Number(m[4]), timeS: Number(m[6]), cpuS: Number(m[7]), heapMb: Number(m[8]), hwmMb: Number(m[9]), f1: Number(m[10]) });
  }
}

const rows = [];
const inputs = quick ? ['person', 'excerpt'] : ['person', 'excerpt', 'all'];
const names = { person: 'one person (excerpt)', excerpt: 'excerpt, 10 people', all: 'all controlled, 10 people' };
console.log(`\nwall s: segmenting included (pairs + merge alone in brackets); CPU s: all threads of the process (native: clustering only, the`);
console.log(`trials segmented beforehand); WASM/native: WASM 1 worker's pairs + merge wall time over native wall time; speed-up: 1 worker's`);
console.log(`wall time (segmenting included) over ${pool} workers'`);
console.log(`\n| input | criterion | trials | segment pairs | native wall / CPU s | native MB (heap / VmHWM) | WASM 1 worker wall s (pairs) | CPU s | WASM ${pool} workers wall s (pairs) | CPU s | WASM / native | speed-up 1 → ${pool} | WASM RSS MB (1 / ${pool}) | WASM heap MB per worker (1 / ${pool}) | F1 |`);
console.log('|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|');
for (const input of inputs) {
  for (const criterion of ['area', 'path']) {
    const res = {};
    for (const workers of [1, pool]) {
      const r = spawnSync('node', [fileURLToPath(import.meta.url), '--row', JSON.stringify({ db, input, criterion, workers })], { encoding: 'utf8', maxBuffer: 1 << 26 });
      if (r.status !== 0) throw new Error(`row ${input} ${criterion} ${workers}: ${r.stderr}`);
      res[workers] = JSON.parse(r.stdout.trim().split('\n').at(-1));
    }
    const n = native.get(`${input}/${criterion}`);
    const one = res[1], many = res[pool];
    if (n && Math.abs(n.f1 - one.summary.f1) > 5e-4) throw new Error(`${input} ${criterion}: WASM F1 ${one.summary.f1} ≠ native ${n.f1}`);
    if (one.summary.f1 !== many.summary.f1 || one.summary.unidentified !== many.summary.unidentified) throw new Error(`${input} ${criterion}: pool ≠ single`);
    rows.push({ input, criterion, one, many, n });
    console.log(`| ${names[input]} | ${criterion} | ${one.trials} | ${one.pairs.toLocaleString('en-US')} | ${n ? `${n.timeS.toFixed(2)} / ${n.cpuS.toFixed(2)}` : '–'} | ${n ? `${n.heapMb.toFixed(1)} / ${n.hwmMb.toFixed(0)}` : '–'} | ` +
      `${one.totalS.toFixed(2)} (${one.clusterS.toFixed(2)}) | ${one.cpuS.toFixed(2)} | ${many.totalS.toFixed(2)} (${many.clusterS.toFixed(2)}) | ${many.cpuS.toFixed(2)} | ` +
      `${n ? `${(one.clusterS / n.timeS).toFixed(2)}×` : '–'} | ${(one.totalS / many.totalS).toFixed(2)}× | ` +
      `${one.maxRssMb.toFixed(0)} / ${many.maxRssMb.toFixed(0)} | ${one.heapPeakMb.toFixed(1)} / ${many.heapPeakMb.toFixed(1)} | ${one.summary.f1.toFixed(3)} |`);
  }
}

const paper = {
  area: { clusters: 10.9, classes: 10.8, purity: 0.934, trials: 542, found: 503, correct: 469, incorrect: 34, unidentified: 39, precision: 0.863, recall: 0.941, f1: 0.892 },
  path: { clusters: 11.4, classes: 10.8, purity: 0.957, trials: 542, found: 509, correct: 486, incorrect: 23, unidentified: 33, precision: 0.907, recall: 0.922, f1: 0.911 },
};
const ex = (c) => rows.find((r) => r.input === 'excerpt' && r.criterion === c)?.one.summary;
console.log('\nTable 3, mean/total, on the generated excerpt (WASM pool):\n');
console.log('| mean/total | paper area | ours area | paper path | ours path |\n|---|---:|---:|---:|---:|');
for (const k of ['clusters', 'classes', 'purity', 'trials', 'found', 'correct', 'incorrect', 'unidentified', 'precision', 'recall', 'f1', 'ari', 'nmi']) {
  const f = (v) => (v === undefined ? '–' : Number.isInteger(v) ? String(v) : v.toFixed(k === 'clusters' || k === 'classes' ? 1 : 3));
  console.log(`| ${k} | ${f(paper.area[k])} | ${f(ex('area')?.[k])} | ${f(paper.path[k])} | ${f(ex('path')?.[k])} |`);
}
const wall = (input, c) => rows.find((r) => r.input === input && r.criterion === c)?.many.totalS;
const big = quick ? 'excerpt' : 'all';
console.log(`\nload at the end: ${load()}`);
console.log(`goals (WASM, ${pool} workers, segmenting included): one set in about a second — area ${wall('person', 'area')?.toFixed(2)} s, ` +
  `path ${wall('person', 'path')?.toFixed(2)} s; the whole controlled database under a minute — ` +
  `excerpt (550) area ${wall('excerpt', 'area')?.toFixed(1)} s, path ${wall('excerpt', 'path')?.toFixed(1)} s` +
  (quick ? '' : `; all 1 250 area ${wall(big, 'area')?.toFixed(1)} s, path ${wall(big, 'path')?.toFixed(1)} s`));
writeFileSync(join(crate, 'target', 'bench-cluster.json'), JSON.stringify(rows, null, 1));
