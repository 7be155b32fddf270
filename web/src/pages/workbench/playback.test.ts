import { describe, expect, it } from 'vitest';
import { Playback, type TimedTrial } from './playback';

/** `n` frames at 60 Hz, with a dropped sample after frame 4 (two steps between 4 and 5). */
function trial(n: number): TimedTrial {
  return { nFrames: n, timeS: Float64Array.from({ length: n }, (_, i) => (i < 5 ? i : i + 1) / 60) };
}

describe('Playback', () => {
  it('seeks clamped to the trial and marks the frame for drawing once', () => {
    const t = trial(10);
    const p = new Playback(() => t);
    expect(p.takeDirty()).toBe(true);
    expect(p.takeDirty()).toBe(false);
    p.seek(42);
    expect(p.frame).toBe(9);
    p.seek(-3);
    expect(p.frame).toBe(0);
    expect(p.takeDirty()).toBe(true);
    expect(p.takeDirty()).toBe(false);
  });

  it('plays over the trial’s own timestamps at its speed and stops on the last frame', () => {
    const t = trial(10);
    const p = new Playback(() => t);
    p.play();
    p.advance(1000); // the first tick only starts the clock
    expect(p.frame).toBe(0);
    p.advance(1000 + 4000 / 60 + 1);
    expect(p.frame).toBe(4);
    // The dropped sample: just past 5/60 s is still frame 4, frame 5 is at 6/60 s.
    p.advance(1000 + 5000 / 60 + 1);
    expect(p.frame).toBe(4);
    p.changeSpeed(1);
    expect(p.speed).toBeGreaterThan(1);
    p.advance(1000 + 60_000);
    expect(p.playing).toBe(false);
    expect(p.frame).toBe(9);
    // Play on the last frame starts from the first.
    p.play();
    expect(p.frame).toBe(0);
    expect(p.playing).toBe(true);
  });

  it('pauses while the playhead is dragged and resumes after; does nothing without a trial', () => {
    const t = trial(10);
    const p = new Playback(() => t);
    p.play();
    p.scrubbing(true);
    expect(p.playing).toBe(false);
    p.scrubbing(false);
    expect(p.playing).toBe(true);
    p.pauseAt(3);
    expect([p.playing, p.frame]).toEqual([false, 3]);
    p.scrubbing(true);
    p.scrubbing(false);
    expect(p.playing).toBe(false);

    const none = new Playback(() => null);
    none.play();
    expect(none.playing).toBe(false);
    none.seek(5);
    expect(none.frame).toBe(0);
  });
});
