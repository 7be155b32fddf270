// The one "score against" choice: the name of the annotation set every view scores
// against and draws as the reference (the Workbench's reference track and measures,
// Compare, Evaluate, Sweep; docs/workbench.md). Stored in the settings, so a reload keeps it;
// `reference` (the paired `_annot.txt`, read-only) until the user picks another.
import { REFERENCE_SET, type LibraryStore } from '../store/db';

/** The settings key of the choice. */
export const SCORE_AGAINST_SETTING = 'scoreAgainst';

export class ScoreAgainst {
  private name: string = REFERENCE_SET;
  private readonly listeners: ((name: string) => void)[] = [];

  constructor(private readonly store: LibraryStore) {}

  /** Reads the stored choice (at start). */
  async restore(): Promise<void> {
    const v = await this.store.setting<unknown>(SCORE_AGAINST_SETTING);
    if (typeof v === 'string' && v.trim() !== '') this.set(v, false);
  }

  /** The chosen set's name. */
  get value(): string {
    return this.name;
  }

  /** Chooses set `name` for every view; with `save`, remembers it. */
  set(name: string, save = true): void {
    if (name === this.name || name.trim() === '') return;
    this.name = name;
    if (save) void this.store.setSetting(SCORE_AGAINST_SETTING, name);
    for (const l of this.listeners) l(name);
  }

  /** Calls `listener` after every change of the choice. */
  onChange(listener: (name: string) => void): void {
    this.listeners.push(listener);
  }
}
