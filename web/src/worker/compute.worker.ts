/// <reference lib="webworker" />
// The compute worker: owns the one WASM instance; the main thread never imports pkg.
// It answers each request with one `result` or `error`; a WASM trap (Rust panic) makes
// the instance unusable, so it then posts `fatal` and the client replaces the worker.
//
// A segmentation (and the count of its populated cells) runs in chunks of rows sized to take
// ~25 ms each; between chunks the worker posts `progress` and yields to its event loop, so
// image and cell requests for finished segmentations are answered meanwhile and a newer
// long request supersedes the running one. Cancel is done by the main thread: it terminates
// this worker (a chunk cannot be interrupted) and starts a fresh one.
import {
  CoreError, CoreSegmentation, CoreSweep, CoreSynthPlan, CoreTrial, coreSkeleton, coreVersion, exportAnnotations, importAnnotations, loadCore,
  debugHook, fatalError, importRecording, inspectRecording, methodPresets, parseAnnotation, scoreSegments, table2Row,
} from '../wasm/core';
import { segmentsToCuts } from '../model/analysis';
import type { Api, Kind, Request, Response } from './protocol';
import type { MethodRun, TrialAnalysis } from '../model/analysis';
import type { SegResult } from '../model/segmentation';

declare const self: DedicatedWorkerGlobalScope;

/** The core, loaded once; a failed load (blocked or missing .wasm) fails every request with words a user can act on. */
const ready = loadCore().catch((e: unknown) => {
  throw workerError(`the WASM core (handseg_bg.wasm) could not be loaded: ${e instanceof Error ? e.message : String(e)}. `
    + 'Reload the page; if this persists, the build is incomplete or a proxy, extension or security policy blocks .wasm files.');
});
ready.catch(() => {}); // reported through the requests, not as an unhandled rejection
/** The trial the main thread is viewing (kept for later requests on it). */
let open: CoreTrial | null = null;
/** The synthetic database being generated (kept between its chunks). */
let synth: CoreSynthPlan | null = null;

/** The parameter sweep started by `sweepStart` (the analysis worker's). */
let sweep: CoreSweep | null = null;

/** Finished segmentations, least recently used first (their SSSM stays here for images). */
const cache = new Map<string, { seg: CoreSegmentation; summary: SegResult }>();
const CACHE_SIZE = 6;
/** The running long request (segmentation or count); a newer one sets `superseded` on it. */
let running: { superseded: boolean } | null = null;

/** Target wall time of one chunk of a segmentation, ms. */
const CHUNK_MS = 25;

/** Resolves on the next turn of the event loop (a message to itself: no 4 ms timer clamp). */
const tick = (() => {
  const channel = new MessageChannel();
  const waiting: (() => void)[] = [];
  channel.port1.onmessage = () => waiting.shift()?.();
  return () => new Promise<void>((resolve) => { waiting.push(resolve); channel.port2.postMessage(0); });
})();

/** FNV-1a 32-bit of a string, hex. */
function fnv(text: string): string {
  let h = 0x811c9dc5;
  for (let i = 0; i < text.length; i++) {
    h ^= text.charCodeAt(i);
    h = Math.imul(h, 0x01000193) >>> 0;
  }
  return h.toString(16).padStart(8, '0');
}

function workerError(message: string): CoreError {
  return new CoreError({ file: 'compute worker', line: null, message });
}

function cached(key: string): { seg: CoreSegmentation; summary: SegResult } {
  const c = cache.get(key);
  if (!c) throw workerError(`not cached: ${key}`);
  cache.delete(key);
  cache.set(key, c); // most recently used
  return c;
}

/**
 * Runs `step(rows)` until it reports done, in chunks of rows sized to take ~{@link CHUNK_MS}
 * each (the size restarts small in each new stage, whose rows cost differently); posts
 * `progress` for request `id` and yields between chunks. A newer long request supersedes
 * this one: it then throws.
 */
async function inChunks(id: number, step: (rows: number) => boolean, progress: () => { stage: string; done: number; total: number }): Promise<void> {
  if (running) running.superseded = true;
  const me = { superseded: false };
  running = me;
  let rows = 8;
  let stage = progress().stage;
  try {
    for (;;) {
      const s = performance.now();
      const done = step(rows);
      const dt = performance.now() - s;
      if (dt < CHUNK_MS / 2) rows = Math.min(rows * 2, 1 << 24);
      else if (dt > CHUNK_MS * 2) rows = Math.max(1, Math.floor(rows / 2));
      if (done) return;
      const p = progress();
      if (p.stage !== stage) {
        stage = p.stage;
        rows = 8;
      }
      self.postMessage({ id, kind: 'progress', done: p.done, total: p.total, stage: p.stage } satisfies Response);
      await tick();
      if (me.superseded) throw workerError('superseded by a newer request');
    }
  } finally {
    if (running === me) running = null;
  }
}

type Out<K extends Kind> = { result: Api[K]['res']; transfer: Transferable[] };
type Handlers = { [K in Kind]: (req: Extract<Request, { kind: K }>) => Out<K> | Promise<Out<K>> };

const handlers: Handlers = {
  hello: () => ({ result: { version: coreVersion(), skeleton: coreSkeleton() }, transfer: [] }),
  methodPresets: () => ({ result: methodPresets(), transfer: [] }),
  summarizeTrial: ({ name, text }) => {
    const t = CoreTrial.parse(name, text);
    try {
      return { result: t.summary(), transfer: [] };
    } finally {
      t.free();
    }
  },
  parseAnnotation: ({ name, text, nFrames }) => ({ result: parseAnnotation(name, text, nFrames), transfer: [] }),
  importRecording: ({ name, bytes, companion, options }) => ({ result: importRecording(name, bytes, companion, options), transfer: [] }),
  inspectRecording: ({ name, bytes }) => ({ result: inspectRecording(name, bytes), transfer: [] }),
  openTrial: ({ name, text, annotation, wrist }) => {
    const t = CoreTrial.parse(name, text);
    try {
      const intervals = annotation ? t.setAnnotation(annotation.name, annotation.text) : [];
      const timeS = t.timeS();
      const positionsMm = t.jointPositionsMm(wrist);
      open?.free();
      open = t;
      const nJoints = t.nFrames > 0 ? positionsMm.length / (3 * t.nFrames) : 0;
      const trialKey = `${name}#${text.length}-${fnv(text)}${annotation ? `+${annotation.text.length}-${fnv(annotation.text)}` : ''}`;
      return {
        result: { name, nFrames: t.nFrames, nJoints, timeS, positionsMm, intervals, trialKey },
        transfer: [timeS.buffer, positionsMm.buffer],
      };
    } catch (e) {
      t.free();
      throw e;
    }
  },
  generateTrials: ({ plan, start, count }) => {
    const same = synth && JSON.stringify(synth.config) === JSON.stringify(plan);
    if (!same) {
      synth?.free();
      synth = new CoreSynthPlan(plan);
    }
    const s = synth as CoreSynthPlan;
    const files = [];
    for (let k = start; k < Math.min(start + count, s.total); k++) files.push(...s.files(k));
    return { result: { total: s.total, files }, transfer: [] };
  },
  setWristMode: ({ wrist }) => {
    if (!open) throw workerError('no trial is open');
    const positionsMm = open.jointPositionsMm(wrist);
    return { result: { positionsMm }, transfer: [positionsMm.buffer] };
  },
  segment: async ({ id, key, paramsJson }) => {
    const hit = cache.get(key);
    if (hit) {
      if (running) running.superseded = true;
      cached(key);
      const result = { ...hit.summary, contours: hit.summary.contours.slice() };
      return { result, transfer: [result.contours.buffer] };
    }
    if (!open) throw workerError('no trial is open');
    const job = open.segmentJob(paramsJson);
    const t0 = performance.now();
    try {
      await inChunks(id, (rows) => job.step(rows), () => job.progress());
    } catch (e) {
      job.free();
      throw e;
    }
    const seg = job.finish();
    const summary = seg.summary(key, performance.now() - t0);
    cache.set(key, { seg, summary });
    while (cache.size > CACHE_SIZE) {
      const [oldest, entry] = cache.entries().next().value as [string, { seg: CoreSegmentation }];
      entry.seg.free();
      cache.delete(oldest);
    }
    const result = { ...summary, contours: summary.contours.slice() };
    return { result, transfer: [result.contours.buffer] };
  },
  countPopulated: async ({ id, key }) => {
    const entry = cached(key);
    await inChunks(id, (rows) => entry.seg.countStep(rows), () => ({ stage: 'populated', ...entry.seg.countProgress() }));
    const populatedFraction = entry.seg.populatedFraction ?? 0;
    entry.summary = { ...entry.summary, populatedFraction };
    return { result: { key, populatedFraction }, transfer: [] };
  },
  sssmImage: ({ key, row0, row1, col0, col1, width, height, palette }) => {
    const { seg } = cached(key);
    const rgba = seg.image(row0, row1, col0, col1, width, height, palette);
    return { result: { key, row0, row1, col0, col1, width, height, rgba }, transfer: [rgba.buffer] };
  },
  sssmCell: ({ key, i, j }) => {
    const c = cached(key).seg.cell(i, j);
    return { result: c && { i, j, ...c }, transfer: [] };
  },
  // The analysis views (compare, evaluate, sweep). They post progress and yield between
  // steps; they are cancelled by replacing the worker (client.cancel).
  analyseTrials: async ({ id, trials, methods, paramsJson }) => {
    const out: TrialAnalysis[] = [];
    const total = trials.length * methods.length;
    let done = 0;
    for (const tr of trials) {
      let t: CoreTrial | null = null;
      let parseError: string | null = null;
      try {
        t = CoreTrial.parse(tr.name, tr.text);
      } catch (e) {
        parseError = e instanceof Error ? e.message : String(e);
      }
      const nFrames = t?.nFrames ?? 0;
      const runs: MethodRun[] = [];
      for (const method of methods) {
        const t0 = performance.now();
        const run: MethodRun = { method, segments: [], cuts: [], elapsedMs: 0, error: parseError, measures: [] };
        if (t) {
          try {
            run.segments = t.segments(paramsJson[method] ?? JSON.stringify({ method }));
            run.elapsedMs = performance.now() - t0;
            run.cuts = segmentsToCuts(run.segments, nFrames);
            run.measures = tr.references.map((r) => ({ reference: r.name, measures: scoreSegments(r.intervals, run.segments, nFrames) }));
          } catch (e) {
            if (e instanceof WebAssembly.RuntimeError) throw e;
            run.error = e instanceof Error ? e.message : String(e);
          }
        }
        runs.push(run);
        done++;
        self.postMessage({ id, kind: 'progress', done, total, stage: `${tr.name} · ${method}` } satisfies Response);
        await tick();
      }
      t?.free();
      out.push({ name: tr.name, nFrames, runs });
    }
    return { result: out, transfer: [] };
  },
  scoreAgainst: ({ reference, segments, nFrames }) => ({ result: scoreSegments(reference, segments, nFrames), transfer: [] }),
  table2Rows: ({ rows }) => ({ result: rows.map((r) => table2Row(r.method, r.trials)), transfer: [] }),
  sweepStart: ({ paramsJson, radiiMm, ignorebandsFrames, reproject }) => {
    sweep?.free();
    sweep = null;
    sweep = new CoreSweep(paramsJson, { radiiMm, ignorebandsFrames, reproject });
    return { result: { cells: radiiMm.length * ignorebandsFrames.length * reproject.length }, transfer: [] };
  },
  sweepTrials: async ({ id, trials }) => {
    const s = sweep;
    if (!s) throw workerError('no sweep started');
    for (const t of trials) s.push(t.name, t.text, t.reference);
    for (;;) {
      const finished = s.step();
      const p = s.progress();
      self.postMessage({ id, kind: 'progress', done: p.done, total: p.total, stage: 'sweep' } satisfies Response);
      if (finished) break;
      await tick();
      if (sweep !== s) throw workerError('superseded by a newer sweep');
    }
    return { result: { trialsDone: s.trialsDone, cells: s.cells() }, transfer: [] };
  },
  importAnnotations: ({ name, text, format, defaultRateHz, nFrames }) =>
    ({ result: importAnnotations(name, text, format, defaultRateHz, nFrames), transfer: [] }),
  exportAnnotations: ({ trials, format }) => ({ result: { text: exportAnnotations(trials, format) }, transfer: [] }),
};

self.onmessage = async (ev: MessageEvent<Request>) => {
  const req = ev.data;
  try {
    await ready;
    debugHook();
    const handler = handlers[req.kind] as (r: Request) => Out<Kind> | Promise<Out<Kind>>;
    const { result, transfer } = await handler(req);
    self.postMessage({ id: req.id, kind: 'result', result } satisfies Response, transfer);
  } catch (e) {
    const fatal = fatalError(e);
    if (fatal) {
      self.postMessage({ kind: 'fatal', message: fatal } satisfies Response);
      return;
    }
    const error = e instanceof CoreError ? e.error : { file: 'compute worker', line: null, message: e instanceof Error ? e.message : String(e) };
    self.postMessage({ id: req.id, kind: 'error', error } satisfies Response);
  }
};
