// The annotation-set store over fake-indexeddb: the version-2 upgrade
// of a version-1 library, the reference set from a paired `_annot.txt`, and the checks of
// putAnnotationSet.
import 'fake-indexeddb/auto';
import { openDB } from 'idb';
import { describe, expect, it } from 'vitest';
import { LibraryStore, REFERENCE_SET, SetNameTaken, type AnnotationSet } from './db';
import { ConflictError } from './backup';
import { AnnotationEditor, STORED_HISTORY_STEPS } from '../model/annotation-edit';
import type { TrialEntry } from '../model/library';

let dbCount = 0;
const name = () => `annot-test-${++dbCount}`;
const summary = (nFrames: number) => ({
  meta: { setup: 'controlled' as const, objectId: 1, objectName: 'ball', graspId: 11, graspName: 'power sphere', subject: 4, trial: 4 },
  nFrames, durationS: nFrames / 60, rateHz: 60, droppedSamples: 0, rawCounts: false,
});
const REF = [{ startFrame: 0, endFrame: 4, label: '.rest' }, { startFrame: 4, endFrame: 10, label: '.grasp' }];
const entry = (id: string, nFrames: number, annotated: boolean): TrialEntry => ({
  id, summary: summary(nFrames), annotation: annotated ? { name: id.replace('.txt', '_annot.txt'), intervals: REF } : null, addedAt: 1,
});
const source = (id: string, text: string | null) => ({ id, trialText: 'x', annotation: text === null ? null : { name: id.replace('.txt', '_annot.txt'), text } });
const set = (trialId: string, setName: string, intervals = [{ startFrame: 0, endFrame: 10, label: '.rest' }], id = `${trialId}/${setName}`): AnnotationSet =>
  ({ id, trialId, name: setName, intervals, updatedAt: 5 });

describe('annotation sets in IndexedDB', () => {
  it('upgrades a version-1 library: each paired annotation becomes the reference set', async () => {
    const db = name();
    const v1 = await openDB(db, 1, {
      upgrade(d) {
        d.createObjectStore('trials', { keyPath: 'id' });
        d.createObjectStore('sources', { keyPath: 'id' });
        d.createObjectStore('settings');
      },
    });
    await v1.put('trials', entry('a.txt', 10, true));
    await v1.put('trials', entry('b.txt', 12, false));
    v1.close();
    const store = await LibraryStore.open(db);
    expect((await store.list()).length).toBe(2);
    const sets = await store.annotationSets('a.txt');
    expect(sets.map((s) => [s.name, s.intervals])).toEqual([[REFERENCE_SET, REF]]);
    expect(await store.annotationSets('b.txt')).toEqual([]);
    store.close();
  });

  it('makes the reference set from a new paired text, keeps edits when the same text comes again', async () => {
    const store = await LibraryStore.open(name());
    await store.put(entry('a.txt', 10, true), source('a.txt', '1 4 .rest\n5 10 .grasp'));
    const [ref] = await store.annotationSets('a.txt');
    expect(ref?.intervals).toEqual(REF);
    // An edit of the reference set survives re-adding the trial with the same annotation text.
    const edited = { ...(ref as AnnotationSet), intervals: [{ startFrame: 0, endFrame: 10, label: 'x' }] };
    await store.putAnnotationSet(edited);
    await store.put(entry('a.txt', 10, true), source('a.txt', '1 4 .rest\n5 10 .grasp'));
    expect((await store.annotationSets('a.txt'))[0]?.intervals).toEqual(edited.intervals);
    // A different text replaces it (same id).
    await store.put(entry('a.txt', 10, true), source('a.txt', '1 4 .rest\n5 10 .grasp\n'));
    const again = await store.annotationSets('a.txt');
    expect(again.map((s) => [s.id, s.intervals])).toEqual([[ref?.id, REF]]);
  });

  it('lists the reference first then by name, checks every put and writes all or nothing', async () => {
    const store = await LibraryStore.open(name());
    await store.put(entry('a.txt', 10, true), source('a.txt', 't'));
    await store.put(entry('b.txt', 10, false), source('b.txt', null));
    await store.putAnnotationSet(set('a.txt', 'zoe'));
    await store.putAnnotationSet(set('a.txt', 'anna'));
    expect((await store.annotationSets('a.txt')).map((s) => s.name)).toEqual([REFERENCE_SET, 'anna', 'zoe']);
    await expect(store.putAnnotationSet(set('nope.txt', 'x'))).rejects.toThrow(/not in the library/);
    await expect(store.putAnnotationSet(set('a.txt', 'gap', [{ startFrame: 0, endFrame: 9, label: 'a' }]))).rejects.toThrow(/tile its 10 frames/);
    await expect(store.putAnnotationSet(set('a.txt', 'anna', undefined, 'other-id'))).rejects.toThrow(/already has an annotation set named 'anna'/);
    // One bad set in a batch: nothing of the batch is written.
    await expect(store.putAnnotationSets([set('b.txt', 'ok'), set('b.txt', 'bad', [])])).rejects.toThrow();
    expect(await store.annotationSets('b.txt')).toEqual([]);
    await store.putAnnotationSets([set('b.txt', 'ok'), set('b.txt', 'ok2')]);
    expect((await store.allAnnotationSets()).map((s) => `${s.trialId}:${s.name}`)).toEqual(['a.txt:reference', 'a.txt:anna', 'a.txt:zoe', 'b.txt:ok', 'b.txt:ok2']);
    // Rename = put with the same id.
    await store.putAnnotationSet({ ...set('a.txt', 'zoe'), name: 'zed' });
    expect((await store.annotationSets('a.txt')).map((s) => s.name)).toEqual([REFERENCE_SET, 'anna', 'zed']);
    expect((await store.deleteAnnotationSet('a.txt/anna'))?.name).toBe('anna');
    expect(await store.deleteAnnotationSet('a.txt/anna')).toBeNull();
  });

  it('deletes a trial with its sets and an undo restores exactly them', async () => {
    const db = name();
    const store = await LibraryStore.open(db);
    await store.put(entry('a.txt', 10, true), source('a.txt', 't'));
    const edited = { ...((await store.annotationSets('a.txt'))[0] as AnnotationSet), intervals: [{ startFrame: 0, endFrame: 10, label: 'mine' }] };
    await store.putAnnotationSet(edited);
    await store.putAnnotationSet(set('a.txt', 'anna'));
    const removed = await store.delete('a.txt');
    expect(removed?.sets.length).toBe(2);
    expect(await store.allAnnotationSets()).toEqual([]);
    if (removed) await store.put(removed.entry, removed.source, removed.sets);
    store.close();
    const reopened = await LibraryStore.open(db);
    const back = await reopened.annotationSets('a.txt');
    expect(back.map((s) => [s.name, s.intervals[0]?.label])).toEqual([[REFERENCE_SET, 'mine'], ['anna', '.rest']]);
  });

  it('writes a set only over the version the tab read (two tabs): a stale write is refused and writes nothing', async () => {
    const db = name();
    const tabA = await LibraryStore.open(db), tabB = await LibraryStore.open(db);
    await tabA.put(entry('a.txt', 10, false), source('a.txt', null));
    const [v1] = await tabA.putAnnotationSets([set('a.txt', 'anna')], new Map([['a.txt/anna', undefined]]));
    // Both tabs read v1; A writes v2; B's write made on v1 is refused, A's stays.
    const [v2] = await tabA.putAnnotationSets([{ ...set('a.txt', 'anna'), intervals: [{ startFrame: 0, endFrame: 5, label: 'a' }, { startFrame: 5, endFrame: 10, label: 'b' }] }],
      new Map([['a.txt/anna', v1?.updatedAt]]));
    expect(v2 && v1 && v2.updatedAt > v1.updatedAt).toBe(true);
    await expect(tabB.putAnnotationSets([{ ...set('a.txt', 'anna'), intervals: [{ startFrame: 0, endFrame: 10, label: 'b-tab' }] }],
      new Map([['a.txt/anna', v1?.updatedAt]]))).rejects.toThrow(ConflictError);
    expect((await tabB.annotationSet('a.txt/anna'))?.intervals.map((x) => x.label)).toEqual(['a', 'b']);
    // A set deleted in one tab: the other's write on the old version is refused too; a new set's name taken in another tab is named.
    await tabA.deleteAnnotationSet('a.txt/anna');
    await expect(tabB.putAnnotationSets([set('a.txt', 'anna')], new Map([['a.txt/anna', v2?.updatedAt]]))).rejects.toThrow(ConflictError);
    expect(await tabB.annotationSets('a.txt')).toEqual([]);
    await tabA.putAnnotationSets([set('a.txt', 'zoe', undefined, 'id-a')], new Map([['id-a', undefined]]));
    await expect(tabB.putAnnotationSets([set('a.txt', 'zoe', undefined, 'id-b')], new Map([['id-b', undefined]]))).rejects.toThrow(SetNameTaken);
    tabA.close();
    tabB.close();
  });

  it(`keeps each set's undo history (the last ${STORED_HISTORY_STEPS} steps each way) across a reopen, and removes it with the set`, async () => {
    const db = name();
    const store = await LibraryStore.open(db);
    await store.put(entry('a.txt', 400, false), source('a.txt', null));
    const e = new AnnotationEditor([{ startFrame: 0, endFrame: 400, label: '.rest' }], 400);
    const states: string[] = [JSON.stringify(e.intervals)];
    for (let f = 1; f <= 250; f++) { e.boundaryAt(f); states.push(JSON.stringify(e.intervals)); }
    for (let k = 0; k < 20; k++) e.undo(); // 20 redo steps
    const s = { ...set('a.txt', 'anna', e.intervals.slice()), updatedAt: 1 };
    await store.putAnnotationSets([s], undefined, [{ id: s.id, trialId: 'a.txt', ...e.historyStacks() }]);
    store.close();

    const reopened = await LibraryStore.open(db);
    const [stored] = await reopened.annotationSets('a.txt');
    const [saved] = await reopened.annotationHistories('a.txt');
    expect(saved?.past.length).toBe(STORED_HISTORY_STEPS);
    expect(saved?.future.length).toBe(20);
    const back = new AnnotationEditor(stored?.intervals ?? [], 400, saved);
    expect(JSON.stringify(back.intervals)).toBe(states[230]);
    // Redo walks forward through the 20 undone states, undo back through the stored 200 (and no further).
    for (let k = 231; k <= 250; k++) { expect(back.redo()).toBe('redone'); expect(JSON.stringify(back.intervals)).toBe(states[k]); }
    expect(back.redo()).toBeNull();
    for (let k = 249; k >= 250 - STORED_HISTORY_STEPS - 20; k--) { expect(back.undo()).toBe('undone'); expect(JSON.stringify(back.intervals)).toBe(states[k]); }
    expect(back.undo()).toBeNull();
    // A stored state that does not fit the trial (its frame count changed) is dropped, not restored.
    const bad = new AnnotationEditor([{ startFrame: 0, endFrame: 400, label: '.rest' }], 400,
      { past: [{ intervals: [{ startFrame: 0, endFrame: 99, label: 'x' }], selection: null }], future: [] });
    expect(bad.canUndo).toBe(false);
    // Deleting the set (or its trial) removes its history.
    await reopened.deleteAnnotationSet(s.id);
    expect(await reopened.annotationHistories('a.txt')).toEqual([]);
    await reopened.putAnnotationSets([s], undefined, [{ id: s.id, trialId: 'a.txt', past: [], future: [] }]);
    await reopened.delete('a.txt');
    expect(await reopened.annotationHistories('a.txt')).toEqual([]);
    reopened.close();
  });
});
