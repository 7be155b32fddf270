// Segmentation parameters as the panel edits them: defaults, validation of what the user
// typed (with messages that say what is wrong and what is allowed), the JSON the core's
// `pipeline::Params` reads, and the cache key. The defaults and each method's preset come from
// the core (model/presets.ts), never from copies here. Pure; tested in
// web/src/model/seg-params.test.ts.
import { methodPreset, presets } from './presets';
import type { WristMode } from './trial';

/** Method presets of the core (`pipeline::Method`) the panel offers. */
export type Method = 'paper' | 'paper-nr' | 'handseg';
/** How the SSSM is built (`pipeline::Search`): band (linear) or full lists (O(n²)). */
export type Search = 'band' | 'kd-tree' | 'brute-force';

/** The panel's methods, in the order it lists them. */
const PANEL_METHODS: readonly Method[] = ['handseg', 'paper', 'paper-nr'];

/** `a`, `a and b`, `a, b and c`. */
function andList(parts: readonly string[]): string {
  return parts.length <= 1 ? parts.join('') : `${parts.slice(0, -1).join(', ')} and ${parts[parts.length - 1] ?? ''}`;
}

/**
 * What a method does, in words, with the numbers read from its preset: the paper's
 * methods by their reprojection, others by how they differ from the paper's (stacking,
 * contours, the neighbour merge).
 */
function methodTitle(method: Method): string {
  const p = methodPreset(method), paper = methodPreset('paper');
  const ours = presets().defaultMethod === method ? ' (our default)' : '';
  if (formatOffsets(p.offsets) === formatOffsets(paper.offsets) && p.resolved.monotone === paper.resolved.monotone && p.mergeNeighboursDensity === null) {
    return `the paper’s method ${p.reprojection ? 'with the reprojection test (§4.3)' : 'without reprojection'}${ours}`;
  }
  const reach = (o: readonly number[]) => Math.max(...o.map((x) => Math.abs(x)));
  const extras: string[] = [];
  if (formatOffsets(p.offsets) !== formatOffsets(paper.offsets)) {
    extras.push(reach(p.offsets) > reach(paper.offsets) ? `a wider stacking (±${reach(p.offsets)} frames)` : `the stacking ${formatOffsets(p.offsets)}`);
  }
  if (p.resolved.monotone !== paper.resolved.monotone) extras.push(`${p.resolved.monotone} contours`);
  if (p.mergeNeighboursDensity !== null) extras.push('the neighbour merge');
  if (p.radiusAdaptGain > 0) extras.push('R adapted to the trial');
  const seg = p.resolved.segment;
  if (seg.border_candidates === true) extras.push('border candidates');
  if (typeof seg.refine_frames === 'number' && seg.refine_frames > 0) extras.push(`border refinement (${seg.refine_frames} frames at 60 Hz)`);
  if (typeof seg.keep_agreed_frames === 'number' && seg.keep_agreed_frames > 0) {
    extras.push(`the common part of a pair reprojection refuses (≥ ${seg.keep_agreed_frames} frames at 60 Hz)`);
  }
  if (typeof seg.short_agreed_frames === 'number' && seg.short_agreed_frames > 0) {
    extras.push(`a shorter one (≥ ${seg.short_agreed_frames} frames) where nothing else was found, if as still as the segments`);
  }
  const still = seg.still_merge as { speed_mm_s?: unknown; frame?: unknown } | null | undefined;
  if (still && typeof still.speed_mm_s === 'number') {
    extras.push(`the merge of touching segments where the ${still.frame === 'hand' ? 'fingers are' : 'hand is'} still at the cut (< ${still.speed_mm_s} mm/s)`);
  }
  if (p.reprojection !== paper.reprojection) extras.push(p.reprojection ? 'reprojection' : 'no reprojection');
  return `the paper plus ${andList(extras)}${ours}`;
}

/** The panel's method choices, each titled from its preset (read the presets first). */
export function methodChoices(): { value: Method; label: string; title: string }[] {
  return PANEL_METHODS.map((m) => ({ value: m, label: m, title: methodTitle(m) }));
}

export const SEARCHES: readonly { value: Search; label: string; title: string }[] = [
  { value: 'band', label: 'band (fast)', title: 'only the runs around the diagonal, computed on demand; linear in the length' },
  { value: 'kd-tree', label: 'kd-tree lists', title: 'full neighbour lists by kd-tree (paper §4.2); O(n²)' },
  { value: 'brute-force', label: 'brute-force lists', title: 'full neighbour lists by brute force; O(n²)' },
];

/** One segmentation's parameters (what the worker runs). */
export interface SegParams {
  method: Method;
  /** R in mm; the search radius is r = R·√N. */
  radiusConstMm: number;
  /** Ignoreband B in frames. */
  ignorebandFrames: number;
  /** Time-stacking offsets in frames. */
  offsets: number[];
  /** Reprojection test on/off (paper §4.3). */
  reprojection: boolean;
  /** A merged square must be this populated (0–1]. */
  reprojectionThreshold: number;
  wrist: WristMode;
  search: Search;
  /** R adapted to the trial's still spread (docs/method.md §4), or R as given. */
  adaptRadius: boolean;
}

/** The time-stacking default of each method: its preset's offsets (the core's `Params::offsets`). */
export function methodOffsets(method: Method): number[] {
  return [...methodPreset(method).offsets];
}

/** The reprojection default of each method (its preset's). */
export function methodReprojection(method: Method): boolean {
  return methodPreset(method).reprojection;
}

/** Whether a method's preset adapts R to the trial. */
export function methodAdaptRadius(method: Method): boolean {
  return methodPreset(method).radiusAdaptGain > 0;
}

/** The gain `adaptRadius` asks for: the method's own, or for a method that does not adapt, the largest preset's. */
function adaptGain(method: Method): number {
  const own = methodPreset(method).radiusAdaptGain;
  return own > 0 ? own : Math.max(0, ...presets().methods.map((m) => m.radiusAdaptGain));
}

function unknown(what: string, value: string): never {
  throw new Error(`the core's default ${what} “${value}” is unknown to the panel`);
}

/** True for a method the panel offers. */
function isPanelMethod(m: string): m is Method {
  return (PANEL_METHODS as readonly string[]).includes(m);
}

/**
 * The panel's defaults: the core's `Params::default()` with the fields it leaves to the
 * method (offsets, reprojection) taken from the default method's preset.
 */
export function defaultParams(): SegParams {
  const d = presets().defaults;
  if (!isPanelMethod(d.method)) throw new Error(`the core's default method “${d.method}” is none of the panel's (${PANEL_METHODS.join(', ')})`);
  return {
    method: d.method,
    radiusConstMm: d.radiusConstMm,
    ignorebandFrames: d.ignorebandFrames,
    offsets: [...(d.offsets ?? methodPreset(d.method).offsets)],
    reprojection: d.reprojection ?? methodPreset(d.method).reprojection,
    reprojectionThreshold: d.reprojectionThreshold,
    wrist: d.wrist === 'fixed-root' || d.wrist === 'full' ? d.wrist : unknown('wrist mode', d.wrist),
    search: SEARCHES.find((s) => s.value === d.search)?.value ?? unknown('search', d.search),
    adaptRadius: methodAdaptRadius(d.method),
  };
}

/** Dimension of one frame's feature point (the core's `point_dim`: 5 joints × 3, mm). */
export function pointDim(): number {
  return presets().pointDim;
}

/** The most offsets the kd-tree takes (its largest stacked dimension over the point dimension). */
export function kdTreeMaxOffsets(): number {
  const p = presets();
  return Math.floor(Math.max(...p.kdTreeDims) / p.pointDim);
}

/** Full neighbour lists hold O(n²) entries: refused above this many frames. */
export const FULL_LISTS_MAX_FRAMES = 20000;
const MAX_OFFSETS = 25;
const MAX_ABS_OFFSET = 600;

/** The stacked dimension N = point dimension × number of offsets. */
export function stackedDim(offsets: readonly number[]): number {
  return pointDim() * offsets.length;
}

/** The search radius r = R·√N in mm (paper §4.2; R and r in mm, docs/method.md). */
export function searchRadiusMm(radiusConstMm: number, offsets: readonly number[]): number {
  return radiusConstMm * Math.sqrt(stackedDim(offsets));
}

/** A problem with one field: what the panel shows beside it. */
export interface FieldError {
  field: 'radius' | 'ignoreband' | 'offsets' | 'threshold' | 'search';
  message: string;
}

/** The panel's text fields as typed, plus the choices. */
export interface ParamForm {
  method: Method;
  radius: string;
  ignoreband: string;
  offsets: string;
  reprojection: boolean;
  threshold: string;
  wrist: WristMode;
  search: Search;
  adaptRadius: boolean;
}

/** The form showing `p`. */
export function formOf(p: SegParams): ParamForm {
  return {
    method: p.method, radius: String(p.radiusConstMm), ignoreband: String(p.ignorebandFrames), offsets: formatOffsets(p.offsets),
    reprojection: p.reprojection, threshold: String(p.reprojectionThreshold), wrist: p.wrist, search: p.search, adaptRadius: p.adaptRadius,
  };
}

/** `[-2, 0, 2]` → `-2,0,2`. */
export function formatOffsets(offsets: readonly number[]): string {
  return offsets.join(',');
}

/** A decimal number as typed (`4.25`, `4,25` is refused: comma separates offsets). */
function number(text: string): number | null {
  const t = text.trim();
  if (!/^[+-]?(\d+\.?\d*|\.\d+)(e[+-]?\d+)?$/i.test(t)) return null;
  const v = Number(t);
  return Number.isFinite(v) ? v : null;
}

/** Parses the offsets field: whole numbers of frames separated by commas. */
export function parseOffsets(text: string): { offsets: number[] } | { error: string } {
  const parts = text.split(',').map((s) => s.trim());
  if (parts.length === 1 && parts[0] === '') return { error: `enter at least one offset, e.g. ${formatOffsets(methodPreset('paper').offsets)}` };
  const offsets: number[] = [];
  for (const p of parts) {
    if (p === '') return { error: 'an offset is missing between two commas' };
    if (!/^[+-]?\d+$/.test(p)) return { error: `“${p}” is not a whole number of frames` };
    const v = Number(p);
    if (Math.abs(v) > MAX_ABS_OFFSET) return { error: `${v} is too far: offsets lie within ±${MAX_ABS_OFFSET} frames` };
    if (offsets.includes(v)) return { error: `${v} appears twice` };
    offsets.push(v);
  }
  if (offsets.length > MAX_OFFSETS) return { error: `at most ${MAX_OFFSETS} offsets (${offsets.length} given)` };
  return { offsets };
}

/**
 * Checks the form for a trial of `nFrames` frames: the parameters, or every problem found
 * (one per field).
 */
export function validateForm(form: ParamForm, nFrames: number): { params: SegParams } | { errors: FieldError[] } {
  const errors: FieldError[] = [];
  const paper = methodPreset('paper');
  const r = number(form.radius);
  if (r === null || r <= 0 || r > 100) errors.push({ field: 'radius', message: `R must be a number of millimetres above 0 and at most 100 (the paper finds 3.5–5.5 and uses ${paper.radiusConstMm})` });
  const b = number(form.ignoreband);
  if (b === null || !Number.isInteger(b) || b < 0 || b > 1000) errors.push({ field: 'ignoreband', message: `B must be a whole number of frames from 0 to 1000 (the paper uses ${paper.ignorebandFrames})` });
  const o = parseOffsets(form.offsets);
  if ('error' in o) errors.push({ field: 'offsets', message: `Offsets: ${o.error}` });
  const t = number(form.threshold);
  if (form.reprojection && (t === null || t <= 0 || t > 1)) errors.push({ field: 'threshold', message: `The reprojection threshold must be a number above 0 and at most 1 (the paper uses ${paper.reprojectionThreshold})` });
  if (form.search !== 'band' && nFrames > FULL_LISTS_MAX_FRAMES) {
    errors.push({ field: 'search', message: `Full lists need O(n²) memory: at most ${FULL_LISTS_MAX_FRAMES.toLocaleString('en-US')} frames (this trial has ${nFrames.toLocaleString('en-US')}); use band` });
  }
  const kdMax = kdTreeMaxOffsets();
  if (form.search === 'kd-tree' && 'offsets' in o && o.offsets.length > kdMax) {
    errors.push({ field: 'search', message: `The kd-tree takes at most ${kdMax} offsets (${o.offsets.length} given); use band or brute force` });
  }
  if (errors.length) return { errors };
  // With reprojection off the threshold is kept when valid, else the default's.
  const fallback = presets().defaults.reprojectionThreshold;
  return {
    params: {
      method: form.method, radiusConstMm: r ?? 0, ignorebandFrames: b ?? 0, offsets: 'offsets' in o ? o.offsets : [],
      reprojection: form.reprojection, reprojectionThreshold: form.reprojection ? (t ?? fallback) : (t !== null && t > 0 && t <= 1 ? t : fallback),
      wrist: form.wrist, search: form.search, adaptRadius: form.adaptRadius,
    },
  };
}

/**
 * The JSON the core's `pipeline::Params` reads (snake_case, kebab-case enums). The radius
 * adaptation is sent only where it differs from the method's preset.
 */
export function coreParamsJson(p: SegParams): string {
  return JSON.stringify({
    method: p.method, radius_const_mm: p.radiusConstMm, ignoreband_frames: p.ignorebandFrames, offsets: p.offsets,
    wrist: p.wrist, search: p.search, reprojection: p.reprojection, reprojection_threshold: p.reprojectionThreshold,
    ...(p.adaptRadius === methodAdaptRadius(p.method) ? {} : { radius_adapt_gain: p.adaptRadius ? adaptGain(p.method) : 0 }),
  });
}

/** Cache key of one segmentation: the trial's content key and the parameters. */
export function segmentationKey(trialKey: string, p: SegParams): string {
  return `${trialKey}|${coreParamsJson(p)}`;
}

/** Stages a job passes through, in order; `populated` is the separate count on the band. */
export type SegStage = 'neighbours' | 'contours' | 'segments' | 'populated' | 'done';

/** The stages a job runs, each with its rough share of the time (they add up to 1). */
export type StagePlan = readonly { stage: SegStage; share: number }[];

/**
 * The stages a segmentation with `search` runs and their shares of the time, as measured
 * by `npm run bench`: full lists spend nearly everything in the neighbour search. The
 * count of populated cells on the band is a request of its own (one stage).
 */
export function stagePlan(search: Search): StagePlan {
  if (search !== 'band') return [{ stage: 'neighbours', share: 0.94 }, { stage: 'contours', share: 0.03 }, { stage: 'segments', share: 0.03 }];
  return [{ stage: 'contours', share: 0.4 }, { stage: 'segments', share: 0.6 }];
}

/** The plan of the populated-fraction count. */
export const COUNT_PLAN: StagePlan = [{ stage: 'populated', share: 1 }];

/** Overall progress 0–1 of a job at `stage` with `done` of `total` units, along `plan`. */
export function overallProgress(plan: StagePlan, stage: SegStage, done: number, total: number): number {
  if (stage === 'done') return 1;
  const k = plan.findIndex((p) => p.stage === stage);
  if (k < 0) return 0;
  const within = total > 0 ? Math.min(1, Math.max(0, done / total)) : 0;
  const before = plan.slice(0, k).reduce((a, p) => a + p.share, 0);
  return Math.min(1, before + within * (plan[k]?.share ?? 0));
}

/** What a stage is called in the progress line. */
export const STAGE_LABEL: Readonly<Record<SegStage, string>> = {
  neighbours: 'neighbour search',
  contours: 'contours',
  segments: 'segments',
  populated: 'counting populated cells',
  done: 'done',
};
