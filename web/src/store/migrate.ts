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
  /** `file`: read from a file (the paired `_annot.txt`, an import), read-only in the editor; `user`: made in the editor (schema ≥ 5). */
  source?: 'file' | 'user';
}

/** A new opaque annotation set id. */
export function newSetId(): string {
  return globalThis.crypto?.randomUUID?.() ?? `set-${Date.now().toString(36)}-${Math.random().toString(36).slice(2)}`;
}

/** The set name of a trial's paired `_annot.txt` (db.ts `REFERENCE_SET`). */
export const REFERENCE_NAME = 'reference';

/** The reference set of `entry` (made from its paired annotation, read-only), or null when it has none. */
export function referenceSetOf(entry: TrialEntry, id: string, now: number): StoredSet | null {
  if (!entry.annotation) return null;
  return { id, trialId: entry.id, name: REFERENCE_NAME, intervals: toPartition(entry.annotation.intervals, entry.summary.nFrames), updatedAt: now, source: 'file' };
}

/** The name of the copy an edit of the read-only set `name` goes to (docs/workbench.md, Annotating). */
export function editedName(name: string): string {
  return `${name} (edited)`;
}

/** `base`, or `base 2`, `base 3`, … : the first not in `taken`. */
export function uniqueSetName(base: string, taken: ReadonlySet<string>): string {
  if (!taken.has(base)) return base;
  for (let k = 2; ; k++) if (!taken.has(`${base} ${k}`)) return `${base} ${k}`;
}

/**
 * Schema 5 marks where each set came from. Before it the paired annotation's `reference`
 * set could be edited in place; such an edited set keeps its id (so its undo history) as a
 * user set renamed "reference (edited)", and the reference is made again from the trial's
 * paired annotation, read-only. An unedited reference becomes read-only; every other set is
 * a user set (imports were not told apart before). Answers the sets of one trial to write
 * (`sets` are that trial's stored sets; `entry` null when the trial is gone).
 */
export function markSources(sets: readonly StoredSet[], entry: TrialEntry | null, newId: () => string, now: number): StoredSet[] {
  const out: StoredSet[] = [];
  const names = new Set(sets.map((s) => s.name));
  for (const s of sets) {
    if (s.source === 'file' || s.source === 'user') { out.push(s); continue; }
    const ref = s.name === REFERENCE_NAME && entry ? referenceSetOf(entry, s.id, now) : null;
    if (!ref) { out.push({ ...s, source: 'user' }); continue; }
    if (JSON.stringify(ref.intervals) === JSON.stringify(s.intervals)) { out.push({ ...s, source: 'file' }); continue; }
    const name = uniqueSetName(editedName(REFERENCE_NAME), names);
    names.add(name);
    out.push({ ...s, name, source: 'user' }, { ...ref, id: newId() });
  }
  return out;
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
  // v5 marks each set read from a file (read-only) or made by the user; an edited reference becomes "reference (edited)".
  5: (stores, ctx) => {
    const entries = new Map((stores.trials?.records ?? []).map((r) => { const e = asEntry(r.value); return [e.id, e]; }));
    const byTrial = new Map<string, StoredSet[]>();
    for (const r of stores.annotations?.records ?? []) {
      const s = asSet(r.value);
      byTrial.set(s.trialId, [...(byTrial.get(s.trialId) ?? []), s]);
    }
    const records: { value: unknown }[] = [];
    for (const [trialId, sets] of byTrial) for (const s of markSources(sets, entries.get(trialId) ?? null, ctx.newId, ctx.now)) records.push({ value: s });
    if (stores.annotations) stores.annotations.records = records;
  },
};

/** An annotation set record of a schema-2…4 file, checked as far as the migration reads it. */
function asSet(v: unknown): StoredSet {
  const s = v as Partial<StoredSet> | null;
  if (!s || typeof s.id !== 'string' || typeof s.trialId !== 'string' || typeof s.name !== 'string' || !Array.isArray(s.intervals)) {
    throw new Error(`an annotation set record has no id, trial, name or intervals (${JSON.stringify(v)?.slice(0, 80)})`);
  }
  return s as StoredSet;
}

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
