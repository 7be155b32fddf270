import { describe, expect, it } from 'vitest';
import {
  clampFrame, frameAtTime, frameAtX, nextSpeed, playheadValueText, SPEEDS, timeTicks, xOfFrame, xOfFrameEdge, xOfTime,
} from './timeline-math';
import { displayLabel, intervalAt, phaseOf } from './phases';

describe('frames and pixels', () => {
  it('clamps and rounds frames', () => {
    expect(clampFrame(-3, 10)).toBe(0);
    expect(clampFrame(12, 10)).toBe(9);
    expect(clampFrame(4.6, 10)).toBe(5);
    expect(clampFrame(Number.NaN, 10)).toBe(0);
    expect(clampFrame(5, 0)).toBe(0);
  });
  it('maps pixels to the frame whose cell they fall in, and back to its centre', () => {
    expect(frameAtX(0, 100, 10)).toBe(0);
    expect(frameAtX(9.99, 100, 10)).toBe(0);
    expect(frameAtX(10, 100, 10)).toBe(1);
    expect(frameAtX(100, 100, 10)).toBe(9);
    expect(frameAtX(-5, 100, 10)).toBe(0);
    for (let f = 0; f < 282; f++) expect(frameAtX(xOfFrame(f, 800, 282), 800, 282)).toBe(f);
    expect(xOfFrameEdge(282, 800, 282)).toBe(800);
  });
});

describe('frameAtTime', () => {
  const t = [0, 0.016, 0.031, 0.063, 0.079]; // a dropped sample between 0.031 and 0.063
  it('finds the last frame at or before t', () => {
    expect(frameAtTime(t, -1)).toBe(0);
    expect(frameAtTime(t, 0)).toBe(0);
    expect(frameAtTime(t, 0.0159)).toBe(0);
    expect(frameAtTime(t, 0.016)).toBe(1);
    expect(frameAtTime(t, 0.05)).toBe(2);
    expect(frameAtTime(t, 10)).toBe(4);
    expect(frameAtTime([], 1)).toBe(0);
  });
  it('agrees with a linear scan on random times', () => {
    const ts = [0];
    for (let i = 1; i < 500; i++) ts.push((ts[i - 1] ?? 0) + (i % 37 === 0 ? 0.032 : 0.016));
    for (let k = 0; k < 200; k++) {
      const q = (k * 8.13) % 9;
      let want = 0;
      for (let i = 0; i < ts.length; i++) if ((ts[i] ?? 0) <= q) want = i;
      expect(frameAtTime(ts, q)).toBe(want);
    }
  });
});

describe('speed', () => {
  it('steps through the list and saturates', () => {
    expect(nextSpeed(1, 1)).toBe(1.5);
    expect(nextSpeed(1, -1)).toBe(0.75);
    expect(nextSpeed(SPEEDS[SPEEDS.length - 1] ?? 4, 1)).toBe(4);
    expect(nextSpeed(0.1, -1)).toBe(0.1);
    expect(nextSpeed(2, 0)).toBe(1);
    expect(nextSpeed(1.2, 1)).toBe(1.5); // from a value not on the list
  });
});

describe('labels and ticks', () => {
  it('speaks the playhead as frame (1-based), seconds and phase', () => {
    expect(playheadValueText(122, 2.049, 'grasp')).toBe('frame 123, 2.05 s, grasp');
    expect(playheadValueText(0, 0, null)).toBe('frame 1, 0.00 s');
  });
  it('maps GraspDB14 labels to phases', () => {
    expect(phaseOf('.rest')).toBe('rest');
    expect(phaseOf('reach-overopen-closing')).toBe('reaching');
    expect(phaseOf('.grasp')).toBe('grasp');
    expect(phaseOf('retract-opening')).toBe('retraction');
    expect(phaseOf('wave')).toBe('other');
    expect(displayLabel('.grasp')).toBe('grasp');
  });
  it('finds the interval under a frame (half-open)', () => {
    const ivs = [{ startFrame: 0, endFrame: 24, label: '.rest' }, { startFrame: 24, endFrame: 81, label: 'reach' }];
    expect(intervalAt(ivs, 23)?.label).toBe('.rest');
    expect(intervalAt(ivs, 24)?.label).toBe('reach');
    expect(intervalAt(ivs, 81)).toBeNull();
  });
  it('places ruler ticks on a 1-2-5 step at least minPx apart', () => {
    expect(timeTicks(4.68, 800, 60)).toEqual([0, 0.5, 1, 1.5, 2, 2.5, 3, 3.5, 4, 4.5]);
    expect(timeTicks(111, 600, 60)).toEqual([0, 20, 40, 60, 80, 100]);
    expect(timeTicks(0, 600)).toEqual([0]);
  });
});

describe('xOfTime', () => {
  it('puts a frame time on that frame and interpolates between frames', () => {
    const t = [0, 0.1, 0.2, 0.4]; // a gap between frames 2 and 3
    expect(xOfTime(t, 0.1, 400)).toBe(xOfFrame(1, 400, 4));
    expect(xOfTime(t, 0.3, 400)).toBeCloseTo(xOfFrame(2.5, 400, 4));
    expect(xOfTime(t, 9, 400)).toBe(xOfFrame(3, 400, 4));
    expect(xOfTime([], 1, 400)).toBe(0);
  });
});
