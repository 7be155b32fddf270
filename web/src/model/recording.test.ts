import { describe, expect, it } from 'vitest';
import { companionOf, isAnnotationCsv, isRecordingFile, mappingKey } from './recording';

describe('recording files', () => {
  it('tells recordings from annotation sets', () => {
    expect(isRecordingFile('S1_A1_E1.mat', '')).toBe(true);
    expect(isRecordingFile('log.tsv', 'time\ta0')).toBe(true);
    expect(isRecordingFile('log.csv', 'time_s,a0,a1\n0,1,2\n')).toBe(true);
    expect(isRecordingFile('sets.csv', '# handseg-annotations/1 segments CSV\n')).toBe(false);
    expect(isRecordingFile('sets.csv', 'trial_id,annotator,source,label,start_frame,end_frame,start_s,end_s\n')).toBe(false);
    expect(isAnnotationCsv('# note\ntrial_id,annotator,source,label,start_frame,end_frame\n')).toBe(true);
    expect(isRecordingFile('t.txt', '')).toBe(false);
  });

  it('pairs a data file with the file of its times', () => {
    const names = ['X_R2G_raw.mat', 't_R2G_raw.mat', 'other.mat'];
    expect(companionOf('X_R2G_raw.mat', names)).toBe('t_R2G_raw.mat');
    expect(companionOf('other.mat', names)).toBeNull();
    expect(mappingKey('a,b')).toBe('recordingMapping:a,b');
  });
});
