// The trial library in IndexedDB. Two stores: `trials` holds what the list shows (small,
// read at start), `sources` the raw file texts (the source of truth, read when a trial is
// opened). Both are written in one transaction, so they never disagree.
import { openDB, type DBSchema, type IDBPDatabase } from 'idb';
import type { TrialEntry } from '../model/library';
import { unwrap } from 'idb';
import { writeAll } from './backup';

/** The raw texts of a trial and of its annotation, exactly as the files held them. */
export interface TrialSource {
  id: string;
  trialText: string;
  annotation: { name: string; text: string } | null;
}

interface Schema extends DBSchema {
  trials: { key: string; value: TrialEntry };
  sources: { key: string; value: TrialSource };
  settings: { key: string; value: unknown };
}

/** Bump when the stores change shape (and migrate in `upgrade`). */
const VERSION = 1;

export class LibraryStore {
  private constructor(private readonly db: IDBPDatabase<Schema>) {}

  /** Opens (creating on first use) the database `name`. */
  static async open(name = 'handseg'): Promise<LibraryStore> {
    const db = await openDB<Schema>(name, VERSION, {
      upgrade(db) {
        db.createObjectStore('trials', { keyPath: 'id' });
        db.createObjectStore('sources', { keyPath: 'id' });
        db.createObjectStore('settings');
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

  /** Adds or replaces a trial with its texts. */
  async put(entry: TrialEntry, source: TrialSource): Promise<void> {
    const tx = this.db.transaction(['trials', 'sources'], 'readwrite');
    await writeAll(tx, `trial ${entry.id}`, [() => tx.objectStore('trials').put(entry), () => tx.objectStore('sources').put(source)]);
  }

  /** Removes trial `id`; resolves with what was removed (for undo), or null. */
  async delete(id: string): Promise<{ entry: TrialEntry; source: TrialSource } | null> {
    const tx = this.db.transaction(['trials', 'sources'], 'readwrite');
    const [entry, source] = await Promise.all([tx.objectStore('trials').get(id), tx.objectStore('sources').get(id)]);
    await Promise.all([tx.objectStore('trials').delete(id), tx.objectStore('sources').delete(id), tx.done]);
    return entry && source ? { entry, source } : null;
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

  /** Closes the connection. */
  close(): void {
    this.db.close();
  }
}
