// The front end and the core agree on the method presets: the real core under Node hands its
// `method_presets_json()` to the model (as the compute worker does at start-up), and the
// panel's defaults, each method's offsets and reprojection, the titles and the analysis
// views' parameters are then the core's, not copies; and no source of web/src (tests aside)
// spells out a preset's offsets.
import { existsSync, readdirSync, readFileSync } from 'node:fs';
import { dirname, join, relative, sep } from 'node:path';
import { fileURLToPath } from 'node:url';
import { beforeAll, describe, expect, it } from 'vitest';
import { CoreTrial, loadCoreSync, methodPresets } from './core';
import { method_presets_json } from './pkg/handseg.js';
import { ANALYSIS_METHODS, methodParamsJson } from '../model/analysis';
import { installPresets, type MethodPresets } from '../model/presets';
import {
  defaultParams, formatOffsets, formOf, kdTreeMaxOffsets, methodChoices, methodOffsets, methodReprojection, stackedDim, validateForm, type Method,
} from '../model/seg-params';

const SRC = join(dirname(fileURLToPath(import.meta.url)), '..');
const DEMO = new URL('../../../data/demo/', import.meta.url);

/** The core's document as it writes it (snake_case). */
interface RawPreset { method: string; offsets: number[]; reprojection: boolean; radius_const_mm: number; ignoreband_frames: number; reprojection_threshold: number; resolved: { segment: { refine_frames: number; keep_agreed_frames: number; short_agreed_frames: number } }; params: unknown }
let raw: { default_method: string; point_dim: number; kd_tree_dims: number[]; defaults: Record<string, unknown>; methods: RawPreset[] };
let doc: MethodPresets;
const rawPreset = (m: string): RawPreset => {
  const p = raw.methods.find((x) => x.method === m);
  if (!p) throw new Error(`the core has no ${m}`);
  return p;
};

beforeAll(() => {
  loadCoreSync(readFileSync(new URL('./pkg/handseg_bg.wasm', import.meta.url)));
  raw = JSON.parse(method_presets_json()) as typeof raw;
  doc = methodPresets();
  installPresets(doc);
});

describe('the front end reads the core\'s presets', () => {
  it('the parsed document is the core\'s', () => {
    expect(doc.methods.map((m) => m.method)).toEqual(raw.methods.map((m) => m.method));
    expect(doc.methods.map((m) => m.method)).toEqual([...ANALYSIS_METHODS]);
    for (const m of raw.methods) {
      expect(doc.methods.find((x) => x.method === m.method)).toMatchObject({
        offsets: m.offsets, reprojection: m.reprojection, radiusConstMm: m.radius_const_mm, ignorebandFrames: m.ignoreband_frames,
        reprojectionThreshold: m.reprojection_threshold, params: m.params,
      });
    }
  });

  it('the defaults the panel shows are the core\'s default method preset', () => {
    const d = defaultParams();
    const preset = rawPreset(raw.default_method);
    expect(d.method).toBe(raw.default_method);
    expect(raw.default_method).toBe('handseg');
    expect(d).toEqual({
      method: 'handseg', radiusConstMm: preset.radius_const_mm, ignorebandFrames: preset.ignoreband_frames, offsets: preset.offsets,
      reprojection: preset.reprojection, reprojectionThreshold: preset.reprojection_threshold, wrist: raw.defaults.wrist, search: raw.defaults.search,
      adaptRadius: (preset.params as { radius_adapt_gain: number }).radius_adapt_gain > 0,
    });
    expect((preset.params as { radius_adapt_gain: number }).radius_adapt_gain).toBeGreaterThan(0);
    // `Params::default()` leaves the offsets and reprojection to the preset; its scalars are the preset's.
    expect([raw.defaults.offsets, raw.defaults.reprojection]).toEqual([null, null]);
    expect([raw.defaults.radius_const_mm, raw.defaults.ignoreband_frames, raw.defaults.reprojection_threshold])
      .toEqual([preset.radius_const_mm, preset.ignoreband_frames, preset.reprojection_threshold]);
    // The panel's fields as it fills them, and they validate back to the same parameters.
    const form = formOf(d);
    expect([form.method, form.radius, form.ignoreband, form.offsets, form.reprojection, form.threshold]).toEqual([
      'handseg', String(preset.radius_const_mm), String(preset.ignoreband_frames), preset.offsets.join(','), preset.reprojection, String(preset.reprojection_threshold),
    ]);
    expect(validateForm(form, 282)).toEqual({ params: d });
  });

  it('each method brings the core\'s offsets and reprojection, and its title reads them', () => {
    for (const m of ['paper', 'paper-nr', 'handseg'] as Method[]) {
      expect(methodOffsets(m)).toEqual(rawPreset(m).offsets);
      expect(methodReprojection(m)).toBe(rawPreset(m).reprojection);
    }
    const reach = Math.max(...rawPreset('handseg').offsets.map(Math.abs));
    const titles = Object.fromEntries(methodChoices().map((c) => [c.value, c.title]));
    expect(titles.handseg).toContain(`(±${reach} frames)`);
    const seg = rawPreset('handseg').resolved.segment;
    expect(titles.handseg).toContain(`border candidates, border refinement (${seg.refine_frames} frames at 60 Hz)`);
    expect(titles.handseg).toContain(`the common part of a pair reprojection refuses (≥ ${seg.keep_agreed_frames} frames at 60 Hz)`);
    expect(titles.handseg).toContain(`a shorter one (≥ ${seg.short_agreed_frames} frames) where nothing else was found`);
    expect(titles.paper).not.toMatch(/border/);
    expect(titles.handseg).toMatch(/\(our default\)$/);
    expect(titles['paper-nr']).toMatch(/without reprojection/);
    expect(stackedDim(rawPreset('paper').offsets)).toBe(raw.point_dim * rawPreset('paper').offsets.length);
    expect(kdTreeMaxOffsets() * raw.point_dim).toBe(Math.max(...raw.kd_tree_dims));
  });

  it('the analysis views segment each method as its preset does', () => {
    const names = existsSync(DEMO) ? readdirSync(DEMO).filter((n) => n.endsWith('.txt') && !n.endsWith('_annot.txt')).sort() : [];
    if (names.length === 0) {
      console.log('skipped: data/demo has no trials');
      return;
    }
    const name = names[0] ?? '';
    const t = CoreTrial.parse(name, readFileSync(new URL(name, DEMO), 'utf8'));
    try {
      for (const m of ANALYSIS_METHODS) {
        const ours = t.segments(methodParamsJson(m, defaultParams()));
        expect(ours, m).toEqual(t.segments(JSON.stringify(rawPreset(m).params)));
        expect(ours, m).toEqual(t.segments(JSON.stringify({ method: m })));
      }
    } finally {
      t.free();
    }
  });
});

/** Every TypeScript source of web/src outside the tests and the generated bindings (relative, posix). */
function sources(dir = SRC): string[] {
  return readdirSync(dir, { withFileTypes: true }).flatMap((e) => {
    const p = join(dir, e.name);
    if (e.isDirectory()) return e.name === 'pkg' || e.name === 'node_modules' ? [] : sources(p);
    return e.name.endsWith('.ts') && !e.name.endsWith('.test.ts') && !e.name.endsWith('.d.ts') ? [relative(SRC, p).split(sep).join('/')] : [];
  }).sort();
}

/** A pattern for `offsets` written out in any spacing, with `-` or `−`, bracketed or not. */
function spelled(offsets: readonly number[]): RegExp {
  const one = (v: number) => (v < 0 ? `[-−]\\s*${-v}` : `\\+?${v}`);
  return new RegExp(`(?<![\\d.])${offsets.map(one).join('\\s*,\\s*')}(?![\\d.])`);
}

describe('no copy of a preset in the front end', () => {
  it('finds the sources and the pattern finds what it should', () => {
    expect(sources()).toContain('model/seg-params.ts');
    const p = spelled(rawPreset('paper').offsets);
    expect(p.test(`[${rawPreset('paper').offsets.join(', ')}]`)).toBe(true);
    expect(p.test(formatOffsets(rawPreset('paper').offsets))).toBe(true);
    expect(p.test(rawPreset('paper').offsets.join(',').replace(/-/g, '−'))).toBe(true);
    expect(p.test(`1${rawPreset('paper').offsets.join(',')}`)).toBe(false);
  });

  it('no source outside the tests spells out a method preset\'s offsets', () => {
    const patterns = [...new Set(raw.methods.map((m) => m.offsets.join(',')))].map((o) => ({ o, re: spelled(o.split(',').map(Number)) }));
    const found: string[] = [];
    for (const f of sources()) {
      readFileSync(join(SRC, f), 'utf8').split('\n').forEach((line, k) => {
        for (const { o, re } of patterns) if (re.test(line)) found.push(`${f}:${k + 1}: the offsets ${o}: ${line.trim()}`);
      });
    }
    expect(found, found.join('\n')).toEqual([]);
  });
});
