// Segmentation through the WASM facade under Node, as the compute worker runs it: the real
// annotated trial must give what the native command line gives (`handseg segment --json`,
// `handseg evaluate --json`), and the view's images, cells and counts must hold together.
import { execFileSync } from 'node:child_process';
import { existsSync, readFileSync, statSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { beforeAll, describe, expect, it } from 'vitest';
import { CoreError, CoreTrial, loadCoreSync, methodPresets, type CoreSegmentation } from './core';
import { installPresets } from '../model/presets';
import { coreParamsJson, defaultParams, methodAdaptRadius, methodOffsets, type SegParams } from '../model/seg-params';

const REAL = new URL('../../../../shared/data/graspdb14/', import.meta.url);
const TRIAL = '01_11_ex03-rad-004-grasp-su04.txt';
const ANNOT = '01_11_ex03-rad-004-grasp-su04_annot.txt';
const haveReal = existsSync(new URL(TRIAL, REAL));
if (!haveReal) console.log(`skipped: ${fileURLToPath(REAL)} is absent`);

/** The newest native `handseg` binary cargo has built, if any. */
function nativeCli(): string | null {
  const bins = ['debug', 'release'].map((p) => fileURLToPath(new URL(`../../../wasm/target/${p}/handseg`, import.meta.url))).filter((p) => existsSync(p));
  bins.sort((a, b) => statSync(b).mtimeMs - statSync(a).mtimeMs);
  return bins[0] ?? null;
}

/** Segments in small steps as the worker does (the method's own offsets unless `p` gives
 * some, as the panel does), then counts the populated cells (unless `count` is false). */
function segment(t: CoreTrial, p: Partial<SegParams> = {}, count = true, rows = 37): { seg: CoreSegmentation; stages: string[] } {
  const d = defaultParams();
  const m = p.method ?? d.method;
  const job = t.segmentJob(coreParamsJson({ ...d, offsets: methodOffsets(m), adaptRadius: methodAdaptRadius(m), ...p }));
  const stages: string[] = [];
  for (;;) {
    const done = job.step(rows);
    if (done) break;
    const s = job.progress().stage;
    if (stages.at(-1) !== s) stages.push(s);
  }
  const seg = job.finish();
  if (count) {
    let last = -1;
    while (!seg.countStep(rows)) {
      const c = seg.countProgress();
      if (!(c.done > last && c.done < c.total)) throw new Error(`count progress ${JSON.stringify(c)}`);
      last = c.done;
    }
  }
  return { seg, stages };
}

beforeAll(() => {
  loadCoreSync(readFileSync(new URL('./pkg/handseg_bg.wasm', import.meta.url)));
  installPresets(methodPresets());
});

describe.skipIf(!haveReal)('segmentation of the real annotated trial', () => {
  const open = () => {
    const t = CoreTrial.parse(TRIAL, readFileSync(new URL(TRIAL, REAL), 'utf8'));
    t.setAnnotation(ANNOT, readFileSync(new URL(ANNOT, REAL), 'utf8'));
    return t;
  };

  it('method paper gives rest, grasp, rest with 4 cuts, as `handseg segment --json` does', () => {
    const t = open();
    const { seg, stages } = segment(t, { method: 'paper' });
    const r = seg.summary('k');
    expect(stages).toEqual(['contours', 'segments']);
    expect(r.cuts).toHaveLength(4);
    // 1-based inclusive as the command line prints them.
    const oneBased = r.segments.map((s) => [s.startFrame + 1, s.endFrame]);
    expect(oneBased).toEqual([[1, 17], [77, 163], [232, 282]]);
    expect(r.populatedFraction).toBeCloseTo(0.171, 3);
    expect(r.dim).toBe(75);
    expect(r.radiusMm).toBeCloseTo(36.806, 3);
    const cli = nativeCli();
    if (!cli) {
      console.log('skipped: no native handseg binary built (wasm/target/*/handseg) to compare with');
      return;
    }
    const path = fileURLToPath(new URL(TRIAL, REAL));
    const native = JSON.parse(execFileSync(cli, ['segment', path, '--method', 'paper', '--json'], { encoding: 'utf8' }));
    expect(oneBased).toEqual(native.segments);
    expect(native.cuts).toHaveLength(r.cuts.length);
    expect(native.frames).toBe(r.nFrames);
    // The measures are the core's, the same numbers `handseg evaluate` prints.
    const ev = JSON.parse(execFileSync(cli, ['evaluate', path, '--method', 'paper', '--json'], { encoding: 'utf8' }));
    expect(r.scores?.overlapUnionMean).toBeCloseTo(ev.summary.overlap_union.mean, 12);
    expect(r.scores?.overlapUnionStd).toBeCloseTo(ev.summary.overlap_union.std, 12);
    expect(r.scores?.cutLocalisationMean).toBeCloseTo(ev.summary.cut_localisation.mean, 12);
    expect(r.scores?.numberOfCuts).toBe(4);
    expect(r.scores?.referenceNumberOfCuts).toBe(4);
    seg.free();
    t.free();
  });

  it('every method and search agree on the segments; the band count equals the full lists', () => {
    const t = open();
    const band = segment(t, { method: 'handseg' }).seg.summary('b');
    const lists = segment(t, { method: 'handseg', search: 'brute-force' });
    expect(lists.stages[0]).toBe('neighbours');
    const l = lists.seg.summary('l');
    expect(l.segments).toEqual(band.segments);
    expect(l.populatedFraction).toBe(band.populatedFraction);
    // Not known on the band before the count.
    const uncounted = segment(t, {}, false).seg;
    expect(uncounted.populatedFraction).toBeNull();
    expect(uncounted.summary('x').populatedFraction).toBeNull();
    expect(uncounted.countStep(1e9)).toBe(true);
    expect(uncounted.populatedFraction).toBe(band.populatedFraction);
    // A larger R populates more of the matrix.
    const wide = segment(t, { radiusConstMm: 5.5 }).seg.summary('w');
    expect(wide.populatedFraction ?? 0).toBeGreaterThan(band.populatedFraction ?? 1);
    t.free();
  });

  it('renders blue and grey pixels and reads cells with their distance', () => {
    const t = open();
    const { seg } = segment(t);
    const n = seg.nFrames;
    const img = seg.image(0, n, 0, n, 141, 141, 'paper');
    expect(img.length).toBe(141 * 141 * 4);
    let blue = 0, grey = 0;
    for (let k = 0; k < img.length; k += 4) {
      const [r, g, b] = [img[k] ?? 0, img[k + 1] ?? 0, img[k + 2] ?? 0];
      if (r === 35 && g === 60 && b === 150) blue++;
      else if (r === g && g === b) grey++;
    }
    expect(blue + grey).toBe(141 * 141);
    expect(blue / (141 * 141)).toBeGreaterThan(0.6);
    expect(grey / (141 * 141)).toBeGreaterThan(0.1);
    const diag = seg.cell(100, 100);
    expect(diag).toEqual({ distanceMm: 0, inRadius: true });
    const far = seg.cell(10, 120); // rest against grasp
    expect(far?.inRadius).toBe(false);
    expect(far?.distanceMm ?? 0).toBeGreaterThan(36.8);
    expect(seg.cell(n, 0)).toBeNull();
    const safe = seg.image(0, n, 0, n, 141, 141, 'safe');
    expect(safe).not.toEqual(img);
    expect(() => seg.image(0, n, 0, n, 4, 4, 'neon' as 'paper')).toThrow(/palette/);
    t.free();
  });
});

describe('segmentation errors', () => {
  it('name the problem in the parameters', () => {
    const text = Array.from({ length: 40 }, (_, i) => `2014 09 15 08 02 ${(9 + i / 60).toFixed(5).padStart(8, '0')} 1 ${Array(23).fill('0.00000').join(' ')}`).join('\n');
    const t = CoreTrial.parse('03_ex01-rad-001-grasp-su02.txt', text);
    expect(() => t.segmentJob(coreParamsJson({ ...defaultParams(), radiusConstMm: -1 }))).toThrow(CoreError);
    expect(() => t.segmentJob('{"method":"nope"}')).toThrow(/parameters/);
    const r = segment(t).seg.summary('z');
    expect(r.segments).toEqual([{ startFrame: 0, endFrame: 40 }]); // one rest
    expect(r.scores).toBeNull();
    t.free();
  });
});
