// A worker that dies — an error event, or a trap / failed allocation in its
// WASM core reported as `fatal` — is replaced, what was asked of it rejects as crashed, and
// the user is told which jobs were lost. Fake workers for the three clients; the real core
// for the out-of-memory path (its own file: the trapped instance is not used again).
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { ComputeClient, ComputeError, jobLabel, restartNotice } from './client';
import { ClusterError, PortExecutor } from './cluster-pool';
import { LiveClient } from './live-client';
import { debugHook, fatalError, loadCoreSync } from '../wasm/core';

/** A stand-in for a module worker: records what is posted, lets the test answer. */
class FakeWorker {
  posted: unknown[] = [];
  terminated = false;
  onmessage: ((ev: MessageEvent) => void) | null = null;
  onerror: ((ev: ErrorEvent) => void) | null = null;
  onmessageerror: (() => void) | null = null;
  postMessage(msg: unknown): void { this.posted.push(msg); }
  terminate(): void { this.terminated = true; }
  answer(data: unknown): void { this.onmessage?.({ data } as MessageEvent); }
  fail(message: string): void { this.onerror?.({ message, preventDefault() {} } as ErrorEvent); }
}

function fakes(): { made: FakeWorker[]; factory: () => Worker } {
  const made: FakeWorker[] = [];
  return { made, factory: () => { const w = new FakeWorker(); made.push(w); return w as unknown as Worker; } };
}

describe('compute worker client', () => {
  it('a fatal report replaces the worker, rejects what was pending as crashed and names the lost jobs', async () => {
    const { made, factory } = fakes();
    const c = new ComputeClient(factory);
    const restarts: [string, string[]][] = [];
    c.onRestart = (m, lost) => restarts.push([m, lost]);
    const open = c.request('openTrial', { name: 'a.txt', text: '', annotation: null, wrist: 'full' });
    const seg = c.request('segment', { key: 'k', paramsJson: '{}' });
    made[0]?.answer({ kind: 'fatal', message: 'the WASM core stopped (unreachable)' });
    for (const p of [open, seg]) {
      const e = await p.catch((x: unknown) => x);
      expect(e).toBeInstanceOf(ComputeError);
      expect((e as ComputeError).crashed).toBe(true);
    }
    expect(made).toHaveLength(2);
    expect(made[0]?.terminated).toBe(true);
    expect(c.restarts).toBe(1);
    expect(restarts).toEqual([['the WASM core stopped (unreachable)', ['opening a.txt', 'segmenting the open trial']]]);
    // The new worker takes the next request.
    const v = c.request('hello', {});
    expect(made[1]?.posted).toHaveLength(1);
    made[1]?.answer({ id: (made[1]?.posted[0] as { id: number }).id, kind: 'result', result: { version: '1' } });
    expect(await v).toEqual({ version: '1' });
  });

  it('an error event does the same; nothing pending is said so', () => {
    const { made, factory } = fakes();
    const c = new ComputeClient(factory);
    let lost: string[] | null = null;
    c.onRestart = (_m, l) => { lost = l; };
    made[0]?.fail('Uncaught RangeError: Array buffer allocation failed');
    expect(lost).toEqual([]);
    expect(made).toHaveLength(2);
    expect(restartNotice('compute worker', 'x', [])).toBe('The compute worker stopped (x) and was restarted. No job was running.');
    expect(restartNotice('compute worker', 'x', ['a', 'b'], 't.txt')).toBe('The compute worker stopped (x) and was restarted. Lost: a; b (open trial t.txt).');
  });

  it('labels every job in words', () => {
    expect(jobLabel('analyseTrials', { trials: [{ name: 't.txt', text: '', references: [] }], methods: [], paramsJson: {} })).toBe('analysing t.txt');
    expect(jobLabel('analyseTrials', { trials: [], methods: [], paramsJson: {} })).toBe('analysing 0 trials');
    expect(jobLabel('hello', {})).toBe('hello');
  });
});

describe('clustering pool executor', () => {
  it('a fatal report rejects every pending request as crashed', async () => {
    const posted: unknown[] = [];
    const ex = new PortExecutor((m) => posted.push(m));
    const a = ex.call('summary', { scores: [] });
    ex.receive({ kind: 'fatal', message: 'the WASM core stopped (unreachable)' });
    const e = await a.catch((x: unknown) => x);
    expect(e).toBeInstanceOf(ClusterError);
    expect((e as ClusterError).crashed).toBe(true);
    expect((e as ClusterError).cancelled).toBe(false);
    expect((e as ClusterError).message).toBe('clustering worker: the WASM core stopped (unreachable)');
  });
});

describe('live worker client', () => {
  it('a dead live worker is replaced; the session is reported lost and its requests reject', async () => {
    const { made, factory } = fakes();
    const c = new LiveClient(factory);
    const crashes: [string, number][] = [];
    c.onCrash = (m, s) => crashes.push([m, s]);
    const session = c.start({ kind: 'cyber-glove' } as never, '{}', '{}');
    const means = c.rawMeans(0, 10);
    made[0]?.answer({ kind: 'fatal', message: 'out of memory' });
    await expect(means).rejects.toThrow('the live worker stopped (out of memory)');
    expect(crashes).toEqual([['out of memory', session]]);
    expect(c.session).toBe(-1);
    expect(c.restarts).toBe(1);
    expect(made).toHaveLength(2);
    c.start({ kind: 'cyber-glove' } as never, '{}', '{}');
    expect(made[1]?.posted).toHaveLength(1);
    made[1]?.fail('boom');
    expect(crashes[1]?.[0]).toBe('boom');
  });
});

describe('out of memory inside the WASM core (the real allocator)', () => {
  it('the debug hook reserves memory until the allocator fails; the trap reads as out of memory', () => {
    loadCoreSync(readFileSync(new URL('../wasm/pkg/handseg_bg.wasm', import.meta.url)));
    expect(fatalError(new Error('x'))).toBeNull();
    expect(fatalError(new RangeError('Invalid array length'))).toBeNull();
    expect(fatalError(new RangeError('WebAssembly.Memory.grow(): Maximum memory size exceeded'))).toMatch(/^out of memory/);
    debugHook(); // not armed: nothing happens
    (globalThis as { __handsegExhaustMemory?: unknown }).__handsegExhaustMemory = { chunkMib: 1024, maxChunks: 8 };
    const t0 = performance.now();
    let caught: unknown = null;
    try { debugHook(); } catch (e) { caught = e; }
    const ms = performance.now() - t0;
    expect(caught).toBeInstanceOf(WebAssembly.RuntimeError);
    const message = fatalError(caught);
    console.log(`    ${message} after ${ms.toFixed(0)} ms`);
    expect(message).toMatch(/^the WASM core stopped \(unreachable, out of memory: [\d,]+ MiB in use\)$/);
    expect('__handsegExhaustMemory' in globalThis).toBe(false);
    expect(ms).toBeLessThan(5000);
  });
});
