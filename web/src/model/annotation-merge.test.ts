import { describe, expect, it } from 'vitest';
import { AnnotationEditor, NUMBER_LABELS } from './annotation-edit';
import { mergePartitions } from './annotation-merge';
import { rng } from './test-rng';
import type { Interval } from './trial';

const iv = (startFrame: number, endFrame: number, label: string): Interval => ({ startFrame, endFrame, label });
const BASE: Interval[] = [iv(0, 36, '.rest'), iv(36, 84, 'reaching'), iv(84, 156, '.grasp'), iv(156, 204, 'retraction'), iv(204, 240, '.rest')];

/** One random editor command on `e` (frames of a 240-frame trial). */
function randomEdit(e: AnnotationEditor, rand: () => number): void {
  const f = Math.floor(rand() * 240);
  const k = 1 + Math.floor(rand() * Math.max(1, e.intervals.length - 1));
  switch (Math.floor(rand() * 5)) {
    case 0: e.boundaryAt(f); break;
    case 1: e.moveBoundary(k, f); break;
    case 2: e.label(NUMBER_LABELS[Math.floor(rand() * 5)] ?? '.rest', f); break;
    case 3: e.merge(rand() < 0.5 ? 1 : -1, f); break;
    default: e.split(f);
  }
}

/** Per frame: its label and whether a segment starts there. */
function perFrame(ivs: readonly Interval[]): string[] {
  return ivs.flatMap((x) => Array.from({ length: x.endFrame - x.startFrame }, (_, k) => `${x.label}|${k === 0}`));
}

describe('three-way merge of annotation sets edited in two tabs', () => {
  it('re-applies a boundary move on top of another tab’s relabel', () => {
    const mine = BASE.map((x, i) => (i === 0 ? { ...x, endFrame: 40 } : i === 1 ? { ...x, startFrame: 40 } : x));
    const theirs = BASE.map((x, i) => (i === 3 ? { ...x, label: 'opening' } : x));
    expect(mergePartitions(BASE, mine, theirs)).toEqual([iv(0, 40, '.rest'), iv(40, 84, 'reaching'), iv(84, 156, '.grasp'), iv(156, 204, 'opening'), iv(204, 240, '.rest')]);
  });

  it('keeps both new boundaries when the tabs added different ones', () => {
    const mine = [...BASE.slice(0, 2), iv(84, 120, '.grasp'), iv(120, 156, '.grasp'), ...BASE.slice(3)];
    const theirs = [iv(0, 10, '.rest'), iv(10, 36, '.rest'), ...BASE.slice(1)];
    expect(mergePartitions(BASE, mine, theirs)?.map((x) => x.startFrame)).toEqual([0, 10, 36, 84, 120, 156, 204]);
  });

  it('refuses when both moved the same boundary to different frames, or one relabels what the other split', () => {
    const move = (to: number) => BASE.map((x, i) => (i === 1 ? { ...x, endFrame: to } : i === 2 ? { ...x, startFrame: to } : x));
    expect(mergePartitions(BASE, move(90), move(80))).toBeNull();
    expect(mergePartitions(BASE, move(90), move(90))).toEqual(move(90)); // the same change twice is one change
    const relabel = BASE.map((x, i) => (i === 2 ? { ...x, label: 'hold' } : x));
    const split = [...BASE.slice(0, 2), iv(84, 120, '.grasp'), iv(120, 156, '.grasp'), ...BASE.slice(3)];
    expect(mergePartitions(BASE, relabel, split)).toBeNull();
  });

  it('refuses partitions of different lengths or non-partitions', () => {
    expect(mergePartitions(BASE, BASE, [iv(0, 100, '.rest')])).toBeNull();
    expect(mergePartitions(BASE, [iv(0, 100, '.rest'), iv(120, 240, '.rest')], BASE)).toBeNull();
  });

  it('over 400 random pairs of edit sequences: a partition with each side’s changes, or a refusal only when they touch', () => {
    const rand = rng(7);
    let merged = 0, refused = 0;
    for (let trial = 0; trial < 400; trial++) {
      const a = new AnnotationEditor(BASE, 240), b = new AnnotationEditor(BASE, 240);
      const steps = 1 + Math.floor(rand() * 3);
      for (let s = 0; s < steps; s++) { randomEdit(a, rand); randomEdit(b, rand); }
      const mine = a.intervals, theirs = b.intervals;
      // Identities: nothing changed on one side gives the other side.
      expect(mergePartitions(BASE, mine, BASE)).toEqual(mine);
      expect(mergePartitions(BASE, BASE, theirs)).toEqual(theirs);
      const out = mergePartitions(BASE, mine, theirs);
      const [o, m, t] = [perFrame(BASE), perFrame(mine), perFrame(theirs)];
      const changedM = m.map((x, f) => x !== o[f]), changedT = t.map((x, f) => x !== o[f]);
      if (out === null) {
        refused++;
        // A refusal needs both sides to have changed something.
        expect(changedM.some(Boolean) && changedT.some(Boolean)).toBe(true);
        continue;
      }
      merged++;
      expect(out[0]?.startFrame).toBe(0);
      expect(out[out.length - 1]?.endFrame).toBe(240);
      for (let i = 1; i < out.length; i++) expect(out[i]?.startFrame).toBe(out[i - 1]?.endFrame);
      // Brute-force oracle per frame: this tab's change where it made one, else the other tab's.
      expect(perFrame(out)).toEqual(m.map((x, f) => (changedM[f] ? x : t[f])));
    }
    expect(merged).toBeGreaterThan(100);
    expect(refused).toBeGreaterThan(20); // 219 merged, 181 refused with seed 7
  }, 20000);
});
