// The Workbench page: the library at the left, the open trial's 3D hand and SSSM (paper
// Fig. 2) with the segmentation panel, the timeline with the annotation editor under them.
// This module owns the library list and the open trial and wires the parts together; each
// concern lives beside it: playback (`playback.ts`), the segmentation and its result cache
// (`segmentation.ts`), the views (`views.ts`), adding files (`file-input.ts`), the keyboard
// (`keys.ts`), the annotation editor (`annotations.ts`) and the test hooks (`test-hooks.ts`).
// Views render what they are given; the worker computes; the workbench decides. The other
// pages use it through `PageHost`.
import { DEFAULT_QUERY, queryLibrary, type LibraryQuery, type TrialEntry } from '../../model/library';
import { defaultParams, type SegParams } from '../../model/seg-params';
import type { OpenedTrial, Skeleton, WristMode } from '../../model/trial';
import { LibraryChannel, type LibraryChange } from '../../store/backup';
import type { AnnotationSet, LibraryStore } from '../../store/db';
import { toReaderError } from '../../store/ingest';
import { h } from '../../view/dom';
import { HelpOverlay } from '../../view/help';
import { LibraryView } from '../../view/library-view';
import { ErrorList, StatusLine, type Notices } from '../../view/messages';
import { SegPanel } from '../../view/seg-panel';
import { TimelineView } from '../../view/timeline';
import { ComputeError, restartNotice, type ComputeClient } from '../../worker/client';
import type { Page, PageHost, SegmentColourKey } from '../page';
import { ScoreAgainst } from '../score-against';
import { SetChoice } from '../set-choice';
import { Annotations } from './annotations';
import { FileInput } from './file-input';
import { installKeys } from './keys';
import { libraryFileControls } from './library-file';
import { Playback } from './playback';
import { Segmentation } from './segmentation';
import { testHooks, type TestHooks } from './test-hooks';
import { keepViewsHeight, WorkbenchViews } from './views';

/** What the workbench needs from the app around it. */
export interface WorkbenchDeps {
  store: LibraryStore;
  client: ComputeClient;
  notices: Notices;
  /** Shows the workbench page. */
  show(): void;
  /** True while the workbench page is shown. */
  active(): boolean;
}

export class Workbench implements Page {
  readonly id = 'workbench';
  readonly label = 'Workbench';
  readonly root: HTMLElement;
  /** The header's controls: add, demo, generate, export and restore. */
  readonly actions: HTMLElement[];
  /** The header's help button. */
  readonly helpButton: HTMLButtonElement;
  /** The header's status line. */
  readonly status = new StatusLine('starting…');
  /** The left column: library, segmentation panel, reader errors. */
  readonly side: HTMLElement[];
  /** Dialogs and overlays appended to the page. */
  readonly overlays: HTMLElement[];

  private entries: TrialEntry[] = [];
  private query: LibraryQuery = DEFAULT_QUERY;
  private selectedId: string | null = null;
  private opened: OpenedTrial | null = null;
  private wrist: WristMode = 'full';

  private readonly store: LibraryStore;
  private readonly client: ComputeClient;
  private readonly notices: Notices;
  private readonly library: LibraryView;
  private readonly timeline: TimelineView;
  private readonly errors = new ErrorList();
  private readonly help = new HelpOverlay();
  private readonly panel: SegPanel;
  private readonly views: WorkbenchViews;
  private readonly playback = new Playback(() => this.opened);
  private readonly segmentation: Segmentation;
  private readonly files: FileInput;
  private readonly libraryListeners: (() => void)[] = [];
  private readonly selectListeners: ((id: string | null) => void)[] = [];
  /** Change notices to and from the app's other open tabs. */
  private readonly channel = new LibraryChannel();
  /** The annotation editor under the timeline. */
  private readonly annotations: Annotations;
  /** The set every page scores against; the reference track and the measures show it. */
  readonly scoreAgainst: ScoreAgainst;
  /** The key of the segment colouring (clusters), for the trial open. */
  private segmentKey: SegmentColourKey | null = null;
  /** The open trial's sets as the editor shows them. */
  private shownSets: readonly AnnotationSet[] = [];
  private readonly scoreChoice: SetChoice;

  constructor(private readonly deps: WorkbenchDeps) {
    const { store, client, notices } = deps;
    this.store = store;
    this.client = client;
    this.notices = notices;
    this.scoreAgainst = new ScoreAgainst(store);
    const playback = this.playback;
    this.library = new LibraryView({
      select: (id) => void this.select(id),
      remove: (id) => void this.remove(id),
      query: (q) => { this.query = q; this.renderLibrary(); },
    }, this.query);
    this.timeline = new TimelineView({
      seek: (f) => playback.seek(f),
      togglePlay: () => playback.toggle(),
      step: (n) => playback.seek(playback.frame + n),
      first: () => playback.seek(0),
      last: () => playback.seek(Number.MAX_SAFE_INTEGER),
      setSpeed: (s) => { playback.speed = s; },
      scrubbing: (active) => playback.scrubbing(active),
    });
    this.annotations = new Annotations({
      store, client, entries: () => this.entries, seek: (f) => playback.seek(f),
      notify: (message, tone = 'info', action) => notices.notify(message, { tone, action, ms: action ? 10000 : undefined }),
      errors: (list) => this.errors.add(list),
      changed: (trialId) => { this.channel.changed(['annotations'], [trialId]); void this.scoreChoice.refresh(); },
      setsShown: (sets) => { this.shownSets = sets; this.updateReference(); },
    });
    this.files = new FileInput({
      store, client, errors: this.errors, notices, status: this.status,
      importSets: (files) => this.annotations.importFiles(files),
      trialsChanged: () => this.channel.changed(['trials', 'sources']),
      refresh: () => this.refresh(),
      selectedId: () => this.selectedId,
      select: (id) => this.select(id),
    });
    this.helpButton = h('button', { type: 'button', class: 'icon', 'aria-label': 'Keyboard shortcuts (?)', title: 'Keyboard shortcuts (?)' }, '?');
    this.helpButton.addEventListener('click', () => this.help.toggle());
    this.views = new WorkbenchViews({
      image: (req, palette) => this.segmentation.image(req, palette),
      cell: (i, j) => this.segmentation.cell(i, j),
      seekCell: (row, col) => { playback.pauseAt(row); this.setGhost(col); },
      setWrist: (mode) => void this.setWrist(mode),
    }, this.wrist);
    this.panel = new SegPanel({
      change: (p) => void this.setSegParams(p),
      cancel: () => this.cancelSegmentation(),
      retry: () => void this.segmentation.segmentOpen(),
    }, defaultParams());
    this.segmentation = new Segmentation({
      client, panel: this.panel, heatmap: this.views.heatmap, timeline: this.timeline,
      setCuts: (cuts) => this.annotations.setCuts(cuts),
      opened: () => this.opened,
    });
    this.timeline.root.append(this.annotations.root);
    this.root = h('div', { class: 'workbench' }, this.views.root, this.timeline.root);
    keepViewsHeight(this.root, this.views.root, this.timeline.root);
    this.actions = [...this.files.controls,
      ...libraryFileControls({ store, channel: this.channel, notify: (t, o) => notices.notify(t, o), refresh: () => this.refresh() })];
    this.side = [this.library.root, this.panel.root, this.errors.root];
    this.overlays = [this.help.root, ...this.files.overlays];
    this.scoreChoice = new SetChoice(this.host(), 'workbench-score', true);
    this.panel.setScoreChoice(this.scoreChoice.root);
    this.scoreAgainst.onChange(() => this.updateReference());
    installKeys({
      playback, help: this.help, annotations: this.annotations,
      resetCamera: () => this.views.hand?.resetCamera(),
      clearGhost: () => this.setGhost(null),
      active: () => deps.active(),
    });
  }

  /** Listens to the worker and the other tabs and restores the saved parameters (before the core has loaded). */
  async restore(): Promise<void> {
    this.client.onRestart = (message, lost) => void this.onWorkerRestart(message, lost);
    this.channel.onChange = (c) => void this.onOtherTab(c);
    await this.scoreAgainst.restore();
    const saved = await this.store.setting<SegParams>('segParams');
    if (saved && typeof saved === 'object' && Array.isArray(saved.offsets)) {
      this.segmentation.params = { ...defaultParams(), ...saved };
      this.panel.setParams(this.segmentation.params);
      this.applyWrist(this.segmentation.params.wrist);
    }
  }

  /**
   * With the core loaded: the 3D hand, the frame loop, the library (the demo added on the
   * first start) and the trial open last time.
   */
  async start(core: { version: string; skeleton: Skeleton }): Promise<void> {
    this.status.idle(`core ${core.version}`);
    this.views.createHand(core.skeleton);
    requestAnimationFrame((t) => this.tick(t));
    await this.refresh();
    // `?demo=off` starts with an empty library (the end-to-end tests use it to stay fast).
    const demoOff = new URLSearchParams(location.search).get('demo') === 'off';
    if (!demoOff && this.entries.length === 0 && !(await this.store.setting<boolean>('demoSeeded'))) await this.files.loadDemo(false);
    const last = await this.store.setting<string>('selectedId');
    const first = last && this.entries.some((e) => e.id === last) ? last : this.entries[0]?.id;
    if (first) await this.select(first);
  }

  /** Where the help's *Take the tour* goes. */
  onTour(open: () => void): void {
    this.help.tour = open;
  }

  /** What the other pages may use of the workbench (see `PageHost`). */
  host(): PageHost {
    return {
      store: this.store,
      client: this.client,
      scoreAgainst: this.scoreAgainst,
      entries: () => this.entries,
      onLibraryChange: (l) => { this.libraryListeners.push(l); },
      selectedId: () => this.selectedId,
      onSelect: (l) => { this.selectListeners.push(l); },
      open: async (id, show = true) => {
        if (show) this.deps.show();
        if (id !== this.selectedId) await this.select(id);
      },
      refresh: () => this.refresh(),
      segParams: () => {
        const p = this.segmentation.params;
        return { ...p, offsets: [...p.offsets] };
      },
      setSegParams: (p) => { this.panel.setParams(p); void this.setSegParams(p); },
      notify: (message, tone = 'info') => this.notices.notify(message, { tone }),
      filteredEntries: () => queryLibrary(this.entries, this.query),
      seek: (f) => this.playback.pauseAt(f),
      frame: () => this.playback.frame,
      setSegmentColour: (colour, key) => {
        const bound = colour && ((seg: { startFrame: number; endFrame: number }) => (this.selectedId ? colour(this.selectedId, seg) : null));
        this.segmentKey = key ?? null;
        this.timeline.setSegmentFill(bound, key && this.selectedId ? key(this.selectedId) : null);
        this.views.heatmap.setSquareColour(bound);
      },
    };
  }

  /** The hooks the end-to-end tests use. */
  testHooks(): TestHooks {
    return testHooks({
      selectedId: () => this.selectedId,
      opened: () => this.opened,
      trials: () => this.entries.length,
      flushFrame: () => this.flushFrame(),
      client: this.client,
      playback: this.playback,
      segmentation: this.segmentation,
      views: this.views,
      annotations: this.annotations,
      scoreAgainst: () => this.scoreAgainst.value,
    });
  }

  private async refresh(): Promise<void> {
    this.entries = await this.store.list();
    this.renderLibrary();
    for (const l of this.libraryListeners) l();
  }

  private renderLibrary(): void {
    this.library.render(this.entries, this.selectedId);
  }

  /** Opens trial `id` for viewing and segments it. */
  private async select(id: string): Promise<void> {
    const source = await this.store.source(id);
    if (!source) return;
    this.selectedId = id;
    this.renderLibrary();
    for (const l of this.selectListeners) l(id);
    void this.store.setSetting('selectedId', id);
    try {
      const wrist = this.wrist;
      const opened = await this.client.request('openTrial', { name: id, text: source.trialText, annotation: source.annotation, wrist });
      if (this.selectedId !== id) return; // another trial was chosen meanwhile
      this.opened = opened;
      // The wrist mode changed while the trial was opening: its positions follow the buttons.
      if (wrist !== this.wrist) void this.setWrist(this.wrist);
      this.playback.pause();
      this.views.hand?.frameTrial(opened.positionsMm, opened.nJoints);
      this.timeline.setTrial(opened);
      if (this.segmentKey) this.timeline.setSegmentKey(this.segmentKey(id));
      this.segmentation.setReference({ name: this.scoreAgainst.value, intervals: null });
      void this.annotations.setTrial(id, opened.nFrames);
      this.setGhost(null);
      this.playback.seek(0);
      this.panel.setFrames(opened.nFrames);
      void this.segmentation.segmentOpen();
    } catch (e) {
      this.errors.add([toReaderError(id, e)]);
    }
  }

  private async remove(id: string): Promise<void> {
    const removed = await this.store.delete(id);
    this.channel.changed(['trials', 'sources']);
    if (this.selectedId === id) this.close();
    await this.refresh();
    if (removed) {
      this.notices.notify(`Deleted ${id}.`, {
        ms: 10000,
        action: { label: 'Undo', run: () => void this.store.put(removed.entry, removed.source, removed.sets).then(() => this.refresh()) },
      });
    }
  }

  private close(): void {
    this.selectedId = null;
    for (const l of this.selectListeners) l(null);
    this.opened = null;
    this.playback.pause();
    this.segmentation.clear();
    this.timeline.setTrial(null);
    void this.annotations.setTrial(null, 0);
    this.views.hand?.setFrame(null, 0, 0);
    this.playback.invalidate();
  }

  /** The wrist mode on the buttons, the panel and in the parameters (no recompute). */
  private applyWrist(mode: WristMode): void {
    this.wrist = mode;
    this.views.showWrist(mode);
    this.panel.setWrist(mode);
    const seg = this.segmentation;
    if (seg.params.wrist !== mode) {
      seg.params = { ...seg.params, wrist: mode };
      void this.store.setSetting('segParams', seg.params);
    }
  }

  /** One wrist mode for the 3D hand and the segmentation's features (the hand model, docs/method.md). */
  private async setWrist(mode: WristMode): Promise<void> {
    const changed = mode !== this.segmentation.params.wrist;
    this.applyWrist(mode);
    if (changed) void this.segmentation.segmentOpen();
    if (!this.opened) return;
    const opened = this.opened;
    try {
      const { positionsMm } = await this.client.request('setWristMode', { wrist: mode });
      if (this.opened === opened) {
        opened.positionsMm = positionsMm;
        this.playback.invalidate();
      }
    } catch (e) {
      this.errors.add([toReaderError(opened.name, e)]);
    }
  }

  /** New parameters from the panel: remember them and segment the open trial. */
  private async setSegParams(p: SegParams): Promise<void> {
    const wristChanged = p.wrist !== this.wrist;
    this.segmentation.params = p;
    void this.store.setSetting('segParams', p);
    if (wristChanged) void this.setWrist(p.wrist);
    void this.segmentation.segmentOpen();
  }

  /**
   * Cancel: the worker is replaced (a WASM call cannot be interrupted); the parameters go
   * back to the last finished ones of this trial, the trial is re-sent to the new worker and
   * that result recomputed there (its summary is still shown meanwhile).
   */
  private cancelSegmentation(): void {
    const prev = this.segmentation.cancel();
    if (prev) {
      const wristChanged = prev.wrist !== this.wrist;
      this.segmentation.params = prev;
      this.panel.setParams(prev);
      void this.store.setSetting('segParams', prev);
      if (wristChanged) this.applyWrist(prev.wrist);
    }
    void this.resend(prev !== undefined);
  }

  /** Re-sends the open trial to a fresh worker (keeping playhead and camera), then segments. */
  private async resend(segment: boolean): Promise<void> {
    const id = this.selectedId, o = this.opened;
    if (!id || !o) return;
    const source = await this.store.source(id);
    if (!source || this.opened !== o) return;
    try {
      const again = await this.client.request('openTrial', { name: id, text: source.trialText, annotation: source.annotation, wrist: this.wrist });
      if (this.opened !== o) return;
      o.positionsMm = again.positionsMm;
      this.playback.invalidate();
      if (segment) await this.segmentation.segmentOpen();
      else this.views.heatmap.setMessage(this.segmentation.shown ? 'cancelled — the matrix image needs a recompute (Compute)' : 'cancelled');
    } catch (e) {
      if (!(e instanceof ComputeError && (e.cancelled || e.crashed))) this.errors.add([toReaderError(id, e)]);
    }
  }

  /** Another tab changed the library: re-read the list; reopen the open trial if it changed or went. */
  private async onOtherTab(c: LibraryChange): Promise<void> {
    if (c.trials && c.stores.every((s) => s === 'annotations')) {
      // Annotation edits: the open trial's lane follows, quietly; the analysis pages re-read.
      await this.annotations.externalChange(c.trials);
      for (const l of this.libraryListeners) l();
      return;
    }
    void this.annotations.externalChange();
    await this.refresh();
    if (this.selectedId && !this.entries.some((e) => e.id === this.selectedId)) this.close();
    this.notices.notify('The library was changed in another tab; this tab shows the new state.', { ms: 6000 });
  }

  private async onWorkerRestart(message: string, lost: string[]): Promise<void> {
    this.notices.notify(restartNotice('compute worker', message, lost, this.selectedId), { tone: 'warn', ms: 0 });
    if (this.selectedId) await this.select(this.selectedId);
  }

  /** The reference track and the measures follow the "Score against" set of the open trial. */
  private updateReference(): void {
    if (!this.opened || !this.selectedId) return;
    const name = this.scoreAgainst.value, id = this.selectedId;
    const set = this.shownSets.find((s) => s.trialId === id && s.name === name);
    const intervals = set && set.intervals.length ? set.intervals : null;
    this.timeline.setReference(name, intervals);
    this.segmentation.setReference({ name, intervals });
  }

  private setGhost(col: number | null): void {
    this.views.setGhost(this.opened, col);
  }

  /** Hands the playhead frame to the 3D view if it changed. */
  private flushFrame(): void {
    if (this.playback.takeDirty()) this.views.drawFrame(this.opened, this.playback.frame);
  }

  /** The frame loop: advances playback, then redraws what changed. */
  private tick(now: number): void {
    const p = this.playback;
    p.advance(now);
    this.flushFrame();
    this.timeline.update(p.frame, p.playing, p.speed);
    this.annotations.update(p.frame);
    this.views.heatmap.setPlayhead(p.frame);
    this.views.hand?.renderIfNeeded();
    requestAnimationFrame((t) => this.tick(t));
  }
}
