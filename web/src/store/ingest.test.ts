import 'fake-indexeddb/auto';
import { describe, expect, it } from 'vitest';
import { ingest, toReaderError, type Readers } from './ingest';
import { LibraryStore } from './db';
import type { Interval, TrialSummary } from '../model/trial';

/** Readers standing in for the worker: a "trial" is lines of numbers; "BAD" on a line is an error there. */
const readers: Readers = {
  async summarizeTrial(name, text) {
    const lines = text.split('\n').filter(Boolean);
    const bad = lines.findIndex((l) => l.includes('BAD'));
    if (bad >= 0) throw { error: { file: name, line: bad + 1, message: 'not a number' } };
    return {
      meta: { setup: 'controlled', objectId: 1, objectName: 'ball', graspId: 11, graspName: 'power sphere', subject: 4, trial: 4 },
      nFrames: lines.length, durationS: lines.length / 60, rateHz: 60, droppedSamples: 0, rawCounts: false,
    } satisfies TrialSummary;
  },
  async parseAnnotation(name, text, nFrames): Promise<Interval[]> {
    const [s, e] = text.split(' ').map(Number);
    if (!(e !== undefined && s !== undefined && e <= nFrames)) throw { error: { file: name, line: 1, message: `end ${e} beyond ${nFrames} frames` } };
    return [{ startFrame: s - 1, endFrame: e, label: '.rest' }];
  },
};

let dbCount = 0;
const fresh = () => LibraryStore.open(`test-${++dbCount}`);
const trial = (n: number) => Array.from({ length: n }, (_, i) => String(i)).join('\n');

describe('ingest', () => {
  it('stores trials with their texts and pairs an annotation in the same batch', async () => {
    const store = await fresh();
    const r = await ingest([{ name: 'a_annot.txt', text: '1 3' }, { name: 'a.txt', text: trial(5) }, { name: 'b.txt', text: trial(2) }], store, readers);
    expect(r.errors).toEqual([]);
    expect(r.stored.sort()).toEqual(['a.txt', 'b.txt']);
    expect(r.annotated).toEqual(['a.txt']);
    const a = (await store.list()).find((e) => e.id === 'a.txt');
    expect(a?.summary.nFrames).toBe(5);
    expect(a?.annotation).toEqual({ name: 'a_annot.txt', intervals: [{ startFrame: 0, endFrame: 3, label: '.rest' }] });
    expect((await store.source('a.txt'))?.annotation).toEqual({ name: 'a_annot.txt', text: '1 3' });
    expect((await store.source('b.txt'))?.trialText).toBe(trial(2));
  });

  it('keeps the good files of a batch when one fails, and reports file and line', async () => {
    const store = await fresh();
    const r = await ingest([{ name: 'bad.txt', text: '1\n2\nBAD\n' }, { name: 'bad_annot.txt', text: '1 2' }, { name: 'good.txt', text: trial(4) }], store, readers);
    expect(r.stored).toEqual(['good.txt']);
    expect(r.errors).toEqual([
      { file: 'bad.txt', line: 3, message: 'not a number' },
      { file: 'bad_annot.txt', line: null, message: 'not paired: its trial bad.txt could not be read' },
    ]);
    expect((await store.list()).map((e) => e.id)).toEqual(['good.txt']);
  });

  it('pairs an annotation that arrives in a later batch', async () => {
    const store = await fresh();
    await ingest([{ name: 'a.txt', text: trial(5) }], store, readers);
    const r = await ingest([{ name: 'a_annot.txt', text: '2 5' }], store, readers);
    expect(r).toEqual({ stored: ['a.txt'], annotated: ['a.txt'], errors: [] });
    expect((await store.list())[0]?.annotation?.intervals).toEqual([{ startFrame: 1, endFrame: 5, label: '.rest' }]);
  });

  it('rejects an annotation that does not fit, leaving the trial unannotated', async () => {
    const store = await fresh();
    await ingest([{ name: 'a.txt', text: trial(5) }], store, readers);
    const r = await ingest([{ name: 'a_annot.txt', text: '1 9' }, { name: 'x_annot.txt', text: '1 2' }], store, readers);
    expect(r.errors.map((e) => e.file)).toEqual(['x_annot.txt', 'a_annot.txt']);
    expect(r.errors[1]?.line).toBe(1);
    expect((await store.list())[0]?.annotation).toBeNull();
  });

  it('keeps a stored annotation when its trial is re-added, and drops it when it no longer fits', async () => {
    const store = await fresh();
    await ingest([{ name: 'a.txt', text: trial(5) }, { name: 'a_annot.txt', text: '1 5' }], store, readers);
    const same = await ingest([{ name: 'a.txt', text: trial(6) }], store, readers);
    expect(same.errors).toEqual([]);
    expect((await store.list())[0]?.annotation?.name).toBe('a_annot.txt');
    const shorter = await ingest([{ name: 'a.txt', text: trial(3) }], store, readers);
    expect(shorter.errors[0]?.message).toContain('no longer fits');
    const [e] = await store.list();
    expect(e?.summary.nFrames).toBe(3);
    expect(e?.annotation).toBeNull();
    expect((await store.source('a.txt'))?.annotation).toBeNull();
  });

  it('reports progress per file', async () => {
    const store = await fresh();
    const seen: string[] = [];
    await ingest([{ name: 'a.txt', text: trial(2) }, { name: 'a_annot.txt', text: '1 2' }], store, readers, (d, t) => seen.push(`${d}/${t}`));
    expect(seen).toEqual(['1/2', '2/2']);
  });
});

describe('LibraryStore', () => {
  it('deletes and restores (undo) a trial with its source', async () => {
    const store = await fresh();
    await ingest([{ name: 'a.txt', text: trial(2) }], store, readers);
    const removed = await store.delete('a.txt');
    expect(await store.list()).toEqual([]);
    expect(await store.source('a.txt')).toBeUndefined();
    expect(removed?.entry.id).toBe('a.txt');
    if (removed) await store.put(removed.entry, removed.source);
    expect((await store.list()).map((e) => e.id)).toEqual(['a.txt']);
    expect(await store.delete('nope')).toBeNull();
  });
  it('survives reopening (a reload)', async () => {
    const store = await LibraryStore.open('persist');
    await ingest([{ name: 'a.txt', text: trial(2) }], store, readers);
    await store.setSetting('demoSeeded', true);
    store.close();
    const again = await LibraryStore.open('persist');
    expect((await again.list()).map((e) => e.id)).toEqual(['a.txt']);
    expect(await again.setting('demoSeeded')).toBe(true);
  });
});

describe('toReaderError', () => {
  it('unwraps a carried reader error or wraps a plain one', () => {
    expect(toReaderError('f', { error: { file: 'g', line: 2, message: 'm' } })).toEqual({ file: 'g', line: 2, message: 'm' });
    expect(toReaderError('f', new Error('boom'))).toEqual({ file: 'f', line: null, message: 'boom' });
  });
});
