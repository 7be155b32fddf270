// A library backup written by an older schema version (db v1, v2) is
// migrated on restore (hand-written old-format files), or refused with the version named.
import 'fake-indexeddb/auto';
import { describe, expect, it } from 'vitest';
import { LibraryStore } from './db';
import { restoreLibrary, RestoreError } from './backup';
import { BACKUP_STEPS, migrateBackup, type BackupStores } from './migrate';

let n = 0;
const fresh = () => LibraryStore.open(`migrate-${++n}-${Date.now()}`);
let ids = 0;
const ctx = { newId: () => `id-${++ids}`, now: 1_700_000_000_000 };

const meta = { setup: 'controlled', objectId: 1, objectName: 'ball', graspId: 11, graspName: 'power sphere', subject: 4, trial: 4 };
const summary = (nFrames: number) => ({ meta, nFrames, durationS: nFrames / 60, rateHz: 60, droppedSamples: 0, rawCounts: false });

/** A backup as the first release wrote it: schema 1 had trials, sources and settings only. */
const V1 = {
  format: 'handseg-library/1', schemaVersion: 1, exportedAt: '2026-11-01T10:00:00.000Z',
  stores: {
    settings: { keyPath: null, records: [{ key: 'palette', value: 'safe' }, { key: 'selectedId', value: 'a.txt' }] },
    sources: { keyPath: 'id', records: [
      { value: { id: 'a.txt', trialText: 'a text', annotation: { name: 'a_annot.txt', text: '1 10 .rest\n11 24 .grasp\n' } } },
      { value: { id: 'b.txt', trialText: 'b text', annotation: null } },
    ] },
    trials: { keyPath: 'id', records: [
      // Its paired annotation leaves frames 24–29 unlabelled: the reference set fills the gap.
      { value: { id: 'a.txt', addedAt: 1, summary: summary(30), annotation: { name: 'a_annot.txt', intervals: [
        { startFrame: 0, endFrame: 10, label: '.rest' }, { startFrame: 10, endFrame: 24, label: '.grasp' }] } } },
      { value: { id: 'b.txt', addedAt: 2, summary: summary(12), annotation: null } },
    ] },
  },
};

/** Schema 2 added the annotation sets (before the live-capture stores of schema 3). */
const V2 = {
  format: 'handseg-library/1', schemaVersion: 2, exportedAt: '2026-11-20T10:00:00.000Z',
  stores: {
    settings: { keyPath: null, records: [{ key: 'palette', value: 'paper' }] },
    sources: { keyPath: 'id', records: [{ value: { id: 'a.txt', trialText: 'a text', annotation: null } }] },
    trials: { keyPath: 'id', records: [{ value: { id: 'a.txt', addedAt: 1, summary: summary(20), annotation: null } }] },
    annotations: { keyPath: 'id', records: [
      { value: { id: 's1', trialId: 'a.txt', name: 'reference', intervals: [{ startFrame: 0, endFrame: 20, label: '.rest' }], updatedAt: 5 } },
      { value: { id: 's2', trialId: 'a.txt', name: 'anna', intervals: [{ startFrame: 0, endFrame: 8, label: '.rest' }, { startFrame: 8, endFrame: 20, label: '.grasp' }], updatedAt: 6 } },
    ] },
  },
};

async function count(store: LibraryStore, name: string): Promise<number> {
  const tx = store.connection.transaction(name, 'readonly');
  return new Promise((ok) => { const r = tx.objectStore(name).count(); r.onsuccess = () => ok(r.result); });
}

describe('restoring old backups', () => {
  it('a schema-1 file: paired annotations become reference sets, settings and texts restored, later stores empty', async () => {
    const s = await fresh();
    const out = await restoreLibrary(s.connection, 'v1.json', JSON.stringify(V1), ctx);
    expect(out.skipped).toEqual([]);
    expect((await s.list()).map((e) => e.id)).toEqual(['a.txt', 'b.txt']);
    expect((await s.source('a.txt'))?.annotation?.text).toBe('1 10 .rest\n11 24 .grasp\n');
    expect(await s.setting('palette')).toBe('safe');
    const sets = await s.annotationSets('a.txt');
    expect(sets).toHaveLength(1);
    expect(sets[0]?.name).toBe('reference');
    expect(sets[0]?.updatedAt).toBe(ctx.now);
    expect(sets[0]?.intervals.map((iv) => [iv.startFrame, iv.endFrame])).toEqual([[0, 10], [10, 24], [24, 30]]);
    expect(sets[0]?.intervals.slice(0, 2).map((iv) => iv.label)).toEqual(['.rest', '.grasp']);
    expect(await s.annotationSets('b.txt')).toEqual([]);
    expect(out.counts.annotations).toBe(1);
    for (const name of ['calibrations', 'liveRecordings', 'liveChunks', 'rawSidecars', 'annotationHistory']) expect(await count(s, name)).toBe(0);
    s.close();
  });

  it('a schema-2 file: its annotation sets are kept as they were', async () => {
    const s = await fresh();
    await restoreLibrary(s.connection, 'v2.json', JSON.stringify(V2), ctx);
    const sets = await s.annotationSets('a.txt');
    expect(sets.map((x) => [x.id, x.name, x.updatedAt])).toEqual([['s1', 'reference', 5], ['s2', 'anna', 6]]);
    expect(sets[1]?.intervals).toEqual(V2.stores.annotations.records[1]?.value.intervals);
    expect(await s.setting('palette')).toBe('paper');
    s.close();
  });

  it('a schema-1 file with an unreadable trial is refused with its version named; the library is unchanged', async () => {
    const s = await fresh();
    await restoreLibrary(s.connection, 'v2.json', JSON.stringify(V2), ctx);
    const bad = structuredClone(V1);
    (bad.stores.trials.records[1] as { value: unknown }).value = { id: 'b.txt', addedAt: 2 };
    const err = await restoreLibrary(s.connection, 'old.json', JSON.stringify(bad), ctx).catch((e: unknown) => e);
    expect(err).toBeInstanceOf(RestoreError);
    expect(String((err as Error).message)).toMatch(/^old\.json: written by library schema 1 and not restored, the library is unchanged: migrating library schema 1 to 2: a trial record has no id or frame count/);
    expect((await s.list()).map((e) => e.id)).toEqual(['a.txt']);
    expect((await s.annotationSets('a.txt')).map((x) => x.name)).toEqual(['reference', 'anna']);
    s.close();
  });

  it('a step no migration is known for is refused with both versions named', () => {
    const last = Math.max(...Object.keys(BACKUP_STEPS).map(Number));
    const stores: BackupStores = structuredClone(V2.stores);
    expect(() => migrateBackup(stores, 2, last + 1, ctx)).toThrow(`library schema ${last} cannot be migrated to ${last + 1} by this version of handseg`);
    // Every version up to the database's has a step (db.ts VERSION bumps must add one).
    for (let v = 2; v <= last; v++) expect(v in BACKUP_STEPS).toBe(true);
  });
});

describe('every schema version up to the database’s can be migrated to', () => {
  it('BACKUP_STEPS covers 2 … the current version', async () => {
    const s = await fresh();
    for (let v = 2; v <= s.connection.version; v++) expect(v in BACKUP_STEPS, `step to ${v}`).toBe(true);
    s.close();
  });
});
