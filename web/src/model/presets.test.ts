import { describe, expect, it } from 'vitest';
import { installPresets, methodPreset, parseMethodPresets, presets, PresetsError } from './presets';
import { FAKE_HANDSEG_OFFSETS, fakePresetsJson } from './test-presets';

describe('the method presets document', () => {
  it('is read before anything is installed only with a clear error', () => {
    expect(() => presets()).toThrow(/read before the core sent them/);
    expect(() => methodPreset('paper')).toThrow(/read before the core sent them/);
  });

  it('parses into the typed model and installs frozen', () => {
    const p = parseMethodPresets(fakePresetsJson());
    expect(p.defaultMethod).toBe('handseg');
    expect(p.methods.map((m) => m.method)).toEqual(['paper', 'paper-nr', 'handseg', 'voegele', 'speed']);
    expect(p.defaults).toEqual({
      method: 'handseg', radiusConstMm: 3.5, ignorebandFrames: 3, offsets: null, reprojection: null, reprojectionThreshold: 0.9, wrist: 'full', search: 'band',
      radiusAdaptRange: [0.85, 1.6],
    });
    installPresets(p);
    const h = methodPreset('handseg');
    expect(h).toMatchObject({ offsets: FAKE_HANDSEG_OFFSETS, reprojection: true, mergeNeighboursDensity: 0.7, stackedDim: 75, usesContours: true });
    expect(h.resolved.monotone).toBe('inner');
    expect(methodPreset('voegele').usesContours).toBe(false);
    expect(() => (h.offsets as number[]).push(1)).toThrow(TypeError);
    expect(() => methodPreset('nope')).toThrow(/no preset for the method “nope” \(it has paper, paper-nr, handseg, voegele, speed\)/);
  });

  it('refuses a malformed document, naming the field', () => {
    const bad = (over: Record<string, unknown>) => () => parseMethodPresets(fakePresetsJson(over));
    expect(() => parseMethodPresets('{')).toThrow(/^method presets: not JSON/);
    expect(() => parseMethodPresets('[]')).toThrow(PresetsError);
    expect(bad({ format: 'handseg-method-presets/0' })).toThrow(/format "handseg-method-presets\/0" is not handseg-method-presets\/1/);
    expect(bad({ point_dim: 'x' })).toThrow(/document\.point_dim: expected a number, got "x"/);
    expect(bad({ methods: [] })).toThrow(/methods: expected a non-empty list/);
    expect(bad({ default_method: 'other' })).toThrow(/default_method: “other” is none of the methods/);
    const doc = JSON.parse(fakePresetsJson()) as { methods: Record<string, unknown>[]; defaults: Record<string, unknown> };
    const withMethod = (k: number, over: Record<string, unknown>) => () =>
      parseMethodPresets(fakePresetsJson({ methods: doc.methods.map((m, i) => (i === k ? { ...m, ...over } : m)) }));
    expect(withMethod(2, { offsets: [1.5] })).toThrow(/methods\[2\]\.offsets: expected a non-empty list of whole numbers, got \[1\.5\]/);
    expect(withMethod(0, { reprojection: 'yes' })).toThrow(/methods\[0\]\.reprojection: expected true or false/);
    expect(withMethod(1, { stacked_dim: 74 })).toThrow(/methods\[1\]\.stacked_dim: 74 is not point_dim 15 × 5 offsets/);
    expect(withMethod(1, { method: 'paper' })).toThrow(/“paper” appears twice/);
    expect(() => parseMethodPresets(fakePresetsJson({ defaults: { ...doc.defaults, ignoreband_frames: -1 } }))).toThrow(/defaults\.ignoreband_frames: expected a whole number/);
  });
});
