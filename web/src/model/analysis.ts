// Pure maths of the analysis views (Compare, Evaluate, Sweep): the methods compared, cuts and the
// intervals between them (paper §6.2, as `metrics.rs` defines them), best-matched reference
// colouring (paper Fig. 5), the shape of a Table 2 row (the pooling itself is the core's,
// `table2_row_json`, through the analysis worker), Fig. 6 histograms, the sweep's colour
// scale and the CSV text. Tested in web/src/model/analysis.test.ts.
import { defaultParams } from './seg-params';
import { colours } from './palette';
import type { Interval } from './trial';

/** A half-open 0-based frame interval `[startFrame, endFrame)`. */
export interface Span {
  startFrame: number;
  endFrame: number;
}

/** The methods of the core's pipeline (`pipeline::Method`), in the order the tables list them. */
export const ANALYSIS_METHODS = ['paper', 'paper-nr', 'handseg', 'voegele', 'speed'] as const;
/** One of {@link ANALYSIS_METHODS}. */
export type AnalysisMethod = (typeof ANALYSIS_METHODS)[number];

/** Display names (paper Table 2 wording where the paper has the method). */
export const METHOD_LABEL: Readonly<Record<AnalysisMethod, string>> = {
  paper: 'paper (our method)',
  'paper-nr': 'paper (nr)',
  handseg: 'handseg',
  voegele: 'Vögele et al.',
  speed: 'speed threshold',
};

/**
 * The measures of one trial against one reference (the core's `metrics::TrialScores`,
 * both readings of the overlap union ratio).
 */
export interface TrialMeasures {
  /** Overlap union ratio (best IoU) per reference interval. */
  overlapUnion: number[];
  /** Overlap union ratio (literal reading: the largest overlapping interval) per reference interval. */
  overlapUnionLiteral: number[];
  /** Distance of each reference cut to the closest computed cut, frames. */
  cutLocalisationFrames: number[];
  /** Cuts of the computed segmentation. */
  numberOfCuts: number;
  /** Cuts of the reference. */
  referenceNumberOfCuts: number;
  /** The trial's means of the lists above, as the core computes them (`MeanStd::of`; 0 for an empty list). */
  mean: { overlapUnion: number; overlapUnionLiteral: number; cutLocalisationFrames: number };
  /** Their population standard deviations, likewise. */
  std: { overlapUnion: number; overlapUnionLiteral: number; cutLocalisationFrames: number };
}

/** Mean and population standard deviation. */
export interface MeanStd {
  mean: number;
  std: number;
}

/**
 * Cuts of segments (paper §6.2, `metrics::segments_to_cuts`): sorted, distinct boundary
 * positions strictly inside `(0, nFrames)`; a cut at `p` lies between frames `p − 1` and `p`.
 */
export function segmentsToCuts(segments: readonly Span[], nFrames: number): number[] {
  const cuts = segments.flatMap((s) => [s.startFrame, s.endFrame]).filter((p) => p > 0 && p < nFrames);
  cuts.sort((a, b) => a - b);
  return cuts.filter((c, i) => i === 0 || c !== cuts[i - 1]);
}

/** The intervals between consecutive cuts: the partition of `[0, nFrames)` (`metrics::cuts_to_intervals`). */
export function cutsToIntervals(cuts: readonly number[], nFrames: number): Span[] {
  const bounds = [0, ...cuts.filter((c) => c > 0 && c < nFrames), nFrames];
  const out: Span[] = [];
  for (let i = 1; i < bounds.length; i++) {
    const a = bounds[i - 1] ?? 0, b = bounds[i] ?? 0;
    if (b > a) out.push({ startFrame: a, endFrame: b });
  }
  return out;
}

/** `|a ∩ b| / |a ∪ b|` (paper §6.2); 0 without overlap. */
export function overlapRatio(a: Span, b: Span): number {
  const inter = Math.max(0, Math.min(a.endFrame, b.endFrame) - Math.max(a.startFrame, b.startFrame));
  if (inter === 0) return 0;
  return inter / (a.endFrame - a.startFrame + (b.endFrame - b.startFrame) - inter);
}

/**
 * For each computed interval, the index of the reference interval it matches best (largest
 * overlap union ratio; ties: the earlier one), or −1 when it overlaps none (paper Fig. 5:
 * "segments are colour-coded according to the best matched reference segment").
 */
export function bestMatch(reference: readonly Span[], computed: readonly Span[]): number[] {
  return computed.map((c) => {
    let best = -1, bestRatio = 0;
    reference.forEach((r, k) => {
      const q = overlapRatio(r, c);
      if (q > bestRatio) { best = k; bestRatio = q; }
    });
    return best;
  });
}

/** The colour of reference interval `k` (or of a computed interval matched to it; −1: none), current palette. */
export function matchColour(k: number): string {
  const c = colours();
  return k < 0 ? c.noMatch : c.matches[k % c.matches.length] ?? c.noMatch;
}

/** One method's line of paper Table 2 over a set of trials, as the core pools it (`measures::table2_row`). */
export interface Table2Row {
  method: string;
  trials: number;
  overlapUnion: MeanStd;
  overlapUnionLiteral: MeanStd;
  cutLocalisation: MeanStd;
  numberOfCuts: MeanStd;
}

/** Counts per bin: bin `k` holds values in `[k·width, (k+1)·width)`; the last bin also takes everything above. */
export interface Histogram {
  /** Width of a bin (same unit as the values). */
  width: number;
  /** Count per bin, `bins` values. */
  counts: number[];
  /** Values in the last (overflow) bin that lie above its range. */
  overflow: number;
}

/** Histogram of non-negative values into `bins` bins of `width`; negative values count in bin 0. */
export function histogram(values: readonly number[], width: number, bins: number): Histogram {
  const counts = new Array<number>(Math.max(1, bins)).fill(0);
  let overflow = 0;
  const last = counts.length - 1;
  for (const v of values) {
    if (!Number.isFinite(v)) continue;
    let k = Math.floor(Math.max(0, v) / width);
    if (k > last) { overflow++; k = last; }
    counts[k] = (counts[k] ?? 0) + 1;
  }
  return { width, counts, overflow };
}

/**
 * Position of `value` on the scale from `lo` to `hi`, 1 meaning best: for a measure where
 * lower is better (cut localisation) pass `lowerIsBetter`. A flat range gives 0.5.
 */
export function scalePosition(value: number, lo: number, hi: number, lowerIsBetter = false): number {
  if (!(hi > lo)) return 0.5;
  const t = (value - lo) / (hi - lo);
  return lowerIsBetter ? 1 - t : t;
}

/** One CSV field: quoted when it holds a comma, quote or line break (RFC 4180). */
export function csvField(v: string | number): string {
  const s = typeof v === 'number' ? (Number.isFinite(v) ? String(v) : '') : v;
  return /[",\r\n]/.test(s) ? `"${s.replace(/"/g, '""')}"` : s;
}

/** CSV text from a header and rows (`\n` line ends, final newline). */
export function csvText(header: readonly string[], rows: readonly (readonly (string | number)[])[]): string {
  return [header, ...rows].map((r) => r.map(csvField).join(',')).join('\n') + '\n';
}

/** Header of the Table 2 CSV. */
export const TABLE2_CSV_HEADER = [
  'method', 'trials', 'overlap_union_mean', 'overlap_union_std', 'overlap_union_literal_mean', 'overlap_union_literal_std',
  'cut_localisation_mean', 'cut_localisation_std', 'number_of_cuts_mean', 'number_of_cuts_std',
] as const;

/** Paper Table 2 as CSV (full precision), one row per method. */
export function table2Csv(rows: readonly Table2Row[]): string {
  return csvText(TABLE2_CSV_HEADER, rows.map((r) => [
    r.method, r.trials, r.overlapUnion.mean, r.overlapUnion.std, r.overlapUnionLiteral.mean, r.overlapUnionLiteral.std,
    r.cutLocalisation.mean, r.cutLocalisation.std, r.numberOfCuts.mean, r.numberOfCuts.std,
  ]));
}

/** The parameters the analysis views segment with (the fields of the panel they keep). */
export interface AnalysisParams {
  radiusConstMm: number;
  ignorebandFrames: number;
  offsets: number[];
  wrist: 'full' | 'fixed-root';
  search: 'band' | 'kd-tree' | 'brute-force';
}

/**
 * The core's `pipeline::Params` JSON for `method` with the panel's R, B, offsets, wrist and
 * search; reprojection and the other open choices are left to the method's preset (so
 * `paper-nr` is without reprojection), as `handseg evaluate --method M` runs it.
 */
export function methodParamsJson(method: string, p: AnalysisParams): string {
  // Untouched default offsets: each method takes its own preset's (left to the core, as
  // `handseg evaluate --method M` does); offsets the user changed apply to every method.
  const offsets = p.offsets.join(',') === defaultParams().offsets.join(',') ? null : p.offsets;
  return JSON.stringify({
    method, radius_const_mm: p.radiusConstMm, ignoreband_frames: p.ignorebandFrames, offsets, wrist: p.wrist, search: p.search,
  });
}

/** The sweep's grid (paper Fig. 3 ranges by default). */
export interface SweepGridSpec {
  /** Radius constants R, mm. */
  radiiMm: number[];
  /** Ignorebands B, frames. */
  ignorebandsFrames: number[];
  /** Reprojection off and/or on, in the order of the cells. */
  reproject: boolean[];
}

/** R 3.5…5.5 mm step 0.25 × B 2…6 frames × reprojection off, on: 90 cells (`sweep::SweepGrid::default`). */
export const DEFAULT_SWEEP_GRID: Readonly<SweepGridSpec> = Object.freeze({
  radiiMm: [3.5, 3.75, 4, 4.25, 4.5, 4.75, 5, 5.25, 5.5],
  ignorebandsFrames: [2, 3, 4, 5, 6],
  reproject: [false, true],
});

/** `from, from + step, …` up to `to` (inclusive within 1e-9), rounded to 1e-9; empty for a bad range. */
export function range(from: number, to: number, step: number): number[] {
  if (!(Number.isFinite(from) && Number.isFinite(to) && step > 0) || to < from) return [];
  const n = Math.floor((to - from) / step + 1e-9);
  if (n > 1000) return [];
  return Array.from({ length: n + 1 }, (_, k) => Math.round((from + k * step) * 1e9) / 1e9);
}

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
