import { describe, expect, it, vi } from 'vitest';
import { GloveConnection, type StreamEnd } from './serial';
import { SimulatedPort } from './simulated-port';

describe('a glove connection over an injected port', () => {
  it('streams after the start command, in order, and reports the end of the stream', async () => {
    const bytes = Uint8Array.from({ length: 40 }, (_, i) => i + 1);
    const port = new SimulatedPort({ bytes, recordEnds: Uint32Array.from([4, 10, 17, 25, 40]), rateHz: 500, start: Uint8Array.of(0x53), stop: Uint8Array.of(3) });
    const got: number[] = [];
    let end: StreamEnd | null = null;
    const done = new Promise<void>((ok) => {
      void GloveConnection.open(null, port, 115200, { chunk: (b) => got.push(...b), end: (how) => { end = how; ok(); } }).then(async (c) => {
        await new Promise((r) => setTimeout(r, 60));
        expect(got).toEqual([]); // nothing before the start command
        await c.write(Uint8Array.of(0x53));
      });
    });
    await done;
    expect(got).toEqual([...bytes]);
    expect(port.recordsSent).toBe(5);
    expect(end).toEqual({ kind: 'disconnected', message: 'the glove stopped sending (stream closed)' });
  });

  it('close ends the read loop as closed, and the stop command pauses the stream', async () => {
    const bytes = new Uint8Array(600).fill(7);
    const port = new SimulatedPort({ bytes, recordEnds: Uint32Array.from({ length: 600 }, (_, i) => i + 1), rateHz: 1000, start: new Uint8Array(), stop: Uint8Array.of(3) });
    let n = 0;
    let end: StreamEnd | null = null;
    const c = await GloveConnection.open(null, port, 9600, { chunk: (b) => { n += b.length; }, end: (how) => { end = how; } });
    await new Promise((r) => setTimeout(r, 80));
    await c.write(Uint8Array.of(3));
    const paused = port.recordsSent;
    expect(paused).toBeGreaterThan(0);
    await new Promise((r) => setTimeout(r, 80));
    expect(port.recordsSent).toBe(paused);
    await c.close();
    expect(end).toEqual({ kind: 'closed' });
    expect(n).toBe(paused);
  });
});

describe('the simulated glove’s pace', () => {
  /**
   * A GraspDB14-like time line: steps of 16, 15 and 16 ms with a 31 ms gap (a dropped
   * sample) before every 16th record — a median step of 16 ms (62.5 Hz) but 60 records a second.
   */
  function recordedTimes(n: number): Float64Array {
    const t = new Float64Array(n);
    const steps = [16, 15, 16];
    for (let k = 1; k < n; k++) t[k] = (t[k - 1] ?? 0) + ((k % 16 === 0 ? 31 : steps[k % 3]) ?? 16) / 1000;
    return t;
  }

  /** Records the port has sent once `ms` of (fake) time have passed since the start. */
  async function sentAfter(ms: number, timesS: Float64Array | undefined, speed = 1): Promise<{ sent: number; mean: number }> {
    let now = 0;
    const n = 2000;
    const port = new SimulatedPort({ bytes: new Uint8Array(n).fill(1), recordEnds: Uint32Array.from({ length: n }, (_, i) => i + 1), rateHz: 62.5, timesS, start: new Uint8Array(), stop: Uint8Array.of(3) }, speed, () => now);
    vi.useFakeTimers();
    try {
      await port.open({ baudRate: 115200 });
      for (let t = 0; t < ms; t += 15) { now = t + 15; vi.advanceTimersByTime(15); }
      const times = timesS ?? new Float64Array(0);
      return { sent: port.recordsSent, mean: times.length ? (n - 1) / ((times[n - 1] ?? 1) - (times[0] ?? 0)) : 0 };
    } finally {
      vi.useRealTimers();
      await port.close();
    }
  }

  it('sends records when their time stamps fall due: a 60 Hz recording replays at 60 Hz, not at its median step', async () => {
    const times = recordedTimes(2000);
    const { sent, mean } = await sentAfter(10_000, times);
    expect(mean).toBeGreaterThan(59.5);
    expect(mean).toBeLessThan(60.6);
    // Ten seconds of the recording's own clock: the records stamped within them (±1 tick).
    const expected = times.findIndex((t) => t > 10);
    expect(Math.abs(sent - expected)).toBeLessThanOrEqual(1);
    expect(sent / 10).toBeGreaterThan(59);
    expect(sent / 10).toBeLessThan(61);
    // Without time stamps the pace is the nominal rate (here the median step's 62.5 Hz).
    expect((await sentAfter(10_000, undefined)).sent).toBe(625);
    // At 2× the same records arrive in half the time.
    expect(Math.abs((await sentAfter(5_000, times, 2)).sent - expected)).toBeLessThanOrEqual(2);
  });
});
