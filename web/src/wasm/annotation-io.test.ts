// Annotation import/export through the WASM facade under Node, as the compute worker runs
// it (docs/formats.md): every format round-trips the sets exactly, the real GraspDB14
// reference reads as its five phases, malformed files name file:line, and the helpers
// (file names, ZIP) hold.
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { crc32 as zlibCrc32 } from 'node:zlib';
import { beforeAll, describe, expect, it } from 'vitest';
import { CoreError, exportAnnotations, importAnnotations, loadCoreSync } from './core';
import {
  annotFileName, crc32, formatOfFile, fromHandsegJson, isSetFile, parseAnnotName, toHandsegJson, zipStored, type AnnotationFormat, type TrialAnnotations,
} from '../model/annotation-io';

const REAL = new URL('../../../../shared/data/graspdb14/01_11_ex03-rad-004-grasp-su04_annot.txt', import.meta.url);

beforeAll(() => {
  loadCoreSync(readFileSync(new URL('./pkg/handseg_bg.wasm', import.meta.url)));
});

const iv = (startFrame: number, endFrame: number, label: string) => ({ startFrame, endFrame, label });
const trial = (name: string, rateHz: number, nFrames: number, sets: TrialAnnotations['sets']): TrialAnnotations => ({ trial: name, rateHz, nFrames, sets });
const A = trial('01_11_ex03-rad-004-grasp-su04', 59.94, 282, [
  { name: 'reference', intervals: [iv(0, 24, '.rest'), iv(24, 81, 'reach-overopen-closing'), iv(81, 164, '.grasp'), iv(164, 233, 'retract-opening'), iv(233, 282, '.rest')] },
  { name: 'anna, "the second"', intervals: [iv(0, 30, '.rest'), iv(30, 100, 'reaching'), iv(100, 170, 'a grasp, held'), iv(170, 282, '.rest')] },
]);
const B = trial('03_ex01-rad-001-grasp-su02', 60, 7, [{ name: 'annotator-1', intervals: [iv(0, 1, '.rest'), iv(1, 7, '.grasp')] }]);

describe('annotation round trips through the WASM core', () => {
  it('JSON and CSV carry a whole library exactly', () => {
    for (const format of ['json', 'csv'] as AnnotationFormat[]) {
      const text = exportAnnotations([A, B], format);
      const back = importAnnotations(`lib.${format}`, text, null, 1, 0);
      expect(back, format).toEqual([A, B]);
    }
  });

  it('.eaf carries one trial with every set exactly (frames through milliseconds)', () => {
    for (const t of [A, B]) {
      const text = exportAnnotations([t], 'eaf');
      expect(text).toContain('FORMAT="3.0"');
      const back = importAnnotations('x.eaf', text, null, 1, 0);
      expect(back).toEqual([t]);
    }
  });

  it('_annot.txt carries one set exactly; the name gives the trial', () => {
    const one = trial(A.trial, 60, 282, [A.sets[0] as TrialAnnotations['sets'][number]]);
    const text = exportAnnotations([one], 'graspdb14');
    const back = importAnnotations(`${A.trial}_annot.txt`, text, null, 60, 282);
    expect(back).toEqual([{ ...one, nFrames: null }]);
    expect(() => exportAnnotations([A], 'graspdb14')).toThrow(/one annotation set/);
    expect(() => exportAnnotations([trial('t', 60, 10, [{ name: 'x', intervals: [iv(0, 10, 'two words')] }])], 'graspdb14')).toThrow(/white space/);
  });

  it('reads the real GraspDB14 reference as its five phases', () => {
    if (!existsSync(REAL)) { console.log('skipped: ../shared/data/graspdb14 is absent'); return; }
    const [t] = importAnnotations('01_11_ex03-rad-004-grasp-su04_annot.txt', readFileSync(REAL, 'utf8'), null, 60, 282);
    expect(t?.trial).toBe('01_11_ex03-rad-004-grasp-su04');
    expect(t?.sets).toEqual([A.sets[0]]);
  });

  it('names file and line of a malformed file', () => {
    const bad = (name: string, text: string, nFrames = 0) => {
      try {
        importAnnotations(name, text, null, 60, nFrames);
      } catch (e) {
        expect(e).toBeInstanceOf(CoreError);
        return (e as CoreError).error;
      }
      throw new Error(`${name} was read`);
    };
    expect(bad('t_annot.txt', '1 24 .rest\n25 x .grasp\n')).toMatchObject({ file: 't_annot.txt', line: 2 });
    expect(bad('t_annot.txt', '1 24 .rest\n25 300 .grasp\n', 282)).toMatchObject({ file: 't_annot.txt', line: 2 });
    expect(bad('l.json', '{\n "format": "handseg-annotations/1",\n "trials": [ oops ]\n}')).toMatchObject({ file: 'l.json', line: 3 });
    const csv = exportAnnotations([B], 'csv').replace('.grasp,2,7,', '.grasp,2,x,');
    expect(bad('l.csv', csv).line).toBeGreaterThan(3);
    expect(bad('x.eaf', exportAnnotations([B], 'eaf').replace('</TIER>', '')).line).not.toBeNull();
    expect(bad('what.xml', 'x').message).toMatch(/unknown annotation format/);
  });
});

describe('annotation file helpers', () => {
  it('names _annot.txt files so the set comes back', () => {
    expect(annotFileName('a.txt', 'reference', 'reference')).toBe('a_annot.txt');
    const name = annotFileName('01_ex01-rad-002-grasp-su01.txt', 'anna b/c*', 'reference');
    expect(name).toBe('01_ex01-rad-002-grasp-su01@anna%20b%2Fc%2A_annot.txt');
    expect(parseAnnotName(name, 'reference')).toEqual({ stem: '01_ex01-rad-002-grasp-su01', set: 'anna b/c*' });
    expect(parseAnnotName('x/a_annot.txt', 'reference')).toEqual({ stem: 'a', set: 'reference' });
    expect(parseAnnotName('a.txt', 'reference')).toBeNull();
    expect(formatOfFile('A.EAF')).toBe('eaf');
    expect(formatOfFile('a.txt')).toBeNull();
    expect(isSetFile('a_annot.txt')).toBe(false); // paired with its trial by the library
    expect(isSetFile('a@b_annot.txt')).toBe(true);
    expect(isSetFile('a.json')).toBe(true);
  });

  it('bridges the JSON both ways', () => {
    expect(fromHandsegJson(toHandsegJson([A, B]))).toEqual([A, B]);
  });

  it('writes a stored ZIP that unzip reads back byte for byte', () => {
    const enc = new TextEncoder();
    for (const s of ['', 'a', 'hello, world\n', 'ünïcødé']) expect(crc32(enc.encode(s))).toBe(zlibCrc32(enc.encode(s)));
    const files = [{ name: 'a_annot.txt', text: '1 2 .rest\n' }, { name: 'b@anna_annot.txt', text: 'x'.repeat(1000) }];
    const zip = zipStored(files);
    // End of central directory: 2 entries.
    const view = new DataView(zip.buffer, zip.byteOffset, zip.byteLength);
    expect(view.getUint32(zip.length - 22, true)).toBe(0x06054b50);
    expect(view.getUint16(zip.length - 12, true)).toBe(2);
    let unzip = '';
    try { unzip = execFileSync('which', ['unzip'], { encoding: 'utf8' }).trim(); } catch { /* absent */ }
    if (!unzip) { console.log('skipped: unzip is absent (ZIP checked by its headers only)'); return; }
    const dir = mkdtempSync(join(tmpdir(), 'handseg-zip-'));
    writeFileSync(join(dir, 'x.zip'), zip);
    execFileSync(unzip, ['-tq', join(dir, 'x.zip')]);
    expect(execFileSync(unzip, ['-p', join(dir, 'x.zip'), 'a_annot.txt'], { encoding: 'utf8' })).toBe(files[0]?.text);
    expect(execFileSync(unzip, ['-p', join(dir, 'x.zip'), 'b@anna_annot.txt'], { encoding: 'utf8' })).toBe(files[1]?.text);
  });
});
