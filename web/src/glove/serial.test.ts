import { describe, expect, it } from 'vitest';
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
