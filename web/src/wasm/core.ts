// Typed facade over the generated WASM glue (`./pkg`), used only inside the compute
// worker and in Node tests. It turns the binding's flat arrays and `file:line: message`
// errors into the app's types; it computes nothing itself.
import init, {
  AnnotationIntervals, ClusterPartJob, SegmentJob, SegmentationResult, SweepRun, SynthPlan, TrialHandle, WristMode as PkgWristMode, debug_exhaust_memory, export_annotations,
  feature_joints, choose_cluster_sets_json, cluster_merge, cluster_summary, heap_bytes, heap_reset_peak, import_annotations, import_recording, initSync, inspect_recording, joint_names,
  mean_std, method_presets_json, parse_annotation, score_segments_json, skeleton_parents, table2_row_json, version,
} from './pkg/handseg.js';
import type { MeanStd, Span, SweepCellResult, SweepGridSpec, Table2Row, TrialMeasures } from '../model/analysis';
import { fromHandsegJson, toHandsegJson, type AnnotationFormat, type TrialAnnotations } from '../model/annotation-io';
import type { Interval, ReaderError, Setup, Skeleton, TrialSummary, WristMode } from '../model/trial';
import type { SegStage } from '../model/seg-params';
import type { Palette } from '../model/palette';
import type { SegResult, SegScores } from '../model/segmentation';
import type { SynthPlanConfig } from '../model/synth';
import type { ImportedRecording, ImportOptions, RecordingInspection } from '../model/recording';
import type { ClusterSummary, FlatSet, MergeRequest, PartResult, SegmentSource, SetClustering, SetScores } from '../model/cluster';
import type { CoreChosenSets, CoreSetChoice } from '../model/cluster-view';
import { parseMethodPresets, type MethodPresets } from '../model/presets';

/** The instance's linear memory (for the benchmark's memory figures). */
let memory: WebAssembly.Memory | null = null;

/** Loads the WASM module in a browser (fetches the bundled `.wasm`). */
export async function loadCore(): Promise<void> {
  memory = (await init()).memory;
}

/** Loads the WASM module from its bytes (Node tests). */
export function loadCoreSync(wasmBytes: BufferSource): void {
  memory = initSync({ module: wasmBytes }).memory;
}

/** The crate version. */
export function coreVersion(): string {
  return version();
}

/**
 * The method presets and parameter defaults (`method_presets_json`, the document
 * `handseg-method-presets/1` of `pipeline::presets`), parsed and checked
 * ({@link parseMethodPresets} throws a `PresetsError` naming the field).
 */
export function methodPresets(): MethodPresets {
  return parseMethodPresets(method_presets_json());
}

/** The skeleton the core computes positions for. */
export function coreSkeleton(): Skeleton {
  return { jointNames: joint_names(), parents: skeleton_parents(), featureJoints: feature_joints() };
}

/**
 * Why a worker must be replaced after `e`, or null for an ordinary error: a trap of the WASM
 * instance (`RuntimeError`: `unreachable` after a failed allocation or an abort — its state
 * is lost) or a failed memory allocation (`RangeError` from growing memory or a buffer).
 */
export function fatalError(e: unknown): string | null {
  const mib = Math.round((memory?.buffer.byteLength ?? 0) / 2 ** 20);
  const oom = mib >= 2048 ? `, out of memory: ${mib.toLocaleString('en-US')} MiB in use` : '';
  if (e instanceof WebAssembly.RuntimeError) return `the WASM core stopped (${e.message}${oom})`;
  if (e instanceof RangeError && /memory|allocat/i.test(e.message)) return `out of memory (${e.message})`;
  return null;
}

/** The test hook the end-to-end tests set in a worker's global scope (`worker.evaluate`). */
interface DebugScope {
  /** Before the next request, reserve memory until the WASM instance fails (see `debug_exhaust_memory`). */
  __handsegExhaustMemory?: { chunkMib: number; maxChunks: number };
}

/**
 * Runs the out-of-memory test hook when a test armed it (once): the request about to run is
 * then lost to a real failed allocation inside the core.
 */
export function debugHook(): void {
  const scope = globalThis as DebugScope;
  const d = scope.__handsegExhaustMemory;
  if (!d) return;
  delete scope.__handsegExhaustMemory;
  debug_exhaust_memory(d.chunkMib, d.maxChunks);
}

/** A core error carrying the reader's message split into file, line and problem. */
export class CoreError extends Error {
  constructor(readonly error: ReaderError) {
    super(error.line === null ? `${error.file}: ${error.message}` : `${error.file}:${error.line}: ${error.message}`);
    this.name = 'CoreError';
  }
}

/** Splits `file:line: message` (the reader's Display) into a {@link ReaderError}. */
export function readerError(file: string, e: unknown): ReaderError {
  const text = e instanceof Error ? e.message : String(e);
  if (text.startsWith(`${file}:`)) {
    const rest = text.slice(file.length + 1);
    const m = /^(\d+):\s?([\s\S]*)$/.exec(rest);
    if (m) return { file, line: Number(m[1]), message: m[2] ?? '' };
    return { file, line: null, message: rest.trimStart() };
  }
  return { file, line: null, message: text };
}

const SETUPS: ReadonlySet<string> = new Set<Setup>(['controlled', 'uncontrolled', 'single-action', 'calibration', 'unknown']);

/** One parsed trial on the WASM side. Call {@link CoreTrial.free} when done. */
export class CoreTrial {
  private constructor(private readonly handle: TrialHandle) {}

  /** Parses trial text; throws a {@link CoreError} naming file, line and problem. */
  static parse(name: string, text: string): CoreTrial {
    try {
      return new CoreTrial(TrialHandle.parse(name, text));
    } catch (e) {
      throw new CoreError(readerError(name, e));
    }
  }

  get nFrames(): number {
    return this.handle.n_frames();
  }

  /** The summary the library lists. */
  summary(): TrialSummary {
    const h = this.handle;
    const setup = h.setup();
    return {
      meta: {
        setup: SETUPS.has(setup) ? (setup as Setup) : 'unknown',
        objectId: h.object_id() ?? null,
        objectName: h.object_name() ?? null,
        graspId: h.grasp_id() ?? null,
        graspName: h.grasp_name() ?? null,
        subject: h.subject() ?? null,
        trial: h.trial_number() ?? null,
      },
      nFrames: h.n_frames(),
      durationS: h.duration_s(),
      rateHz: h.rate_hz(),
      droppedSamples: h.dropped_samples(),
      rawCounts: h.raw_counts(),
    };
  }

  /** Seconds since the first frame, one per frame. */
  timeS(): Float64Array {
    return this.handle.time_s();
  }

  /** Joint positions, frame-major `[frame][joint][xyz]`, `nFrames * nJoints * 3`, mm, wrist frame. */
  jointPositionsMm(wrist: WristMode): Float32Array {
    return this.handle.joint_positions_mm(wrist === 'full' ? PkgWristMode.Full : PkgWristMode.FixedRoot);
  }

  /** Parses and attaches an annotation; throws a {@link CoreError}. Returns its intervals. */
  setAnnotation(name: string, text: string): Interval[] {
    return annotationCall(name, () => this.handle.set_annotation(name, text));
  }

  /**
   * A segmentation job on this trial with `paramsJson` (the core's `pipeline::Params`),
   * scored against the attached annotation. Throws a {@link CoreError} for bad parameters.
   */
  segmentJob(paramsJson: string): CoreSegmentJob {
    try {
      return new CoreSegmentJob(this.handle.segment_job(paramsJson));
    } catch (e) {
      throw new CoreError(readerError(this.handle.name(), e));
    }
  }

  /**
   * Segments the trial at once with `paramsJson` (any method of the core, `handseg
   * evaluate`'s path): segments, half-open 0-based, sorted. Throws a {@link CoreError}.
   */
  segments(paramsJson: string): Span[] {
    let flat: Uint32Array;
    try {
      flat = this.handle.segments_flat(paramsJson);
    } catch (e) {
      throw new CoreError(readerError(this.handle.name(), e));
    }
    return spans(flat);
  }

  /**
   * The clustering input of this trial (paper §5): feature points and segments, computed with
   * `paramsJson` (`pipeline::Params`) or the attached annotation's `.` segments.
   */
  clusterInput(paramsJson: string, source: SegmentSource): { pointsMm: Float64Array; segments: Uint32Array } {
    let input;
    try {
      input = this.handle.cluster_input(paramsJson, source);
    } catch (e) {
      throw new CoreError(readerError(this.handle.name(), e));
    }
    try {
      return { pointsMm: input.points_mm(), segments: input.segments() };
    } finally {
      input.free();
    }
  }

  /** Releases the WASM-side trial. */
  free(): void {
    this.handle.free();
  }
}

/** A segmentation in progress (paper §4): step it until done, then {@link CoreSegmentJob.finish}. */
export class CoreSegmentJob {
  constructor(private readonly job: SegmentJob) {}

  /** Works on at most `maxRows` rows of the current stage; true when done. */
  step(maxRows: number): boolean {
    return this.job.step(Math.max(1, Math.min(0xffffffff, Math.floor(maxRows))));
  }

  /** Stage, and units done of total in it. */
  progress(): { stage: SegStage; done: number; total: number } {
    return { stage: this.job.stage() as SegStage, done: this.job.done(), total: this.job.total() };
  }

  /** Finishes (running what is left) and returns the result; the job is used up. */
  finish(): CoreSegmentation {
    return new CoreSegmentation(this.job.finish());
  }

  /** Drops an unfinished job. */
  free(): void {
    this.job.free();
  }
}

interface SummaryJson {
  n_frames: number; method: string; search: string; dim: number; radius_const_mm: number; radius_mm: number;
  segments: [number, number][]; cuts: number[]; populated_fraction: number | null;
  scores: null | {
    trial: { overlap_union: number[]; cut_localisation_frames: number[]; number_of_cuts: number; reference_number_of_cuts: number };
    overlap_union: { mean: number; std: number }; cut_localisation_frames: { mean: number; std: number };
  };
}

/** A finished segmentation held on the WASM side. Call {@link CoreSegmentation.free} when done. */
export class CoreSegmentation {
  constructor(private readonly result: SegmentationResult) {}

  get nFrames(): number {
    return this.result.n_frames();
  }

  /** Everything the main thread draws and lists, under cache `key`. */
  summary(key: string, elapsedMs = 0): SegResult {
    const s = JSON.parse(this.result.summary_json()) as SummaryJson;
    const scores: SegScores | null = s.scores && {
      overlapUnion: s.scores.trial.overlap_union,
      overlapUnionMean: s.scores.overlap_union.mean,
      overlapUnionStd: s.scores.overlap_union.std,
      cutLocalisationFrames: s.scores.trial.cut_localisation_frames,
      cutLocalisationMean: s.scores.cut_localisation_frames.mean,
      cutLocalisationStd: s.scores.cut_localisation_frames.std,
      numberOfCuts: s.scores.trial.number_of_cuts,
      referenceNumberOfCuts: s.scores.trial.reference_number_of_cuts,
    };
    return {
      key, nFrames: s.n_frames, method: s.method, search: s.search, dim: s.dim, radiusConstMm: s.radius_const_mm,
      radiusMm: s.radius_mm, segments: s.segments.map(([startFrame, endFrame]) => ({ startFrame, endFrame })), cuts: s.cuts,
      populatedFraction: s.populated_fraction, scores, contours: this.result.contours(), elapsedMs,
    };
  }

  /** RGBA8 image (row-major `height × width × 4`) of rows `[row0, row1)` × columns `[col0, col1)`. */
  image(row0: number, row1: number, col0: number, col1: number, width: number, height: number, palette: Palette): Uint8ClampedArray {
    const bytes = this.result.image(row0, row1, col0, col1, width, height, palette);
    return new Uint8ClampedArray(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  }

  /** Counts populated cells of at most `maxRows` more rows (banded SSSM); true once the fraction is known. */
  countStep(maxRows: number): boolean {
    return this.result.count_step(Math.max(1, Math.min(0xffffffff, Math.floor(maxRows))));
  }

  /** The count's progress in cells of the upper triangle. */
  countProgress(): { done: number; total: number } {
    const [done = 0, total = 0] = this.result.count_progress();
    return { done, total };
  }

  /** The populated fraction, null until counted (banded SSSM). */
  get populatedFraction(): number | null {
    return this.result.populated_fraction() ?? null;
  }

  /** Cell (i, j): stacked distance in mm and whether it is within the radius; null off the matrix. */
  cell(i: number, j: number): { distanceMm: number; inRadius: boolean } | null {
    const c = this.result.cell(i, j);
    return c.length === 2 ? { distanceMm: c[0] ?? 0, inRadius: c[1] === 1 } : null;
  }

  /** Releases the WASM-side result. */
  free(): void {
    this.result.free();
  }
}

/** Copies the binding's flat annotation arrays into intervals and frees them. */
function annotationCall(name: string, call: () => AnnotationIntervals): Interval[] {
  let a: AnnotationIntervals;
  try {
    a = call();
  } catch (e) {
    throw new CoreError(readerError(name, e));
  }
  try {
    const frames = a.frames();
    return a.labels().map((label, i) => ({ startFrame: frames[2 * i] ?? 0, endFrame: frames[2 * i + 1] ?? 0, label }));
  } finally {
    a.free();
  }
}

/**
 * Parses a GraspDB14 `_annot.txt` for a trial of `nFrames` frames: half-open 0-based
 * intervals in file order. Throws a {@link CoreError} naming file, line and problem.
 */
export function parseAnnotation(name: string, text: string, nFrames: number): Interval[] {
  return annotationCall(name, () => parse_annotation(name, text, nFrames));
}

/** A planned synthetic database (`handseg generate`, docs/cli.md); generates its trials one at a time. */
export class CoreSynthPlan {
  private readonly plan: SynthPlan;

  constructor(readonly config: SynthPlanConfig) {
    try {
      this.plan = new SynthPlan(config.subjects, config.setup, BigInt(config.seed));
    } catch (e) {
      throw new CoreError({ file: 'generator', line: null, message: e instanceof Error ? e.message : String(e) });
    }
  }

  /** Number of trials in the plan. */
  get total(): number {
    return this.plan.len();
  }

  /** Trial `index` and its annotation, as GraspDB14 files. */
  files(index: number): { name: string; text: string }[] {
    const [name = '', text = '', annotName = '', annotText = ''] = this.plan.generate(index);
    return [{ name, text }, { name: annotName, text: annotText }];
  }

  free(): void {
    this.plan.free();
  }
}

/** Spans from flat half-open pairs. */
function spans(flat: ArrayLike<number>): Span[] {
  const out: Span[] = [];
  for (let k = 0; k + 1 < flat.length; k += 2) out.push({ startFrame: flat[k] ?? 0, endFrame: flat[k + 1] ?? 0 });
  return out;
}

/** Flat `[start, end, …]` pairs of spans. */
function flatPairs(s: readonly Span[]): Uint32Array {
  return Uint32Array.from(s.flatMap((iv) => [iv.startFrame, iv.endFrame]));
}

interface TrialScoresJson { overlap_union: number[]; cut_localisation_frames: number[]; number_of_cuts: number; reference_number_of_cuts: number }

/**
 * The paper §6.2 measures of `segments` against a reference annotation (its `.`-labelled
 * intervals are the segments) of a trial of `nFrames` frames, both overlap readings
 * (`metrics::score_trial`). Throws a {@link CoreError} for intervals outside the trial.
 */
export function scoreSegments(reference: readonly Interval[], segments: readonly Span[], nFrames: number): TrialMeasures {
  let text: string;
  try {
    text = score_segments_json(flatPairs(reference), reference.map((r) => r.label), flatPairs(segments), nFrames);
  } catch (e) {
    throw new CoreError(readerError('scores', e));
  }
  const j = JSON.parse(text) as { best_iou: TrialScoresJson; literal: TrialScoresJson };
  const ou = meanStd(j.best_iou.overlap_union), lit = meanStd(j.literal.overlap_union), cl = meanStd(j.best_iou.cut_localisation_frames);
  return {
    overlapUnion: j.best_iou.overlap_union, overlapUnionLiteral: j.literal.overlap_union,
    cutLocalisationFrames: j.best_iou.cut_localisation_frames, numberOfCuts: j.best_iou.number_of_cuts,
    referenceNumberOfCuts: j.best_iou.reference_number_of_cuts,
    mean: { overlapUnion: ou.mean, overlapUnionLiteral: lit.mean, cutLocalisationFrames: cl.mean },
    std: { overlapUnion: ou.std, overlapUnionLiteral: lit.std, cutLocalisationFrames: cl.std },
  };
}

/** Mean and population standard deviation of `values`, summed in order (`mean_std`, `measures::MeanStd::of`); 0, 0 when empty. */
export function meanStd(values: readonly number[]): MeanStd {
  const [mean = 0, std = 0] = mean_std(Float64Array.from(values));
  return { mean, std };
}

/**
 * One method's line of paper Table 2 (`table2_row_json`, `measures::table2_row`): the
 * trials' measures pooled in the order given, mean ± population std over all reference
 * intervals (overlap union, both readings), all reference cuts (cut localisation, frames)
 * and all trials (number of cuts); all 0 for no trials. The binding reads the trials as
 * `score_segments_json` returned them, `[{"best_iou": TrialScores, "literal": TrialScores}, …]`
 * (the cut measures are the same in both readings), and answers
 * `{"trials", "overlap_union": {"mean", "std"}, "overlap_union_literal", "cut_localisation", "number_of_cuts"}`.
 */
export function table2Row(method: string, trials: readonly TrialMeasures[]): Table2Row {
  const scores = trials.map((t) => {
    const cuts = { cut_localisation_frames: t.cutLocalisationFrames, number_of_cuts: t.numberOfCuts, reference_number_of_cuts: t.referenceNumberOfCuts };
    return { best_iou: { overlap_union: t.overlapUnion, ...cuts }, literal: { overlap_union: t.overlapUnionLiteral, ...cuts } };
  });
  let text: string;
  try {
    text = table2_row_json(JSON.stringify(scores));
  } catch (e) {
    throw new CoreError(readerError('table 2', e));
  }
  const r = JSON.parse(text) as { trials: number; overlap_union: MeanStd; overlap_union_literal: MeanStd; cut_localisation: MeanStd; number_of_cuts: MeanStd };
  return {
    method, trials: r.trials, overlapUnion: r.overlap_union, overlapUnionLiteral: r.overlap_union_literal,
    cutLocalisation: r.cut_localisation, numberOfCuts: r.number_of_cuts,
  };
}

/** The parameter sweep in steps (paper §6.1, `sweep::SweepJob`). Call {@link CoreSweep.free} when done. */
export class CoreSweep {
  private readonly run: SweepRun;

  /** A sweep of `grid` around `paramsJson`; throws a {@link CoreError} for bad parameters. */
  constructor(paramsJson: string, grid: SweepGridSpec) {
    try {
      this.run = new SweepRun(paramsJson, Float64Array.from(grid.radiiMm), Uint32Array.from(grid.ignorebandsFrames), Uint8Array.from(grid.reproject.map((r) => (r ? 1 : 0))));
    } catch (e) {
      throw new CoreError(readerError('sweep', e));
    }
  }

  /** Queues an annotated trial; throws a {@link CoreError} naming file, line and problem. */
  push(name: string, text: string, reference: readonly Interval[]): void {
    try {
      this.run.push_trial(name, text, flatPairs(reference), reference.map((r) => r.label));
    } catch (e) {
      throw new CoreError(readerError(name, e));
    }
  }

  /** Runs one trial at one radius; true when nothing is left. */
  step(): boolean {
    try {
      return this.run.step();
    } catch (e) {
      throw new CoreError(readerError('sweep', e));
    }
  }

  /** Units (trial × radius) done and queued. */
  progress(): { done: number; total: number } {
    const [done = 0, total = 0] = this.run.progress();
    return { done, total };
  }

  get trialsDone(): number {
    return this.run.trials_done();
  }

  /** The cells over the finished trials (reprojection, then R, then B). */
  cells(): SweepCellResult[] {
    const raw = JSON.parse(this.run.cells_json()) as { radius: number; ignoreband: number; reproject: boolean; overlap_union: number; cut_localisation: number; number_of_cuts: number }[];
    return raw.map((c) => ({
      radius: c.radius, ignoreband: c.ignoreband, reproject: c.reproject,
      overlapUnion: c.overlap_union, cutLocalisation: c.cut_localisation, numberOfCuts: c.number_of_cuts,
    }));
  }

  free(): void {
    this.run.free();
  }
}
/** A core error from a clustering call (no file: the message names set, trial or parameter). */
function clusterError(e: unknown): CoreError {
  return new CoreError({ file: 'clustering', line: null, message: e instanceof Error ? e.message : String(e) });
}

/** One part of a set's segment pairs (paper §5.1, `cluster::Partition`), evaluated in steps. */
export class CoreClusterPart {
  private readonly job: ClusterPartJob;

  constructor(set: FlatSet, offsets: readonly number[], paramsJson: string, part: number, parts: number) {
    try {
      this.job = new ClusterPartJob(set.pointsMm, set.frames, set.segments, set.segmentCounts, Int32Array.from(offsets), paramsJson, part, parts);
    } catch (e) {
      throw clusterError(e);
    }
  }

  /** Evaluates at least `maxPairs` more pairs; true when done. */
  step(maxPairs: number): boolean {
    return this.job.step(Math.max(1, Math.min(0xffffffff, Math.floor(maxPairs))));
  }

  /** Pairs done and in this part. */
  progress(): { done: number; total: number } {
    return { done: this.job.done(), total: this.job.total() };
  }

  /** The part's edges (the job is used up). */
  finish(): PartResult {
    const r = this.job.finish();
    try {
      return { edgePairs: r.edge_pairs(), edgeAreas: r.edge_areas(), edgePaths: r.edge_paths(), pairsCompared: r.pairs_compared(), neighbourEntries: r.neighbour_entries() };
    } finally {
      r.free();
    }
  }

  /** Drops an unfinished part. */
  free(): void {
    this.job.free();
  }
}

/** Concatenates typed arrays of one kind. */
function concat<T extends Uint32Array | Float64Array>(parts: readonly T[], make: (n: number) => T): T {
  const out = make(parts.reduce((n, p) => n + p.length, 0));
  let at = 0;
  for (const p of parts) {
    out.set(p, at);
    at += p.length;
  }
  return out;
}

/** The clusters and Table 3 measures of one set from all its parts (`cluster_merge`, wasm/src/api/clustering.rs). */
export function clusterMerge(req: MergeRequest): SetClustering {
  try {
    const json = cluster_merge(req.segments, req.segmentCounts, req.paramsJson,
      concat(req.parts.map((p) => p.edgePairs), (n) => new Uint32Array(n)),
      concat(req.parts.map((p) => p.edgeAreas), (n) => new Float64Array(n)),
      concat(req.parts.map((p) => p.edgePaths), (n) => new Float64Array(n)),
      req.parts.reduce((n, p) => n + p.pairsCompared, 0), req.parts.reduce((n, p) => n + p.neighbourEntries, 0), req.classes);
    return JSON.parse(json) as SetClustering;
  } catch (e) {
    throw clusterError(e);
  }
}

/** Table 3's mean/total column of the sets' scores. */
export function clusterSummary(scores: readonly SetScores[]): ClusterSummary {
  try {
    return JSON.parse(cluster_summary(JSON.stringify(scores))) as ClusterSummary;
  } catch (e) {
    throw clusterError(e);
  }
}

/**
 * Which trials form which sets (paper §6.3, `choose_cluster_sets_json`, the selection
 * `handseg cluster` makes): `names` are the trials' file names (they carry the metadata),
 * sorted by name as the command line reads a directory; `choice` is `cluster::sets::SetChoice`.
 * Answers the sets by person ascending (one set with `subject` null for grouping `one`),
 * each with its members (indices into `names`, in the order given) and their classes, and
 * `left`: the trials that passed the filters but have no person or no class.
 */
export function chooseClusterSets(names: readonly string[], choice: CoreSetChoice): CoreChosenSets {
  try {
    return JSON.parse(choose_cluster_sets_json([...names], JSON.stringify(choice))) as CoreChosenSets;
  } catch (e) {
    throw clusterError(e);
  }
}

/** Heap of the core (live and peak since the last reset, bytes) and its linear memory size. */
export function coreHeap(reset: boolean): { live: number; peak: number; memoryBytes: number } {
  const [live = 0, peak = 0] = heap_bytes();
  if (reset) heap_reset_peak();
  return { live, peak, memoryBytes: memory?.buffer.byteLength ?? 0 };
}

/**
 * Reads annotation file `name` (`format`, or guessed from the name when null) into the
 * annotation sets of its trials; `defaultRateHz` applies where the file has no rate,
 * `nFrames` (0 = unknown) checks a GraspDB14 file against its trial. Throws a
 * {@link CoreError} naming file, line and problem.
 */
export function importAnnotations(name: string, text: string, format: AnnotationFormat | null, defaultRateHz: number, nFrames: number): TrialAnnotations[] {
  try {
    return fromHandsegJson(import_annotations(name, text, format ?? '', defaultRateHz, nFrames));
  } catch (e) {
    throw new CoreError(readerError(name, e));
  }
}

/** Writes `trials` in `format` (`graspdb14`: one trial, one set; `eaf`: one trial). Throws a {@link CoreError}. */
export function exportAnnotations(trials: readonly TrialAnnotations[], format: AnnotationFormat): string {
  try {
    return export_annotations(toHandsegJson(trials), format);
  } catch (e) {
    throw new CoreError(readerError('export', e));
  }
}

/**
 * Opens a MATLAB or CSV/TSV recording with `options` (the core's import options; `{}` =
 * guess), `companion` a second MAT file holding its times. Each trial comes back as
 * GraspDB14 text with its labels as an annotation. Throws a {@link CoreError}.
 */
export function importRecording(name: string, bytes: Uint8Array, companion: { name: string; bytes: Uint8Array } | null, options: ImportOptions): ImportedRecording {
  try {
    return JSON.parse(import_recording(name, bytes, companion?.name ?? '', companion?.bytes ?? new Uint8Array(0), JSON.stringify(options))) as ImportedRecording;
  } catch (e) {
    throw new CoreError(readerError(name, e));
  }
}

/** What a recording holds before it is opened (MAT variables; a CSV header). Throws a {@link CoreError}. */
export function inspectRecording(name: string, bytes: Uint8Array): RecordingInspection {
  try {
    return JSON.parse(inspect_recording(name, bytes)) as RecordingInspection;
  } catch (e) {
    throw new CoreError(readerError(name, e));
  }
}
