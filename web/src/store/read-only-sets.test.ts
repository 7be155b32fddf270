// Sets read from a file are read-only (schema 5): the upgrade of a version-4 library and the
// migration of a version-4 backup keep an edited reference as "reference (edited)" and make
// the reference again from the paired annotation; the store refuses an editor's write over a
// file set.
import 'fake-indexeddb/auto';
import { openDB } from 'idb';
import { describe, expect, it } from 'vitest';
import { isReadOnly, LibraryStore, ReadOnlySet, REFERENCE_SET, type AnnotationSet } from './db';
import { restoreLibrary } from './backup';
import { markSources } from './migrate';
import type { TrialEntry } from '../model/library';

let dbCount = 0;
const name = () => `readonly-test-${++dbCount}-${Date.now()}`;
const summary = (nFrames: number) => ({
  meta: { setup: 'controlled' as const, objectId: 1, objectName: 'ball', graspId: 11, graspName: 'power sphere', subject: 4, trial: 4 },
  nFrames, durationS: nFrames / 60, rateHz: 60, droppedSamples: 0, rawCounts: false,
});
const REF = [{ startFrame: 0, endFrame: 4, label: '.rest' }, { startFrame: 4, endFrame: 10, label: '.grasp' }];
const EDITED = [{ startFrame: 0, endFrame: 6, label: '.rest' }, { startFrame: 6, endFrame: 10, label: '.grasp' }];
const entry = (id: string, annotated: boolean): TrialEntry => ({
  id, summary: summary(10), annotation: annotated ? { name: id.replace('.txt', '_annot.txt'), intervals: REF } : null, addedAt: 1,
});
const old = (id: string, trialId: string, setName: string, intervals = REF) => ({ id, trialId, name: setName, intervals, updatedAt: 5 });
let ids = 0;
const newId = () => `new-${++ids}`;

/** A version-4 library (the stores as db.ts made them then) holding `trials` and `sets`. */
async function v4Library(db: string, trials: TrialEntry[], sets: object[], histories: object[] = []): Promise<void> {
  const v4 = await openDB(db, 4, {
    upgrade(d) {
      d.createObjectStore('trials', { keyPath: 'id' });
      d.createObjectStore('sources', { keyPath: 'id' });
      d.createObjectStore('settings');
      d.createObjectStore('calibrations', { keyPath: 'key' });
      d.createObjectStore('liveRecordings', { keyPath: 'id' });
      d.createObjectStore('liveChunks', { keyPath: ['recording', 'seq'] });
      d.createObjectStore('rawSidecars', { keyPath: 'id' });
      d.createObjectStore('annotationHistory', { keyPath: 'id' }).createIndex('trialId', 'trialId');
      d.createObjectStore('annotations', { keyPath: 'id' }).createIndex('trialId', 'trialId');
    },
  });
  for (const t of trials) await v4.put('trials', t);
  for (const s of sets) await v4.put('annotations', s);
  for (const x of histories) await v4.put('annotationHistory', x);
  v4.close();
}

const view = (sets: AnnotationSet[]) => sets.map((s) => [s.name, s.source, s.intervals[1]?.startFrame]);

describe('sets read from a file are read-only', () => {
  it('markSources: an unedited reference becomes read-only, an edited one a user copy (same id) beside a new reference', () => {
    const sets = markSources([old('r', 'a.txt', REFERENCE_SET, EDITED), old('x', 'a.txt', 'anna')], entry('a.txt', true), newId, 7);
    expect(sets.map((s) => [s.id, s.name, s.source, s.intervals])).toEqual([
      ['r', 'reference (edited)', 'user', EDITED], ['new-1', REFERENCE_SET, 'file', REF], ['x', 'anna', 'user', REF]]);
    expect(markSources([old('r', 'a.txt', REFERENCE_SET)], entry('a.txt', true), newId, 7).map((s) => [s.id, s.source])).toEqual([['r', 'file']]);
    // A trial without its paired annotation: a set named reference is the user's; marked sets stay as they are.
    expect(markSources([old('r', 'a.txt', REFERENCE_SET, EDITED)], entry('a.txt', false), newId, 7)[0]?.source).toBe('user');
    const marked = { ...old('f', 'a.txt', 'imported', EDITED), source: 'file' as const };
    expect(markSources([marked], entry('a.txt', true), newId, 7)).toEqual([marked]);
    // The copy's name never clashes with a set the trial already has.
    const clash = markSources([old('r', 'a.txt', REFERENCE_SET, EDITED), old('y', 'a.txt', 'reference (edited)')], entry('a.txt', true), newId, 7);
    expect(clash.map((s) => s.name)).toEqual(['reference (edited) 2', REFERENCE_SET, 'reference (edited)']);
  });

  it('upgrades a version-4 library: the edited reference is kept as "reference (edited)" with its history, the reference is the file again', async () => {
    const db = name();
    await v4Library(db, [entry('a.txt', true), entry('b.txt', true)],
      [old('ra', 'a.txt', REFERENCE_SET, EDITED), old('rb', 'b.txt', REFERENCE_SET), old('anna', 'b.txt', 'anna', EDITED)],
      [{ id: 'ra', trialId: 'a.txt', past: [{ intervals: REF, selection: null }], future: [] }]);
    const store = await LibraryStore.open(db);
    const a = await store.annotationSets('a.txt');
    expect(view(a)).toEqual([[REFERENCE_SET, 'file', 4], ['reference (edited)', 'user', 6]]);
    expect(a[1]?.id).toBe('ra');
    expect((await store.annotationHistories('a.txt')).map((x) => x.id)).toEqual(['ra']);
    expect(view(await store.annotationSets('b.txt'))).toEqual([[REFERENCE_SET, 'file', 4], ['anna', 'user', 6]]);
    store.close();
  });

  it('refuses an editor write over a file set, writing nothing; a file set may be replaced by another import', async () => {
    const store = await LibraryStore.open(name());
    await store.put(entry('a.txt', true), { id: 'a.txt', trialText: 'x', annotation: { name: 'a_annot.txt', text: '1 4 .rest\n5 10 .grasp' } });
    const [ref] = await store.annotationSets('a.txt');
    expect(ref && isReadOnly(ref)).toBe(true);
    if (!ref) return;
    const err = await store.putAnnotationSets([{ ...ref, intervals: EDITED, source: 'user' }], new Map([[ref.id, ref.updatedAt]])).catch((e: unknown) => e);
    expect(err).toBeInstanceOf(ReadOnlySet);
    expect((await store.annotationSet(ref.id))?.intervals).toEqual(REF);
    await store.putAnnotationSets([{ ...ref, intervals: EDITED, source: 'file' }]);
    expect((await store.annotationSet(ref.id))?.intervals).toEqual(EDITED);
    store.close();
  });

  it('restores a version-4 backup the same way', async () => {
    const file = {
      format: 'handseg-library/1', schemaVersion: 4, exportedAt: '2026-12-01T10:00:00.000Z',
      stores: {
        settings: { keyPath: null, records: [] },
        sources: { keyPath: 'id', records: [{ value: { id: 'a.txt', trialText: 'x', annotation: { name: 'a_annot.txt', text: '1 4 .rest\n5 10 .grasp' } } }] },
        trials: { keyPath: 'id', records: [{ value: entry('a.txt', true) }] },
        annotations: { keyPath: 'id', records: [{ value: old('ra', 'a.txt', REFERENCE_SET, EDITED) }, { value: old('z', 'a.txt', 'zoe') }] },
        annotationHistory: { keyPath: 'id', records: [] },
      },
    };
    const store = await LibraryStore.open(name());
    await restoreLibrary(store.connection, 'v4.json', JSON.stringify(file), { newId, now: 9 });
    expect(view(await store.annotationSets('a.txt'))).toEqual([[REFERENCE_SET, 'file', 4], ['reference (edited)', 'user', 6], ['zoe', 'user', 4]]);
    store.close();
  });
});
