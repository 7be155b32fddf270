// Messages between the live page and the live worker (`live.worker.ts`), which owns the
// core's `LiveSession`: framing, calibration, forward kinematics and online segmentation run
// there, so the page never waits on them.
import type { GloveProtocol } from '../glove/protocols';
import type { LiveSegment } from '../model/segmentation';

/** What the worker reports about the stream, at most every `snapshotMs`. */
export interface LiveSnapshot {
  /** Session it belongs to. */
  session: number;
  nFrames: number;
  /** Decoder counters: records decoded, bad records, records dropped (device sequence gaps), bytes discarded. */
  good: number;
  bad: number;
  dropped: number;
  discardedBytes: number;
  /** Joint positions of the last frame, `nJoints × 3`, mm, wrist frame (null before the first frame). */
  jointsMm: Float32Array | null;
  segments: LiveSegment[];
  /** Delays (frames after a segment's end until it became final) of the final segments. */
  delaysFrames: number[];
  /** SSSM picture: `maskSize × maskSize` values, row-major, 1 populated, 0 empty, 2 not final (null: not requested). */
  mask: Uint8Array | null;
  maskSize: number;
  /** Worker time spent in `feed` since the last snapshot (ms), and frames fed. */
  busyMs: number;
  fedFrames: number;
}

/** Page → worker. */
export type LiveRequest =
  | { kind: 'start'; session: number; protocol: GloveProtocol; calibrationJson: string; paramsJson: string }
  | { kind: 'chunk'; session: number; bytes: Uint8Array; hostTimeMs: number }
  /** Replays stored chunks at once (recovery), then reports a snapshot. */
  | { kind: 'replay'; session: number; chunks: { bytes: Uint8Array; hostTimeMs: number }[] }
  | { kind: 'mask'; session: number; size: number }
  | { kind: 'rawMeans'; id: number; session: number; fromFrame: number; toFrame: number }
  | { kind: 'finish'; id: number; session: number; name: string; rateHz: number }
  /** The simulated glove: a library trial as the bytes of `protocol`. */
  | { kind: 'simulate'; id: number; session: number; name: string; text: string; protocol: GloveProtocol; calibrationJson: string }
  /** Calibration helpers of the core (JSON in, JSON out). */
  | { kind: 'calibration'; id: number; session: number; op: CalibrationOp };

/** A calibration computation: the protocol's default, a check, a two-point table, the two-pose fit. */
export type CalibrationOp =
  | { op: 'default'; protocol: GloveProtocol; glove: string; person: string }
  | { op: 'check'; protocol: GloveProtocol; json: string }
  | { op: 'table'; json: string; tableName: string; csv: string }
  | { op: 'fit'; json: string; flatRaw: Float64Array; fistRaw: Float64Array }
  | { op: 'info'; protocol: GloveProtocol };

/** What a calibration computation returns: the calibration JSON (or the protocol info JSON) and fit warnings. */
export interface CalibrationResult {
  json: string;
  warnings: string[];
}

/** Worker → page. */
export type LiveResponse =
  | { kind: 'ready' }
  | { kind: 'snapshot'; snapshot: LiveSnapshot }
  | { kind: 'rawMeans'; id: number; means: Float64Array }
  | { kind: 'finished'; id: number; session: number; trialText: string; rawCsv: string; snapshot: LiveSnapshot }
  /** `timesS`: every record's time stamp in the trial, seconds since the first (one per record). */
  | { kind: 'simulated'; id: number; bytes: Uint8Array; recordEnds: Uint32Array; rateHz: number; timesS: Float64Array }
  | { kind: 'calibration'; id: number; result: CalibrationResult }
  | { kind: 'error'; session: number; id: number | null; message: string }
  /** The WASM instance trapped or ran out of memory: the worker must be replaced. */
  | { kind: 'fatal'; message: string };
