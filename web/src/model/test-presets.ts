// A made-up method presets document for the model's unit tests (they cannot load the core):
// the shape of `method_presets_json()`, with values that are deliberately not the core's, so a
// test passes only when the code reads the presets instead of knowing them. The real document
// is checked against the front end in web/src/wasm/presets-core.test.ts.
import { installPresets, parseMethodPresets, type MethodPresets } from './presets';

/** Offsets of the made-up paper methods and of the made-up `handseg`. */
export const FAKE_PAPER_OFFSETS: readonly number[] = [-5, -2, 0, 2, 5];
export const FAKE_HANDSEG_OFFSETS: readonly number[] = [-9, -2, 0, 2, 9];

function method(name: string, offsets: readonly number[], reprojection: boolean, over: Record<string, unknown> = {}): Record<string, unknown> {
  const merge = (over.merge_neighbours_density as number | null | undefined) ?? null;
  const monotone = (over.monotone as string | undefined) ?? 'running-max';
  return {
    method: name, uses_contours: !['voegele', 'speed'].includes(name), offsets, reprojection, radius_const_mm: 3.5,
    stacked_dim: 15 * offsets.length, search_radius_mm: 3.5 * Math.sqrt(15 * offsets.length), ignoreband_frames: 3, reprojection_threshold: 0.9,
    merge_neighbours_density: merge,
    resolved: { max_gap: 0, monotone, segment: { ignoreband_frames: 3, reprojection, reprojection_threshold: 0.9 } },
    params: { method: name, offsets, reprojection, monotone, radius_adapt_gain: (over.radius_adapt_gain as number | undefined) ?? 0 },
  };
}

/** The made-up document as the core would write it, with `over` replacing top-level fields. */
export function fakePresetsJson(over: Record<string, unknown> = {}): string {
  return JSON.stringify({
    format: 'handseg-method-presets/1', default_method: 'handseg', point_dim: 15, kd_tree_dims: [15, 30, 45, 60, 75, 90, 105],
    nominal_rate_hz: 50,
    defaults: { method: 'handseg', radius_const_mm: 3.5, ignoreband_frames: 3, offsets: null, reprojection: null, reprojection_threshold: 0.9, wrist: 'full', search: 'band', radius_adapt_min: 0.85, radius_adapt_max: 1.6 },
    methods: [
      method('paper', FAKE_PAPER_OFFSETS, true), method('paper-nr', FAKE_PAPER_OFFSETS, false),
      method('handseg', FAKE_HANDSEG_OFFSETS, true, { merge_neighbours_density: 0.7, monotone: 'inner', radius_adapt_gain: 0.7 }),
      method('voegele', FAKE_PAPER_OFFSETS, true), method('speed', FAKE_PAPER_OFFSETS, true),
    ],
    ...over,
  });
}

/** Parses and installs the made-up document; returns it. */
export function installFakePresets(): MethodPresets {
  const p = parseMethodPresets(fakePresetsJson());
  installPresets(p);
  return p;
}
