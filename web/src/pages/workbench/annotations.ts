// The annotation editor's controller: the named sets of the open
// trial, one AnnotationEditor (with its own undo history) per set, every edit written to
// IndexedDB at once, and import/export through the worker's `annotation_io`. The editing
// rules live in model/annotation-edit.ts, the drawing in view/annotation-lane.ts.
// Two tabs: every set write is conditional on the version this tab last
// read or wrote; a refused write re-reads the set and re-applies this tab's change on top
// (model/annotation-merge.ts) or, when the changes touch, keeps this tab's version as the
// set "<name> (conflict <time>)". Every write is broadcast, so the other tabs' lanes follow.
// A set read from a file (the paired `_annot.txt`, an import) is never changed here: the
// first edit of it goes to a copy "<name> (edited)" (docs/workbench.md, Annotating).
import { AnnotationEditor, newPartition, NUMBER_LABELS, toPartition, type EditResult, type HistoryStacks } from '../../model/annotation-edit';
import { mergePartitions } from '../../model/annotation-merge';
import {
  annotFileName, FILE_TYPE, formatOfFile, parseAnnotName, trialStem, zipStored, type AnnotationFormat, type TrialAnnotations,
} from '../../model/annotation-io';
import type { TrialEntry } from '../../model/library';
import { displayLabel, keyLabels } from '../../model/phases';
import type { Interval, ReaderError } from '../../model/trial';
import { ConflictError } from '../../store/backup';
import { isReadOnly, newSetId, ReadOnlySet, REFERENCE_SET, SetNameTaken, type AnnotationSet, type LibraryStore, type SetHistory } from '../../store/db';
import { editedName, uniqueSetName } from '../../store/migrate';
import { AnnotationLane, askText } from '../../view/annotation-lane';
import type { ComputeClient } from '../../worker/client';
import type { TextFile } from '../../store/ingest';
import { toReaderError } from '../../store/ingest';
import type { Action } from '../../model/keymap';

/** What the controller needs from the workbench. */
export interface AnnotationHost {
  store: LibraryStore;
  client: ComputeClient;
  entries(): readonly TrialEntry[];
  seek(frame: number): void;
  notify(message: string, tone?: 'info' | 'warn', action?: { label: string; run: () => void }): void;
  errors(list: ReaderError[]): void;
  /** Tells the other tabs that trial `trialId`'s annotation sets changed. */
  changed(trialId: string): void;
  /** The open trial's sets as shown (after every change), for the reference track and measures. */
  setsShown?(sets: readonly AnnotationSet[]): void;
}

/** The setting that remembers the user was told that sets read from a file are edited as copies. */
export const READ_ONLY_NOTICE_SETTING = 'readOnlyNoticeSeen';

/** What the end-to-end tests read (window.__handseg.annotations()). */
export interface AnnotationTestState {
  trialId: string | null;
  activeId: string | null;
  sets: { id: string; name: string; intervals: Interval[]; readOnly: boolean }[];
  selection: AnnotationEditor['selection'];
  /** Writes not yet acknowledged by IndexedDB. */
  pendingWrites: number;
  imports: number;
  exports: number;
  /** Writes refused because another tab had changed the set: re-applied on top, kept as a copy. */
  conflicts: { merged: number; copied: number };
}

/** Default rate for files that carry none and match no trial, Hz (GraspDB14 records at ~60 Hz). */
const DEFAULT_RATE_HZ = 60;

export class Annotations {
  readonly lane: AnnotationLane;
  private trial: { id: string; nFrames: number } | null = null;
  private sets: AnnotationSet[] = [];
  private activeId: string | null = null;
  private readonly editors = new Map<string, AnnotationEditor>();
  private frame = 0;
  private seq = 0;
  private writes: Promise<void> = Promise.resolve();
  private pendingWrites = 0;
  /** Per set id: the version this tab last read or wrote (what its next write expects to replace). */
  private readonly known = new Map<string, AnnotationSet>();
  /** Per set id: this tab's newest version not yet written (several edits coalesce into one write). */
  private readonly latest = new Map<string, AnnotationSet>();
  /** Per set id: writes queued or running. */
  private readonly pending = new Map<string, number>();
  private readonly conflicts = { merged: 0, copied: 0 };
  private imports = 0;
  private exports = 0;
  /** The label each number key sets on the open trial (its own labels of the five phases). */
  private keys: string[] = [...NUMBER_LABELS];
  /** True once the user dismissed the notice about read-only sets (remembered in the settings). */
  private noticeSeen: boolean | null = null;

  constructor(private readonly host: AnnotationHost) {
    this.lane = new AnnotationLane({
      seek: (f) => host.seek(f),
      select: (sel) => { this.editor()?.select(sel); this.render(); this.announceSelection(); },
      moveBoundary: (k, f) => this.edit((e) => e.moveBoundary(k, f)),
      chooseSet: (id) => void this.choose(id),
      newSet: () => void this.newSet(true),
      renameSet: () => void this.renameSet(),
      duplicateSet: () => void this.duplicateSet(),
      deleteSet: () => void this.deleteSet(),
      undo: () => this.edit((e) => e.undo()),
      redo: () => this.edit((e) => e.redo()),
      boundary: () => this.edit((e) => e.boundaryAt(this.frame)),
      importFiles: (files) => void this.importFiles(files),
      exportSets: (format, scope) => void this.exportSets(format, scope),
    });
  }

  get root(): HTMLElement {
    return this.lane.root;
  }

  /** Opens the sets of trial `id` (`nFrames` frames), or nothing. */
  async setTrial(id: string | null, nFrames: number): Promise<void> {
    const seq = ++this.seq;
    if (!id || nFrames <= 0) {
      this.trial = null;
      this.sets = [];
      this.activeId = null;
      this.render();
      return;
    }
    const sets = await this.host.store.annotationSets(id);
    const histories = await this.host.store.annotationHistories(id);
    const remembered = await this.host.store.setting<string>(`annotationSet:${id}`);
    this.noticeSeen ??= (await this.host.store.setting<boolean>(READ_ONLY_NOTICE_SETTING)) === true;
    if (seq !== this.seq) return;
    this.trial = { id, nFrames };
    this.sets = [];
    this.adopt(sets, null, new Map(histories.map((x) => [x.id, x])));
    this.activeId = this.sets.find((s) => s.id === remembered)?.id ?? this.sets[0]?.id ?? null;
    this.render();
  }

  /**
   * Shows `stored` (the open trial's sets as the store holds them), except the sets with
   * writes of this tab still pending (their next write checks the version; `force` is taken
   * from the store anyway) and keeps sets of this tab not yet written.
   */
  private adopt(stored: readonly AnnotationSet[], force: string | null = null, histories?: ReadonlyMap<string, HistoryStacks>): void {
    const busy = (id: string) => id !== force && (this.pending.get(id) ?? 0) > 0;
    const local = new Map([...this.sets, ...this.latest.values()].map((s) => [s.id, s]));
    const next: AnnotationSet[] = [];
    for (const s of stored) {
      const mine = local.get(s.id);
      if (mine && busy(s.id)) { next.push(mine); continue; }
      this.known.set(s.id, s);
      this.syncEditor(s, histories?.get(s.id));
      next.push(s);
    }
    for (const s of local.values()) if (s.trialId === this.trial?.id && busy(s.id) && !stored.some((x) => x.id === s.id)) next.push(s);
    this.sets = next;
    if (!this.sets.some((s) => s.id === this.activeId)) this.activeId = this.sets[0]?.id ?? null;
  }

  /** Re-reads the open trial's sets after another tab changed those of `trialIds` (all: undefined). */
  async externalChange(trialIds?: readonly string[]): Promise<void> {
    const t = this.trial;
    if (!t || (trialIds && !trialIds.includes(t.id))) return;
    const seq = this.seq;
    const stored = await this.host.store.annotationSets(t.id);
    if (seq !== this.seq || this.trial?.id !== t.id) return;
    const before = JSON.stringify(this.sets.map((s) => [s.id, s.name, s.intervals]));
    this.adopt(stored);
    if (JSON.stringify(this.sets.map((s) => [s.id, s.name, s.intervals])) === before) return;
    this.render();
    this.lane.announce('annotation sets updated from another tab');
  }

  /** The editor of `s`, made (continuing its stored `history`) or brought up to date with what the store holds. */
  private syncEditor(s: AnnotationSet, history?: HistoryStacks): AnnotationEditor {
    const n = this.trial?.nFrames ?? 0;
    let e = this.editors.get(s.id);
    if (!e || e.nFrames !== n) {
      e = new AnnotationEditor(s.intervals, n, history);
      this.editors.set(s.id, e);
    } else if (JSON.stringify(e.intervals) !== JSON.stringify(s.intervals)) {
      e.replace(s.intervals, 'changed elsewhere');
    }
    return e;
  }

  /** The automatic segmentation's cuts (snapping targets). */
  setCuts(cuts: readonly number[]): void {
    this.lane.setCuts(cuts);
  }

  /** The playhead, from the frame loop. */
  update(frame: number): void {
    this.frame = frame;
    this.lane.update(frame);
  }

  private active(): AnnotationSet | null {
    return this.sets.find((s) => s.id === this.activeId) ?? null;
  }

  private editor(): AnnotationEditor | null {
    const a = this.active();
    return a ? (this.editors.get(a.id) ?? this.syncEditor(a)) : null;
  }

  private render(): void {
    const e = this.editor();
    const files = this.sets.filter(isReadOnly);
    this.keys = keyLabels((files.length ? files : this.sets).flatMap((s) => s.intervals.map((iv) => iv.label)), NUMBER_LABELS);
    this.lane.render({
      nFrames: this.trial?.nFrames ?? 0,
      sets: this.sets.map((s) => ({ id: s.id, name: s.name, readOnly: isReadOnly(s) })),
      activeId: this.activeId,
      intervals: e?.intervals ?? [],
      selection: e?.selection ?? null,
      canUndo: e?.canUndo ?? false,
      canRedo: e?.canRedo ?? false,
      keyLabels: this.keys,
    });
    this.host.setsShown?.(this.sets);
  }

  private announceSelection(): void {
    const e = this.editor();
    const s = e?.selection;
    if (!e || !s) { this.lane.announce('nothing selected'); return; }
    if (s.kind === 'boundary') {
      this.lane.announce(`boundary ${s.index} of ${e.intervals.length - 1} at frame ${(e.intervals[s.index]?.startFrame ?? 0) + 1}`);
    } else {
      const iv = e.intervals[s.index];
      if (iv) this.lane.announce(`segment ${s.index + 1} of ${e.intervals.length}: ${displayLabel(iv.label)}, frames ${iv.startFrame + 1}–${iv.endFrame}`);
    }
  }

  /**
   * Runs the annotation action `a` (from the keymap) at the playhead `frame`; true when it
   * was an annotation action. Actions that create start a set when the trial has none.
   */
  run(a: Action, frame: number): boolean {
    this.frame = frame;
    switch (a.type) {
      case 'boundary': this.edit((e) => e.boundaryAt(frame), true); return true;
      case 'label': {
        const label = this.keys[a.key] ?? a.label;
        this.edit((e) => e.label(label, frame), true);
        return true;
      }
      case 'free-label': void this.freeLabel(); return true;
      case 'nudge': this.edit((e) => e.nudge(a.frames)); return true;
      case 'split': this.edit((e) => e.split(frame), true); return true;
      case 'merge': this.edit((e) => e.merge(a.dir, frame)); return true;
      case 'delete': this.edit((e) => e.deleteSelected()); return true;
      case 'undo': this.edit((e) => e.undo()); return true;
      case 'redo': this.edit((e) => e.redo()); return true;
      case 'select': {
        const e = this.editor();
        if (e) { e.step(a.dir, frame); this.render(); this.announceSelection(); }
        return true;
      }
      default: return false;
    }
  }

  /** Esc: deselects; true when something was selected. */
  escape(): boolean {
    const e = this.editor();
    if (!e?.selection) return false;
    e.select(null);
    this.render();
    this.announceSelection();
    return true;
  }

  /**
   * Applies one edit to the active set (starting a set first with `start` when there is
   * none), then writes the set at once and redraws.
   */
  private edit(fn: (e: AnnotationEditor) => EditResult, start = false): void {
    if (!this.trial) return;
    if (!this.active() && start) this.createSet(this.uniqueName('annotator-1'), newPartition(this.trial.nFrames));
    const current = this.active();
    if (current && isReadOnly(current)) { this.editCopy(current, fn); return; }
    const e = this.editor(), set = this.active();
    if (!e || !set) return;
    const what = fn(e);
    if (what === null) { this.render(); return; }
    this.save({ ...set, intervals: e.intervals.slice(), updatedAt: Date.now() });
    this.render();
    this.lane.announce(what);
  }

  /**
   * An edit of `file`, a set read from a file: it goes to the copy "<name> (edited)" (the one
   * the trial has, or a new one starting from `file` with this edit as its first undo step),
   * which becomes the active set; `file` stays as it is. An edit that changes nothing makes
   * no copy. The user is told (the first time with a notice they dismiss, remembered).
   */
  private editCopy(file: AnnotationSet, fn: (e: AnnotationEditor) => EditResult): void {
    if (!this.trial) return;
    const source = this.editors.get(file.id) ?? this.syncEditor(file);
    const probe = new AnnotationEditor(file.intervals, this.trial.nFrames);
    probe.select(source.selection);
    const tried = fn(probe);
    if (tried === null) { this.render(); return; }
    const existing = this.sets.find((s) => s.name === editedName(file.name) && !isReadOnly(s));
    let copy: AnnotationSet | null;
    let what: EditResult = tried;
    if (existing) {
      this.setActive(existing.id);
      const e = this.editor();
      if (!e) return;
      if (JSON.stringify(e.intervals) === JSON.stringify(file.intervals)) e.select(source.selection);
      what = fn(e);
      copy = existing;
      if (what !== null) this.save({ ...existing, intervals: e.intervals.slice(), updatedAt: Date.now() });
    } else {
      copy = this.createSet(uniqueSetName(editedName(file.name), new Set(this.sets.map((s) => s.name))), probe.intervals.slice(), probe);
    }
    source.select(null);
    this.render();
    if (!copy) return;
    this.lane.announce(`${file.name} is read-only; editing the copy ${copy.name}${what ? `: ${what}` : ''}`);
    this.tellCopied(file.name, copy.name);
  }

  /** Tells the user that `file` is read-only and the edits go to `copy`: once as a notice to dismiss, then briefly. */
  private tellCopied(file: string, copy: string): void {
    if (this.noticeSeen) {
      this.host.notify(`“${file}” is read-only: your edit went to “${copy}”.`, 'info');
      return;
    }
    this.lane.showNotice(`“${file}” was read from a file, so it is kept as it is: edits go to the copy “${copy}”, now the active set. `
      + 'Measures still score against the set chosen under “Score against”.', () => {
      this.noticeSeen = true;
      void this.host.store.setSetting(READ_ONLY_NOTICE_SETTING, true);
    });
  }

  /** Writes `set` (in order with earlier writes) and keeps it as the current version. */
  private save(set: AnnotationSet): void {
    this.sets = this.sets.map((s) => (s.id === set.id ? set : s));
    this.latest.set(set.id, set);
    this.pendingWrites++;
    this.pending.set(set.id, (this.pending.get(set.id) ?? 0) + 1);
    this.writes = this.writes.then(() => this.flush(set.id)).catch((err: unknown) => {
      this.host.notify(`Annotation not saved: ${err instanceof Error ? err.message : String(err)}`, 'warn');
    }).finally(() => {
      this.pendingWrites--;
      const left = (this.pending.get(set.id) ?? 1) - 1;
      if (left > 0) this.pending.set(set.id, left);
      else this.pending.delete(set.id);
    });
  }

  /** Writes this tab's newest version of set `id`, if the store still holds the version it was made on. */
  private async flush(id: string): Promise<void> {
    const mine = this.latest.get(id);
    if (!mine) return; // an earlier write took it
    const base = this.known.get(id);
    try {
      const [written] = await this.host.store.putAnnotationSets([mine], new Map([[id, base?.updatedAt]]), this.historyOf(mine));
      if (written) this.known.set(id, written);
    } catch (e) {
      if (!(e instanceof ConflictError || e instanceof SetNameTaken || e instanceof ReadOnlySet)) throw e;
      await this.resolveConflict(mine, base);
    } finally {
      // Kept until written (a re-read meanwhile shows it); a newer version waits for the next write.
      if (this.latest.get(id) === mine) this.latest.delete(id);
    }
    this.host.changed(mine.trialId);
  }

  /**
   * After a refused write of `mine` (made on `base`): re-reads the set; re-applies this
   * tab's change on top of the stored version when the two do not touch, else keeps
   * `mine` as a new set "<name> (conflict <time>)" and shows the stored version. Tells the user.
   */
  private async resolveConflict(mine: AnnotationSet, base: AnnotationSet | undefined): Promise<void> {
    const store = this.host.store;
    const theirs = await store.annotationSet(mine.id);
    // A set another tab replaced by a file's (an import) is never merged into: this tab's version becomes a copy.
    const merged = theirs && base && !isReadOnly(theirs) ? mergePartitions(base.intervals, mine.intervals, theirs.intervals) : null;
    if (theirs && base && merged) {
      const name = mine.name !== base.name ? mine.name : theirs.name;
      try {
        const [written] = await store.putAnnotationSets([{ ...theirs, name, intervals: merged }], new Map([[theirs.id, theirs.updatedAt]]));
        if (written) {
          this.conflicts.merged++;
          await this.reloadAfterConflict(mine.trialId, mine.id);
          this.host.notify(`“${theirs.name}” was changed in another tab; that version was loaded and your edit re-applied on top of it.`, 'info');
          return;
        }
      } catch (e) {
        if (!(e instanceof ConflictError || e instanceof SetNameTaken)) throw e;
      }
    }
    const when = new Date().toTimeString().slice(0, 8);
    const names = new Set((await store.annotationSets(mine.trialId)).map((s) => s.name));
    let name = `${mine.name} (conflict ${when})`;
    for (let k = 2; names.has(name); k++) name = `${mine.name} (conflict ${when} ${k})`;
    const copy: AnnotationSet = { ...mine, id: newSetId(), name };
    const editor = this.editors.get(mine.id);
    const stacks = editor ? [{ id: copy.id, trialId: copy.trialId, ...editor.historyStacks() }] : [];
    const [written] = await store.putAnnotationSets([copy], new Map([[copy.id, undefined]]), stacks);
    if (written) this.known.set(copy.id, written);
    // The copy keeps this tab's undo history; the set itself starts afresh from the stored version.
    if (editor) { this.editors.set(copy.id, editor); this.editors.delete(mine.id); }
    this.conflicts.copied++;
    await this.reloadAfterConflict(mine.trialId, mine.id);
    this.host.notify(theirs
      ? `“${theirs.name}” was changed in another tab; that version was loaded, and yours is kept as the set “${name}”.`
      : `“${mine.name}” could not be saved (${base ? 'deleted' : 'its name was taken'} in another tab); your version is kept as the set “${name}”.`, 'warn');
  }

  /** The undo/redo history of `set`'s editor, to store with it (none when it has no editor). */
  private historyOf(set: AnnotationSet): SetHistory[] {
    const e = this.editors.get(set.id);
    return e ? [{ id: set.id, trialId: set.trialId, ...e.historyStacks() }] : [];
  }

  /** Shows the stored sets of the open trial (when it is `trialId`), taking set `id` from the store. */
  private async reloadAfterConflict(trialId: string, id: string): Promise<void> {
    if (this.trial?.id !== trialId) return;
    const stored = await this.host.store.annotationSets(trialId);
    if (this.trial?.id !== trialId) return;
    this.latest.delete(id);
    this.adopt(stored, id);
    this.render();
  }

  private uniqueName(base: string): string {
    const names = new Set(this.sets.map((s) => s.name));
    if (!names.has(base)) return base;
    const stem = base.replace(/-\d+$/, '');
    for (let k = 1; ; k++) if (!names.has(`${stem}-${k}`)) return `${stem}-${k}`;
  }

  private nameProblem(name: string, except: string | null): string | null {
    return this.sets.some((s) => s.name === name && s.id !== except) ? `This trial already has a set named “${name}”.` : null;
  }

  /** A new user set `name` of the open trial (with `editor`, its undo history so far), written and made active. */
  private createSet(name: string, intervals: Interval[], editor?: AnnotationEditor): AnnotationSet | null {
    if (!this.trial) return null;
    const set: AnnotationSet = { id: newSetId(), trialId: this.trial.id, name, intervals, updatedAt: Date.now(), source: 'user' };
    this.sets = [...this.sets, set];
    this.editors.set(set.id, editor ?? new AnnotationEditor(intervals, this.trial.nFrames));
    this.save(set);
    this.setActive(set.id);
    this.lane.announce(`new annotation set ${name}`);
    return set;
  }

  private setActive(id: string | null): void {
    this.activeId = id;
    if (this.trial && id) void this.host.store.setSetting(`annotationSet:${this.trial.id}`, id);
    this.render();
  }

  private async choose(id: string): Promise<void> {
    if (this.sets.some((s) => s.id === id)) this.setActive(id);
  }

  private async newSet(ask: boolean): Promise<void> {
    if (!this.trial) return;
    const name = ask
      ? await askText('New annotation set', 'Annotator name', this.uniqueName('annotator-1'), (t) => this.nameProblem(t, null))
      : this.uniqueName('annotator-1');
    if (name && this.trial) this.createSet(name, newPartition(this.trial.nFrames));
  }

  private async renameSet(): Promise<void> {
    const set = this.active();
    if (!set || isReadOnly(set)) return;
    const name = await askText('Rename annotation set', 'New name', set.name, (t) => this.nameProblem(t, set.id));
    if (!name || name === set.name) return;
    const current = this.sets.find((s) => s.id === set.id);
    if (!current) return;
    this.save({ ...current, name, updatedAt: Date.now() });
    this.render();
    this.lane.announce(`renamed to ${name}`);
  }

  private duplicateSet(): void {
    const set = this.active();
    if (set) this.createSet(this.uniqueName(`${set.name}-copy`), set.intervals.slice());
  }

  private async deleteSet(): Promise<void> {
    const set = this.active();
    if (!set) return;
    this.sets = this.sets.filter((s) => s.id !== set.id);
    this.setActive(this.sets[0]?.id ?? null);
    this.pendingWrites++;
    this.writes = this.writes.then(async () => {
      await this.host.store.deleteAnnotationSet(set.id);
      this.known.delete(set.id);
      this.host.changed(set.trialId);
    }).finally(() => { this.pendingWrites--; });
    await this.writes;
    this.lane.announce(`deleted annotation set ${set.name}`);
    this.host.notify(`Deleted annotation set ${set.name}.`, 'info', {
      label: 'Undo',
      run: () => void this.host.store.putAnnotationSet(set).then(() => { this.host.changed(set.trialId); return this.reload(set.trialId, set.id); }),
    });
  }

  /** Re-reads the open trial's sets (after an import or an undone delete) and shows `activeId`. */
  private async reload(trialId: string, activeId: string | null = null): Promise<void> {
    if (!this.trial || this.trial.id !== trialId) return;
    if (activeId) await this.host.store.setSetting(`annotationSet:${trialId}`, activeId);
    await this.setTrial(trialId, this.trial.nFrames);
  }

  private async freeLabel(): Promise<void> {
    if (!this.trial) return;
    const e = this.editor();
    const i = e ? e.targetSegment(this.frame) : 0;
    const current = e?.intervals[i]?.label ?? NUMBER_LABELS[0] ?? '';
    const used = new Set([...NUMBER_LABELS, ...this.sets.flatMap((s) => s.intervals.map((iv) => iv.label))]);
    const label = await askText(`Label for segment ${i + 1}`, 'Label', current, () => null, [...used]);
    if (label) this.edit((ed) => ed.labelSegment(i, label), true);
  }

  // --- import / export -------------------------------------------------------------------

  /**
   * Imports annotation files (`_annot.txt`, JSON, CSV, `.eaf`) into the library's sets:
   * all files are read first; if any is malformed (or does not fit its trial) its
   * `file:line: problem` is shown and nothing changes. Sets of trials not in the library
   * are skipped with a warning. A set replaces the trial's set of the same name.
   */
  async importFiles(files: readonly (File | TextFile)[]): Promise<void> {
    const texts: TextFile[] = [];
    for (const f of files) texts.push(f instanceof File ? { name: f.name, text: await f.text() } : f);
    const entries = new Map(this.host.entries().map((e) => [trialStem(e.id), e]));
    const errors: ReaderError[] = [];
    const found: { file: string; trial: TrialEntry; name: string; intervals: Interval[] }[] = [];
    const skipped = new Set<string>();
    for (const f of texts) {
      const format = formatOfFile(f.name);
      try {
        if (!format) throw new Error('not an annotation file (expected _annot.txt, .json, .csv or .eaf)');
        const named = format === 'graspdb14' ? parseAnnotName(f.name, REFERENCE_SET) : null;
        const hinted = named ? entries.get(named.stem) : this.trial ? this.host.entries().find((e) => e.id === this.trial?.id) : undefined;
        let trials = await this.read(f, format, hinted?.summary.rateHz ?? DEFAULT_RATE_HZ, named ? hinted?.summary.nFrames ?? 0 : 0);
        // A file without its own rate was read at the hinted rate; read it again at its trial's.
        const first = trials[0];
        const byName = first && entries.get(first.trial);
        if (!named && trials.length === 1 && byName && byName.summary.rateHz !== (hinted?.summary.rateHz ?? DEFAULT_RATE_HZ) && (format === 'eaf' || format === 'csv')) {
          trials = await this.read(f, format, byName.summary.rateHz, 0);
        }
        for (const t of trials) {
          const stem = named ? named.stem : t.trial;
          const entry = entries.get(stem);
          if (!entry) { skipped.add(stem); continue; }
          for (const s of t.sets) {
            const name = named ? named.set : s.name;
            const end = Math.max(0, ...s.intervals.map((iv) => iv.endFrame));
            if (end > entry.summary.nFrames) {
              throw new Error(`trial '${stem}', set '${name}': an interval ends at frame ${end}, beyond the trial's ${entry.summary.nFrames} frames`);
            }
            found.push({ file: f.name, trial: entry, name, intervals: toPartition(s.intervals, entry.summary.nFrames) });
          }
        }
      } catch (e) {
        errors.push(toReaderError(f.name, e));
      }
    }
    if (errors.length) {
      this.host.errors(errors);
      this.host.notify(`Import failed: ${errors.length} file${errors.length === 1 ? '' : 's'} could not be read; nothing was changed.`, 'warn');
      this.lane.announce('import failed; nothing changed');
      return;
    }
    // One set per (trial, name): the last file wins; an existing set of that name keeps its id.
    const byKey = new Map<string, AnnotationSet>();
    const now = Date.now();
    for (const x of found) {
      const key = `${x.trial.id}\u0000${x.name}`;
      const old = byKey.get(key) ?? (await this.host.store.annotationSets(x.trial.id)).find((s) => s.name === x.name);
      byKey.set(key, { id: old?.id ?? newSetId(), trialId: x.trial.id, name: x.name, intervals: x.intervals, updatedAt: now, source: 'file' });
    }
    const sets = [...byKey.values()];
    try {
      await this.writes;
      await this.host.store.putAnnotationSets(sets);
    } catch (e) {
      this.host.errors([toReaderError(texts[0]?.name ?? 'import', e)]);
      this.host.notify('Import failed; nothing was changed.', 'warn');
      return;
    }
    this.imports++;
    const trials = new Set(sets.map((s) => s.trialId));
    for (const t of trials) this.host.changed(t);
    const skip = skipped.size ? `; skipped ${skipped.size} trial${skipped.size === 1 ? '' : 's'} not in the library (${[...skipped].slice(0, 3).join(', ')}${skipped.size > 3 ? ', …' : ''})` : '';
    this.host.notify(`Imported ${sets.length} annotation set${sets.length === 1 ? '' : 's'} for ${trials.size} trial${trials.size === 1 ? '' : 's'}${skip}.`, skipped.size ? 'warn' : 'info');
    const mine = this.trial ? sets.find((s) => s.trialId === this.trial?.id) : undefined;
    if (this.trial && mine) await this.reload(this.trial.id, mine.id);
    this.lane.announce(`imported ${sets.length} set${sets.length === 1 ? '' : 's'}`);
  }

  private read(f: TextFile, format: AnnotationFormat, defaultRateHz: number, nFrames: number): Promise<TrialAnnotations[]> {
    return this.host.client.request('importAnnotations', { name: f.name, text: f.text, format, defaultRateHz, nFrames });
  }

  /** Exports the open trial's sets or the library's in `format` as a download (a ZIP when it makes several files). */
  async exportSets(format: AnnotationFormat, scope: 'trial' | 'library'): Promise<void> {
    await this.writes;
    const sets = scope === 'trial' ? (this.trial ? await this.host.store.annotationSets(this.trial.id) : []) : await this.host.store.allAnnotationSets();
    if (sets.length === 0) {
      this.host.notify(scope === 'trial' ? 'This trial has no annotation sets to export.' : 'The library has no annotation sets to export.', 'warn');
      return;
    }
    const entries = new Map(this.host.entries().map((e) => [e.id, e]));
    const byTrial = new Map<string, AnnotationSet[]>();
    for (const s of sets) if (entries.has(s.trialId)) byTrial.set(s.trialId, [...(byTrial.get(s.trialId) ?? []), s]);
    const data = (trialId: string, list: AnnotationSet[]): TrialAnnotations => {
      const e = entries.get(trialId);
      return { trial: trialStem(trialId), rateHz: e?.summary.rateHz ?? DEFAULT_RATE_HZ, nFrames: e?.summary.nFrames ?? null, sets: list.map((s) => ({ name: s.name, intervals: s.intervals })) };
    };
    const files: TextFile[] = [];
    try {
      if (format === 'graspdb14') {
        for (const [id, list] of byTrial) for (const s of list) files.push({ name: annotFileName(id, s.name, REFERENCE_SET), text: await this.write([data(id, [s])], format) });
      } else if (format === 'eaf') {
        for (const [id, list] of byTrial) files.push({ name: `${trialStem(id)}.eaf`, text: await this.write([data(id, list)], format) });
      } else {
        const all = [...byTrial].map(([id, list]) => data(id, list));
        const base = scope === 'trial' && this.trial ? `${trialStem(this.trial.id)}.annotations` : 'handseg-annotations';
        files.push({ name: `${base}${FILE_TYPE[format].ext}`, text: await this.write(all, format) });
      }
    } catch (e) {
      this.host.errors([toReaderError('export', e)]);
      return;
    }
    if (files.length === 1 && files[0]) download(files[0].name, new Blob([files[0].text], { type: FILE_TYPE[format].mime }));
    else {
      const base = scope === 'trial' && this.trial ? trialStem(this.trial.id) : 'handseg-annotations';
      download(`${base}-${format === 'graspdb14' ? 'annot' : format}.zip`, new Blob([zipStored(files) as BlobPart], { type: 'application/zip' }));
    }
    this.exports++;
    this.lane.announce(`exported ${sets.length} set${sets.length === 1 ? '' : 's'} in ${files.length} file${files.length === 1 ? '' : 's'}`);
  }

  private async write(trials: TrialAnnotations[], format: AnnotationFormat): Promise<string> {
    return (await this.host.client.request('exportAnnotations', { trials, format })).text;
  }

  /** What the end-to-end tests read. */
  testState(): AnnotationTestState {
    const e = this.editor();
    return {
      trialId: this.trial?.id ?? null, activeId: this.activeId,
      sets: this.sets.map((s) => ({ id: s.id, name: s.name, intervals: s.intervals, readOnly: isReadOnly(s) })),
      selection: e?.selection ?? null, pendingWrites: this.pendingWrites, imports: this.imports, exports: this.exports,
      conflicts: { ...this.conflicts },
    };
  }
}

/** Saves `blob` as `name` through a temporary link. */
function download(name: string, blob: Blob): void {
  const url = URL.createObjectURL(blob);
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  a.hidden = true;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 30000);
}
