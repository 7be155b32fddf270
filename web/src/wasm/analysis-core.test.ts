// The analysis views' computations through the WASM facade under Node, as the analysis
// worker runs them, checked against the native command line on the demo database:
// Table 2 per method (`handseg evaluate --json`) and the sweep (`handseg sweep --json`).
import { execFileSync } from 'node:child_process';
import { existsSync, readdirSync, readFileSync, statSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { beforeAll, describe, expect, it } from 'vitest';
import { CoreSweep, CoreTrial, loadCoreSync, meanStd, methodPresets, parseAnnotation, scoreSegments, table2Row } from './core';
import { ANALYSIS_METHODS, methodParamsJson, segmentsToCuts, table2Csv, type TrialMeasures } from '../model/analysis';
import { installPresets } from '../model/presets';
import { defaultParams, type SegParams } from '../model/seg-params';
import type { Interval } from '../model/trial';

const DEMO = new URL('../../../data/demo/', import.meta.url);
const names = existsSync(DEMO) ? readdirSync(DEMO).filter((n) => n.endsWith('.txt') && !n.endsWith('_annot.txt')).sort() : [];
if (names.length === 0) console.log('skipped: data/demo has no trials');

/** The newest native `handseg` binary cargo has built, if any. */
function nativeCli(): string | null {
  const bins = ['debug', 'release'].map((p) => fileURLToPath(new URL(`../../../wasm/target/${p}/handseg`, import.meta.url))).filter((p) => existsSync(p));
  bins.sort((a, b) => statSync(b).mtimeMs - statSync(a).mtimeMs);
  return bins[0] ?? null;
}

interface Demo { name: string; text: string; reference: Interval[] }
let demo: Demo[] = [];

beforeAll(() => {
  loadCoreSync(readFileSync(new URL('./pkg/handseg_bg.wasm', import.meta.url)));
  installPresets(methodPresets());
  params = defaultParams();
  demo = names.map((name) => {
    const text = readFileSync(new URL(name, DEMO), 'utf8');
    const annot = name.replace(/\.txt$/, '_annot.txt');
    const t = CoreTrial.parse(name, text);
    const reference = parseAnnotation(annot, readFileSync(new URL(annot, DEMO), 'utf8'), t.nFrames);
    t.free();
    return { name, text, reference };
  });
});

let params: SegParams;

describe.skipIf(names.length === 0)('analysis on the demo database', () => {
  it('Table 2 of every method equals `handseg evaluate --json`', () => {
    const cli = nativeCli();
    const per = new Map<string, TrialMeasures[]>();
    for (const d of demo) {
      const t = CoreTrial.parse(d.name, d.text);
      for (const m of ANALYSIS_METHODS) {
        const segments = t.segments(methodParamsJson(m, params));
        const s = scoreSegments(d.reference, segments, t.nFrames);
        expect(s.numberOfCuts).toBe(segmentsToCuts(segments, t.nFrames).length);
        expect(s.overlapUnion.length).toBe(s.referenceNumberOfCuts + 1);
        expect(s.overlapUnionLiteral.length).toBe(s.overlapUnion.length);
        // The literal reading never beats the best-IoU one.
        s.overlapUnionLiteral.forEach((v, k) => expect(v).toBeLessThanOrEqual((s.overlapUnion[k] ?? 0) + 1e-12));
        per.set(m, [...(per.get(m) ?? []), s]);
      }
      t.free();
    }
    const rows = ANALYSIS_METHODS.map((m) => table2Row(m, per.get(m) ?? []));
    // Our methods beat the speed baseline's cut count (4 reference cuts per demo trial).
    const cuts = (m: string) => rows.find((r) => r.method === m)?.numberOfCuts.mean ?? 0;
    expect(Math.abs(cuts('handseg') - 4)).toBeLessThan(Math.abs(cuts('speed') - 4));
    if (!cli) {
      console.log('skipped: no native handseg binary built (wasm/target/*/handseg) to compare with');
      return;
    }
    const files = names.map((n) => fileURLToPath(new URL(n, DEMO)));
    for (const r of rows) {
      const ev = JSON.parse(execFileSync(cli, ['evaluate', ...files, '--method', r.method, '--json'], { encoding: 'utf8' }));
      expect(ev.trials.length).toBe(r.trials);
      expect(r.overlapUnion.mean).toBeCloseTo(ev.summary.overlap_union.mean, 12);
      expect(r.overlapUnion.std).toBeCloseTo(ev.summary.overlap_union.std, 12);
      expect(r.cutLocalisation.mean).toBeCloseTo(ev.summary.cut_localisation.mean, 12);
      expect(r.cutLocalisation.std).toBeCloseTo(ev.summary.cut_localisation.std, 12);
      expect(r.numberOfCuts.mean).toBeCloseTo(ev.summary.number_of_cuts.mean, 12);
      expect(r.numberOfCuts.std).toBeCloseTo(ev.summary.number_of_cuts.std, 12);
    }
  }, 180_000);

  it('the stepped sweep equals `handseg sweep --json` on a small grid', () => {
    const grid = { radiiMm: [4, 4.75], ignorebandsFrames: [3, 5], reproject: [false, true] };
    const sweep = new CoreSweep(methodParamsJson('handseg', params), grid);
    for (const d of demo) sweep.push(d.name, d.text, d.reference);
    let steps = 0;
    while (!sweep.step()) steps++;
    expect(steps + 1).toBe(demo.length * grid.radiiMm.length);
    expect(sweep.progress()).toEqual({ done: steps + 1, total: steps + 1 });
    expect(sweep.trialsDone).toBe(demo.length);
    const cells = sweep.cells();
    expect(cells.map((c) => [c.reproject, c.radius, c.ignoreband])).toEqual([
      [false, 4, 3], [false, 4, 5], [false, 4.75, 3], [false, 4.75, 5], [true, 4, 3], [true, 4, 5], [true, 4.75, 3], [true, 4.75, 5]]);
    sweep.free();
    expect(() => new CoreSweep('{"method":"nope"}', grid)).toThrow(/parameters/);
    const cli = nativeCli();
    if (!cli) {
      console.log('skipped: no native handseg binary built (wasm/target/*/handseg) to compare with');
      return;
    }
    const out = JSON.parse(execFileSync(cli, ['sweep', fileURLToPath(DEMO), '--radii', '4,4.75', '--ignorebands', '3,5', '--json'], { encoding: 'utf8', stdio: ['ignore', 'pipe', 'ignore'] }));
    expect(out.trials).toBe(demo.length);
    expect(out.cells.length).toBe(cells.length);
    out.cells.forEach((c: { radius: number; ignoreband: number; reproject: boolean; overlap_union: number; cut_localisation: number; number_of_cuts: number }, k: number) => {
      const w = cells[k];
      expect([w?.radius, w?.ignoreband, w?.reproject]).toEqual([c.radius, c.ignoreband, c.reproject]);
      expect(w?.overlapUnion).toBeCloseTo(c.overlap_union, 12);
      expect(w?.cutLocalisation).toBeCloseTo(c.cut_localisation, 12);
      expect(w?.numberOfCuts).toBeCloseTo(c.number_of_cuts, 12);
    });
  }, 180_000);

  it('scores refuse intervals outside the trial', () => {
    expect(() => scoreSegments([{ startFrame: 0, endFrame: 50, label: '.rest' }], [], 40)).toThrow(/outside/);
    const s = scoreSegments([{ startFrame: 0, endFrame: 10, label: '.rest' }, { startFrame: 10, endFrame: 30, label: 'reach' }, { startFrame: 30, endFrame: 40, label: '.grasp' }],
      [{ startFrame: 0, endFrame: 12 }, { startFrame: 28, endFrame: 40 }], 40);
    expect(s.cutLocalisationFrames).toEqual([2, 2]);
    expect(s.referenceNumberOfCuts).toBe(2);
  });
});

describe('Table 2 pooling by the core', () => {
  const measures = (overlapUnion: number[], overlapUnionLiteral: number[], cutLocalisationFrames: number[], numberOfCuts: number): TrialMeasures => ({
    overlapUnion, overlapUnionLiteral, cutLocalisationFrames, numberOfCuts, referenceNumberOfCuts: 4,
    mean: { overlapUnion: meanStd(overlapUnion).mean, overlapUnionLiteral: meanStd(overlapUnionLiteral).mean, cutLocalisationFrames: meanStd(cutLocalisationFrames).mean },
    std: { overlapUnion: meanStd(overlapUnion).std, overlapUnionLiteral: meanStd(overlapUnionLiteral).std, cutLocalisationFrames: meanStd(cutLocalisationFrames).std },
  });

  it('is mean and population std over intervals, cuts and trials (metrics::summarise test values)', () => {
    const r = table2Row('paper', [measures([1, 0.5], [1, 0.5], [0, 2], 4), measures([0, 0.5], [0, 0], [4, 2], 6)]);
    expect(r.method).toBe('paper');
    expect(r.trials).toBe(2);
    expect(r.overlapUnion).toEqual({ mean: 0.5, std: Math.sqrt(0.125) });
    expect(r.overlapUnionLiteral.mean).toBeCloseTo(0.375, 12);
    expect(r.cutLocalisation).toEqual({ mean: 2, std: Math.sqrt(2) });
    expect(r.numberOfCuts).toEqual({ mean: 5, std: 1 });
    expect(table2Row('speed', [])).toEqual({
      method: 'speed', trials: 0, overlapUnion: { mean: 0, std: 0 }, overlapUnionLiteral: { mean: 0, std: 0 },
      cutLocalisation: { mean: 0, std: 0 }, numberOfCuts: { mean: 0, std: 0 },
    });
    const lines = table2Csv([r]).trimEnd().split('\n');
    expect(lines[1]?.split(',').map(Number).slice(1)).toEqual([2, 0.5, Math.sqrt(0.125), 0.375, r.overlapUnionLiteral.std, 2, Math.sqrt(2), 5, 1]);
  });

  it('mean_std sums in order; a trial\'s scores carry the core\'s means', () => {
    expect(meanStd([])).toEqual({ mean: 0, std: 0 });
    expect(meanStd([1, 2, 3])).toEqual({ mean: 2, std: Math.sqrt(2 / 3) });
    const s = scoreSegments([{ startFrame: 0, endFrame: 10, label: '.rest' }, { startFrame: 10, endFrame: 30, label: 'reach' }, { startFrame: 30, endFrame: 40, label: '.grasp' }],
      [{ startFrame: 0, endFrame: 12 }, { startFrame: 28, endFrame: 40 }], 40);
    expect(s.mean).toEqual({ overlapUnion: meanStd(s.overlapUnion).mean, overlapUnionLiteral: meanStd(s.overlapUnionLiteral).mean, cutLocalisationFrames: 2 });
  });
});
