// Plain data types shared by the worker, the library and the views. Everything here is
// structured-cloneable (it crosses postMessage and is stored in IndexedDB).

/** Recording set-up, from the GraspDB14 file name (`ex01`, `ex02`, `ex03`, `calib`). */
export type Setup = 'uncontrolled' | 'single-action' | 'controlled' | 'calibration' | 'unknown';

/** Every set-up, in the order the filter menu lists them. */
export const SETUPS: readonly Setup[] = ['controlled', 'uncontrolled', 'single-action', 'calibration', 'unknown'];

/** Human label of a set-up. */
export const SETUP_LABEL: Readonly<Record<Setup, string>> = {
  controlled: 'controlled',
  uncontrolled: 'uncontrolled',
  'single-action': 'single action',
  calibration: 'calibration',
  unknown: 'unknown',
};

/** Metadata parsed from a trial's file name by the core reader; null = not in the name. */
export interface TrialMeta {
  setup: Setup;
  objectId: number | null;
  objectName: string | null;
  /** Feix taxonomy grasp number (paper Table 1). */
  graspId: number | null;
  graspName: string | null;
  subject: number | null;
  trial: number | null;
}

/** What the core reader reports about a trial file, without its samples. */
export interface TrialSummary {
  meta: TrialMeta;
  nFrames: number;
  /** Time of the last frame after the first, seconds. */
  durationS: number;
  /** Estimated sample rate (median timestamp step), Hz. */
  rateHz: number;
  /** Gaps of about 1.5 nominal steps or more. */
  droppedSamples: number;
  /** True when the file holds raw sensor counts instead of radians. */
  rawCounts: boolean;
  /** Where an imported trial came from (`NinaPro MAT`, `MAT`, `CSV`, `TSV`); absent for GraspDB14 text. */
  sourceFormat?: string;
}

/** One annotated interval: half-open `[startFrame, endFrame)`, 0-based frames. */
export interface Interval {
  startFrame: number;
  endFrame: number;
  label: string;
}

/** A reader error: the file, the 1-based line (null when not tied to a line) and the problem. */
export interface ReaderError {
  file: string;
  line: number | null;
  message: string;
}

/** `file:line: message`, the reader's own wording. */
export function formatReaderError(e: ReaderError): string {
  return e.line === null ? `${e.file}: ${e.message}` : `${e.file}:${e.line}: ${e.message}`;
}

/** The skeleton as the core defines it (GraspDB14 `default.xmlskel`, the hand model of paper Fig. 4, docs/method.md). */
export interface Skeleton {
  /** Joint names in skeleton order (`root`, `th-tmc`, …, `lf-tip`). */
  jointNames: string[];
  /** Parent joint index per joint, −1 for the root; length = number of joints. */
  parents: Int32Array;
  /** The five feature joints (th-tip, if-dip, mf-dip, rf-dip, lf-dip), joint indices. */
  featureJoints: Uint32Array;
}

/** `full` applies the wrist rotations, `fixed-root` skips them (the hand model, docs/method.md). */
export type WristMode = 'full' | 'fixed-root';

/** A trial opened for viewing: what the 3D hand and the timeline draw. */
export interface OpenedTrial {
  name: string;
  nFrames: number;
  nJoints: number;
  /** Seconds since the first frame, one per frame. */
  timeS: Float64Array;
  /** Joint positions, frame-major `[frame][joint][xyz]`, `nFrames * nJoints * 3`, mm, wrist frame. */
  positionsMm: Float32Array;
  /** The paired reference annotation (half-open, 0-based), empty when none. */
  intervals: Interval[];
  /** Content key of trial and annotation (name, lengths, hashes): segmentations are cached under it. */
  trialKey: string;
}
