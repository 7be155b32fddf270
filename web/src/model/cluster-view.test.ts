import { describe, expect, it } from 'vitest';
import {
  agreement, cellTrials, chosenSets, coreSetChoice, DEFAULT_CHOICE, matchSegment, matrixView, segmentClusterColour, segmentColouring, setCandidates,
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

// The selection itself is the core's (`choose_cluster_sets_json`): web/src/worker/cluster-wasm.test.ts.
describe('the set choice handed to the core and its answer', () => {
  const lib = [
    entry('b_su01.txt', 1, 2, 5), entry('a_su01.txt', 1, 1, 9), entry('c_su02.txt', 2, 1, 3), entry('d_su02.txt', 2, 1, 4),
    entry('e_nosubject.txt', null, 1, 3), entry('g_su01.txt', 1, 1, 2, 'uncontrolled'),
  ];
  it('hands the core the ids the text filter passes, sorted by name, and the rest of the choice', () => {
    expect(setCandidates(lib, { ...DEFAULT_CHOICE })).toEqual(['a_su01.txt', 'b_su01.txt', 'c_su02.txt', 'd_su02.txt', 'e_nosubject.txt', 'g_su01.txt']);
    expect(setCandidates(lib, { ...DEFAULT_CHOICE, text: 'su02' })).toEqual(['c_su02.txt', 'd_su02.txt']);
    expect(coreSetChoice({ ...DEFAULT_CHOICE, text: 'x', subject: 3, excerpt: true, classKey: 'grasp' })).toEqual({
      setup: 'controlled', subject: 3, object: null, excerpt: true, grouping: 'person', class: 'grasp',
    });
  });
  it('keys and labels the sets the core chose by person, or one set of all', () => {
    const ids = ['a_su01.txt', 'b_su01.txt', 'c_su02.txt'];
    expect(chosenSets(ids, { sets: [{ subject: 1, members: [0, 1], classes: [1, 2] }, { subject: 12, members: [2], classes: [1] }], left: 1 })).toEqual([
      { key: 'su01', label: 'set 01', ids: ['a_su01.txt', 'b_su01.txt'], classes: [1, 2] },
      { key: 'su12', label: 'set 12', ids: ['c_su02.txt'], classes: [1] },
    ]);
    expect(chosenSets(ids, { sets: [{ subject: null, members: [2, 0], classes: [7, 8] }], left: 0 })).toEqual([
      { key: 'all', label: 'all trials', ids: ['c_su02.txt', 'a_su01.txt'], classes: [7, 8] },
    ]);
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
