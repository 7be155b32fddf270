// The WASM facade under Node: the real core, loaded from the built glue.
import { existsSync, readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { CoreError, CoreTrial, coreSkeleton, loadCoreSync, parseAnnotation, readerError } from './core';

const REAL = new URL('../../../../shared/data/graspdb14/', import.meta.url);
const TRIAL = '01_11_ex03-rad-004-grasp-su04.txt';
const ANNOT = '01_11_ex03-rad-004-grasp-su04_annot.txt';
const haveReal = existsSync(new URL(TRIAL, REAL));
if (!haveReal) console.log(`skipped: ${REAL.pathname} is absent`);

/** A small valid GraspDB14 text: `n` frames at 60 Hz, all angles zero except a bend on frame 1. */
function tiny(n: number, bad: number | null = null): string {
  return Array.from({ length: n }, (_, i) => {
    const vals: string[] = Array.from({ length: 23 }, (_, k) => (i === 1 && k === 4 ? '-1.00000' : '0.00000'));
    if (bad === i + 1) vals[3] = 'x1';
    return `2014 09 15 08 02 ${(9 + i / 60).toFixed(5).padStart(8, '0')} 1 ${vals.join(' ')}`;
  }).join('\n');
}

beforeAll(() => {
  loadCoreSync(readFileSync(new URL('./pkg/handseg_bg.wasm', import.meta.url)));
});

describe('skeleton', () => {
  it('is a tree rooted at joint 0 with five feature joints', () => {
    const s = coreSkeleton();
    const n = s.parents.length;
    expect(s.jointNames).toHaveLength(n);
    expect(s.parents[0]).toBe(-1);
    for (let j = 1; j < n; j++) expect(s.parents[j]).toBeGreaterThanOrEqual(0);
    for (let j = 1; j < n; j++) expect(s.parents[j]).toBeLessThan(j);
    expect(Array.from(s.featureJoints).map((j) => s.jointNames[j])).toEqual(['th-tip', 'if-dip', 'mf-dip', 'rf-dip', 'lf-dip']);
  });
});

describe('CoreTrial', () => {
  it('parses a trial and returns frame-major joint positions in mm', () => {
    const t = CoreTrial.parse('03_ex01-rad-001-grasp-su02.txt', tiny(5));
    try {
      const s = t.summary();
      expect(s.meta).toMatchObject({ setup: 'uncontrolled', objectId: 3, subject: 2, trial: 1, graspId: null });
      expect(s.nFrames).toBe(5);
      expect(s.rawCounts).toBe(false);
      expect(t.timeS()[4]).toBeCloseTo(4 / 60, 3);
      const nJ = coreSkeleton().parents.length;
      const p = t.jointPositionsMm('full');
      expect(p).toHaveLength(5 * nJ * 3);
      // All-zero angles: the rest skeleton (middle fingertip at (0, −200, 0) mm; the hand model, docs/method.md).
      const mfTip = coreSkeleton().jointNames.indexOf('mf-tip');
      expect([p[mfTip * 3], p[mfTip * 3 + 1], p[mfTip * 3 + 2]].map((v) => Math.round(v ?? NaN))).toEqual([0, -200, 0]);
      // Frame 1 flexes the index MCP: its tip moves to the palmar side (−z), the middle tip does not.
      const ifTip = coreSkeleton().jointNames.indexOf('if-tip');
      const k = (nJ + ifTip) * 3;
      expect(p[k + 2]).toBeLessThan(-50);
      expect(p[(nJ + mfTip) * 3 + 1]).toBeCloseTo(-200, 0);
    } finally {
      t.free();
    }
  });

  it('reports the reader error with file and line', () => {
    let err: unknown;
    try {
      CoreTrial.parse('bad.txt', tiny(6, 4));
    } catch (e) {
      err = e;
    }
    expect(err).toBeInstanceOf(CoreError);
    const e = (err as CoreError).error;
    expect(e.file).toBe('bad.txt');
    expect(e.line).toBe(4);
    expect(e.message.length).toBeGreaterThan(3);
  });

  it('rejects an annotation beyond the trial', () => {
    expect(() => parseAnnotation('a_annot.txt', '1 3 .rest\n4 9 .grasp\n', 5)).toThrow(CoreError);
    expect(parseAnnotation('a_annot.txt', '1 3 .rest\n4 5 .grasp\n', 5)).toEqual([
      { startFrame: 0, endFrame: 3, label: '.rest' }, { startFrame: 3, endFrame: 5, label: '.grasp' },
    ]);
  });

  it.skipIf(!haveReal)('reads the real annotated trial (282 frames, power sphere, five phases)', () => {
    const t = CoreTrial.parse(TRIAL, readFileSync(new URL(TRIAL, REAL), 'utf8'));
    try {
      const s = t.summary();
      expect(s.meta).toEqual({ setup: 'controlled', objectId: 1, objectName: 'ball', graspId: 11, graspName: 'power sphere', subject: 4, trial: 4 });
      expect(s.nFrames).toBe(282);
      expect(s.rateHz).toBeGreaterThan(55);
      expect(s.rateHz).toBeLessThan(70);
      const ivs = t.setAnnotation(ANNOT, readFileSync(new URL(ANNOT, REAL), 'utf8'));
      expect(ivs.map((i) => [i.startFrame, i.endFrame])).toEqual([[0, 24], [24, 81], [81, 164], [164, 233], [233, 282]]);
      expect(ivs[2]?.label).toBe('.grasp');
      const full = t.jointPositionsMm('full'), fixed = t.jointPositionsMm('fixed-root');
      expect(full.length).toBe(fixed.length);
      expect(full.some((v, i) => Math.abs(v - (fixed[i] ?? 0)) > 1)).toBe(true); // the wrist moves the hand
      expect(full.every(Number.isFinite)).toBe(true);
    } finally {
      t.free();
    }
  });
});

describe('readerError', () => {
  it('splits file:line: message, also for names with colons', () => {
    expect(readerError('a.txt', new Error('a.txt:12: not a number'))).toEqual({ file: 'a.txt', line: 12, message: 'not a number' });
    expect(readerError('a.txt', new Error('a.txt: empty file'))).toEqual({ file: 'a.txt', line: null, message: 'empty file' });
    expect(readerError('c:d.txt', 'c:d.txt:3: bad')).toEqual({ file: 'c:d.txt', line: 3, message: 'bad' });
    expect(readerError('a.txt', 'something else')).toEqual({ file: 'a.txt', line: null, message: 'something else' });
  });
});
