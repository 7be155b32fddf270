// Messages between the main thread and the one compute worker that owns the WASM core.
// Every request carries an id; the worker answers it with exactly one `result` or `error`
// (and any number of `progress` messages before). `fatal` means the WASM instance is
// unusable (a Rust panic or trap): the client replaces the worker.
import type { AnalysisTrial, Span, SweepCellResult, Table2Row, TrialAnalysis, TrialMeasures } from '../model/analysis';
import type { AnnotationFormat, TrialAnnotations } from '../model/annotation-io';
import type { Palette } from '../model/palette';
import type { MethodPresets } from '../model/presets';
import type { SegResult, SssmImage } from '../model/segmentation';
import type { SynthPlanConfig } from '../model/synth';
import type { ImportedRecording, ImportOptions, RecordingInspection } from '../model/recording';
import type { Interval, OpenedTrial, ReaderError, Skeleton, TrialSummary, WristMode } from '../model/trial';

/** Every request kind with its payload (`req`) and the payload of its result (`res`). */
export interface Api {
  /** Loads the core; answers its version and skeleton. */
  hello: { req: Record<string, never>; res: { version: string; skeleton: Skeleton } };
  /** The core's method presets and parameter defaults (the main thread installs them once at start-up). */
  methodPresets: { req: Record<string, never>; res: MethodPresets };
  /** Parses a trial file and reports its summary. */
  summarizeTrial: { req: { name: string; text: string }; res: TrialSummary };
  /** Opens a MATLAB or CSV/TSV recording (docs/formats.md): its trials as GraspDB14 text. */
  importRecording: {
    req: { name: string; bytes: Uint8Array; companion: { name: string; bytes: Uint8Array } | null; options: ImportOptions };
    res: ImportedRecording;
  };
  /** What a recording holds before it is opened (MAT variables, a CSV header). */
  inspectRecording: { req: { name: string; bytes: Uint8Array }; res: RecordingInspection };
  /** Parses an annotation file against a trial of `nFrames` frames. */
  parseAnnotation: { req: { name: string; text: string; nFrames: number }; res: Interval[] };
  /** Parses a trial (and its annotation) and computes the joint positions of every frame. */
  openTrial: {
    req: { name: string; text: string; annotation: { name: string; text: string } | null; wrist: WristMode };
    res: OpenedTrial;
  };
  /**
   * Generates trials `[start, start + count)` of the synthetic database planned by
   * `plan` (the same bytes as `handseg generate`, docs/cli.md); answers the plan's size and the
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
  /**
   * Paper Table 2 by the core (`table2_row_json`): one row per method, its trials' measures
   * pooled in the order given.
   */
  table2Rows: { req: { rows: { method: string; trials: TrialMeasures[] }[] }; res: Table2Row[] };
  /** Starts a parameter sweep (paper §6.1) around `paramsJson`; replaces one already started. */
  sweepStart: { req: { paramsJson: string; radiiMm: number[]; ignorebandsFrames: number[]; reproject: boolean[] }; res: { cells: number } };
  /**
   * Adds annotated trials to the started sweep and runs them (one trial × one radius per
   * step, `progress` in those units); answers the cells over every trial added so far.
   */
  sweepTrials: { req: { trials: { name: string; text: string; reference: Interval[] }[] }; res: { trialsDone: number; cells: SweepCellResult[] } };
  /**
   * Reads an annotation file (`_annot.txt`, JSON, CSV, `.eaf`; `format` null: by its name)
   * into annotation sets per trial (docs/formats.md); `nFrames` (0 = unknown) checks a GraspDB14 file.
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
