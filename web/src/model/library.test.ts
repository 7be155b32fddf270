import { describe, expect, it } from 'vitest';
import { annotationTarget, planBatch, queryLibrary, DEFAULT_QUERY, type TrialEntry } from './library';
import type { Setup } from './trial';

const f = (name: string) => ({ name });

describe('annotationTarget', () => {
  it('maps both sidecar spellings to the trial file name', () => {
    expect(annotationTarget('01_11_ex03-rad-004-grasp-su04_annot.txt')).toBe('01_11_ex03-rad-004-grasp-su04.txt');
    expect(annotationTarget('x_annot-.txt')).toBe('x.txt');
    expect(annotationTarget('X_ANNOT.TXT')).toBe('X.txt');
  });
  it('is null for trials and for a bare suffix', () => {
    expect(annotationTarget('01_11_ex03-rad-004-grasp-su04.txt')).toBeNull();
    expect(annotationTarget('_annot.txt')).toBeNull();
  });
});

describe('planBatch', () => {
  it('pairs an annotation with its trial in the same batch, whatever the order', () => {
    const p = planBatch([f('a_annot.txt'), f('a.txt'), f('b.txt')], new Set());
    expect(p.trials.map((x) => x.name)).toEqual(['a.txt', 'b.txt']);
    expect(p.annotations).toEqual([{ file: f('a_annot.txt'), trialId: 'a.txt' }]);
    expect(p.rejected).toEqual([]);
  });
  it('pairs an annotation arriving later with a stored trial', () => {
    const p = planBatch([f('a_annot.txt')], new Set(['a.txt']));
    expect(p.annotations).toEqual([{ file: f('a_annot.txt'), trialId: 'a.txt' }]);
  });
  it('rejects orphans, non-txt files and repeated names, keeping the rest', () => {
    const p = planBatch([f('z_annot.txt'), f('notes.pdf'), f('a.txt'), f('a.txt'), f('default.xmlskel')], new Set(['b.txt']));
    expect(p.trials.map((x) => x.name)).toEqual(['a.txt']);
    expect(p.annotations).toEqual([]);
    expect(p.rejected.map((r) => r.file.name)).toEqual(['notes.pdf', 'a.txt', 'default.xmlskel', 'z_annot.txt']);
    expect(p.rejected[3]?.reason).toContain('z.txt');
  });
});

function entry(id: string, setup: Setup, subject: number | null, objectId: number | null, graspId: number | null,
  nFrames: number, annotated: boolean): TrialEntry {
  return {
    id,
    summary: {
      meta: { setup, objectId, objectName: objectId === 1 ? 'ball' : objectId === 4 ? 'mug' : null, graspId,
        graspName: graspId === 11 ? 'power sphere' : null, subject, trial: 1 },
      nFrames, durationS: nFrames / 60, rateHz: 60, droppedSamples: 0, rawCounts: false,
    },
    annotation: annotated ? { name: `${id}_annot`, intervals: [] } : null,
    addedAt: 0,
  };
}

const lib = [
  entry('c.txt', 'controlled', 4, 1, 11, 282, true),
  entry('a.txt', 'uncontrolled', 1, 1, null, 231, false),
  entry('b.txt', 'uncontrolled', 3, 4, null, 276, false),
  entry('d.txt', 'calibration', 1, null, null, 6674, false),
];
const ids = (es: TrialEntry[]) => es.map((e) => e.id);

describe('queryLibrary', () => {
  it('sorts by name by default and does not modify its input', () => {
    expect(ids(queryLibrary(lib, DEFAULT_QUERY))).toEqual(['a.txt', 'b.txt', 'c.txt', 'd.txt']);
    expect(ids(lib)).toEqual(['c.txt', 'a.txt', 'b.txt', 'd.txt']);
  });
  it('sorts numeric columns numerically, both ways, ties by name', () => {
    expect(ids(queryLibrary(lib, { ...DEFAULT_QUERY, sort: 'frames' }))).toEqual(['a.txt', 'b.txt', 'c.txt', 'd.txt']);
    expect(ids(queryLibrary(lib, { ...DEFAULT_QUERY, sort: 'frames', descending: true }))).toEqual(['d.txt', 'c.txt', 'b.txt', 'a.txt']);
    expect(ids(queryLibrary(lib, { ...DEFAULT_QUERY, sort: 'subject' }))).toEqual(['a.txt', 'd.txt', 'b.txt', 'c.txt']);
  });
  it('puts missing values last in either direction', () => {
    expect(ids(queryLibrary(lib, { ...DEFAULT_QUERY, sort: 'grasp' })).at(0)).toBe('c.txt');
    expect(ids(queryLibrary(lib, { ...DEFAULT_QUERY, sort: 'object', descending: true }))).toEqual(['b.txt', 'a.txt', 'c.txt', 'd.txt']);
    expect(ids(queryLibrary(lib, { ...DEFAULT_QUERY, sort: 'object' }))).toEqual(['a.txt', 'c.txt', 'b.txt', 'd.txt']);
  });
  it('sorts by annotated', () => {
    expect(ids(queryLibrary(lib, { ...DEFAULT_QUERY, sort: 'annotated', descending: true })).at(0)).toBe('c.txt');
  });
  it('filters by set-up and by every word of the text', () => {
    expect(ids(queryLibrary(lib, { ...DEFAULT_QUERY, setup: 'uncontrolled' }))).toEqual(['a.txt', 'b.txt']);
    expect(ids(queryLibrary(lib, { ...DEFAULT_QUERY, text: 'ball' }))).toEqual(['a.txt', 'c.txt']);
    expect(ids(queryLibrary(lib, { ...DEFAULT_QUERY, text: 'BALL  su04' }))).toEqual(['c.txt']);
    expect(ids(queryLibrary(lib, { ...DEFAULT_QUERY, text: 'power sphere' }))).toEqual(['c.txt']);
    expect(ids(queryLibrary(lib, { ...DEFAULT_QUERY, text: 'mug', setup: 'controlled' }))).toEqual([]);
    expect(ids(queryLibrary(lib, { ...DEFAULT_QUERY, text: 'annotated' }))).toEqual(['c.txt']);
  });
});
