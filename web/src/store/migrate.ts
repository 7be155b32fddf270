// Migration of library backups written by an older schema version. The
// database migrates itself in `db.ts`' upgrade; a backup file is restored into the current
// stores, so what an upgrade derives from old records must be derived here too, one schema
// step at a time. A step this file does not know is refused with the versions named.
import { toPartition } from '../model/annotation-edit';
import type { TrialEntry } from '../model/library';

/** An annotation set as `db.ts` stores it (store `annotations`, schema ≥ 2). */
export interface StoredSet {
  id: string;
  trialId: string;
  name: string;
  intervals: { startFrame: number; endFrame: number; label: string }[];
  updatedAt: number;
}

/** A new opaque annotation set id. */
export function newSetId(): string {
  return globalThis.crypto?.randomUUID?.() ?? `set-${Date.now().toString(36)}-${Math.random().toString(36).slice(2)}`;
}

/** The set name of a trial's paired `_annot.txt` (db.ts `REFERENCE_SET`). */
export const REFERENCE_NAME = 'reference';

/** The reference set of `entry` (made from its paired annotation), or null when it has none. */
export function referenceSetOf(entry: TrialEntry, id: string, now: number): StoredSet | null {
  if (!entry.annotation) return null;
  return { id, trialId: entry.id, name: REFERENCE_NAME, intervals: toPartition(entry.annotation.intervals, entry.summary.nFrames), updatedAt: now };
}

/** The stores of a backup file: records as the file holds them (values still encoded). */
export type BackupStores = Record<string, { keyPath: string | string[] | null; records: { key?: unknown; value: unknown }[] }>;

/** What a migration step needs besides the stores. */
export interface MigrationContext {
  /** A new annotation set id. */
  newId(): string;
  /** Time stamp for derived records, ms since the epoch. */
  now: number;
}

/**
 * Per schema version `v`, how a backup of version `v − 1` becomes one of version `v`
 * (null: the step only added empty stores). A version missing here cannot be migrated to:
 * whoever bumps `VERSION` in db.ts adds its step.
 */
export const BACKUP_STEPS: Readonly<Record<number, ((stores: BackupStores, ctx: MigrationContext) => void) | null>> = {
  // v2 added the annotation sets: the paired annotation of every trial becomes its reference set.
  2: (stores, ctx) => {
    const sets: { value: unknown }[] = [];
    for (const r of stores.trials?.records ?? []) {
      const set = referenceSetOf(asEntry(r.value), ctx.newId(), ctx.now);
      if (set) sets.push({ value: set });
    }
    stores.annotations = { keyPath: 'id', records: sets };
  },
  // v3 added the live-capture stores (calibrations, recordings, chunks, raw sidecars): empty.
  3: null,
  // v4 added the sets' undo/redo histories (annotationHistory): restored sets start without one.
  4: null,
};

/** A trial record of a v1 file, checked as far as the migration reads it. */
function asEntry(v: unknown): TrialEntry {
  const e = v as Partial<TrialEntry> | null;
  const n = e?.summary?.nFrames;
  if (!e || typeof e.id !== 'string' || typeof n !== 'number' || !Number.isInteger(n) || n < 0) {
    throw new Error(`a trial record has no id or frame count (${JSON.stringify(v)?.slice(0, 80)})`);
  }
  const a = e.annotation;
  if (a !== null && a !== undefined && !Array.isArray(a.intervals)) throw new Error(`trial ${e.id}: its annotation has no intervals`);
  return { ...(e as TrialEntry), annotation: a ?? null };
}

/**
 * Migrates `stores` (in place) from schema `from` to schema `to`, step by step; throws with
 * the versions named when a step is unknown or a record cannot be read.
 */
export function migrateBackup(stores: BackupStores, from: number, to: number, ctx: MigrationContext): void {
  for (let v = from + 1; v <= to; v++) {
    if (!(v in BACKUP_STEPS)) throw new Error(`library schema ${v - 1} cannot be migrated to ${v} by this version of handseg`);
    const step = BACKUP_STEPS[v];
    try {
      step?.(stores, ctx);
    } catch (e) {
      throw new Error(`migrating library schema ${v - 1} to ${v}: ${e instanceof Error ? e.message : String(e)}`);
    }
  }
}
