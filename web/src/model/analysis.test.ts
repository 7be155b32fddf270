import { beforeAll, describe, expect, it } from 'vitest';
import {
  bestMatch, csvField, csvText, cutsToIntervals, DEFAULT_SWEEP_GRID, histogram, matchColour, methodParamsJson,
  overlapRatio, range, scalePosition, segmentsToCuts, table2Csv, type Table2Row,
} from './analysis';
import { FAKE_HANDSEG_OFFSETS, FAKE_PAPER_OFFSETS, installFakePresets } from './test-presets';

beforeAll(() => {
  installFakePresets();
});
import { colours, hex, interpolate, textOn, VIRIDIS } from './palette';

const scaleColour = (t: number) => interpolate(VIRIDIS, t);

const iv = (startFrame: number, endFrame: number) => ({ startFrame, endFrame });

describe('cuts and intervals (metrics.rs semantics)', () => {
  it('cuts of the real annotation and the partition between them', () => {
    // 1–24 rest, 82–164 grasp, 234–282 rest (1-based inclusive) as in metrics.rs' test.
    const cuts = segmentsToCuts([iv(0, 24), iv(81, 164), iv(233, 282)], 282);
    expect(cuts).toEqual([24, 81, 164, 233]);
    expect(cutsToIntervals(cuts, 282)).toEqual([iv(0, 24), iv(24, 81), iv(81, 164), iv(164, 233), iv(233, 282)]);
    expect(segmentsToCuts([iv(10, 20), iv(0, 10)], 20)).toEqual([10]);
    expect(cutsToIntervals([], 7)).toEqual([iv(0, 7)]);
    expect(cutsToIntervals([0, 3, 3, 7], 7)).toEqual([iv(0, 3), iv(3, 7)]);
  });

  it('overlap ratio and best match', () => {
    expect(overlapRatio(iv(0, 24), iv(0, 20))).toBeCloseTo(20 / 24, 12);
    expect(overlapRatio(iv(0, 10), iv(10, 20))).toBe(0);
    // Reference [0,24) [24,81) [81,164) [164,233) [233,282) against metrics.rs' shifted example.
    const ref = cutsToIntervals([24, 81, 164, 233], 282);
    const comp = cutsToIntervals([20, 90, 130, 135, 160, 240], 282);
    expect(bestMatch(ref, comp)).toEqual([0, 1, 2, 2, 2, 3, 4]);
    expect(bestMatch([], comp)).toEqual(comp.map(() => -1));
    expect(bestMatch([iv(0, 5)], [iv(5, 9)])).toEqual([-1]);
    // A tie goes to the earlier reference interval.
    expect(bestMatch([iv(0, 10), iv(10, 20)], [iv(5, 15)])).toEqual([0]);
    expect(matchColour(-1)).toBe(colours().noMatch);
    expect(matchColour(0)).not.toBe(matchColour(1));
    expect(matchColour(colours().matches.length)).toBe(matchColour(0));
  });
});

describe('Table 2 (pooled by the core: web/src/wasm/analysis-core.test.ts)', () => {
  it('as CSV at full precision', () => {
    const r: Table2Row = {
      method: 'paper', trials: 2, overlapUnion: { mean: 0.5, std: Math.sqrt(0.125) }, overlapUnionLiteral: { mean: 0.375, std: 0.25 },
      cutLocalisation: { mean: 2, std: Math.sqrt(2) }, numberOfCuts: { mean: 5, std: 1 },
    };
    const csv = table2Csv([r]);
    const lines = csv.trimEnd().split('\n');
    expect(lines[0]).toBe('method,trials,overlap_union_mean,overlap_union_std,overlap_union_literal_mean,overlap_union_literal_std,cut_localisation_mean,cut_localisation_std,number_of_cuts_mean,number_of_cuts_std');
    expect(lines[1]?.split(',').map(Number).slice(1)).toEqual([2, 0.5, Math.sqrt(0.125), 0.375, r.overlapUnionLiteral.std, 2, Math.sqrt(2), 5, 1]);
    expect(csv.endsWith('\n')).toBe(true);
  });

  it('CSV fields are quoted when needed', () => {
    expect(csvField('a,b')).toBe('"a,b"');
    expect(csvField('say "hi"')).toBe('"say ""hi"""');
    expect(csvField(Number.NaN)).toBe('');
    expect(csvText(['x', 'y'], [[1, 'line\nbreak']])).toBe('x,y\n1,"line\nbreak"\n');
  });
});

describe('Fig. 6 histograms', () => {
  it('bins values, the last bin takes the overflow', () => {
    const hst = histogram([0, 0.5, 1, 2.9, 3, 40, -1, Number.NaN], 1, 4);
    expect(hst.counts).toEqual([3, 1, 1, 2]);
    expect(hst.overflow).toBe(1);
    expect(histogram([], 2, 3).counts).toEqual([0, 0, 0]);
    expect(histogram([5], 2, 3).counts).toEqual([0, 0, 1]);
    expect(histogram([4, 5], 2, 4).counts).toEqual([0, 0, 2, 0]);
  });
});

describe('sweep colour scale', () => {
  it('viridis ends, interpolation and readable text', () => {
    expect(hex(scaleColour(0))).toBe('#440154');
    expect(hex(scaleColour(1))).toBe('#fde725');
    expect(hex(scaleColour(2))).toBe('#fde725');
    expect(hex(scaleColour(Number.NaN))).toBe('#440154');
    expect(scaleColour(0.125)).toEqual([64, 42, 112]);
    expect(textOn(scaleColour(0))).toBe('#ffffff');
    expect(textOn(scaleColour(1))).toBe('#000000');
    expect(scalePosition(5, 0, 10)).toBe(0.5);
    expect(scalePosition(2, 0, 10, true)).toBe(0.8);
    expect(scalePosition(3, 3, 3)).toBe(0.5);
  });

  it('ranges and the default grid', () => {
    expect(range(3.5, 5.5, 0.25)).toEqual(DEFAULT_SWEEP_GRID.radiiMm);
    expect(range(2, 6, 1)).toEqual(DEFAULT_SWEEP_GRID.ignorebandsFrames);
    expect(range(0.1, 0.3, 0.1)).toEqual([0.1, 0.2, 0.3]);
    expect(range(5, 4, 1)).toEqual([]);
    expect(range(0, 1, 0)).toEqual([]);
    expect(range(0, 1e6, 1)).toEqual([]);
  });

  it('method parameters leave reprojection, and untouched default offsets, to the preset', () => {
    const p = { radiusConstMm: 4.5, ignorebandFrames: 3, offsets: [...FAKE_PAPER_OFFSETS], wrist: 'full' as const, search: 'band' as const };
    const j = JSON.parse(methodParamsJson('paper-nr', p));
    expect(j).toEqual({ method: 'paper-nr', radius_const_mm: 4.5, ignoreband_frames: 3, offsets: FAKE_PAPER_OFFSETS, wrist: 'full', search: 'band' });
    expect('reprojection' in j).toBe(false);
    // The panel's default offsets: every method takes its own preset's (null: the core decides).
    for (const m of ['paper', 'handseg', 'speed']) expect(JSON.parse(methodParamsJson(m, { ...p, offsets: [...FAKE_HANDSEG_OFFSETS] })).offsets).toBeNull();
  });
});
