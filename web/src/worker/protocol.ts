// Messages between the main thread and the one compute worker that owns the WASM core.
// Every request carries an id; the worker answers it with exactly one `result` or `error`
// (and any number of `progress` messages before). `fatal` means the WASM instance is
// unusable (a Rust panic or trap): the client replaces the worker.
import type { Interval, ReaderError, TrialSummary } from '../model/trial';
import type { Span, TrialMeasures } from '../model/analysis';
import type { AnnotationFormat, TrialAnnotations } from '../model/annotation-io';

/** The skeleton as the core defines it (GraspDB14 `default.xmlskel`, method.md §2). */
export interface Skeleton {
  /** Joint names in skeleton order (`root`, `th-tmc`, …, `lf-tip`). */
  jointNames: string[];
  /** Parent joint index per joint, −1 for the root; length = number of joints. */
  parents: Int32Array;
  /** The five feature joints (th-tip, if-dip, mf-dip, rf-dip, lf-dip), joint indices. */
  featureJoints: Uint32Array;
}

/** A synthetic database to generate: people 1…`subjects`, which set-ups, the seed. */
export interface SynthPlanConfig {
  subjects: number;
  setup: 'controlled' | 'uncontrolled' | 'both';
  seed: number;
}

/** `full` applies the wrist rotations, `fixed-root` skips them (method.md §2). */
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

/** The paper §6.2 measures of a segmentation against the reference annotation. */
export interface SegScores {
  /** Overlap union ratio per reference interval (best IoU). */
  overlapUnion: number[];
  overlapUnionMean: number;
  overlapUnionStd: number;
  /** Distance of each reference cut to the closest computed cut, frames. */
  cutLocalisationFrames: number[];
  cutLocalisationMean: number;
  cutLocalisationStd: number;
  numberOfCuts: number;
  referenceNumberOfCuts: number;
}

/** A finished segmentation as the main thread keeps it (the worker keeps the SSSM). */
export interface SegResult {
  /** Cache key (trial key and parameters). */
  key: string;
  nFrames: number;
  method: string;
  search: string;
  /** Stacked dimension N. */
  dim: number;
  radiusConstMm: number;
  /** r = R·√N, mm. */
  radiusMm: number;
  /** Segments, half-open 0-based. */
  segments: { startFrame: number; endFrame: number }[];
  /** Cut positions (a cut at p lies between frames p − 1 and p). */
  cuts: number[];
  /** Populated fraction of the whole SSSM; null until counted (band: `countPopulated`). */
  populatedFraction: number | null;
  /** Measures against the reference; null without a reference annotation. */
  scores: SegScores | null;
  /** Contours, flat `[s_0, e_0, s_1, e_1, …]`, 0-based inclusive columns per row. */
  contours: Uint32Array;
  /** Wall time of the job in the worker, ms. */
  elapsedMs: number;
}

/** The SSSM image of a window: RGBA8 row-major `height × width × 4`. */
export interface SssmImage {
  key: string;
  row0: number;
  row1: number;
  col0: number;
  col1: number;
  width: number;
  height: number;
  rgba: Uint8ClampedArray;
}

/** Colours of the SSSM image: paper Fig. 2, or colour-blind and greyscale safe. */
export type Palette = 'paper' | 'safe';

/** A named reference annotation of a trial (paper §6.2), as the analysis views compare with it. */
export interface ReferenceSet {
  name: string;
  /** Half-open 0-based intervals with their labels (`.rest`, `reach-…`, …; `.`-labels are segments). */
  intervals: Interval[];
}

/** A trial to analyse: its GraspDB14 text and its reference sets. */
export interface AnalysisTrial {
  name: string;
  text: string;
  references: ReferenceSet[];
}

/** One method on one trial: segments, cuts and the measures against each reference set. */
export interface MethodRun {
  method: string;
  /** Segments (rests, grasps), half-open 0-based, sorted. */
  segments: Span[];
  /** Cut positions (paper §6.2). */
  cuts: number[];
  /** Worker time of the segmentation, ms. */
  elapsedMs: number;
  /** Why the method failed on this trial, or null. */
  error: string | null;
  /** Per reference set (same order as the request's), the paper §6.2 measures. */
  measures: { reference: string; measures: TrialMeasures }[];
}

/** Every method on one trial. */
export interface TrialAnalysis {
  name: string;
  nFrames: number;
  runs: MethodRun[];
}

/** One cell of the sweep (`sweep::SweepCell`): means over the trials done. */
export interface SweepCellResult {
  radius: number;
  ignoreband: number;
  reproject: boolean;
  overlapUnion: number;
  cutLocalisation: number;
  numberOfCuts: number;
}

/** Every request kind with its payload (`req`) and the payload of its result (`res`). */
export interface Api {
  /** Loads the core; answers its version and skeleton. */
  hello: { req: Record<string, never>; res: { version: string; skeleton: Skeleton } };
  /** Parses a trial file and reports its summary. */
  summarizeTrial: { req: { name: string; text: string }; res: TrialSummary };
  /** Parses an annotation file against a trial of `nFrames` frames. */
  parseAnnotation: { req: { name: string; text: string; nFrames: number }; res: Interval[] };
  /** Parses a trial (and its annotation) and computes the joint positions of every frame. */
  openTrial: {
    req: { name: string; text: string; annotation: { name: string; text: string } | null; wrist: WristMode };
    res: OpenedTrial;
  };
  /**
   * Generates trials `[start, start + count)` of the synthetic database planned by
   * `plan` (issue 4, the same bytes as `handseg generate`); answers the plan's size and the
   * files (trial and `_annot.txt`, GraspDB14 text).
   */
  generateTrials: { req: { plan: SynthPlanConfig; start: number; count: number }; res: { total: number; files: { name: string; text: string }[] } };
  /** Recomputes the joint positions of the open trial in another wrist mode. */
  setWristMode: { req: { wrist: WristMode }; res: { positionsMm: Float32Array } };
  /**
   * Segments the open trial (in steps, posting `progress`); answers from the worker's
   * cache when `key` was computed already. A newer `segment` request supersedes it.
   */
  segment: { req: { key: string; paramsJson: string }; res: SegResult };
  /**
   * Counts the populated fraction of a cached segmentation's banded SSSM (O(n²), in steps
   * with `progress`); a newer `segment` or count request supersedes it.
   */
  countPopulated: { req: { key: string }; res: { key: string; populatedFraction: number } };
  /** Renders the window of a cached segmentation's SSSM; fails when `key` is not cached. */
  sssmImage: {
    req: { key: string; row0: number; row1: number; col0: number; col1: number; width: number; height: number; palette: Palette };
    res: SssmImage;
  };
  /** One cell of a cached segmentation: stacked distance (mm) and whether it is populated. */
  sssmCell: { req: { key: string; i: number; j: number }; res: { i: number; j: number; distanceMm: number; inRadius: boolean } | null };
  /**
   * Segments each trial with each method (`methodParamsJson` per method) and scores every
   * run against each reference set (both overlap readings); `progress` after every
   * trial × method. The analysis views (compare, evaluate) use it.
   */
  analyseTrials: { req: { trials: AnalysisTrial[]; methods: string[]; paramsJson: Record<string, string> }; res: TrialAnalysis[] };
  /**
   * The paper §6.2 measures of `segments` against `reference` (e.g. one annotator's set
   * against another's) on a trial of `nFrames` frames.
   */
  scoreAgainst: { req: { reference: Interval[]; segments: Span[]; nFrames: number }; res: TrialMeasures };
  /** Starts a parameter sweep (paper §6.1) around `paramsJson`; replaces one already started. */
  sweepStart: { req: { paramsJson: string; radiiMm: number[]; ignorebandsFrames: number[]; reproject: boolean[] }; res: { cells: number } };
  /**
   * Adds annotated trials to the started sweep and runs them (one trial × one radius per
   * step, `progress` in those units); answers the cells over every trial added so far.
   */
  sweepTrials: { req: { trials: { name: string; text: string; reference: Interval[] }[] }; res: { trialsDone: number; cells: SweepCellResult[] } };
  /**
   * Reads an annotation file (`_annot.txt`, JSON, CSV, `.eaf`; `format` null: by its name)
   * into annotation sets per trial (issue 5); `nFrames` (0 = unknown) checks a GraspDB14 file.
   */
  importAnnotations: {
    req: { name: string; text: string; format: AnnotationFormat | null; defaultRateHz: number; nFrames: number };
    res: TrialAnnotations[];
  };
  /** Writes annotation sets in `format` (`graspdb14`: one trial with one set; `eaf`: one trial). */
  exportAnnotations: { req: { trials: TrialAnnotations[]; format: AnnotationFormat }; res: { text: string } };
}

/** A request kind. */
export type Kind = keyof Api;

/** A request as posted to the worker. */
export type Request = { [K in Kind]: { id: number; kind: K } & Api[K]['req'] }[Kind];

/** The worker's messages. */
export type Response =
  | { id: number; kind: 'result'; result: Api[Kind]['res'] }
  | { id: number; kind: 'error'; error: ReaderError }
  | { id: number; kind: 'progress'; done: number; total: number; stage?: string }
  | { kind: 'fatal'; message: string };
