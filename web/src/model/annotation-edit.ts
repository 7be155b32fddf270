// The pure editing model of an annotation set: an ordered partition of
// the trial's frames [0, n) into labelled half-open intervals, a selection (a segment or a
// boundary between two segments) and an undo/redo history. Every operation returns a new
// partition (the input is never changed) and keeps it a partition of [0, n); operations
// that cannot apply return null. The view draws it, the app persists it; nothing here
// touches the DOM or the store.
import type { Interval } from './trial';

/** The phase labels of number keys 1–5 (rest, reaching, grasp, retraction, rest; paper §6.2). */
export const NUMBER_LABELS: readonly string[] = ['.rest', 'reaching', '.grasp', 'retraction', '.rest'];

/** The label given to frames an imported annotation leaves out (gaps, the start, the end). */
export const GAP_LABEL = 'unlabelled';

/** What is selected: a segment by index, or boundary `k` (the start of segment `k`, 1 ≤ k < length). */
export type Selection = { kind: 'segment'; index: number } | { kind: 'boundary'; index: number } | null;

/** True when `ivs` tiles [0, n) exactly: in order, each non-empty, each with a non-empty label. */
export function isPartition(ivs: readonly Interval[], n: number): boolean {
  if (n <= 0) return ivs.length === 0;
  let at = 0;
  for (const iv of ivs) {
    if (iv.startFrame !== at || iv.endFrame <= iv.startFrame || iv.label === '') return false;
    at = iv.endFrame;
  }
  return at === n;
}

/** The single interval of a new set: all `n` frames at rest. */
export function newPartition(n: number, label = NUMBER_LABELS[0] ?? '.rest'): Interval[] {
  return n > 0 ? [{ startFrame: 0, endFrame: n, label }] : [];
}

/**
 * Makes a partition of [0, n) from any intervals (an import): sorted by start, clipped to
 * [0, n), overlaps cut at the later start, gaps filled with {@link GAP_LABEL}. A partition
 * comes back unchanged (equal values).
 */
export function toPartition(ivs: readonly Interval[], n: number): Interval[] {
  if (n <= 0) return [];
  const sorted = ivs
    .map((iv) => ({ startFrame: Math.max(0, Math.floor(iv.startFrame)), endFrame: Math.min(n, Math.floor(iv.endFrame)), label: iv.label || GAP_LABEL }))
    .filter((iv) => iv.endFrame > iv.startFrame)
    .sort((a, b) => a.startFrame - b.startFrame || a.endFrame - b.endFrame);
  const out: Interval[] = [];
  let at = 0;
  for (const iv of sorted) {
    const start = Math.max(iv.startFrame, at);
    if (start >= iv.endFrame) continue;
    if (start > at) out.push({ startFrame: at, endFrame: start, label: GAP_LABEL });
    out.push({ startFrame: start, endFrame: iv.endFrame, label: iv.label });
    at = iv.endFrame;
  }
  if (at < n) out.push({ startFrame: at, endFrame: n, label: GAP_LABEL });
  return out;
}

/** Index of the segment holding `frame` (clamped into the partition), or −1 when empty. */
export function segmentAt(ivs: readonly Interval[], frame: number): number {
  if (ivs.length === 0) return -1;
  let lo = 0, hi = ivs.length - 1;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if ((ivs[mid]?.startFrame ?? 0) <= frame) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}

/** Boundary frames: the start of each segment but the first (a cut between frames p − 1 and p). */
export function boundaries(ivs: readonly Interval[]): number[] {
  return ivs.slice(1).map((iv) => iv.startFrame);
}

/**
 * Puts a boundary at `frame` (splitting the segment that holds it; both halves keep its
 * label). Returns the partition and the new boundary's index, or null when `frame` is
 * already a boundary or outside (0, n).
 */
export function insertBoundary(ivs: readonly Interval[], frame: number): { intervals: Interval[]; boundary: number } | null {
  const f = Math.round(frame);
  const i = segmentAt(ivs, f);
  const iv = ivs[i];
  if (!iv || f <= iv.startFrame || f >= iv.endFrame) return null;
  const out = ivs.slice();
  out.splice(i, 1, { ...iv, endFrame: f }, { ...iv, startFrame: f });
  return { intervals: out, boundary: i + 1 };
}

/** The frames boundary `k` may move to: one frame short of its neighbours' far ends. */
export function boundaryRange(ivs: readonly Interval[], k: number): { min: number; max: number } | null {
  const left = ivs[k - 1], right = ivs[k];
  if (k < 1 || !left || !right) return null;
  return { min: left.startFrame + 1, max: right.endFrame - 1 };
}

/**
 * Moves boundary `k` to `frame` (rounded, clamped so neither neighbour empties): the
 * shared border of both neighbours moves. Null when `k` is no boundary or nothing moves.
 */
export function moveBoundary(ivs: readonly Interval[], k: number, frame: number): Interval[] | null {
  const r = boundaryRange(ivs, k);
  const left = ivs[k - 1], right = ivs[k];
  if (!r || !left || !right || !Number.isFinite(frame)) return null;
  const f = Math.min(r.max, Math.max(r.min, Math.round(frame)));
  if (f === right.startFrame) return null;
  const out = ivs.slice();
  out[k - 1] = { ...left, endFrame: f };
  out[k] = { ...right, startFrame: f };
  return out;
}

/**
 * Snaps a fractional frame position to a whole frame boundary, and to the nearest of
 * `cuts` (the automatic segmentation's cut positions) when one lies within `tolerance`
 * frames.
 */
export function snapFrame(position: number, cuts: readonly number[], tolerance: number): number {
  let best = Math.round(position), dist = Infinity;
  for (const c of cuts) {
    const d = Math.abs(c - position);
    if (d <= tolerance && d < dist) { best = c; dist = d; }
  }
  return best;
}

/** Removes boundary `k`: its two segments merge and keep the left one's label. */
export function removeBoundary(ivs: readonly Interval[], k: number): Interval[] | null {
  const left = ivs[k - 1], right = ivs[k];
  if (k < 1 || !left || !right) return null;
  const out = ivs.slice();
  out.splice(k - 1, 2, { ...left, endFrame: right.endFrame });
  return out;
}

/** Merges segment `i` with its next (`dir` 1) or previous (`dir` −1) neighbour, keeping segment `i`'s label. */
export function mergeSegment(ivs: readonly Interval[], i: number, dir: 1 | -1): Interval[] | null {
  const iv = ivs[i], other = ivs[i + dir];
  if (!iv || !other) return null;
  const out = ivs.slice();
  const merged = { label: iv.label, startFrame: Math.min(iv.startFrame, other.startFrame), endFrame: Math.max(iv.endFrame, other.endFrame) };
  out.splice(Math.min(i, i + dir), 2, merged);
  return out;
}

/**
 * Deletes segment `i`: its frames go to the previous segment (to the next for the first).
 * Null for the only segment (a partition is never empty).
 */
export function deleteSegment(ivs: readonly Interval[], i: number): Interval[] | null {
  if (ivs.length < 2 || !ivs[i]) return null;
  return i === 0 ? mergeSegment(ivs, 1, -1) : mergeSegment(ivs, i - 1, 1);
}

/** Splits segment `i` in the middle (it needs at least two frames). */
export function splitSegment(ivs: readonly Interval[], i: number): { intervals: Interval[]; boundary: number } | null {
  const iv = ivs[i];
  if (!iv || iv.endFrame - iv.startFrame < 2) return null;
  return insertBoundary(ivs, Math.floor((iv.startFrame + iv.endFrame) / 2));
}

/** Gives segment `i` the label `label` (non-empty after trimming). Null when nothing changes. */
export function relabel(ivs: readonly Interval[], i: number, label: string): Interval[] | null {
  const iv = ivs[i], l = label.trim();
  if (!iv || l === '' || iv.label === l) return null;
  const out = ivs.slice();
  out[i] = { ...iv, label: l };
  return out;
}

/**
 * The next (`dir` 1) or previous (−1) item in the order segment 0, boundary 1, segment 1,
 * boundary 2, …, last segment; from no selection, the segment at `frame`. Stops at the ends.
 */
export function stepSelection(ivs: readonly Interval[], sel: Selection, dir: 1 | -1, frame: number): Selection {
  if (ivs.length === 0) return null;
  if (!sel) return { kind: 'segment', index: Math.max(0, segmentAt(ivs, frame)) };
  // Position in the interleaved order: segment i at 2i, boundary k at 2k − 1.
  const pos = sel.kind === 'segment' ? 2 * sel.index : 2 * sel.index - 1;
  const next = Math.min(2 * (ivs.length - 1), Math.max(0, pos + dir));
  return next % 2 === 0 ? { kind: 'segment', index: next / 2 } : { kind: 'boundary', index: (next + 1) / 2 };
}

/** A selection that still exists in `ivs` (else null). */
export function validSelection(ivs: readonly Interval[], sel: Selection): Selection {
  if (!sel) return null;
  if (sel.kind === 'segment') return sel.index >= 0 && sel.index < ivs.length ? sel : null;
  return sel.index >= 1 && sel.index < ivs.length ? sel : null;
}

/** One state of a set: its partition and what was selected. */
export interface EditState {
  intervals: Interval[];
  selection: Selection;
}

/**
 * An undo/redo history as stored beside its set (IndexedDB `annotationHistory`): `past` the
 * states undo returns to (the last is the next undo), `future` those redo returns to (the
 * last is the next redo).
 */
export interface HistoryStacks {
  past: EditState[];
  future: EditState[];
}

/** Undo steps kept per set across reloads (each way). */
export const STORED_HISTORY_STEPS = 200;

/** Undo/redo of whole states (a set's partition is small); one history per annotation set. */
export class History {
  private readonly past: EditState[] = [];
  private future: EditState[] = [];

  /** A history of at most `limit` undo steps, continuing `saved` (a stored one) when given. */
  constructor(private readonly limit = 500, saved?: HistoryStacks) {
    if (saved) {
      this.past = saved.past.slice(-limit);
      this.future = saved.future.slice(-limit);
    }
  }

  /** The last `steps` undo and redo states, to store (copies of the arrays; states are never changed in place). */
  stacks(steps = STORED_HISTORY_STEPS): HistoryStacks {
    return { past: this.past.slice(-steps), future: this.future.slice(-steps) };
  }

  /** Records `before` as the state to return to on undo; clears the redo stack. */
  push(before: EditState): void {
    this.past.push(before);
    if (this.past.length > this.limit) this.past.shift();
    this.future = [];
  }

  get canUndo(): boolean {
    return this.past.length > 0;
  }

  get canRedo(): boolean {
    return this.future.length > 0;
  }

  /** The state before the last edit (`current` goes to the redo stack), or null. */
  undo(current: EditState): EditState | null {
    const s = this.past.pop();
    if (!s) return null;
    this.future.push(current);
    return s;
  }

  /** The state the last undo left (`current` goes back to the undo stack), or null. */
  redo(current: EditState): EditState | null {
    const s = this.future.pop();
    if (!s) return null;
    this.past.push(current);
    return s;
  }
}

/** What an edit did, for the live region (`null`: nothing applied). */
export type EditResult = string | null;

/**
 * One set being edited: its partition, selection and history. Each method applies one
 * command (one undo step) and answers what it did, or null when it did not apply; the
 * caller persists {@link AnnotationEditor.intervals} after every non-null answer.
 */
export class AnnotationEditor {
  private state: EditState;
  private readonly history: History;

  /**
   * Edits `intervals` (a partition of `nFrames` frames), continuing the stored history
   * `saved` (its states that are not partitions of `nFrames` frames are dropped).
   */
  constructor(intervals: readonly Interval[], readonly nFrames: number, saved?: HistoryStacks) {
    this.state = { intervals: isPartition(intervals, nFrames) ? intervals.slice() : toPartition(intervals, nFrames), selection: null };
    const fits = (s: EditState) => isPartition(s.intervals, nFrames);
    this.history = new History(500, saved && { past: saved.past.filter(fits), future: saved.future.filter(fits) });
  }

  /** The history to store with the set (the last {@link STORED_HISTORY_STEPS} steps each way). */
  historyStacks(): HistoryStacks {
    return this.history.stacks();
  }

  get intervals(): readonly Interval[] {
    return this.state.intervals;
  }

  get selection(): Selection {
    return this.state.selection;
  }

  get canUndo(): boolean {
    return this.history.canUndo;
  }

  get canRedo(): boolean {
    return this.history.canRedo;
  }

  /** The segment a label or split applies to: the selected one, else the one at `frame`. */
  targetSegment(frame: number): number {
    const s = this.state.selection;
    return s?.kind === 'segment' ? s.index : segmentAt(this.state.intervals, frame);
  }

  private commit(intervals: Interval[] | null, selection: Selection, what: string): EditResult {
    if (!intervals) return null;
    this.history.push(this.state);
    this.state = { intervals, selection: validSelection(intervals, selection) };
    return what;
  }

  /** Selects (no undo step). */
  select(selection: Selection): void {
    this.state = { ...this.state, selection: validSelection(this.state.intervals, selection) };
  }

  /** Next (1) or previous (−1) segment or boundary. */
  step(dir: 1 | -1, frame: number): void {
    this.select(stepSelection(this.state.intervals, this.state.selection, dir, frame));
  }

  /** A boundary at `frame` (the playhead); it becomes the selection. */
  boundaryAt(frame: number): EditResult {
    const r = insertBoundary(this.state.intervals, frame);
    return r ? this.commit(r.intervals, { kind: 'boundary', index: r.boundary }, `boundary at frame ${Math.round(frame) + 1}`) : null;
  }

  /** Moves boundary `k` to `frame` (a drag's end or a nudge). */
  moveBoundary(k: number, frame: number): EditResult {
    const out = moveBoundary(this.state.intervals, k, frame);
    const f = out?.[k]?.startFrame;
    return this.commit(out, { kind: 'boundary', index: k }, `boundary moved to frame ${(f ?? 0) + 1}`);
  }

  /** Nudges the selected boundary by `frames`. */
  nudge(frames: number): EditResult {
    const s = this.state.selection;
    if (s?.kind !== 'boundary') return null;
    const at = this.state.intervals[s.index]?.startFrame;
    return at === undefined ? null : this.moveBoundary(s.index, at + frames);
  }

  /** Labels the target segment (see {@link AnnotationEditor.targetSegment}); the selection stays. */
  label(label: string, frame: number): EditResult {
    const i = this.targetSegment(frame);
    return this.commit(relabel(this.state.intervals, i, label), this.state.selection, `segment ${i + 1} labelled ${label.trim()}`);
  }

  /** Labels segment `i` (a free label chosen in a dialog); the selection stays. */
  labelSegment(i: number, label: string): EditResult {
    return this.commit(relabel(this.state.intervals, i, label), this.state.selection, `segment ${i + 1} labelled ${label.trim()}`);
  }

  /** Splits the target segment in the middle. */
  split(frame: number): EditResult {
    const i = this.targetSegment(frame);
    const r = splitSegment(this.state.intervals, i);
    return r ? this.commit(r.intervals, { kind: 'boundary', index: r.boundary }, `segment ${i + 1} split`) : null;
  }

  /** Merges the target segment with its next (1) or previous (−1) neighbour. */
  merge(dir: 1 | -1, frame: number): EditResult {
    const i = this.targetSegment(frame);
    return this.commit(mergeSegment(this.state.intervals, i, dir), { kind: 'segment', index: dir < 0 ? i - 1 : i },
      `segment ${i + 1} merged with the ${dir < 0 ? 'previous' : 'next'}`);
  }

  /** Deletes the selection: a boundary (its segments merge) or a segment (its frames join a neighbour). */
  deleteSelected(): EditResult {
    const s = this.state.selection;
    if (s?.kind === 'boundary') {
      return this.commit(removeBoundary(this.state.intervals, s.index), { kind: 'segment', index: s.index - 1 }, `boundary ${s.index} removed`);
    }
    if (s?.kind === 'segment') {
      const to = s.index === 0 ? 0 : s.index - 1;
      return this.commit(deleteSegment(this.state.intervals, s.index), { kind: 'segment', index: to }, `segment ${s.index + 1} deleted`);
    }
    return null;
  }

  /** Replaces the whole partition (one undo step), e.g. an import into this set. */
  replace(intervals: readonly Interval[], what: string): EditResult {
    return this.commit(toPartition(intervals, this.nFrames), null, what);
  }

  undo(): EditResult {
    const s = this.history.undo(this.state);
    if (!s) return null;
    this.state = s;
    return 'undone';
  }

  redo(): EditResult {
    const s = this.history.redo(this.state);
    if (!s) return null;
    this.state = s;
    return 'redone';
  }
}
