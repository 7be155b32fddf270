// Whole-library backup and restore, storage errors, and tab-to-tab change notices.
// Works on the raw IndexedDB connection and enumerates its object stores, so every store a
// later schema version adds (annotation sets, calibrations, recordings, …) is exported and
// restored without changes here.
//
// File format `handseg-library/1`: one JSON document
//   { "format": "handseg-library/1", "schemaVersion": <db version>, "exportedAt": ISO time,
//     "stores": { "<store>": { "keyPath": <key path or null>, "records": [ { "key"?: <key>, "value": <value> } ] } } }
// with `key` only for stores without a key path (settings). Binary values (typed arrays,
// ArrayBuffers: recorded glove chunks) are written as { "$bytes": "<base64>", "$type": "Uint8Array" }.
// Records are serialised one at a time into Blob parts, so a library of long trials never
// becomes one giant string while exporting.

import { migrateBackup, newSetId, type MigrationContext } from './migrate';

/** The format tag of a library file. */
export const BACKUP_FORMAT = 'handseg-library/1';

/** A store write refused because the browser's storage quota for the site is used up. */
export class StorageFullError extends Error {
  constructor(what: string) {
    super(`the browser's storage for this site is full: ${what} was not saved (nothing was changed). `
      + 'Delete trials you no longer need, or export the library to a file and start a fresh one.');
    this.name = 'StorageFullError';
  }
}

/** True for a quota error as browsers raise it (a DOMException named QuotaExceededError, or its legacy code 22). */
export function isQuotaError(e: unknown): boolean {
  const x = e as { name?: unknown; code?: unknown; inner?: unknown } | null;
  return !!x && (x.name === 'QuotaExceededError' || x.code === 22 || (x.name === 'AbortError' && isQuotaError(x.inner)));
}

/** `e` as an error a user can act on: a {@link StorageFullError} for a quota error, else itself. */
export function storageError(e: unknown, what: string): Error {
  if (isQuotaError(e)) return new StorageFullError(what);
  return e instanceof Error ? e : new Error(String(e));
}

/**
 * Issues the writes of idb transaction `tx` and waits for it to commit. If a write is
 * refused synchronously (a quota or clone error) the transaction is aborted, so the writes
 * already queued in it are not committed either, and the error comes back as a
 * {@link storageError}; an asynchronous refusal aborts the transaction by itself.
 */
export async function writeAll(tx: { abort(): void; done: Promise<void> }, what: string, writes: (() => Promise<unknown>)[]): Promise<void> {
  const issued: Promise<unknown>[] = [];
  try {
    for (const w of writes) {
      const p = w();
      p.catch(() => {}); // awaited below; after an abort every write rejects
      issued.push(p);
    }
  } catch (e) {
    try { tx.abort(); } catch { /* already finished */ }
    await tx.done.catch(() => {});
    throw storageError(e, what);
  }
  try {
    await Promise.all([...issued, tx.done]);
  } catch (e) {
    throw storageError(e, what);
  }
}

/** Runs `work` in one transaction over `stores`: all of it is written, or (on any error) none of it. */
export function atomically(db: IDBDatabase, stores: string[], what: string, work: (tx: IDBTransaction) => void): Promise<void> {
  return new Promise((resolve, reject) => {
    let tx: IDBTransaction;
    try {
      tx = db.transaction(stores, 'readwrite');
    } catch (e) {
      reject(storageError(e, what));
      return;
    }
    tx.oncomplete = () => resolve();
    tx.onabort = () => reject(storageError(tx.error, what));
    try {
      work(tx);
    } catch (e) {
      try { tx.abort(); } catch { /* already finished */ }
      reject(storageError(e, what));
    }
  });
}

type Json = null | boolean | number | string | Json[] | { [k: string]: Json };

function toBase64(bytes: Uint8Array): string {
  let s = '';
  for (let i = 0; i < bytes.length; i += 0x8000) s += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(s);
}

function fromBase64(text: string): Uint8Array<ArrayBuffer> {
  const s = atob(text);
  const out = new Uint8Array(new ArrayBuffer(s.length));
  for (let i = 0; i < s.length; i++) out[i] = s.charCodeAt(i);
  return out;
}

const TYPED = { Uint8Array, Int8Array, Uint16Array, Int16Array, Uint32Array, Int32Array, Float32Array, Float64Array } as const;
type TypedName = keyof typeof TYPED;

/** A stored value as JSON: typed arrays and ArrayBuffers as base64, everything else as is. */
export function encodeValue(v: unknown): Json {
  if (v instanceof ArrayBuffer) return { $bytes: toBase64(new Uint8Array(v)), $type: 'ArrayBuffer' };
  if (ArrayBuffer.isView(v)) {
    const name = v.constructor.name as TypedName;
    if (!(name in TYPED)) throw new Error(`cannot export a ${v.constructor.name}`);
    return { $bytes: toBase64(new Uint8Array(v.buffer, v.byteOffset, v.byteLength)), $type: name };
  }
  if (Array.isArray(v)) return v.map(encodeValue);
  if (v instanceof Date) return v.toISOString();
  if (v && typeof v === 'object') {
    const out: { [k: string]: Json } = {};
    for (const [k, x] of Object.entries(v)) if (x !== undefined) out[k] = encodeValue(x);
    return out;
  }
  return v as Json;
}

/** The inverse of {@link encodeValue}. */
export function decodeValue(v: unknown): unknown {
  if (Array.isArray(v)) return v.map(decodeValue);
  if (v && typeof v === 'object') {
    const o = v as Record<string, unknown>;
    if (typeof o.$bytes === 'string' && typeof o.$type === 'string') {
      const bytes = fromBase64(o.$bytes);
      if (o.$type === 'ArrayBuffer') return bytes.buffer;
      const T = TYPED[o.$type as TypedName];
      if (!T) throw new Error(`unknown binary type ${o.$type}`);
      return new T(bytes.buffer, 0, bytes.byteLength / T.BYTES_PER_ELEMENT);
    }
    const out: Record<string, unknown> = {};
    for (const [k, x] of Object.entries(o)) out[k] = decodeValue(x);
    return out;
  }
  return v;
}

function request<T>(r: IDBRequest<T>): Promise<T> {
  return new Promise((ok, fail) => { r.onsuccess = () => ok(r.result); r.onerror = () => fail(r.error); });
}

/** What an export held. */
export interface ExportSummary {
  /** Records per store. */
  counts: Record<string, number>;
  /** Size of the file, bytes. */
  bytes: number;
}

/**
 * The whole library as one `handseg-library/1` file, read in one transaction over every
 * store (a consistent snapshot even while another tab writes).
 */
export async function exportLibrary(db: IDBDatabase, now: () => Date = () => new Date()): Promise<{ blob: Blob; summary: ExportSummary }> {
  const names = [...db.objectStoreNames].sort();
  const tx = db.transaction(names, 'readonly');
  const parts: string[] = [`{"format":${JSON.stringify(BACKUP_FORMAT)},"schemaVersion":${db.version},"exportedAt":${JSON.stringify(now().toISOString())},"stores":{`];
  const counts: Record<string, number> = {};
  for (const [i, name] of names.entries()) {
    const store = tx.objectStore(name);
    const [keys, values] = await Promise.all([request(store.getAllKeys()), request(store.getAll())]);
    const outOfLine = store.keyPath === null;
    parts.push(`${i ? ',' : ''}${JSON.stringify(name)}:{"keyPath":${JSON.stringify(store.keyPath)},"records":[`);
    values.forEach((value, k) => {
      const rec = outOfLine ? { key: encodeValue(keys[k]), value: encodeValue(value) } : { value: encodeValue(value) };
      parts.push(`${k ? ',' : ''}${JSON.stringify(rec)}`);
    });
    parts.push(']}');
    counts[name] = values.length;
  }
  parts.push('}}\n');
  const blob = new Blob(parts, { type: 'application/json' });
  return { blob, summary: { counts, bytes: blob.size } };
}

/** What a restore did. */
export interface RestoreSummary {
  /** Records written per store. */
  counts: Record<string, number>;
  /** Stores in the file this version of the app does not have (not restored). */
  skipped: string[];
}

/** A library file that cannot be restored, with the reason. */
export class RestoreError extends Error {
  constructor(file: string, message: string) {
    super(`${file}: ${message}`);
    this.name = 'RestoreError';
  }
}

interface BackupFile {
  format: string;
  schemaVersion: number;
  stores: Record<string, { keyPath: string | string[] | null; records: { key?: unknown; value: unknown }[] }>;
}

function parseBackup(file: string, text: string, dbVersion: number): BackupFile {
  let doc: unknown;
  try {
    doc = JSON.parse(text);
  } catch (e) {
    throw new RestoreError(file, `not JSON (${e instanceof Error ? e.message : String(e)})`);
  }
  const b = doc as Partial<BackupFile> | null;
  if (!b || typeof b !== 'object' || b.format !== BACKUP_FORMAT) throw new RestoreError(file, `not a handseg library file (format ${JSON.stringify(b?.format ?? null)}, expected ${BACKUP_FORMAT})`);
  if (typeof b.schemaVersion !== 'number' || !Number.isInteger(b.schemaVersion) || b.schemaVersion < 1) throw new RestoreError(file, 'schemaVersion is missing or not a positive whole number');
  if (b.schemaVersion > dbVersion) throw new RestoreError(file, `written by a newer handseg (library schema ${b.schemaVersion}; this one has ${dbVersion}); update the app first`);
  if (!b.stores || typeof b.stores !== 'object') throw new RestoreError(file, '"stores" is missing');
  for (const [name, s] of Object.entries(b.stores)) {
    if (!s || !Array.isArray(s.records)) throw new RestoreError(file, `store ${name}: "records" is not a list`);
  }
  return b as BackupFile;
}

/**
 * Replaces the whole library with a `handseg-library/1` file: every store is cleared and
 * refilled in ONE transaction, so a bad record or a full disk leaves the library exactly as
 * it was. A file from an older schema version is migrated first (migrate.ts: e.g. a v1
 * file's paired annotations become reference sets; stores added later start empty), or
 * refused with its version named when it cannot be; one from a newer version is refused.
 */
export async function restoreLibrary(db: IDBDatabase, file: string, text: string,
  ctx: MigrationContext = { newId: newSetId, now: Date.now() }): Promise<RestoreSummary> {
  const b = parseBackup(file, text, db.version);
  if (b.schemaVersion < db.version) {
    try {
      migrateBackup(b.stores, b.schemaVersion, db.version, ctx);
    } catch (e) {
      throw new RestoreError(file, `written by library schema ${b.schemaVersion} and not restored, the library is unchanged: ${e instanceof Error ? e.message : String(e)}`);
    }
  }
  const names = [...db.objectStoreNames];
  const skipped = Object.keys(b.stores).filter((n) => !names.includes(n)).sort();
  const counts: Record<string, number> = {};
  await atomically(db, names, 'the restored library', (tx) => {
    for (const name of names) {
      const store = tx.objectStore(name);
      store.clear();
      const records = b.stores[name]?.records ?? [];
      for (const r of records) {
        const value = decodeValue(r.value);
        if (store.keyPath === null) store.put(value, decodeValue(r.key) as IDBValidKey);
        else store.put(value);
      }
      counts[name] = records.length;
    }
  }).catch((e: unknown) => {
    throw e instanceof StorageFullError ? e : new RestoreError(file, `not restored, the library is unchanged: ${e instanceof Error ? e.message : String(e)}`);
  });
  return { counts, skipped };
}

/** What one tab tells the others after it changed the library. */
export interface LibraryChange {
  /** Stores written. */
  stores: string[];
  /** Random id of the tab that wrote (a tab ignores its own messages). */
  tab: string;
  /** The trials whose annotation sets changed, when only those did (absent: anything may have). */
  trials?: string[];
}

/**
 * Tab-to-tab change notices over a BroadcastChannel: after a write a tab calls
 * {@link LibraryChannel.changed}; every other tab of the same origin gets `onChange` and
 * re-reads what it shows. A no-op where BroadcastChannel is missing.
 */
export class LibraryChannel {
  private readonly channel: BroadcastChannel | null;
  readonly tab = globalThis.crypto?.randomUUID?.() ?? Math.random().toString(36).slice(2);
  /** Called with another tab's change. */
  onChange: (c: LibraryChange) => void = () => {};

  constructor(name = 'handseg-library') {
    this.channel = typeof BroadcastChannel === 'undefined' ? null : new BroadcastChannel(name);
    if (this.channel) {
      this.channel.onmessage = (ev: MessageEvent<LibraryChange>) => {
        if (ev.data && ev.data.tab !== this.tab && Array.isArray(ev.data.stores)) this.onChange(ev.data);
      };
    }
  }

  /** Tells the other tabs that `stores` changed (with `trials`: only those trials' records). */
  changed(stores: string[], trials?: string[]): void {
    this.channel?.postMessage({ stores, tab: this.tab, ...(trials ? { trials } : {}) } satisfies LibraryChange);
  }

  /** Stops listening. */
  close(): void {
    this.channel?.close();
  }
}

/** A write refused because another tab changed the record since this tab read it. */
export class ConflictError extends Error {
  constructor(what: string) {
    super(`${what} was changed in another tab since it was opened here; reload it to see that version (your change was not saved).`);
    this.name = 'ConflictError';
  }
}

/**
 * Writes `value` (with `updatedAt` = `now`) into `store` unless the stored record's
 * `updatedAt` differs from `expectedUpdatedAt` (the version this tab read; undefined for a
 * new record): last-writer conflicts are refused, not silently overwritten.
 */
export function putIfUnchanged<T extends object>(db: IDBDatabase, store: string, key: IDBValidKey, value: T,
  expectedUpdatedAt: number | undefined, what: string, now: number = Date.now()): Promise<T & { updatedAt: number }> {
  const next = { ...value, updatedAt: now };
  let conflict = false;
  return atomically(db, [store], what, (tx) => {
    const s = tx.objectStore(store);
    const r = s.get(key);
    r.onsuccess = () => {
      const current = r.result as { updatedAt?: number } | undefined;
      if ((current?.updatedAt ?? undefined) !== expectedUpdatedAt) {
        conflict = true;
        tx.abort();
        return;
      }
      s.keyPath === null ? s.put(next, key) : s.put(next);
    };
  }).then(() => next, (e: unknown) => {
    throw conflict ? new ConflictError(what) : e;
  });
}
