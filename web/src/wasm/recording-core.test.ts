// Recordings through the WASM facade under Node: the core's importer on the hand-made
// fixtures, its trials read back as GraspDB14 text by the same reader the library uses.
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { CoreError, CoreTrial, importRecording, inspectRecording, loadCoreSync, parseAnnotation } from './core';

const FIX = new URL('../../../tests/fixtures/recordings/', import.meta.url);
const bytes = (name: string) => new Uint8Array(readFileSync(new URL(name, FIX)));

beforeAll(() => {
  loadCoreSync(readFileSync(new URL('./pkg/handseg_bg.wasm', import.meta.url)));
});

describe('recordings in the core', () => {
  it('opens a NinaPro session as one trial with its labels, at 100 Hz', () => {
    const info = inspectRecording('ninapro-small.mat', bytes('ninapro-small.mat'));
    expect(info.kind === 'mat' && info.ninapro).toBe(true);
    if (info.kind === 'mat') expect(info.calibration?.gain_rad_per_count[4]).toBe(-0.0155);
    const r = importRecording('ninapro-small.mat', bytes('ninapro-small.mat'), null, {});
    expect(r.trials).toHaveLength(1);
    const t = r.trials[0]!;
    expect(t.formatLabel).toBe('NinaPro MAT');
    const trial = CoreTrial.parse(t.name, t.trialText);
    try {
      const s = trial.summary();
      expect(s.nFrames).toBe(900);
      expect(s.rateHz).toBeCloseTo(100, 6);
    } finally {
      trial.free();
    }
    const labels = parseAnnotation('a_annot.txt', t.annotationText ?? '', 900).map((i) => i.label);
    expect(labels.slice(0, 3)).toEqual(['.rest', 'move-index-flexion-r01', '.rest']);
  });

  it('opens every cell of a cell array at its own rate, and one cell when asked', () => {
    const all = importRecording('cells.mat', bytes('cells.mat'), null, {});
    expect(all.trials.map((t) => t.name)).toEqual(['cells.mat{1,1}', 'cells.mat{2,1}', 'cells.mat{1,2}', 'cells.mat{2,2}']);
    expect(all.trials[2]!.rateHz).toBeGreaterThan(165);
    const one = importRecording('cells.mat', bytes('cells.mat'), null, { layout: { cell: { index: 3 } } });
    expect(one.trials.map((t) => t.nFrames)).toEqual([282]);
  });

  it('reads a CSV by its header or through a mapping, and refuses bad files with file and problem', () => {
    const info = inspectRecording('glove-log.csv', bytes('glove-log.csv'));
    expect(info.kind === 'table' && !info.automatic && info.time === 'time_ms').toBe(true);
    expect(() => importRecording('glove-log.csv', bytes('glove-log.csv'), null, {})).toThrow(CoreError);
    const m = importRecording('glove-log.csv', bytes('glove-log.csv'), null, { mapping: { units: 'degrees', columns: [{ source: 'index_mcp', sensor: 4, sign: -1 }] } });
    expect(m.trials[0]!.nFrames).toBe(307);
    expect(importRecording('demo-trial.csv', bytes('demo-trial.csv'), null, {}).trials[0]!.formatLabel).toBe('CSV');
    try {
      importRecording('v73.mat', bytes('v73.mat'), null, {});
      throw new Error('accepted');
    } catch (e) {
      expect(e).toBeInstanceOf(CoreError);
      expect((e as CoreError).error.file).toBe('v73.mat');
      expect((e as CoreError).error.message).toMatch(/save\(f, '-v7'\)/);
    }
  });
});
