import { describe, expect, it } from 'vitest';
import {
  AnnotationEditor, boundaries, deleteSegment, GAP_LABEL, History, insertBoundary, isPartition, mergeSegment, moveBoundary,
  newPartition, NUMBER_LABELS, relabel, removeBoundary, segmentAt, snapFrame, splitSegment, stepSelection, toPartition,
} from './annotation-edit';
import { rng } from './test-rng';
import type { Interval } from './trial';

const iv = (startFrame: number, endFrame: number, label: string): Interval => ({ startFrame, endFrame, label });
/** The real GraspDB14 reference of 01_11_ex03-rad-004-grasp-su04 (1–24, 25–81, 82–164, 165–233, 234–282). */
const REAL: Interval[] = [iv(0, 24, '.rest'), iv(24, 81, 'reach-overopen-closing'), iv(81, 164, '.grasp'), iv(164, 233, 'retract-opening'), iv(233, 282, '.rest')];

describe('partition operations', () => {
  it('recognises partitions', () => {
    expect(isPartition(REAL, 282)).toBe(true);
    expect(isPartition(REAL, 283)).toBe(false);
    expect(isPartition([iv(0, 10, 'a'), iv(11, 20, 'b')], 20)).toBe(false); // gap
    expect(isPartition([iv(0, 10, 'a'), iv(10, 10, 'b'), iv(10, 20, 'c')], 20)).toBe(false); // empty interval
    expect(isPartition([iv(0, 20, '')], 20)).toBe(false);
    expect(isPartition(newPartition(50), 50)).toBe(true);
    expect(isPartition([], 0)).toBe(true);
  });

  it('inserts a boundary inside a segment only', () => {
    const r = insertBoundary(REAL, 100);
    expect(r?.boundary).toBe(3);
    expect(r?.intervals.slice(2, 4)).toEqual([iv(81, 100, '.grasp'), iv(100, 164, '.grasp')]);
    expect(insertBoundary(REAL, 81)).toBeNull(); // already a boundary
    expect(insertBoundary(REAL, 0)).toBeNull();
    expect(insertBoundary(REAL, 282)).toBeNull();
    expect(REAL).toHaveLength(5); // inputs never change
  });

  it('moves a shared boundary and clamps so neither neighbour empties', () => {
    expect(moveBoundary(REAL, 2, 90)?.slice(1, 3)).toEqual([iv(24, 90, 'reach-overopen-closing'), iv(90, 164, '.grasp')]);
    expect(moveBoundary(REAL, 2, 1000)?.[2]).toEqual(iv(163, 164, '.grasp'));
    expect(moveBoundary(REAL, 2, -5)?.[1]).toEqual(iv(24, 25, 'reach-overopen-closing'));
    expect(moveBoundary(REAL, 2, 81)).toBeNull(); // no move
    expect(moveBoundary(REAL, 0, 5)).toBeNull(); // no boundary 0
    expect(moveBoundary(REAL, 5, 5)).toBeNull();
  });

  it('snaps to frames and to automatic cuts within the tolerance', () => {
    expect(snapFrame(41.4, [], 3)).toBe(41);
    expect(snapFrame(41.6, [], 3)).toBe(42);
  });

  it('snaps to the nearest cut', () => {
    expect(snapFrame(41.6, [44, 39], 3)).toBe(44);
    expect(snapFrame(41.6, [45.5, 38], 3)).toBe(42); // none within 3
    expect(snapFrame(10, [12], 2)).toBe(12);
  });

  it('merges, removes, splits, deletes and relabels', () => {
    expect(removeBoundary(REAL, 1)?.[0]).toEqual(iv(0, 81, '.rest'));
    expect(mergeSegment(REAL, 2, -1)?.[1]).toEqual(iv(24, 164, '.grasp'));
    expect(mergeSegment(REAL, 2, 1)?.[2]).toEqual(iv(81, 233, '.grasp'));
    expect(mergeSegment(REAL, 4, 1)).toBeNull();
    expect(mergeSegment(REAL, 0, -1)).toBeNull();
    expect(splitSegment(REAL, 0)?.intervals.slice(0, 2)).toEqual([iv(0, 12, '.rest'), iv(12, 24, '.rest')]);
    expect(splitSegment([iv(0, 1, 'a'), iv(1, 5, 'b')], 0)).toBeNull();
    expect(deleteSegment(REAL, 0)?.[0]).toEqual(iv(0, 81, 'reach-overopen-closing'));
    expect(deleteSegment(REAL, 2)?.[1]).toEqual(iv(24, 164, 'reach-overopen-closing'));
    expect(deleteSegment(newPartition(10), 0)).toBeNull();
    expect(relabel(REAL, 1, ' reaching ')?.[1]?.label).toBe('reaching');
    expect(relabel(REAL, 1, '  ')).toBeNull();
    expect(relabel(REAL, 2, '.grasp')).toBeNull();
  });

  it('finds segments and boundaries', () => {
    expect(segmentAt(REAL, 0)).toBe(0);
    expect(segmentAt(REAL, 23)).toBe(0);
    expect(segmentAt(REAL, 24)).toBe(1);
    expect(segmentAt(REAL, 281)).toBe(4);
    expect(segmentAt([], 3)).toBe(-1);
    expect(boundaries(REAL)).toEqual([24, 81, 164, 233]);
  });

  it('makes partitions of imported intervals: sorts, clips, cuts overlaps, fills gaps', () => {
    expect(toPartition(REAL, 282)).toEqual(REAL);
    const p = toPartition([iv(50, 70, 'b'), iv(10, 55, 'a'), iv(90, 400, 'c')], 100);
    expect(p).toEqual([iv(0, 10, GAP_LABEL), iv(10, 55, 'a'), iv(55, 70, 'b'), iv(70, 90, GAP_LABEL), iv(90, 100, 'c')]);
    expect(isPartition(p, 100)).toBe(true);
    expect(toPartition([], 5)).toEqual([iv(0, 5, GAP_LABEL)]);
  });

  it('steps the selection through segments and boundaries, stopping at the ends', () => {
    expect(stepSelection(REAL, null, 1, 100)).toEqual({ kind: 'segment', index: 2 });
    expect(stepSelection(REAL, { kind: 'segment', index: 2 }, 1, 0)).toEqual({ kind: 'boundary', index: 3 });
    expect(stepSelection(REAL, { kind: 'boundary', index: 3 }, -1, 0)).toEqual({ kind: 'segment', index: 2 });
    expect(stepSelection(REAL, { kind: 'segment', index: 4 }, 1, 0)).toEqual({ kind: 'segment', index: 4 });
    expect(stepSelection(REAL, { kind: 'segment', index: 0 }, -1, 0)).toEqual({ kind: 'segment', index: 0 });
  });
});

describe('AnnotationEditor', () => {
  it('annotates the five phases from one segment by boundaries and number keys', () => {
    const e = new AnnotationEditor(newPartition(282), 282);
    for (const f of [24, 81, 164, 233]) expect(e.boundaryAt(f)).not.toBeNull();
    expect(e.label(NUMBER_LABELS[0] ?? '', 10)).toBeNull(); // already rest
    for (const [k, f] of [[1, 50], [2, 100], [3, 200]] as const) expect(e.label(NUMBER_LABELS[k] ?? '', f)).not.toBeNull();
    expect(e.intervals.map((x) => [x.startFrame, x.endFrame, x.label])).toEqual([
      [0, 24, '.rest'], [24, 81, 'reaching'], [81, 164, '.grasp'], [164, 233, 'retraction'], [233, 282, '.rest']]);
  });

  it('nudges the selected boundary, labels the selected segment, deletes', () => {
    const e = new AnnotationEditor(REAL, 282);
    expect(e.nudge(1)).toBeNull(); // nothing selected
    e.select({ kind: 'boundary', index: 2 });
    expect(e.nudge(-10)).toBe('boundary moved to frame 72');
    expect(e.intervals[2]?.startFrame).toBe(71);
    e.select({ kind: 'segment', index: 3 });
    expect(e.label('retraction', 0)).not.toBeNull(); // the selected segment, not the one at frame 0
    expect(e.intervals[3]?.label).toBe('retraction');
    expect(e.deleteSelected()).not.toBeNull();
    expect(e.intervals).toHaveLength(4);
    expect(e.intervals[2]).toEqual(iv(71, 233, '.grasp'));
    e.select({ kind: 'boundary', index: 1 });
    expect(e.deleteSelected()).toBe('boundary 1 removed');
    expect(e.intervals[0]).toEqual(iv(0, 71, '.rest'));
    expect(e.selection).toEqual({ kind: 'segment', index: 0 });
  });

  it('undo and redo walk the history back and forth; a new edit clears redo', () => {
    const e = new AnnotationEditor(REAL, 282);
    e.boundaryAt(100);
    e.label('hold', 120);
    expect(e.canUndo).toBe(true);
    expect(e.undo()).toBe('undone');
    expect(e.intervals[3]?.label).toBe('.grasp');
    expect(e.undo()).toBe('undone');
    expect(e.intervals).toEqual(REAL);
    expect(e.undo()).toBeNull();
    expect(e.redo()).toBe('redone');
    expect(e.intervals).toHaveLength(6);
    e.merge(1, 0);
    expect(e.canRedo).toBe(false);
  });

  it('normalises a non-partition it is given', () => {
    const e = new AnnotationEditor([iv(5, 10, 'a')], 20);
    expect(isPartition(e.intervals, 20)).toBe(true);
  });

  it('keeps a partition of [0, n) through 1600 random edits (under the history limit), and undo/redo restore every state', () => {
    const rand = rng(42);
    for (const n of [1, 2, 7, 282]) {
      const e = new AnnotationEditor(newPartition(n), n);
      const states: string[] = [JSON.stringify(e.intervals)];
      for (let k = 0; k < 400; k++) {
        const f = Math.floor(rand() * n);
        const op = Math.floor(rand() * 9);
        const len = e.intervals.length;
        let r: string | null = null;
        if (op === 0) r = e.boundaryAt(f);
        else if (op === 1) r = e.moveBoundary(1 + Math.floor(rand() * Math.max(1, len - 1)), snapFrame(rand() * n, [3, 40, 100], 2));
        else if (op === 2) { e.step(rand() < 0.5 ? 1 : -1, f); r = e.nudge(Math.round((rand() - 0.5) * 30)); }
        else if (op === 3) r = e.label(NUMBER_LABELS[Math.floor(rand() * 5)] ?? 'x', f);
        else if (op === 4) r = e.split(f);
        else if (op === 5) r = e.merge(rand() < 0.5 ? 1 : -1, f);
        else if (op === 6) { e.select(rand() < 0.5 ? { kind: 'segment', index: Math.floor(rand() * len) } : { kind: 'boundary', index: Math.floor(rand() * len) }); r = e.deleteSelected(); }
        else if (op === 7) r = e.undo();
        else r = e.redo();
        expect(isPartition(e.intervals, n), `n ${n} step ${k} op ${op}`).toBe(true);
        if (r !== null && op < 7) states.push(JSON.stringify(e.intervals));
        else if (op === 7 && r) states.pop();
        else if (op === 8 && r) states.push(JSON.stringify(e.intervals));
        expect(JSON.stringify(e.intervals)).toBe(states[states.length - 1]);
      }
      // Undo to the start passes through the recorded states in reverse.
      while (e.canUndo) {
        e.undo();
        states.pop();
        expect(JSON.stringify(e.intervals)).toBe(states[states.length - 1]);
      }
      expect(e.intervals).toEqual(newPartition(n));
    }
  });
});

describe('History', () => {
  it('drops the oldest state past its limit', () => {
    const h = new History(2);
    const s = (k: number) => ({ intervals: newPartition(k), selection: null });
    h.push(s(1)); h.push(s(2)); h.push(s(3));
    expect(h.undo(s(4))?.intervals[0]?.endFrame).toBe(3);
    expect(h.undo(s(3))?.intervals[0]?.endFrame).toBe(2);
    expect(h.undo(s(2))).toBeNull();
  });
});
