// Clustering through the WASM facade and the pool scheduler under Node: the demo
// database clustered on one executor in one part, on three executors in three parts and in
// the automatic split gives the same result, and it equals `handseg cluster --json`.
import { execFileSync } from 'node:child_process';
import { existsSync, readdirSync, readFileSync, statSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { beforeAll, describe, expect, it } from 'vitest';
import { chooseClusterSets, CoreError, CoreTrial, loadCoreSync, methodPresets } from '../wasm/core';
import { localExecutor } from './cluster-exec';
import { autoParts, crossTrialFramePairs, crossTrialPairs, runClustering, type ClusterJobSpec, type ClusterRun } from './cluster-pool';
import { chosenSets, coreSetChoice, DEFAULT_CHOICE, setCandidates, type ClassKey } from '../model/cluster-view';
import { installPresets } from '../model/presets';
import { coreParamsJson, defaultParams } from '../model/seg-params';
import type { TrialEntry } from '../model/library';

const DEMO = fileURLToPath(new URL('../../../data/demo/', import.meta.url));
const files = existsSync(DEMO) ? readdirSync(DEMO).filter((f) => f.endsWith('.txt') && !f.endsWith('_annot.txt')).sort() : [];
if (files.length === 0) console.log(`skipped: no demo trials in ${DEMO}`);

function nativeCli(): string | null {
  const bins = ['debug', 'release'].map((p) => fileURLToPath(new URL(`../../../wasm/target/${p}/handseg`, import.meta.url))).filter((p) => existsSync(p));
  bins.sort((a, b) => statSync(b).mtimeMs - statSync(a).mtimeMs);
  return bins[0] ?? null;
}

beforeAll(() => {
  loadCoreSync(readFileSync(new URL('../wasm/pkg/handseg_bg.wasm', import.meta.url)));
  installPresets(methodPresets());
});

/** The demo library as entries and texts. */
function demo(): { entries: TrialEntry[]; text: Map<string, { trial: string; annot: string | null }> } {
  const text = new Map<string, { trial: string; annot: string | null }>();
  const entries = files.map((f) => {
    const trial = readFileSync(DEMO + f, 'utf8');
    const annotPath = DEMO + f.replace(/\.txt$/, '_annot.txt');
    text.set(f, { trial, annot: existsSync(annotPath) ? readFileSync(annotPath, 'utf8') : null });
    const t = CoreTrial.parse(f, trial);
    try {
      return { id: f, summary: t.summary(), annotation: null, addedAt: 0 };
    } finally {
      t.free();
    }
  });
  return { entries, text };
}

function spec(criterion: 'area' | 'path', classKey: ClassKey = 'object', parts?: number): ClusterJobSpec {
  const { entries, text } = demo();
  const choice = { ...DEFAULT_CHOICE, setup: 'all' as const, classKey };
  const ids = setCandidates(entries, choice);
  const sets = chosenSets(ids, chooseClusterSets(ids, coreSetChoice(choice)));
  const seg = defaultParams();
  return {
    sets: sets.map((s) => ({
      key: s.key, label: s.label, classes: s.classes,
      trials: s.ids.map((id) => {
        const t = text.get(id);
        return { name: id, text: t?.trial ?? '', annotation: t?.annot ? { name: id.replace(/\.txt$/, '_annot.txt'), text: t.annot } : null };
      }),
    })),
    segParamsJson: coreParamsJson(seg), offsets: [...seg.offsets], source: 'computed',
    paramsJson: JSON.stringify({ criterion }), parts,
  };
}

/** A run without its timing. */
const strip = (r: ClusterRun) => ({ sets: r.sets, summary: r.summary });

describe('the pool scheduler', () => {
  it('splits sets into parts and counts the cross-trial pairs', () => {
    expect(autoParts(10, 2)).toBe(1);
    expect(autoParts(1, 2)).toBe(4);
    expect(autoParts(2, 2)).toBe(2);
    expect(autoParts(3, 4)).toBe(3);
    expect(crossTrialPairs([3, 3, 2])).toBe(3 * 3 + 3 * 2 + 3 * 2);
    expect(crossTrialPairs([])).toBe(0);
    // Frame pairs of segments of different trials: trial 0 has segments of 10 and 5 frames,
    // trial 1 one of 7, trial 2 one of 2: 15·7 + 15·2 + 7·2.
    const set = { pointsMm: new Float64Array(0), frames: new Uint32Array(3), segments: Uint32Array.from([0, 10, 20, 25, 3, 10, 0, 2]), segmentCounts: Uint32Array.from([2, 1, 1]) };
    expect(crossTrialFramePairs(set)).toBe(15 * 7 + 15 * 2 + 7 * 2);
  });
});

describe.skipIf(files.length === 0)('clustering the demo database in WASM', () => {
  for (const criterion of ['area', 'path'] as const) {
    it(`${criterion}: one worker, three workers in three parts, and the automatic split agree`, async () => {
      const progress: [string, number, number][] = [];
      const one = await runClustering([localExecutor()], spec(criterion, 'object', 1), (s, d, t) => progress.push([s, d, t]));
      const three = await runClustering([localExecutor(), localExecutor(), localExecutor()], spec(criterion, 'object', 3));
      const auto = await runClustering([localExecutor(), localExecutor()], spec(criterion));
      expect(three.partsPerSet).toBe(3);
      expect(auto.partsPerSet).toBe(2);
      expect(strip(three)).toEqual(strip(one));
      expect(strip(auto)).toEqual(strip(one));
      expect(one.sets.length).toBe(2);
      expect(one.sets.reduce((n, s) => n + s.names.length, 0)).toBe(files.length);
      // Progress runs through the stages, the pairs reaching their total.
      const pairs = progress.filter(([s]) => s === 'clustering');
      expect(pairs.at(-1)?.[1]).toBe(pairs.at(-1)?.[2]);
      expect(pairs.at(-1)?.[1]).toBe(one.sets.reduce((n, s) => n + s.result.pairs_compared, 0));
      expect(progress.map(([s]) => s).filter((s, i, a) => a[i - 1] !== s)).toEqual(['segmenting', 'clustering', 'merging']);
    }, 120_000);
  }

  const cli = nativeCli();

/**
 * Counts equal exactly; measures to 1e-12 (docs/architecture.md): NMI takes logarithms,
 * which the native build gets from the platform's libm and the WASM build from its own, so
 * they may differ in the last bit.
 */
function expectSameMeasure(ours: unknown, theirs: unknown, what: string): void {
  if (typeof ours === 'number' && typeof theirs === 'number' && !Number.isInteger(ours)) {
    expect(Math.abs(ours - theirs), what).toBeLessThanOrEqual(1e-12 * Math.max(1, Math.abs(theirs)));
  } else {
    expect(ours, what).toBe(theirs);
  }
}
  it.skipIf(!cli)('equals handseg cluster --json (assignments, scores, summary)', async () => {
    for (const criterion of ['area', 'path'] as const) {
      for (const cls of ['object', 'grasp'] as const) {
        const run = await runClustering([localExecutor(), localExecutor()], spec(criterion, cls));
        const out = JSON.parse(execFileSync(cli as string, ['cluster', '--criterion', criterion, '--class', cls, '--json', DEMO],
          { encoding: 'utf8', stdio: ['ignore', 'pipe', 'ignore'] })) as {
          sets: ({ set: number; assignments: { file: string; cluster: number; segment_clusters: number[]; sequence: number[] }[]; segment_clusters: number; segment_edges: number } & Record<string, unknown>)[];
          summary: Record<string, number>;
        };
        expect(out.sets.map((s) => s.set)).toEqual([1, 2]);
        out.sets.forEach((s, k) => {
          const ours = run.sets[k];
          expect(ours?.names).toEqual(s.assignments.map((a) => a.file));
          expect(ours?.result.trial_cluster).toEqual(s.assignments.map((a) => a.cluster));
          expect(ours?.result.segment_cluster).toEqual(s.assignments.flatMap((a) => a.segment_clusters));
          expect(ours?.result.sequences).toEqual(s.assignments.map((a) => a.sequence));
          expect(ours?.result.n_segment_clusters).toBe(s.segment_clusters);
          expect(ours?.result.n_edges).toBe(s.segment_edges);
          for (const [key, v] of Object.entries(ours?.result.scores ?? {})) expectSameMeasure(v, s[key], `${criterion} ${cls} set ${s.set} ${key}`);
          expect(ours?.result.matrix).toEqual(s.matrix);
        });
        expect(Object.keys(run.summary).sort()).toEqual(Object.keys(out.summary).sort());
        for (const [key, v] of Object.entries(run.summary)) expectSameMeasure(v, out.summary[key], `${criterion} ${cls} summary ${key}`);
      }
    }
  }, 120_000);

  it('reports bad parameters as core errors', async () => {
    const bad = { ...spec('path'), paramsJson: JSON.stringify({ coverage_threshold: 2 }) };
    await expect(runClustering([localExecutor()], bad)).rejects.toThrow(CoreError);
    await expect(runClustering([localExecutor()], bad)).rejects.toThrow(/coverage_threshold = 2/);
  }, 60_000);
});

describe('the set selection (paper §6.3) is the core\'s, through a pool worker\'s request', () => {
  // The core reads the metadata from the names; the page's text filter matches the ids.
  const entry = (id: string): TrialEntry => ({
    id, annotation: null, addedAt: 0,
    summary: { meta: { setup: 'unknown', objectId: null, objectName: null, graspId: null, graspName: null, subject: null, trial: null }, nFrames: 0, durationS: 0, rateHz: 0, droppedSamples: 0, rawCounts: false },
  });
  // Controlled trials of persons 1 and 2 (object_grasp_…), an uncontrolled one, a calibration stream (no object) and a name without a person.
  const names = ['02_05_ex03-rad-001-grasp-su01.txt', '01_09_ex03-rad-002-grasp-su01.txt', '01_03_ex03-rad-001-grasp-su02.txt',
    '01_04_ex03-rad-002-grasp-su02.txt', 'free-motion.txt', '00_calib-rad-su01.txt', '01_ex01-rad-002-grasp-su01.txt'];
  const choose = async (over: Partial<typeof DEFAULT_CHOICE>, list = names) => {
    const entries = list.map(entry);
    const choice = { ...DEFAULT_CHOICE, ...over };
    const ids = setCandidates(entries, choice);
    const r = await localExecutor().call('sets', { names: ids, choice: coreSetChoice(choice) });
    return { sets: chosenSets(ids, r), left: r.left };
  };

  it('groups by person, sorted by name, leaving out trials without person or class', async () => {
    const { sets, left } = await choose({ setup: 'all' });
    expect(sets.map((s) => [s.key, s.label, s.ids, s.classes])).toEqual([
      ['su01', 'set 01', ['01_09_ex03-rad-002-grasp-su01.txt', '01_ex01-rad-002-grasp-su01.txt', '02_05_ex03-rad-001-grasp-su01.txt'], [1, 1, 2]],
      ['su02', 'set 02', ['01_03_ex03-rad-001-grasp-su02.txt', '01_04_ex03-rad-002-grasp-su02.txt'], [1, 1]],
    ]);
    expect(left).toBe(2);
  });

  it('filters by set-up, person, object and text; one set; grasp classes; the excerpt', async () => {
    expect((await choose({})).sets.flatMap((s) => s.ids)).not.toContain('01_ex01-rad-002-grasp-su01.txt');
    expect((await choose({ subject: 2 })).sets.map((s) => s.key)).toEqual(['su02']);
    expect((await choose({ object: 2 })).sets.flatMap((s) => s.ids)).toEqual(['02_05_ex03-rad-001-grasp-su01.txt']);
    expect((await choose({ text: 'su02' })).sets.flatMap((s) => s.ids)).toEqual(['01_03_ex03-rad-001-grasp-su02.txt', '01_04_ex03-rad-002-grasp-su02.txt']);
    const one = (await choose({ grouping: 'one', classKey: 'grasp' })).sets;
    expect(one.map((s) => [s.key, s.label, s.classes])).toEqual([['all', 'all trials', [3, 4, 9, 5]]]);
    expect((await choose({ excerpt: true })).sets.flatMap((s) => s.ids)).toEqual(['01_09_ex03-rad-002-grasp-su01.txt', '02_05_ex03-rad-001-grasp-su01.txt', '01_03_ex03-rad-001-grasp-su02.txt']);
    expect(await choose({ subject: 7 })).toEqual({ sets: [], left: 0 });
  });
});
