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
