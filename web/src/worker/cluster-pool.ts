// The clustering pool (paper §5): a few dedicated workers, each with its own WASM core,
// share the independent work of a clustering run: segmenting the trials (in chunks), the
// parts of every set's segment pairs (`cluster::Partition`: part k of n takes the segments
// a ≡ k mod n), and the merges. The merge sorts the edges, so the result does not depend on
// the number of workers or parts nor on the order they finish: it equals one worker's and
// the command line's (worker/cluster-wasm.test.ts).
//
// The scheduler is written against `ClusterExecutor` so the same code drives the browser's
// workers, an in-process core (unit tests) and Node worker threads (the benchmark).
import type { ReaderError } from '../model/trial';
import type { ClusterApi, ClusterKind, ClusterRequest, ClusterResponse } from './cluster-protocol';
import type { ClusterSummary, ClusterTrialFile, FlatSet, PartResult, PreparedTrial, SegmentSource, SetClustering } from '../model/cluster';
import type { CoreChosenSets, CoreSetChoice } from '../model/cluster-view';

/** Runs pool requests somewhere (a worker, a thread, this thread), one at a time. */
export interface ClusterExecutor {
  call<K extends ClusterKind>(kind: K, req: ClusterApi[K]['req'], onProgress?: (done: number, total: number) => void): Promise<ClusterApi[K]['res']>;
}

/** A failed pool request. */
export class ClusterError extends Error {
  constructor(readonly error: ReaderError, readonly cancelled = false, readonly crashed = false) {
    super(error.line === null ? `${error.file}: ${error.message}` : `${error.file}:${error.line}: ${error.message}`);
    this.name = 'ClusterError';
  }
}

/** One set to cluster (the paper's sets are one person's trials). */
export interface ClusterSetSpec {
  /** Stable key, e.g. `su01`. */
  key: string;
  /** Column heading, e.g. `set 01`. */
  label: string;
  trials: ClusterTrialFile[];
  /** Class id per trial (object or grasp). */
  classes: number[];
}

/** A clustering run. */
export interface ClusterJobSpec {
  sets: ClusterSetSpec[];
  /** `pipeline::Params` JSON for segmenting (its offsets must be `offsets`). */
  segParamsJson: string;
  /** Time-stacking offsets (frames). */
  offsets: number[];
  source: SegmentSource;
  /** `cluster::ClusterParams` JSON. */
  paramsJson: string;
  /** Parts per set; default {@link autoParts}. */
  parts?: number;
}

/** A set's clustering with what the page needs to show and open it. */
export interface ClusterRunSet {
  key: string;
  label: string;
  /** Trial names in set order. */
  names: string[];
  classes: number[];
  /** Each trial's segments (flat half-open pairs), as clustered. */
  segments: Uint32Array[];
  result: SetClustering;
}

/** A finished run. */
export interface ClusterRun {
  sets: ClusterRunSet[];
  summary: ClusterSummary;
  workers: number;
  partsPerSet: number;
  /** Wall times, ms. */
  timing: { prepareMs: number; clusterMs: number; mergeMs: number; totalMs: number };
}

/** Stage of a run and its progress (trials for `segmenting`, segment pairs for `clustering`, sets for `merging`). */
export type ClusterProgress = (stage: 'segmenting' | 'clustering' | 'merging', done: number, total: number) => void;

/**
 * Parts per set: one when there are at least twice as many sets as workers, else enough
 * parts that every worker has about two units to take (so an early finisher can help).
 */
export function autoParts(nSets: number, workers: number): number {
  if (nSets <= 0) return 1;
  return nSets >= 2 * workers ? 1 : Math.ceil((2 * workers) / nSets);
}

/** Segment pairs of different trials in a set with these segment counts: (S² − Σ sₜ²) / 2. */
export function crossTrialPairs(segmentCounts: ArrayLike<number>): number {
  let s = 0, sq = 0;
  for (let t = 0; t < segmentCounts.length; t++) {
    const c = segmentCounts[t] ?? 0;
    s += c;
    sq += c * c;
  }
  return (s * s - sq) / 2;
}

/**
 * Work of a set's segment pairs, in frame pairs: Σ |I_a|·|I_b| over the segments of different
 * trials, ((Σ_t F_t)² − Σ_t F_t²) / 2 with F_t a trial's segment frames (what the blocks cost
 * before pruning; the pool hands out the dearest parts first).
 */
export function crossTrialFramePairs(set: FlatSet): number {
  let s = 0, sq = 0, k = 0;
  for (let t = 0; t < set.segmentCounts.length; t++) {
    let f = 0;
    for (let n = 0; n < (set.segmentCounts[t] ?? 0); n++, k += 2) f += (set.segments[k + 1] ?? 0) - (set.segments[k] ?? 0);
    s += f;
    sq += f * f;
  }
  return (s * s - sq) / 2;
}

/** The flat input of a set's prepared trials. */
export function flatSet(trials: readonly PreparedTrial[]): FlatSet {
  const frames = Uint32Array.from(trials, (t) => t.pointsMm.length / 15);
  const segmentCounts = Uint32Array.from(trials, (t) => t.segments.length / 2);
  const pointsMm = new Float64Array(trials.reduce((n, t) => n + t.pointsMm.length, 0));
  const segments = new Uint32Array(trials.reduce((n, t) => n + t.segments.length, 0));
  let p = 0, s = 0;
  for (const t of trials) {
    pointsMm.set(t.pointsMm, p);
    segments.set(t.segments, s);
    p += t.pointsMm.length;
    s += t.segments.length;
  }
  return { pointsMm, frames, segments, segmentCounts };
}

/**
 * Runs `tasks` on the executors: each executor takes the next task when it is free. The
 * first failure stops the hand-out and rejects (running tasks are let finish).
 */
async function drain(executors: readonly ClusterExecutor[], tasks: readonly ((ex: ClusterExecutor) => Promise<void>)[]): Promise<void> {
  let next = 0;
  let failed = false;
  await Promise.all(executors.map(async (ex) => {
    while (!failed && next < tasks.length) {
      const task = tasks[next++];
      try {
        await task?.(ex);
      } catch (e) {
        failed = true;
        throw e;
      }
    }
  }));
}

/** Clusters the sets of `spec` on the executors (module comment). */
export async function runClustering(executors: readonly ClusterExecutor[], spec: ClusterJobSpec, onProgress: ClusterProgress = () => {}): Promise<ClusterRun> {
  if (executors.length === 0) throw new ClusterError({ file: 'clustering', line: null, message: 'no workers' });
  const t0 = performance.now();
  // 1. Segment every trial, in chunks.
  const all = spec.sets.flatMap((s, si) => s.trials.map((f, ti) => ({ f, si, ti })));
  const prepared: PreparedTrial[][] = spec.sets.map((s) => new Array<PreparedTrial>(s.trials.length));
  const chunk = Math.max(1, Math.min(16, Math.ceil(all.length / (4 * executors.length))));
  let segmented = 0;
  onProgress('segmenting', 0, all.length);
  const prepareTasks = [];
  for (let k = 0; k < all.length; k += chunk) {
    const items = all.slice(k, k + chunk);
    prepareTasks.push(async (ex: ClusterExecutor) => {
      const out = await ex.call('prepare', { trials: items.map((i) => i.f), segParamsJson: spec.segParamsJson, source: spec.source });
      items.forEach((i, n) => {
        const p = out[n];
        if (p) (prepared[i.si] as PreparedTrial[])[i.ti] = p;
      });
      segmented += items.length;
      onProgress('segmenting', segmented, all.length);
    });
  }
  await drain(executors, prepareTasks);
  const t1 = performance.now();

  // 2. The parts of every set, dearest first (by frame pairs, not segment pairs).
  const parts = spec.parts ?? autoParts(spec.sets.length, executors.length);
  const flats = prepared.map((p) => flatSet(p));
  const setPairs = flats.map((f) => crossTrialPairs(f.segmentCounts));
  const setCost = flats.map((f) => crossTrialFramePairs(f));
  const totalPairs = setPairs.reduce((a, b) => a + b, 0);
  const partDone = new Map<string, number>();
  let doneSum = 0;
  const partResults: PartResult[][] = spec.sets.map(() => new Array<PartResult>(parts));
  const units = spec.sets.flatMap((_, si) => Array.from({ length: parts }, (_, part) => ({ si, part })))
    .sort((a, b) => (setCost[b.si] ?? 0) - (setCost[a.si] ?? 0) || a.si - b.si || a.part - b.part);
  onProgress('clustering', 0, totalPairs);
  await drain(executors, units.map(({ si, part }) => async (ex: ClusterExecutor) => {
    const key = `${si}/${part}`;
    const report = (done: number) => {
      doneSum += done - (partDone.get(key) ?? 0);
      partDone.set(key, done);
      onProgress('clustering', doneSum, totalPairs);
    };
    const r = await ex.call('part', { set: flats[si] as FlatSet, offsets: spec.offsets, paramsJson: spec.paramsJson, part, parts }, (done) => report(done));
    report(r.pairsCompared);
    (partResults[si] as PartResult[])[part] = r;
  }));
  const t2 = performance.now();

  // 3. Merge each set, then the mean/total column.
  const results: SetClustering[] = new Array<SetClustering>(spec.sets.length);
  let merged = 0;
  onProgress('merging', 0, spec.sets.length);
  await drain(executors, spec.sets.map((s, si) => async (ex: ClusterExecutor) => {
    const f = flats[si] as FlatSet;
    results[si] = await ex.call('merge', {
      segments: f.segments, segmentCounts: f.segmentCounts, paramsJson: spec.paramsJson,
      parts: partResults[si] as PartResult[], classes: Uint32Array.from(s.classes),
    });
    onProgress('merging', ++merged, spec.sets.length);
  }));
  const summary = await (executors[0] as ClusterExecutor).call('summary', { scores: results.map((r) => r.scores) });
  const t3 = performance.now();
  return {
    sets: spec.sets.map((s, si) => ({
      key: s.key, label: s.label, names: s.trials.map((t) => t.name), classes: s.classes,
      segments: (prepared[si] as PreparedTrial[]).map((p) => p.segments), result: results[si] as SetClustering,
    })),
    summary,
    workers: executors.length,
    partsPerSet: parts,
    timing: { prepareMs: t1 - t0, clusterMs: t2 - t1, mergeMs: t3 - t2, totalMs: t3 - t0 },
  };
}

/** An executor over a message port (a browser `Worker` or a Node `worker_threads.Worker`). */
export class PortExecutor implements ClusterExecutor {
  private nextId = 1;
  private readonly pending = new Map<number, { resolve: (v: unknown) => void; reject: (e: ClusterError) => void; onProgress?: (done: number, total: number) => void }>();

  /**
   * `post` sends a request; call {@link PortExecutor.receive} with every message the other
   * side sends and {@link PortExecutor.fail} when it died.
   */
  constructor(private readonly post: (msg: ClusterRequest, transfer: Transferable[]) => void) {}

  call<K extends ClusterKind>(kind: K, req: ClusterApi[K]['req'], onProgress?: (done: number, total: number) => void): Promise<ClusterApi[K]['res']> {
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve: resolve as (v: unknown) => void, reject, onProgress });
      this.post({ ...req, id, kind } as ClusterRequest, []);
    });
  }

  receive(msg: ClusterResponse): void {
    if (msg.kind === 'fatal') {
      this.fail(msg.message);
      return;
    }
    const p = this.pending.get(msg.id);
    if (!p) return;
    if (msg.kind === 'progress') {
      p.onProgress?.(msg.done, msg.total);
      return;
    }
    this.pending.delete(msg.id);
    if (msg.kind === 'result') p.resolve(msg.result);
    else p.reject(new ClusterError(msg.error));
  }

  /** Rejects every pending request (the worker stopped or was cancelled). */
  fail(message: string, cancelled = false): void {
    const pending = [...this.pending.values()];
    this.pending.clear();
    for (const p of pending) p.reject(new ClusterError({ file: 'clustering worker', line: null, message }, cancelled, !cancelled));
  }
}

/** Default worker count: the machine's cores (at least 1, at most 16). */
export function defaultWorkers(): number {
  const n = typeof navigator !== 'undefined' ? navigator.hardwareConcurrency : 0;
  return Math.max(1, Math.min(16, n || 2));
}

/** The browser's pool: dedicated module workers, started on the first run, replaced on cancel. */
export class ClusterPool {
  private workers: { worker: Worker; ex: PortExecutor }[] = [];

  constructor(private readonly factory: () => Worker = () =>
    new Worker(new URL('./cluster.worker.ts', import.meta.url), { type: 'module', name: 'handseg-cluster' })) {}

  /** Number of workers started. */
  get size(): number {
    return this.workers.length;
  }

  private ensure(n: number): PortExecutor[] {
    while (this.workers.length > n) this.workers.pop()?.worker.terminate();
    while (this.workers.length < n) {
      const worker = this.factory();
      const ex = new PortExecutor((msg, transfer) => worker.postMessage(msg, transfer));
      worker.onmessage = (ev: MessageEvent<ClusterResponse>) => {
        if (ev.data.kind === 'fatal') this.drop(worker, ev.data.message, false);
        else ex.receive(ev.data);
      };
      worker.onerror = (ev: ErrorEvent) => {
        ev.preventDefault();
        this.drop(worker, ev.message || 'a clustering worker stopped', false);
      };
      this.workers.push({ worker, ex });
    }
    return this.workers.map((w) => w.ex);
  }

  private drop(worker: Worker, message: string, cancelled: boolean): void {
    const i = this.workers.findIndex((w) => w.worker === worker);
    if (i < 0) return;
    const [w] = this.workers.splice(i, 1);
    w?.worker.terminate();
    w?.ex.fail(message, cancelled);
    // A crashed worker is replaced at once (a cancelled pool is restarted by the next run).
    if (!cancelled) this.ensure(this.workers.length + 1);
  }

  /** Runs `spec` on `workers` workers. */
  run(spec: ClusterJobSpec, workers: number, onProgress?: ClusterProgress): Promise<ClusterRun> {
    return runClustering(this.ensure(Math.max(1, workers)), spec, onProgress);
  }

  /**
   * The core's sets of `choice` among `names` (paper §6.3), answered by the pool's first
   * worker (started if the pool has none; a run keeps it).
   */
  chooseSets(names: readonly string[], choice: CoreSetChoice): Promise<CoreChosenSets> {
    const [ex] = this.ensure(Math.max(1, this.workers.length));
    return (ex as PortExecutor).call('sets', { names: [...names], choice });
  }

  /** Stops every worker (a running WASM call cannot be interrupted); the run rejects as cancelled. */
  cancel(): void {
    for (const w of [...this.workers]) this.drop(w.worker, 'cancelled', true);
  }
}
