import { existsSync, readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { parsePeerScores, PEER_FORMAT } from './peer-scores';

const ms = (mean: number, std: number) => ({ mean, std });
const spread = (mean: number) => ({ mean, std: 0, median: mean });
const method = (name: string) => ({
  method: name, trials: 3, failed: 1, overlap_union: ms(0.8, 0.1), overlap_union_literal: ms(0.7, 0.2),
  cut_localisation_frames: ms(5, 6), number_of_cuts: ms(4.2, 1), covering: spread(0.9), f1_5_frames: spread(0.6),
  f1_1_percent: spread(0.5), hausdorff_frames: spread(12), hausdorff_undefined: 0, first_call_max_s: 0.1, warm_median_s: 0.002,
  peak_heap_max_bytes: 1000, per_trial: [],
});

describe('peer scores (handseg score --json)', () => {
  it('reads every set and method', () => {
    const doc = { format: PEER_FORMAT, meta: { machine: '2-core VM', runs: 3, nested: { x: 1 } }, sets: [
      { set: 'demo', trials: 3, reference: {}, methods: [method('paper'), method('claspy-default')] },
      { set: 'real', trials: 1, reference: {}, methods: [method('ruptures-kernel-pen')] },
    ] };
    const t = parsePeerScores(JSON.stringify(doc));
    expect(t.rows.map((r) => `${r.set}/${r.method}`)).toEqual(['demo/paper', 'demo/claspy-default', 'real/ruptures-kernel-pen']);
    const r = t.rows[0];
    expect(r).toMatchObject({ trials: 3, failed: 1, overlapUnion: ms(0.8, 0.1), overlapUnionLiteral: ms(0.7, 0.2), cutLocalisation: ms(5, 6),
      numberOfCuts: ms(4.2, 1), covering: 0.9, f1At5: 0.6, f1At1Percent: 0.5, hausdorffFrames: 12, warmMedianS: 0.002 });
    expect(t.meta).toEqual([['machine', '2-core VM'], ['nested.x', '1'], ['runs', '3']]);
  });

  it('names what is wrong', () => {
    expect(() => parsePeerScores('{')).toThrow(/not JSON/);
    expect(() => parsePeerScores('[]')).toThrow(/JSON object/);
    expect(() => parsePeerScores(JSON.stringify({ format: 'x', sets: [] }))).toThrow(/format "x"/);
    const bad = { format: PEER_FORMAT, sets: [{ set: 's', methods: [{ ...method('m'), overlap_union: { mean: 'high', std: 0 } }] }] };
    expect(() => parsePeerScores(JSON.stringify(bad))).toThrow('sets[0].methods[0].overlap_union.mean: expected a number');
    const missing = { format: PEER_FORMAT, sets: [{ set: 's', methods: [{ method: 'm', trials: 1 }] }] };
    expect(() => parsePeerScores(JSON.stringify(missing))).toThrow(/overlap_union: expected/);
    // Optional spreads may be absent.
    const sparse = { format: PEER_FORMAT, sets: [{ set: 's', methods: [{ ...method('m'), covering: undefined, warm_median_s: null }] }] };
    expect(parsePeerScores(JSON.stringify(sparse)).rows[0]).toMatchObject({ covering: null, warmMedianS: null });
  });
});

describe('the committed peer run (bench/results/scores.json)', () => {
  const path = new URL('../../../bench/results/scores.json', import.meta.url);
  it.skipIf(!existsSync(path))('reads every set and method of it', () => {
    const t = parsePeerScores(readFileSync(path, 'utf8'));
    const sets = new Set(t.rows.map((r) => r.set));
    expect(sets.size).toBeGreaterThan(0);
    // Our five methods are in every set, beside the peers.
    for (const s of sets) {
      const methods = t.rows.filter((r) => r.set === s).map((r) => r.method);
      for (const m of ['paper', 'paper-nr', 'handseg', 'voegele', 'speed']) expect(methods).toContain(m);
      expect(methods.length).toBeGreaterThan(5);
    }
    for (const r of t.rows) {
      expect(r.overlapUnion.mean).toBeGreaterThanOrEqual(0);
      expect(r.overlapUnion.mean).toBeLessThanOrEqual(1);
    }
    expect(t.meta.some(([k]) => k.startsWith('machine'))).toBe(true);
  });
});
