// The page's side of the live worker: typed messages, one session at a time.
import type { CalibrationOp, CalibrationResult, LiveRequest, LiveResponse, LiveSnapshot } from './live-protocol';
import type { SimulatedStream } from '../glove/simulated-port';
import type { GloveProtocol } from '../glove/protocols';

/** What a finished session gives back. */
export interface FinishedSession {
  /** GraspDB14 trial text of every frame received ('' when none). */
  trialText: string;
  /** Raw sidecar CSV (`frame,device_time_s,status,<channels>`). */
  rawCsv: string;
  snapshot: LiveSnapshot;
}

export class LiveClient {
  private worker: Worker;
  private nextId = 1;
  private nextSession = 1;
  private current = -1;
  private readonly waiting = new Map<number, { resolve: (v: unknown) => void; reject: (e: Error) => void }>();
  /** Called with every snapshot of the current session. */
  onSnapshot: (s: LiveSnapshot) => void = () => {};
  /** Called with an error of a session (bad calibration, a core error while feeding). */
  onError: (message: string) => void = () => {};
  /**
   * Called after the worker died (an error event, a trap or out of memory in its core) and a
   * fresh one replaced it, with the reason and the session that was lost (-1: none).
   */
  onCrash: (message: string, session: number) => void = () => {};
  /** Times the worker was replaced after a crash. */
  restarts = 0;

  constructor(private readonly factory: () => Worker = () => new Worker(new URL('./live.worker.ts', import.meta.url), { type: 'module', name: 'handseg-live' })) {
    this.worker = this.spawn();
  }

  private spawn(): Worker {
    const w = this.factory();
    w.onmessage = (ev: MessageEvent<LiveResponse>) => this.receive(ev.data);
    w.onerror = (ev) => { ev.preventDefault(); this.crash(ev.message || 'the live worker stopped'); };
    return w;
  }

  /** Replaces the dead worker; what was asked of it rejects, the session is gone. */
  private crash(message: string): void {
    this.worker.terminate();
    this.restarts++;
    this.worker = this.spawn();
    const waiting = [...this.waiting.values()];
    this.waiting.clear();
    const lost = this.current;
    this.current = -1;
    for (const w of waiting) w.reject(new Error(`the live worker stopped (${message})`));
    this.onCrash(message, lost);
  }

  private receive(msg: LiveResponse): void {
    switch (msg.kind) {
      case 'ready': return;
      case 'fatal': this.crash(msg.message); return;
      case 'snapshot': if (msg.snapshot.session === this.current) this.onSnapshot(msg.snapshot); return;
      case 'rawMeans': this.waiting.get(msg.id)?.resolve(msg.means); this.waiting.delete(msg.id); return;
      case 'finished': this.waiting.get(msg.id)?.resolve({ trialText: msg.trialText, rawCsv: msg.rawCsv, snapshot: msg.snapshot }); this.waiting.delete(msg.id); return;
      case 'simulated': this.waiting.get(msg.id)?.resolve(msg); this.waiting.delete(msg.id); return;
      case 'calibration': this.waiting.get(msg.id)?.resolve(msg.result); this.waiting.delete(msg.id); return;
      case 'error': {
        const w = msg.id !== null ? this.waiting.get(msg.id) : undefined;
        if (w && msg.id !== null) { w.reject(new Error(msg.message)); this.waiting.delete(msg.id); }
        else this.onError(msg.message);
      }
    }
  }

  private send(msg: LiveRequest, transfer: Transferable[] = []): void {
    this.worker.postMessage(msg, transfer);
  }

  private ask<T>(build: (id: number) => LiveRequest): Promise<T> {
    const id = this.nextId++;
    return new Promise<T>((resolve, reject) => {
      this.waiting.set(id, { resolve: resolve as (v: unknown) => void, reject });
      this.send(build(id));
    });
  }

  /** Starts a new session (the previous one is dropped); returns its number. */
  start(protocol: GloveProtocol, calibrationJson: string, paramsJson: string): number {
    this.current = this.nextSession++;
    this.send({ kind: 'start', session: this.current, protocol, calibrationJson, paramsJson });
    return this.current;
  }

  /** The session snapshots are reported for (-1: none). */
  get session(): number {
    return this.current;
  }

  /** Feeds a chunk to the current session (copied; the caller keeps its buffer). */
  chunk(bytes: Uint8Array, hostTimeMs: number): void {
    if (this.current < 0) return;
    const copy = bytes.slice();
    this.send({ kind: 'chunk', session: this.current, bytes: copy, hostTimeMs }, [copy.buffer]);
  }

  /** Feeds stored chunks at once (recovery). */
  replay(chunks: { bytes: Uint8Array; hostTimeMs: number }[]): void {
    this.send({ kind: 'replay', session: this.current, chunks });
  }

  /** Asks for a snapshot with the SSSM picture (at most `size` × `size`). */
  requestMask(size: number): void {
    if (this.current >= 0) this.send({ kind: 'mask', session: this.current, size });
  }

  /** Mean raw counts (GraspDB14 column order, NaN where not measured) of frames `[from, to)`. */
  rawMeans(fromFrame: number, toFrame: number): Promise<Float64Array> {
    const session = this.current;
    return this.ask((id) => ({ kind: 'rawMeans', id, session, fromFrame, toFrame }));
  }

  /** The bytes a glove of `protocol` would send for trial `name` / `text` (the simulated glove). */
  async simulate(name: string, text: string, protocol: GloveProtocol, calibrationJson: string): Promise<Omit<SimulatedStream, 'start' | 'stop'>> {
    const r = await this.ask<{ bytes: Uint8Array; recordEnds: Uint32Array; rateHz: number; timesS: Float64Array }>((id) => ({ kind: 'simulate', id, session: -1, name, text, protocol, calibrationJson }));
    return { bytes: r.bytes, recordEnds: r.recordEnds, rateHz: r.rateHz, timesS: r.timesS };
  }

  /** A calibration computation in the core (rejects with the core's message). */
  calibration(op: CalibrationOp): Promise<CalibrationResult> {
    return this.ask((id) => ({ kind: 'calibration', id, session: -1, op }));
  }

  /** Ends the current session: the online segmentation finishes; returns the recording. */
  finish(name: string, rateHz: number): Promise<FinishedSession> {
    const session = this.current;
    this.current = -1;
    return this.ask((id) => ({ kind: 'finish', id, session, name, rateHz }));
  }
}
