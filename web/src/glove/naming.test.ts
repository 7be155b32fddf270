import { describe, expect, it } from 'vitest';
import { freeName, nextRecordingName, recordingName, type RecordingMeta } from './naming';

const meta: RecordingMeta = { setup: 'controlled', subject: 4, objectId: 1, graspId: 11, action: 'i', hand: 'r' };

describe('recording names follow GraspDB14', () => {
  it('names every set-up as the database does', () => {
    expect(recordingName(meta, 4)).toBe('01_11_ex03-rad-004-grasp-su04.txt');
    expect(recordingName({ ...meta, setup: 'uncontrolled', objectId: 10 }, 3)).toBe('10_ex01-rad-003-grasp-su04.txt');
    expect(recordingName({ ...meta, setup: 'single-action', objectId: 2, subject: 1 }, 21)).toBe('02_i_r_ex02-rad-021-grasp-su01.txt');
    expect(recordingName({ ...meta, setup: 'calibration', subject: 1 }, 1)).toBe('00_calib-rad-su01.txt');
  });
  it('takes the next free trial number', () => {
    const taken = new Set(['01_11_ex03-rad-001-grasp-su04.txt', '01_11_ex03-rad-002-grasp-su04.txt']);
    expect(nextRecordingName(meta, taken)).toBe('01_11_ex03-rad-003-grasp-su04.txt');
    expect(freeName('01_11_ex03-rad-001-grasp-su04.txt', taken)).toBe('01_11_ex03-rad-003-grasp-su04.txt');
    expect(freeName('01_11_ex03-rad-009-grasp-su04.txt', taken)).toBe('01_11_ex03-rad-009-grasp-su04.txt');
    expect(freeName('00_calib-rad-su01.txt', new Set(['00_calib-rad-su01.txt']))).toBe('00_calib-rad-su01-002.txt');
  });
});
