// Whole-library export and restore over every object store, no partial
// writes on a full disk or a bad file, tab-to-tab notices, conflict checks, and schema
// migration from version 1 (fake-indexeddb).
import 'fake-indexeddb/auto';
import { afterEach, describe, expect, it, vi } from 'vitest';
import { LibraryStore } from './db';
import {
  BACKUP_FORMAT, ConflictError, LibraryChannel, RestoreError, StorageFullError, decodeValue, encodeValue, exportLibrary,
  putIfUnchanged, restoreLibrary,
} from './backup';
import { ingest, type Readers } from './ingest';
import type { TrialEntry } from '../model/library';

let n = 0;
const fresh = () => LibraryStore.open(`backup-${++n}-${Date.now()}`);

function entry(id: string, nFrames: number): TrialEntry {
  return {
    id, addedAt: 1000 + nFrames, annotation: null,
    summary: { meta: { setup: 'controlled', objectId: 1, objectName: 'ball', graspId: 11, graspName: 'power sphere', subject: 4, trial: 4 },
      nFrames, durationS: nFrames / 60, rateHz: 60, droppedSamples: 0, rawCounts: false },
  } as TrialEntry;
}

/** A GraspDB14-sized trial text: `frames` lines of 30 numbers (≈ 230 bytes a line). */
const bigText = (frames: number) => Array.from({ length: frames }, (_, i) => `2014 09 15 08 02 ${(i / 60).toFixed(5)} 1 ${'-0.12345 '.repeat(23)}`).join('\n');

async function snapshot(store: LibraryStore): Promise<Record<string, unknown[]>> {
  const db = store.connection;
  const out: Record<string, unknown[]> = {};
  for (const name of [...db.objectStoreNames].sort()) {
    const tx = db.transaction(name, 'readonly');
    out[name] = await new Promise((ok) => { const r = tx.objectStore(name).getAll(); r.onsuccess = () => ok(r.result); });
  }
  return out;
}

afterEach(() => vi.restoreAllMocks());

describe('library backup', () => {
  it('exports every store (keyed and out-of-line, binary values, a long trial) and restores it exactly', async () => {
    const a = await fresh();
    const text = bigText(20_000); // a 5.5-minute trial: ≈ 5 MB of text
    await a.put(entry("long.txt", 20_000), { id: 'long.txt', trialText: text, annotation: { name: 'long_annot.txt', text: '1 10 .rest\n' } });
    await a.put(entry('b.txt', 5), { id: 'b.txt', trialText: 'x', annotation: null });
    await a.setSetting('palette', 'safe');
    await a.setSetting('bytes', new Uint8Array([0, 1, 254, 255]));
    const { blob, summary } = await exportLibrary(a.connection, () => new Date('2026-12-13T00:00:00Z'));
    expect(summary.counts.trials).toBe(2);
    expect(summary.counts.sources).toBe(2);
    expect(summary.counts.settings).toBe(2);
    // Every store of the schema is in the file, whatever the schema version adds.
    expect(Object.keys(summary.counts).sort()).toEqual([...a.connection.objectStoreNames].sort());
    expect(summary.bytes).toBeGreaterThan(text.length);
    const fileText = await blob.text();
    const doc = JSON.parse(fileText);
    expect(doc.format).toBe(BACKUP_FORMAT);
    expect(doc.schemaVersion).toBe(a.connection.version);

    const b = await fresh();
    await b.put(entry('stale.txt', 3), { id: 'stale.txt', trialText: 'old', annotation: null });
    const r = await restoreLibrary(b.connection, 'lib.json', fileText);
    expect(r.skipped).toEqual([]);
    expect(r.counts.trials).toBe(2);
    expect(await snapshot(b)).toEqual(await snapshot(a));
    expect((await b.source('long.txt'))?.trialText).toBe(text);
    expect(await b.setting('bytes')).toEqual(new Uint8Array([0, 1, 254, 255]));
    expect(await b.source('stale.txt')).toBeUndefined();
  }, 60_000);

  it('refuses a bad file and leaves the library unchanged (one transaction)', async () => {
    const s = await fresh();
    await s.put(entry('keep.txt', 4), { id: 'keep.txt', trialText: 'k', annotation: null });
    const before = await snapshot(s);
    const good = await (await exportLibrary(s.connection)).blob.text();
    await expect(restoreLibrary(s.connection, 'x.json', '{not json')).rejects.toThrow(/x\.json: not JSON/);
    await expect(restoreLibrary(s.connection, 'x.json', '{"format":"other"}')).rejects.toThrow(/not a handseg library file/);
    const newer = JSON.stringify({ ...JSON.parse(good), schemaVersion: 99 });
    await expect(restoreLibrary(s.connection, 'x.json', newer)).rejects.toThrow(/newer handseg/);
    // A record without its key fails mid-way: nothing of the file is written, nothing is cleared.
    const broken = JSON.parse(good);
    broken.stores.trials.records.push({ value: { noId: true } });
    await expect(restoreLibrary(s.connection, 'x.json', JSON.stringify(broken))).rejects.toThrow(RestoreError);
    expect(await snapshot(s)).toEqual(before);
  });

  it('a full disk (QuotaExceededError) gives a message and writes nothing', async () => {
    const s = await fresh();
    await s.put(entry('keep.txt', 4), { id: 'keep.txt', trialText: 'k', annotation: null });
    const before = await snapshot(s);
    const file = await (await exportLibrary(s.connection)).blob.text();
    const doc = JSON.parse(file);
    doc.stores.trials.records.push({ value: { ...entry('new.txt', 9) } });
    doc.stores.sources.records.push({ value: { id: 'new.txt', trialText: 'n', annotation: null } });
    const put = IDBObjectStore.prototype.put;
    let calls = 0;
    vi.spyOn(IDBObjectStore.prototype, 'put').mockImplementation(function (this: IDBObjectStore, ...args: [unknown, IDBValidKey?]) {
      if (++calls === 3) throw new DOMException('quota', 'QuotaExceededError');
      return put.apply(this, args);
    });
    await expect(restoreLibrary(s.connection, 'lib.json', JSON.stringify(doc))).rejects.toThrow(StorageFullError);
    vi.restoreAllMocks();
    expect(await snapshot(s)).toEqual(before);

    // Ingest reports the full disk per trial and stores none of that trial.
    const readers: Readers = {
      summarizeTrial: async (name) => entry(name, 2).summary,
      parseAnnotation: async () => [],
    };
    calls = 0;
    vi.spyOn(IDBObjectStore.prototype, 'put').mockImplementation(function (this: IDBObjectStore, ...args: [unknown, IDBValidKey?]) {
      if (++calls === 2) throw new DOMException('quota', 'QuotaExceededError');
      return put.apply(this, args);
    });
    const r = await ingest([{ name: 'full.txt', text: '1\n2' }], s, readers);
    vi.restoreAllMocks();
    expect(r.stored).toEqual([]);
    expect(r.errors[0]?.message).toMatch(/storage for this site is full/);
    expect(await snapshot(s)).toEqual(before);
  });

  it('encodes binary values losslessly', () => {
    const v = { a: new Float64Array([1.5, -0, NaN]), b: [new Uint8Array([7]), new Int16Array([-2, 3])], c: new Uint8Array(40_000).map((_, i) => i % 251).buffer };
    const back = decodeValue(JSON.parse(JSON.stringify(encodeValue(v)))) as typeof v;
    expect(back.a).toEqual(v.a);
    expect(back.b).toEqual(v.b);
    expect(Buffer.from(back.c).equals(Buffer.from(v.c))).toBe(true);
  });
});

describe('two tabs', () => {
  it('tell each other about changes, never themselves', async () => {
    const one = new LibraryChannel('t-chan'), two = new LibraryChannel('t-chan');
    const seen: string[][] = [], own: string[][] = [];
    two.onChange = (c) => seen.push(c.stores);
    one.onChange = (c) => own.push(c.stores);
    one.changed(['trials', 'sources']);
    await new Promise((r) => setTimeout(r, 50));
    expect(seen).toEqual([['trials', 'sources']]);
    expect(own).toEqual([]);
    one.close(); two.close();
  });

  it('refuse a write over a record another tab changed since it was read', async () => {
    const s = await fresh();
    const db = s.connection;
    const v1 = await putIfUnchanged<{ text: string }>(db, 'settings', 'note', { text: 'a' }, undefined, 'the note', 100);
    // Tab A and tab B both read v1; B saves first; A's save is refused.
    const b = await putIfUnchanged<{ text: string }>(db, 'settings', 'note', { text: 'from B' }, v1.updatedAt, 'the note', 200);
    await expect(putIfUnchanged<{ text: string }>(db, 'settings', 'note', { text: 'from A' }, v1.updatedAt, 'the note', 300)).rejects.toThrow(ConflictError);
    expect(await s.setting('note')).toEqual(b);
    await expect(putIfUnchanged<{ text: string }>(db, 'settings', 'other', { text: 'x' }, 5, 'x', 1)).rejects.toThrow(/changed in another tab/);
  });
});

describe('schema migration', () => {
  it('opens a version-1 library made by the first release and keeps its data', async () => {
    const name = `v1-${Date.now()}`;
    await new Promise<void>((ok, fail) => {
      const r = indexedDB.open(name, 1);
      r.onupgradeneeded = () => {
        const db = r.result;
        db.createObjectStore('trials', { keyPath: 'id' }).put(entry('old.txt', 7));
        db.createObjectStore('sources', { keyPath: 'id' }).put({ id: 'old.txt', trialText: 'seven', annotation: { name: 'old_annot.txt', text: '1 7 .rest\n' } });
        db.createObjectStore('settings').put('safe', 'palette');
      };
      r.onsuccess = () => { r.result.close(); ok(); };
      r.onerror = () => fail(r.error);
    });
    const s = await LibraryStore.open(name);
    expect(s.connection.version).toBeGreaterThanOrEqual(1);
    expect((await s.list()).map((e) => e.id)).toEqual(['old.txt']);
    expect((await s.source('old.txt'))?.trialText).toBe('seven');
    expect(await s.setting('palette')).toBe('safe');
    for (const store of ['trials', 'sources', 'settings']) expect([...s.connection.objectStoreNames]).toContain(store);
    // And a v1 backup restores into the current schema.
    const file = await (await exportLibrary(s.connection)).blob.text();
    const doc = JSON.parse(file);
    doc.schemaVersion = 1;
    const t = await fresh();
    await restoreLibrary(t.connection, 'v1.json', JSON.stringify(doc));
    expect((await t.source('old.txt'))?.annotation?.text).toBe('1 7 .rest\n');
    s.close();
  });
});
