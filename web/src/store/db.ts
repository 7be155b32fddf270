// The trial library in IndexedDB. Two stores: `trials` holds what the list shows (small,
// read at start), `sources` the raw file texts (the source of truth, read when a trial is
// opened). Both are written in one transaction, so they never disagree. `annotations`
// (version 2) holds the named annotation sets of each trial (see AnnotationSet),
// `annotationHistory` (version 4) each set's undo/redo history, so undo survives a reload.
import { openDB, type DBSchema, type IDBPDatabase, type IDBPTransaction, type StoreNames } from 'idb';
import { isPartition, type HistoryStacks } from '../model/annotation-edit';
import type { TrialEntry } from '../model/library';
import { unwrap } from 'idb';
import { ConflictError, writeAll } from './backup';
import { markSources, newSetId, REFERENCE_NAME, referenceSetOf } from './migrate';
import type { Interval } from '../model/trial';

/**
 * One named annotation set of a trial (one per annotator; the paired `_annot.txt` becomes
 * the set named {@link REFERENCE_SET}). `intervals` is always an ordered partition of the
 * trial's frames: half-open 0-based `[startFrame, endFrame)`, the first starting at 0, each
 * starting where the previous ended, the last ending at the trial's frame count, every
 * label non-empty (`.rest`, `reaching`, `.grasp`, `retraction`, or free text).
 */
export interface AnnotationSet {
  /** Unique key (opaque; survives a rename). */
  id: string;
  /** The trial's library id (its file name). */
  trialId: string;
  /** Annotator / set name, unique within the trial. */
  name: string;
  intervals: Interval[];
  /** Last change, ms since the epoch. */
  updatedAt: number;
  /**
   * `file`: read from a file (the paired `_annot.txt`, an imported file): read-only in the
   * editor, an edit goes to a copy; `user` (or absent): made in the editor (version 5).
   */
  source?: 'file' | 'user';
}

/** True for a set read from a file: the editor never changes it (docs/workbench.md). */
export function isReadOnly(set: { source?: 'file' | 'user' }): boolean {
  return set.source === 'file';
}

/** A write that would change a set read from a file from the editor (see {@link isReadOnly}). */
export class ReadOnlySet extends Error {
  constructor(readonly setName: string) {
    super(`the annotation set '${setName}' was read from a file and is read-only`);
    this.name = 'ReadOnlySet';
  }
}

/** The undo/redo history of one annotation set, stored beside it (written with it, removed with it). */
export interface SetHistory extends HistoryStacks {
  /** The set's id. */
  id: string;
  trialId: string;
}

/** The name of the set made from a trial's paired GraspDB14 `_annot.txt`. */
export const REFERENCE_SET = REFERENCE_NAME;

/** A set write refused because another set of its trial has its name (e.g. one made in another tab). */
export class SetNameTaken extends Error {
  constructor(readonly trialId: string, readonly setName: string) {
    super(`${trialId} already has an annotation set named '${setName}'`);
    this.name = 'SetNameTaken';
  }
}

export { newSetId };

/** The raw texts of a trial and of its annotation, exactly as the files held them. */
export interface TrialSource {
  id: string;
  trialText: string;
  annotation: { name: string; text: string } | null;
}

/** A glove calibration saved per glove and person (the core's `Calibration` JSON, docs/gloves.md). */
export interface SavedCalibration {
  /** `<protocol id>|<glove>|<person>`. */
  key: string;
  protocolId: string;
  glove: string;
  person: string;
  json: string;
  savedAt: number;
}

/** A live recording in progress: its chunks are stored as they arrive, so a reload recovers it. */
export interface LiveRecording {
  id: string;
  /** The library name it will be saved under. */
  name: string;
  protocolId: string;
  /** The core's `glove::Protocol` JSON. */
  protocolJson: string;
  calibrationJson: string;
  paramsJson: string;
  rateHz: number;
  startedAt: number;
}

/** One stored chunk of received bytes of a recording, in arrival order (`seq`). */
export interface LiveChunk {
  recording: string;
  seq: number;
  /** Page receive time of the chunk (ms, performance clock). */
  hostTimeMs: number;
  bytes: Uint8Array;
}

/** The raw glove values kept beside a recorded trial (sidecar CSV) and how it was calibrated. */
export interface RawSidecar {
  id: string;
  /** `frame,device_time_s,status,<channels>` (the core's `raw_sidecar_csv`). */
  csv: string;
  protocolJson: string;
  calibrationJson: string;
}

interface Schema extends DBSchema {
  trials: { key: string; value: TrialEntry };
  sources: { key: string; value: TrialSource };
  settings: { key: string; value: unknown };
  annotations: { key: string; value: AnnotationSet; indexes: { trialId: string } };
  calibrations: { key: string; value: SavedCalibration };
  liveRecordings: { key: string; value: LiveRecording };
  liveChunks: { key: [string, number]; value: LiveChunk };
  rawSidecars: { key: string; value: RawSidecar };
  annotationHistory: { key: string; value: SetHistory; indexes: { trialId: string } };
}

/** Bump when the stores change shape (and migrate in `upgrade`, and backups in migrate.ts' `BACKUP_STEPS`). */
const VERSION = 5;

/** Sets sorted for display: the reference first, then by name. */
function sortSets(sets: AnnotationSet[]): AnnotationSet[] {
  return sets.sort((a, b) => Number(b.name === REFERENCE_SET) - Number(a.name === REFERENCE_SET) || (a.name < b.name ? -1 : a.name > b.name ? 1 : 0));
}

type AnyTx = IDBPTransaction<Schema, StoreNames<Schema>[], 'readwrite' | 'versionchange'>;

/** The reference set of `entry` made from its paired annotation (kept id when one exists), or null. */
async function referenceFrom(tx: AnyTx, entry: TrialEntry, now: number): Promise<AnnotationSet | null> {
  if (!entry.annotation) return null;
  const old = (await tx.objectStore('annotations').index('trialId').getAll(entry.id)).find((s) => s.name === REFERENCE_SET);
  return referenceSetOf(entry, old?.id ?? newSetId(), now);
}

export class LibraryStore {
  private constructor(private readonly db: IDBPDatabase<Schema>) {}

  /** Opens (creating on first use) the database `name`. */
  static async open(name = 'handseg'): Promise<LibraryStore> {
    const db = await openDB<Schema>(name, VERSION, {
      async upgrade(db, oldVersion, _newVersion, tx) {
        if (oldVersion < 1) {
          db.createObjectStore('trials', { keyPath: 'id' });
          db.createObjectStore('sources', { keyPath: 'id' });
          db.createObjectStore('settings');
        }
        if (oldVersion < 3) {
          // Live capture (created before the awaits of the v2 migration): calibrations, recordings in progress and their chunks, raw sidecars.
          db.createObjectStore('calibrations', { keyPath: 'key' });
          db.createObjectStore('liveRecordings', { keyPath: 'id' });
          db.createObjectStore('liveChunks', { keyPath: ['recording', 'seq'] });
          db.createObjectStore('rawSidecars', { keyPath: 'id' });
        }
        if (oldVersion < 4) {
          // Undo/redo histories of the annotation sets (created before the awaits of the v2 migration).
          db.createObjectStore('annotationHistory', { keyPath: 'id' }).createIndex('trialId', 'trialId');
        }
        if (oldVersion < 2) {
          // Annotation sets; every stored paired annotation becomes its trial's reference set.
          db.createObjectStore('annotations', { keyPath: 'id' }).createIndex('trialId', 'trialId');
          const now = Date.now();
          for (const entry of await tx.objectStore('trials').getAll()) {
            const set = await referenceFrom(tx as unknown as AnyTx, entry, now);
            if (set) await tx.objectStore('annotations').put(set);
          }
        }
        if (oldVersion < 5) {
          // Where each set came from: the paired reference read-only, an edited one kept as "reference (edited)".
          const annotations = tx.objectStore('annotations');
          const byTrial = new Map<string, AnnotationSet[]>();
          for (const s of await annotations.getAll()) byTrial.set(s.trialId, [...(byTrial.get(s.trialId) ?? []), s]);
          const now = Date.now();
          for (const [trialId, sets] of byTrial) {
            const entry = (await tx.objectStore('trials').get(trialId)) ?? null;
            for (const s of markSources(sets, entry, newSetId, now)) await annotations.put(s as AnnotationSet);
          }
        }
      },
    });
    return new LibraryStore(db);
  }

  /** Every trial entry, in key order. */
  list(): Promise<TrialEntry[]> {
    return this.db.getAll('trials');
  }

  /** The raw texts of trial `id`, or undefined. */
  source(id: string): Promise<TrialSource | undefined> {
    return this.db.get('sources', id);
  }

  /**
   * Adds or replaces a trial with its texts. A paired annotation whose text is new (or whose
   * trial has no reference set yet) (re)makes the trial's {@link REFERENCE_SET} set; the
   * other sets stay. With `sets` (an undone delete), exactly those sets are written instead.
   */
  async put(entry: TrialEntry, source: TrialSource, sets?: readonly AnnotationSet[]): Promise<void> {
    const tx = this.db.transaction(['trials', 'sources', 'annotations'], 'readwrite');
    const annotations = tx.objectStore('annotations');
    const writes: (() => Promise<unknown>)[] = [() => tx.objectStore('trials').put(entry), () => tx.objectStore('sources').put(source)];
    if (sets) for (const s of sets) writes.push(() => annotations.put(s));
    else if (source.annotation) {
      const old = await tx.objectStore('sources').get(entry.id);
      const hasRef = (await annotations.index('trialId').getAll(entry.id)).some((s) => s.name === REFERENCE_SET);
      if (!hasRef || old?.annotation?.text !== source.annotation.text) {
        const ref = await referenceFrom(tx as unknown as AnyTx, entry, Date.now());
        if (ref) writes.push(() => annotations.put(ref));
      }
    }
    await writeAll(tx, `trial ${entry.id}`, writes);
  }

  /** Removes trial `id` and its annotation sets; resolves with what was removed (for undo), or null. */
  async delete(id: string): Promise<{ entry: TrialEntry; source: TrialSource; sets: AnnotationSet[] } | null> {
    const tx = this.db.transaction(['trials', 'sources', 'annotations', 'annotationHistory'], 'readwrite');
    const annotations = tx.objectStore('annotations'), histories = tx.objectStore('annotationHistory');
    const [entry, source, sets, stacks] = await Promise.all([tx.objectStore('trials').get(id), tx.objectStore('sources').get(id),
      annotations.index('trialId').getAll(id), histories.index('trialId').getAllKeys(id)]);
    await Promise.all([tx.objectStore('trials').delete(id), tx.objectStore('sources').delete(id), ...sets.map((s) => annotations.delete(s.id)),
      ...stacks.map((k) => histories.delete(k)), tx.done]);
    return entry && source ? { entry, source, sets } : null;
  }

  // --- annotation sets ---------------------------------------------------------------

  /** The annotation sets of trial `trialId`: the reference first, then by name. */
  async annotationSets(trialId: string): Promise<AnnotationSet[]> {
    return sortSets(await this.db.getAllFromIndex('annotations', 'trialId', trialId));
  }

  /** Every annotation set of the library, by trial id, then as {@link LibraryStore.annotationSets}. */
  async allAnnotationSets(): Promise<AnnotationSet[]> {
    const all = sortSets(await this.db.getAll('annotations'));
    return all.sort((a, b) => (a.trialId < b.trialId ? -1 : a.trialId > b.trialId ? 1 : 0));
  }

  /**
   * Adds or replaces (by id) one set, written at once. Rejects, writing nothing, when its
   * trial is not in the library, its intervals are not a partition of the trial's frames, or
   * another set of the trial has its name.
   */
  async putAnnotationSet(set: AnnotationSet): Promise<void> {
    await this.putAnnotationSets([set]);
  }

  /**
   * Adds or replaces several sets in one transaction: all are written or none (see
   * putAnnotationSet). With `expected` (set id → the `updatedAt` this tab last read or wrote
   * of it; undefined for a set it made), a listed set is written only when the store still
   * holds that version — else it rejects with a {@link ConflictError} (another tab changed or
   * deleted it), writing nothing — and gets a fresh `updatedAt`, later than the one it
   * replaces. A name taken by another set of the trial rejects with {@link SetNameTaken}; a
   * set stored as read from a file is replaced only by one read from a file, else it rejects
   * with {@link ReadOnlySet} (the editor copies such a set instead of changing it).
   * `histories` (undo/redo of some of the sets) are written in the same transaction.
   * Resolves with the sets as written.
   */
  async putAnnotationSets(sets: readonly AnnotationSet[], expected?: ReadonlyMap<string, number | undefined>,
    histories: readonly SetHistory[] = []): Promise<AnnotationSet[]> {
    const tx = this.db.transaction(['trials', 'annotations', 'annotationHistory'], 'readwrite');
    const done = tx.done;
    const annotations = tx.objectStore('annotations');
    const written: AnnotationSet[] = [];
    try {
      for (const given of sets) {
        let set = given;
        const entry = await tx.objectStore('trials').get(set.trialId);
        if (!entry) throw new Error(`annotation set '${set.name}': trial ${set.trialId} is not in the library`);
        if (set.name.trim() === '') throw new Error(`annotation set of ${set.trialId}: the name is empty`);
        if (!isPartition(set.intervals, entry.summary.nFrames)) {
          throw new Error(`annotation set '${set.name}' of ${set.trialId}: the intervals do not tile its ${entry.summary.nFrames} frames`);
        }
        const current = await annotations.get(set.id);
        if (current && isReadOnly(current) && !isReadOnly(set)) throw new ReadOnlySet(current.name);
        if (expected?.has(set.id)) {
          if (current?.updatedAt !== expected.get(set.id)) throw new ConflictError(`The annotation set '${set.name}'`);
          set = { ...set, updatedAt: Math.max(Date.now(), (current?.updatedAt ?? 0) + 1) };
        }
        const clash = (await annotations.index('trialId').getAll(set.trialId)).find((s) => s.name === set.name && s.id !== set.id);
        if (clash) throw new SetNameTaken(set.trialId, set.name);
        await annotations.put(set);
        written.push(set);
      }
      for (const h of histories) await tx.objectStore('annotationHistory').put(h);
    } catch (e) {
      tx.abort();
      await done.catch(() => {});
      throw e;
    }
    await done;
    return written;
  }

  /** Set `id` as stored, or undefined. */
  annotationSet(id: string): Promise<AnnotationSet | undefined> {
    return this.db.get('annotations', id);
  }

  /** Removes set `id` and its history; resolves with the set (for undo), or null. */
  async deleteAnnotationSet(id: string): Promise<AnnotationSet | null> {
    const tx = this.db.transaction(['annotations', 'annotationHistory'], 'readwrite');
    const set = await tx.objectStore('annotations').get(id);
    await Promise.all([tx.objectStore('annotations').delete(id), tx.objectStore('annotationHistory').delete(id), tx.done]);
    return set ?? null;
  }

  /** The stored undo/redo histories of trial `trialId`'s sets. */
  annotationHistories(trialId: string): Promise<SetHistory[]> {
    return this.db.getAllFromIndex('annotationHistory', 'trialId', trialId);
  }

  /** A small setting, or undefined. */
  async setting<T>(key: string): Promise<T | undefined> {
    return (await this.db.get('settings', key)) as T | undefined;
  }

  /** Stores a small setting. */
  async setSetting(key: string, value: unknown): Promise<void> {
    await this.db.put('settings', value, key);
  }

  /** The raw connection, for operations over every store (backup, restore: store/backup.ts). */
  get connection(): IDBDatabase {
    return unwrap(this.db);
  }

  /** Saves a glove calibration (replacing the one of the same glove, person and protocol). */
  async putCalibration(c: SavedCalibration): Promise<void> {
    await this.db.put('calibrations', c);
  }

  /** Every saved calibration, by key. */
  calibrations(): Promise<SavedCalibration[]> {
    return this.db.getAll('calibrations');
  }

  /** Registers a recording in progress (its chunks follow with {@link LibraryStore.putChunks}). */
  async putRecording(r: LiveRecording): Promise<void> {
    await this.db.put('liveRecordings', r);
  }

  /** Appends received chunks of a recording (one transaction). */
  async putChunks(chunks: readonly LiveChunk[]): Promise<void> {
    if (chunks.length === 0) return;
    const tx = this.db.transaction('liveChunks', 'readwrite');
    await Promise.all([...chunks.map((c) => tx.store.put(c)), tx.done]);
  }

  /** Recordings still in progress (interrupted by a reload or a crash when found at start). */
  recordings(): Promise<LiveRecording[]> {
    return this.db.getAll('liveRecordings');
  }

  /** The stored chunks of recording `id`, in arrival order. */
  chunks(id: string): Promise<LiveChunk[]> {
    return this.db.getAll('liveChunks', IDBKeyRange.bound([id, 0], [id, Number.MAX_SAFE_INTEGER]));
  }

  /**
   * Ends recording `id`: its trial goes into the library with its raw sidecar, and the
   * recording and its chunks are removed — all in one transaction.
   */
  async completeRecording(id: string, entry: TrialEntry | null, source: TrialSource | null, sidecar: RawSidecar | null): Promise<void> {
    const tx = this.db.transaction(['trials', 'sources', 'rawSidecars', 'liveRecordings', 'liveChunks'], 'readwrite');
    const work: Promise<unknown>[] = [
      tx.objectStore('liveRecordings').delete(id),
      tx.objectStore('liveChunks').delete(IDBKeyRange.bound([id, 0], [id, Number.MAX_SAFE_INTEGER])),
    ];
    if (entry && source) work.push(tx.objectStore('trials').put(entry), tx.objectStore('sources').put(source));
    if (sidecar) work.push(tx.objectStore('rawSidecars').put(sidecar));
    await Promise.all([...work, tx.done]);
  }

  /** The raw sidecar of trial `id`, or undefined. */
  rawSidecar(id: string): Promise<RawSidecar | undefined> {
    return this.db.get('rawSidecars', id);
  }

  /** Closes the connection. */
  close(): void {
    this.db.close();
  }
}
