// The main thread's side of the compute worker: typed requests, one module worker at a
// time, and replacement of a worker that crashed (pending requests are rejected and the
// app is told, so it can say so and re-open what it showed).
import type { MethodPresets } from '../model/presets';
import type { ReaderError } from '../model/trial';
import type { Api, Kind, Request, Response } from './protocol';

/** A request that failed: the reader's error, or a crash of the worker. */
export class ComputeError extends Error {
  constructor(readonly error: ReaderError, readonly crashed = false, readonly cancelled = false) {
    super(error.line === null ? `${error.file}: ${error.message}` : `${error.file}:${error.line}: ${error.message}`);
    this.name = 'ComputeError';
  }
}

/** Progress of a long request: `done` of `total` units in `stage` (when the worker names one). */
export type OnProgress = (done: number, total: number, stage?: string) => void;

interface Pending {
  resolve: (v: unknown) => void;
  reject: (e: ComputeError) => void;
  onProgress?: OnProgress;
  /** What the request does, for the user when it is lost (see {@link jobLabel}). */
  job: string;
}

/** What a request does, in words (kinds not listed read as their name). */
const JOB: { [K in Kind]?: (req: Api[K]['req']) => string } = {
  summarizeTrial: (r) => `reading ${r.name}`,
  parseAnnotation: (r) => `reading ${r.name}`,
  importRecording: (r) => `importing ${r.name}`,
  inspectRecording: (r) => `reading ${r.name}`,
  openTrial: (r) => `opening ${r.name}`,
  generateTrials: (r) => `generating trials ${r.start + 1}–${r.start + r.count}`,
  setWristMode: () => 'changing the wrist mode',
  segment: () => 'segmenting the open trial',
  countPopulated: () => 'counting the populated SSSM cells',
  sssmImage: () => 'drawing the SSSM',
  sssmCell: () => 'reading an SSSM cell',
  analyseTrials: (r) => `analysing ${r.trials.length === 1 ? r.trials[0]?.name ?? '1 trial' : `${r.trials.length} trials`}`,
  scoreAgainst: () => 'scoring one reference set against another',
  methodPresets: () => 'reading the method presets',
  table2Rows: (r) => `pooling Table 2 (${r.rows.length} methods)`,
  sweepStart: () => 'starting the parameter sweep',
  sweepTrials: (r) => `the parameter sweep (${r.trials.length} trials)`,
  importAnnotations: (r) => `importing ${r.name}`,
  exportAnnotations: () => 'exporting annotations',
};

/** What request `kind` with `req` does, in words. */
export function jobLabel<K extends Kind>(kind: K, req: Api[K]['req']): string {
  const f = JOB[kind] as ((r: Api[K]['req']) => string) | undefined;
  return f ? f(req) : kind;
}

/** Makes a module worker; injectable so tests can pass a fake. */
export type WorkerFactory = () => Worker;

/** Default factory: the bundled compute worker. */
export const defaultWorkerFactory: WorkerFactory = () =>
  new Worker(new URL('./compute.worker.ts', import.meta.url), { type: 'module', name: 'handseg-compute' });

export class ComputeClient {
  private worker: Worker;
  private nextId = 1;
  private readonly pending = new Map<number, Pending>();
  /** Called after a crashed worker was replaced, with the crash message and the jobs it lost (in words, in order sent). */
  onRestart: (message: string, lost: string[]) => void = () => {};
  /** Called after the worker was replaced on purpose by {@link ComputeClient.cancel}. */
  onCancelled: () => void = () => {};
  /** How many times the worker was replaced after a crash. */
  restarts = 0;
  /** How many times the worker was replaced to cancel its work. */
  cancels = 0;

  constructor(private readonly factory: WorkerFactory = defaultWorkerFactory) {
    this.worker = this.spawn();
  }

  private spawn(): Worker {
    const w = this.factory();
    w.onmessage = (ev: MessageEvent<Response>) => this.receive(ev.data);
    w.onerror = (ev: ErrorEvent) => {
      ev.preventDefault();
      this.crash(ev.message || 'the compute worker stopped');
    };
    w.onmessageerror = () => this.crash('a message from the compute worker could not be read');
    return w;
  }

  private receive(msg: Response): void {
    if (msg.kind === 'fatal') {
      this.crash(msg.message);
      return;
    }
    const p = this.pending.get(msg.id);
    if (!p) return;
    if (msg.kind === 'progress') {
      p.onProgress?.(msg.done, msg.total, msg.stage);
      return;
    }
    this.pending.delete(msg.id);
    if (msg.kind === 'result') p.resolve(msg.result);
    else p.reject(new ComputeError(msg.error));
  }

  /** Terminates the current worker, rejects what was pending and starts a fresh one. */
  private crash(message: string): void {
    this.worker.terminate();
    const pending = [...this.pending.values()];
    this.pending.clear();
    this.restarts++;
    this.worker = this.spawn();
    for (const p of pending) p.reject(new ComputeError({ file: 'compute worker', line: null, message }, true));
    this.onRestart(message, [...new Set(pending.map((p) => p.job))]);
  }

  /**
   * Cancels whatever the worker is doing: a running WASM call cannot be interrupted, so the
   * worker is terminated and a fresh one started (its WASM instance empty: the caller
   * re-sends what it needs). Pending requests reject with a `cancelled` {@link ComputeError}.
   */
  cancel(): void {
    this.worker.terminate();
    const pending = [...this.pending.values()];
    this.pending.clear();
    this.cancels++;
    this.worker = this.spawn();
    for (const p of pending) p.reject(new ComputeError({ file: 'compute worker', line: null, message: 'cancelled' }, false, true));
    this.onCancelled();
  }

  /** Number of requests still waiting for an answer. */
  get busy(): number {
    return this.pending.size;
  }

  /** Sends one request; resolves with its result or rejects with a {@link ComputeError}. */
  request<K extends Kind>(kind: K, payload: Api[K]['req'], onProgress?: OnProgress,
    transfer: Transferable[] = []): Promise<Api[K]['res']> {
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve: resolve as (v: unknown) => void, reject, onProgress, job: jobLabel(kind, payload) });
      this.worker.postMessage({ ...payload, id, kind } as Request, transfer);
    });
  }

  /** The core's method presets and parameter defaults (checked by the core's facade). */
  methodPresets(): Promise<MethodPresets> {
    return this.request('methodPresets', {});
  }

  /** Stops the worker for good. */
  dispose(): void {
    this.worker.terminate();
    this.pending.clear();
  }
}

/**
 * The user's message after `worker` was replaced: why, and which jobs were lost (with the
 * trial open at the time, when there is one).
 */
export function restartNotice(worker: string, message: string, lost: readonly string[], openTrial: string | null = null): string {
  const jobs = lost.length ? `Lost: ${lost.join('; ')}${openTrial ? ` (open trial ${openTrial})` : ''}.` : 'No job was running.';
  return `The ${worker} stopped (${message}) and was restarted. ${jobs}`;
}
