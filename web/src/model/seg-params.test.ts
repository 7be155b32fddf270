import { beforeAll, describe, expect, it } from 'vitest';
import {
  COUNT_PLAN, coreParamsJson, defaultParams, formOf, FULL_LISTS_MAX_FRAMES, kdTreeMaxOffsets, methodAdaptRadius, methodChoices, methodOffsets, methodReprojection, overallProgress,
  parseOffsets, searchRadiusMm, segmentationKey, stagePlan, validateForm, type ParamForm, type SegParams,
} from './seg-params';
import { installPresets, parseMethodPresets } from './presets';
import { FAKE_HANDSEG_OFFSETS, FAKE_PAPER_OFFSETS, fakePresetsJson, installFakePresets } from './test-presets';

// The made-up presets (model/test-presets.ts): paper ±5, handseg ±9, R 3.5, B 3, threshold
// 0.9, the kd-tree up to 7 offsets. The real ones are checked in web/src/wasm/presets-core.test.ts.
let DEFAULT_PARAMS: SegParams;
beforeAll(() => {
  installFakePresets();
  DEFAULT_PARAMS = defaultParams();
});

const form = (over: Partial<ParamForm> = {}): ParamForm => ({ ...formOf(DEFAULT_PARAMS), ...over });

describe('the defaults and the method presets', () => {
  it('come from the installed presets', () => {
    expect(DEFAULT_PARAMS).toEqual({
      method: 'handseg', radiusConstMm: 3.5, ignorebandFrames: 3, offsets: FAKE_HANDSEG_OFFSETS, reprojection: true,
      reprojectionThreshold: 0.9, wrist: 'full', search: 'band', adaptRadius: true,
    });
    expect([methodAdaptRadius('paper'), methodAdaptRadius('paper-nr'), methodAdaptRadius('handseg')]).toEqual([false, false, true]);
    // The adaptation goes to the core only where it differs from the method's preset.
    const json = (p: Partial<SegParams>) => JSON.parse(coreParamsJson({ ...DEFAULT_PARAMS, ...p })) as Record<string, unknown>;
    expect(json({}).radius_adapt_gain).toBeUndefined();
    expect(json({ adaptRadius: false }).radius_adapt_gain).toBe(0);
    expect(json({ method: 'paper', adaptRadius: false }).radius_adapt_gain).toBeUndefined();
    expect(json({ method: 'paper', adaptRadius: true }).radius_adapt_gain).toBe(0.7);
    expect(methodOffsets('paper')).toEqual(FAKE_PAPER_OFFSETS);
    expect(methodOffsets('handseg')).toEqual(FAKE_HANDSEG_OFFSETS);
    expect([methodReprojection('paper'), methodReprojection('paper-nr'), methodReprojection('handseg')]).toEqual([true, false, true]);
    expect(kdTreeMaxOffsets()).toBe(7);
    // Copies: changing them changes no preset.
    defaultParams().offsets.push(99);
    methodOffsets('paper').push(99);
    expect(defaultParams().offsets).toEqual(FAKE_HANDSEG_OFFSETS);
    expect(methodOffsets('paper')).toEqual(FAKE_PAPER_OFFSETS);
  });

  it('title the methods from their presets', () => {
    expect(methodChoices()).toEqual([
      { value: 'handseg', label: 'handseg', title: 'the paper plus a wider stacking (±9 frames), inner contours, the neighbour merge and R adapted to the trial (our default)' },
      { value: 'paper', label: 'paper', title: 'the paper’s method with the reprojection test (§4.3)' },
      { value: 'paper-nr', label: 'paper-nr', title: 'the paper’s method without reprojection' },
    ]);
  });

  it('title a preset that merges where the hand is still', () => {
    const doc = JSON.parse(fakePresetsJson()) as { methods: { method: string; resolved: { segment: Record<string, unknown> } }[] };
    const hs = doc.methods.find((m) => m.method === 'handseg');
    if (!hs) throw new Error('the fake presets have no handseg');
    hs.resolved.segment.still_merge = { speed_mm_s: 7, frame: 'hand', window_frames: 6 };
    installPresets(parseMethodPresets(JSON.stringify(doc)));
    try {
      expect(methodChoices()[0]?.title).toBe(
        'the paper plus a wider stacking (±9 frames), inner contours, the neighbour merge, R adapted to the trial and the merge of touching segments where the fingers are still at the cut (< 7 mm/s) (our default)',
      );
    } finally {
      installFakePresets();
    }
  });
});

describe('offsets', () => {
  it('parse the paper form and say what is wrong otherwise', () => {
    expect(parseOffsets('-6,-1,0,1,6')).toEqual({ offsets: [-6, -1, 0, 1, 6] });
    expect(parseOffsets(' -6 , +1 ')).toEqual({ offsets: [-6, 1] });
    expect(parseOffsets('')).toEqual({ error: 'enter at least one offset, e.g. -5,-2,0,2,5' });
    expect(parseOffsets('1,,2')).toEqual({ error: 'an offset is missing between two commas' });
    expect(parseOffsets('1,2.5')).toEqual({ error: '“2.5” is not a whole number of frames' });
    expect(parseOffsets('-6 -1')).toEqual({ error: '“-6 -1” is not a whole number of frames' });
    expect(parseOffsets('1,0,1')).toEqual({ error: '1 appears twice' });
    expect(parseOffsets('700')).toEqual({ error: '700 is too far: offsets lie within ±600 frames' });
    expect('error' in parseOffsets(Array.from({ length: 26 }, (_, k) => k).join(','))).toBe(true);
  });
});

describe('the parameter form', () => {
  it('accepts the defaults and round-trips them', () => {
    expect(validateForm(form(), 282)).toEqual({ params: DEFAULT_PARAMS });
  });

  it('names every bad field', () => {
    const v = validateForm(form({ radius: '0', ignoreband: '2.5', offsets: 'a', threshold: '1.5' }), 282);
    expect('errors' in v && v.errors.map((e) => e.field)).toEqual(['radius', 'ignoreband', 'offsets', 'threshold']);
    if (!('errors' in v)) return;
    expect(v.errors[0]?.message).toMatch(/millimetres .* uses 3\.5\)/);
    expect(v.errors[1]?.message).toMatch(/the paper uses 3\)/);
    expect(v.errors[3]?.message).toMatch(/the paper uses 0\.9\)/);
    expect(v.errors[2]?.message).toBe('Offsets: “a” is not a whole number of frames');
    expect(validateForm(form({ radius: '4,25' }), 282)).toHaveProperty('errors');
    expect(validateForm(form({ radius: '-1' }), 282)).toHaveProperty('errors');
    expect(validateForm(form({ ignoreband: '' }), 282)).toHaveProperty('errors');
  });

  it('ignores the threshold while reprojection is off', () => {
    const v = validateForm(form({ reprojection: false, threshold: 'x' }), 282);
    expect(v).toEqual({ params: { ...DEFAULT_PARAMS, reprojection: false, reprojectionThreshold: 0.9 } });
    expect(validateForm(form({ reprojection: false, threshold: '0.5' }), 282)).toEqual({ params: { ...DEFAULT_PARAMS, reprojection: false, reprojectionThreshold: 0.5 } });
  });

  it('refuses full lists on long trials and the kd-tree beyond 9 offsets', () => {
    const long = validateForm(form({ search: 'brute-force' }), FULL_LISTS_MAX_FRAMES + 1);
    expect('errors' in long && long.errors[0]?.field).toBe('search');
    expect(validateForm(form({ search: 'brute-force' }), FULL_LISTS_MAX_FRAMES)).toHaveProperty('params');
    const kd = validateForm(form({ search: 'kd-tree', offsets: '0,1,2,3,4,5,6,7' }), 300);
    expect('errors' in kd && kd.errors[0]?.message).toMatch(/at most 7 offsets \(8 given\)/);
    expect(validateForm(form({ search: 'kd-tree', offsets: '0,1,2,3,4,5,6' }), 300)).toHaveProperty('params');
    expect(validateForm(form({ search: 'band', offsets: '0,1,2,3,4,5,6,7,8,9' }), 300)).toHaveProperty('params');
  });
});

describe('core parameters', () => {
  it('are the snake_case JSON of pipeline::Params', () => {
    expect(JSON.parse(coreParamsJson({ ...DEFAULT_PARAMS, method: 'paper-nr', wrist: 'fixed-root', search: 'kd-tree', adaptRadius: false }))).toEqual({
      method: 'paper-nr', radius_const_mm: 3.5, ignoreband_frames: 3, offsets: FAKE_HANDSEG_OFFSETS, wrist: 'fixed-root',
      search: 'kd-tree', reprojection: true, reprojection_threshold: 0.9,
    });
    expect(segmentationKey('t#1', DEFAULT_PARAMS)).not.toBe(segmentationKey('t#1', { ...DEFAULT_PARAMS, adaptRadius: false }));
    expect(segmentationKey('t#1', DEFAULT_PARAMS)).not.toBe(segmentationKey('t#1', { ...DEFAULT_PARAMS, radiusConstMm: 5 }));
    expect(segmentationKey('t#1', DEFAULT_PARAMS)).not.toBe(segmentationKey('t#2', DEFAULT_PARAMS));
  });

  it('r = R·√N', () => {
    expect(searchRadiusMm(4.25, [-6, -1, 0, 1, 6])).toBeCloseTo(36.806, 3);
    expect(searchRadiusMm(1, [0])).toBeCloseTo(Math.sqrt(15), 12);
  });

  it('progress runs from 0 to 1 through the stages of the plan, weighted by their shares', () => {
    const plan = stagePlan('band');
    expect(plan.map((p) => p.stage)).toEqual(['contours', 'segments']);
    expect(stagePlan('kd-tree').map((p) => p.stage)).toEqual(['neighbours', 'contours', 'segments']);
    for (const p of [plan, stagePlan('brute-force'), COUNT_PLAN]) expect(p.reduce((a, s) => a + s.share, 0)).toBeCloseTo(1, 12);
    const seq = [overallProgress(plan, 'contours', 0, 100), overallProgress(plan, 'contours', 50, 100), overallProgress(plan, 'segments', 0, 1),
      overallProgress(plan, 'done', 1, 1)];
    expect(seq.map((x) => Number(x.toFixed(12)))).toEqual([0, 0.2, 0.4, 1]);
    expect(overallProgress(plan, 'neighbours', 1, 2)).toBe(0);
    expect(overallProgress(stagePlan('brute-force'), 'neighbours', 1, 2)).toBeCloseTo(0.47, 12);
    expect(overallProgress(COUNT_PLAN, 'populated', 30, 120)).toBe(0.25);
  });
});
