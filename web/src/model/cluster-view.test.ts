import { describe, expect, it } from 'vitest';
import {
  agreement, cellTrials, chooseSets, DEFAULT_CHOICE, matchSegment, matrixView, segmentClusterColour, segmentColouring,
} from './cluster-view';
import type { TrialEntry } from './library';
import { colours, PALETTES } from './palette';
import type { ClassClusterMatrix, SetClustering } from './cluster';
import type { Setup } from './trial';

function entry(id: string, subject: number | null, objectId: number | null, graspId: number | null, setup: Setup = 'controlled'): TrialEntry {
  return {
    id, addedAt: 0, annotation: null,
    summary: {
      meta: { setup, objectId, objectName: objectId === null ? null : `obj${objectId}`, graspId, graspName: null, subject, trial: 1 },
      nFrames: 10, durationS: 1, rateHz: 10, droppedSamples: 0, rawCounts: false,
    },
  };
}

describe('chooseSets', () => {
  const lib = [
    entry('b_su01.txt', 1, 2, 5), entry('a_su01.txt', 1, 1, 9), entry('c_su02.txt', 2, 1, 3), entry('d_su02.txt', 2, 1, 4),
    entry('e_nosubject.txt', null, 1, 3), entry('f_noobject.txt', 1, null, null), entry('g_su01.txt', 1, 1, 2, 'uncontrolled'),
  ];
  it('groups by person, sorted by name, leaving out trials without person or class', () => {
    const { sets, left } = chooseSets(lib, { ...DEFAULT_CHOICE });
    expect(sets.map((s) => [s.key, s.label, s.ids, s.classes])).toEqual([
      ['su01', 'set 01', ['a_su01.txt', 'b_su01.txt'], [1, 2]],
      ['su02', 'set 02', ['c_su02.txt', 'd_su02.txt'], [1, 1]],
    ]);
    expect(left).toBe(2);
  });
  it('filters by set-up, person, object and text; one set; grasp classes', () => {
    expect(chooseSets(lib, { ...DEFAULT_CHOICE, setup: 'all' }).sets[0]?.ids).toEqual(['a_su01.txt', 'b_su01.txt', 'g_su01.txt']);
    expect(chooseSets(lib, { ...DEFAULT_CHOICE, subject: 2 }).sets.map((s) => s.key)).toEqual(['su02']);
    expect(chooseSets(lib, { ...DEFAULT_CHOICE, object: 1 }).sets.flatMap((s) => s.ids)).toEqual(['a_su01.txt', 'c_su02.txt', 'd_su02.txt']);
    expect(chooseSets(lib, { ...DEFAULT_CHOICE, text: 'su02' }).sets.flatMap((s) => s.ids)).toEqual(['c_su02.txt', 'd_su02.txt']);
    const one = chooseSets(lib, { ...DEFAULT_CHOICE, grouping: 'one', classKey: 'grasp' }).sets;
    expect(one.map((s) => [s.key, s.ids.length, s.classes])).toEqual([['all', 4, [9, 5, 3, 4]]]);
  });
  it('the excerpt keeps per person and object the smallest grasp id (handseg cluster --excerpt)', () => {
    const { sets } = chooseSets(lib, { ...DEFAULT_CHOICE, excerpt: true });
    expect(sets.flatMap((s) => s.ids)).toEqual(['a_su01.txt', 'b_su01.txt', 'c_su02.txt']);
  });
});

describe('Fig. 7 matrix', () => {
  it('agreement is n² / (class · cluster), coloured red → yellow → green', () => {
    expect(agreement(5, 5, 5)).toBe(1);
    expect(agreement(3, 5, 3)).toBeCloseTo(0.6);
    expect(agreement(5, 5, 10)).toBe(0.5);
    expect(agreement(0, 5, 5)).toBe(0);
    const paper = PALETTES.paper.agreement;
    expect(paper(1).fill).toBe('hsl(120, 75%, 72%)');
    expect(paper(0.5).fill).toBe('hsl(60, 75%, 72%)');
    expect(paper(0).fill).toBe('hsl(0, 75%, 72%)');
    expect(paper(7)).toEqual(paper(1));
  });

  // Classes 1, 2, 3 (3, 2, 1 trials); cluster 0 = {1,1,2}, cluster 4 = {1, 2}... as the core orders them.
  const m: ClassClusterMatrix = {
    classes: [1, 2, 3], class_trials: [3, 2, 2],
    clusters: [0, 4, 7, 9], majority: [1, 2, 0, 0], cluster_trials: [3, 2, 1, 1],
    counts: [
      2, 1, 0, 0,
      1, 1, 0, 0,
      0, 0, 1, 1,
    ],
  };
  it('puts the singletons into one unidentified column', () => {
    const v = matrixView(m);
    expect(v.columns).toEqual([
      { clusters: [0], majority: 1, trials: 3, alone: false },
      { clusters: [4], majority: 2, trials: 2, alone: false },
      { clusters: [7, 9], majority: null, trials: 2, alone: true },
    ]);
    expect(v.cells.map((c) => c.count)).toEqual([2, 1, 0, 1, 1, 0, 0, 0, 2]);
    expect(v.cells[0]?.agreement).toBeCloseTo(4 / 9);
    expect(v.cells[4]?.agreement).toBeCloseTo(1 / 4);
    expect(v.cells[8]).toEqual({ count: 2, classTrials: 2, agreement: 0, colour: colours().alone });
    expect(v.cells[0]?.colour).toEqual(colours().agreement(4 / 9));
    expect(v.cells[2]?.colour).toBeNull();
  });

  it('lists the trials of a cell', () => {
    const r = { trial_cluster: [0, 4, 0, 7, 0, 4, 9] } as unknown as SetClustering;
    const classes = [1, 1, 2, 3, 1, 2, 3];
    expect(cellTrials(r, classes, 1, [0])).toEqual([0, 4]);
    expect(cellTrials(r, classes, 3, [7, 9])).toEqual([3, 6]);
    expect(cellTrials(r, classes, 2, [7, 9])).toEqual([]);
  });
});

describe('segment colours', () => {
  it('colours clusters by id and lone segments grey', () => {
    const c = colours();
    expect(segmentClusterColour(0, 3)).toBe(c.clusters[0]);
    expect(segmentClusterColour(c.clusters.length + 1, 2)).toBe(c.clusters[1]);
    expect(segmentClusterColour(5, 1)).toBe(c.loneSegment);
  });

  it('maps each trial’s segments to its cluster and the cluster’s size', () => {
    const result = { segment_cluster: [0, 1, 0, 0, 2, 0], trial_segment_start: [0, 3, 6] } as unknown as SetClustering;
    const map = segmentColouring([{ names: ['a', 'b'], segments: [Uint32Array.of(0, 10, 12, 30, 35, 50), Uint32Array.of(0, 8, 9, 20, 22, 40)], result }]);
    expect(map.get('a')?.segments.map((s) => [s.startFrame, s.endFrame, s.cluster])).toEqual([[0, 10, 0], [12, 30, 1], [35, 50, 0]]);
    expect(map.get('a')?.segments.map((s) => s.size)).toEqual([4, 1, 4]);
    expect(map.get('b')?.segments.map((s) => s.size)).toEqual([4, 1, 4]);
  });

  it('matches a shown segment to the clustered one of largest overlap union ratio ≥ ½', () => {
    const segs = [{ startFrame: 0, endFrame: 10 }, { startFrame: 12, endFrame: 30 }];
    expect(matchSegment(segs, { startFrame: 0, endFrame: 10 })).toBe(segs[0]);
    expect(matchSegment(segs, { startFrame: 13, endFrame: 31 })).toBe(segs[1]);
    expect(matchSegment(segs, { startFrame: 5, endFrame: 20 })).toBeNull();
    expect(matchSegment(segs, { startFrame: 40, endFrame: 50 })).toBeNull();
  });
});
