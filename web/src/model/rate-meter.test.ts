import { describe, expect, it } from 'vitest';
import { RateMeter } from './rate-meter';

/** Frames of a 60 Hz recording received by time `t` ms (one every 1000/60 ms). */
const at60 = (t: number) => Math.floor((t * 60) / 1000);

describe('the measured rate', () => {
  it('reads 60 Hz for a 60 Hz stream sampled by jittery 50 ms snapshots', () => {
    const m = new RateMeter();
    let hz = 0;
    for (let k = 0; k < 200; k++) {
      const t = 50 * k + ((k * 37) % 11); // snapshot arrival jitters by up to 10 ms
      hz = m.add(t, at60(t));
    }
    expect(hz).toBeGreaterThan(59.2);
    expect(hz).toBeLessThan(60.8);
  });

  it('reports nothing before half a second, then follows a change of rate within the window', () => {
    const m = new RateMeter(2000, 500);
    expect(m.add(0, 0)).toBe(0);
    expect(m.add(200, 12)).toBe(0);
    for (let t = 250; t <= 4000; t += 50) m.add(t, at60(t));
    expect(m.hz).toBeCloseTo(60, 0);
    // The stream slows to 30 Hz: two seconds later the window holds only the new rate.
    const base = at60(4000);
    for (let t = 4050; t <= 6500; t += 50) m.add(t, base + Math.floor(((t - 4000) * 30) / 1000));
    expect(m.hz).toBeGreaterThan(29);
    expect(m.hz).toBeLessThan(31.5);
  });

  it('starts afresh when the frame count goes back (a new session) and on reset', () => {
    const m = new RateMeter();
    for (let t = 0; t <= 3000; t += 50) m.add(t, at60(t));
    expect(m.hz).toBeCloseTo(60, 0);
    m.add(3050, 0);
    for (let t = 3100; t <= 6000; t += 50) m.add(t, Math.floor(((t - 3050) * 120) / 1000));
    expect(m.hz).toBeCloseTo(120, 0);
    m.reset();
    expect(m.hz).toBe(0);
  });
});
