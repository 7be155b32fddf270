// The workbench: wires the library store, the compute worker and the views, owns the
// playback state and the frame loop. Views render what they are given; the worker
// computes; this file decides.
import { LibraryChannel, type LibraryChange } from '../store/backup';
import { libraryFileControls } from '../pages/workbench/library-file';
import { demoFiles } from '../pages/workbench/demo';
import { DEFAULT_QUERY, queryLibrary, type LibraryQuery, type TrialEntry } from '../model/library';
import { displayLabel, intervalAt } from '../model/phases';
import { clampFrame, frameAtTime, nextSpeed } from '../model/timeline-math';
import {
  COUNT_PLAN, coreParamsJson, DEFAULT_PARAMS, overallProgress, segmentationKey, STAGE_LABEL, stagePlan, type SegParams, type SegStage,
} from '../model/seg-params';
import type { ImageRequest } from '../model/sssm-view-math';
import type { LibraryStore } from '../store/db';
import { ComputeError, restartNotice, type ComputeClient } from '../worker/client';
import type { Palette } from '../model/palette';
import type { SegResult } from '../model/segmentation';
import type { SynthPlanConfig } from '../model/synth';
import type { OpenedTrial, Skeleton, WristMode } from '../model/trial';
import { HeatmapView } from '../view/heatmap';
import { paletteSelect } from '../view/palette-select';
import { isPalette, setPalette as applyPalette } from '../model/palette';
import { SegPanel } from '../view/seg-panel';
import { h } from '../view/dom';
import { HandView, webgl2Available, type HandSample } from '../view/hand3d';
import { GenerateDialog } from '../view/generate-dialog';
import { HelpOverlay } from '../view/help';
import { LibraryView, shortName } from '../view/library-view';
import { ErrorList, Notices } from '../view/messages';
import { TimelineView } from '../view/timeline';
import { ComparePage } from '../pages/compare';
import { EvaluatePage } from '../pages/evaluate';
import { SweepPage } from '../pages/sweep';
import { ClusterPage } from '../pages/cluster';
import { ingest, toReaderError, type Readers, type TextFile } from '../store/ingest';
import { actionFor, isActivatable, isTypingTarget, type Action } from '../model/keymap';
import { Annotations, type AnnotationTestState } from '../pages/workbench/annotations';
import { isSetFile } from '../model/annotation-io';
import { Pages } from './router';
import type { PageHost } from '../pages/page';
import { LivePage } from '../pages/live';

/** Files larger than this are refused before reading (the core's reader limit is 64 MiB). */
export const MAX_FILE_BYTES = 64 * 1024 * 1024;

/** The populated fraction of a banded SSSM is counted (O(n²), in steps) up to this length. */
export const COUNT_MAX_FRAMES = 12000;
/** Finished segmentations kept on the main thread (summary, contours), most recent last. */
const RESULT_CACHE = 32;

/** The segmentation state the end-to-end tests read. */
export interface SegState {
  /** `running`: segmenting; `counting`: segments shown, populated cells being counted. */
  status: 'idle' | 'running' | 'counting' | 'done' | 'error' | 'cancelled';
  /** Key of the result shown (null: none). */
  key: string | null;
  method: string | null;
  segments: { startFrame: number; endFrame: number }[];
  cuts: number[];
  populatedFraction: number | null;
  /** Progress messages received for the current request. */
  progressEvents: number;
  /** Segmentations finished since start (not counting cache hits). */
  computed: number;
  params: SegParams;
  /** Times the worker was replaced to cancel. */
  cancels: number;
  /** SSSM images drawn so far. */
  imagesDrawn: number;
}

/** What the end-to-end tests may ask the running app (window.__handseg). */
export interface TestHooks {
  state(): { selectedId: string | null; frame: number; nFrames: number; playing: boolean; speed: number; trials: number; workerRestarts: number; ghost: number | null };
  seek(frame: number): void;
  /** Renders the 3D view and counts its pixels; null without WebGL. */
  sample(): HandSample | null;
  seg(): SegState;
  /** Counts the SSSM canvas' pixels by colour class (css px of the matrix area). */
  sssmPixels(): { blue: number; grey: number; other: number; total: number };
  /** The SSSM view: css px per cell and the cell at its top left. */
  sssmView(): { scale: number; left: number; top: number; width: number; height: number; n: number };
  /** The annotation editor: sets of the open trial, the active one, selection, pending writes. */
  annotations(): AnnotationTestState;
}

export class App {
  private entries: TrialEntry[] = [];
  private query: LibraryQuery = DEFAULT_QUERY;
  private selectedId: string | null = null;
  private opened: OpenedTrial | null = null;
  private skeleton: Skeleton | null = null;
  private frame = 0;
  private playing = false;
  private resumeAfterScrub = false;
  private speed = 1;
  private wrist: WristMode = 'full';
  /** Playback clock, seconds since the first frame. */
  private playTime = 0;
  private lastTick: number | null = null;
  private frameDirty = true;

  private readonly library: LibraryView;
  private readonly timeline: TimelineView;
  private readonly errors = new ErrorList();
  private readonly notices = new Notices();
  private readonly help = new HelpOverlay();
  private readonly generator = new GenerateDialog({ generate: (c, progress, stopped) => this.generate(c, progress, stopped) });
  private hand: HandView | null = null;
  private readonly viewport: HTMLElement;
  private readonly hud: HTMLElement;
  private readonly status: HTMLElement;
  private readonly fileInput: HTMLInputElement;
  private readonly wristButtons = new Map<WristMode, HTMLButtonElement>();
  private readonly heatmap: HeatmapView;
  private readonly panel: SegPanel;
  private readonly views: HTMLElement;
  private segParams: SegParams = { ...DEFAULT_PARAMS, offsets: [...DEFAULT_PARAMS.offsets] };
  /** The segmentation shown (its SSSM lives in the worker under its key). */
  private segResult: SegResult | null = null;
  private readonly results = new Map<string, SegResult>();
  /** The parameters of the last finished segmentation per trial key (Cancel goes back to them). */
  private readonly lastDone = new Map<string, SegParams>();
  private segSeq = 0;
  /** Results whose populated-cell count was cancelled: not counted again by themselves. */
  private readonly noCount = new Set<string>();
  private segStatus: SegState['status'] = 'idle';
  private progressEvents = 0;
  private computed = 0;
  private ghost: number | null = null;
  /** Applies palette `p` to every view (live); with `save`, remembers it. */
  private setPalette(p: Palette, save: boolean): void {
    applyPalette(p);
    if (save) void this.store.setSetting('palette', p);
  }

  /** The tab bar over the centre column; the workbench page is the first. */
  readonly pages = new Pages();
  private readonly libraryListeners: (() => void)[] = [];
  private readonly selectListeners: ((id: string | null) => void)[] = [];
  /** Change notices to and from the app's other open tabs (issue 9). */
  private readonly channel = new LibraryChannel();
  /** The annotation editor under the timeline (issue 5). */
  private readonly annotations: Annotations;

  constructor(private readonly root: HTMLElement, private readonly store: LibraryStore, private readonly client: ComputeClient) {
    this.library = new LibraryView({
      select: (id) => void this.select(id),
      remove: (id) => void this.remove(id),
      query: (q) => { this.query = q; this.renderLibrary(); },
    }, this.query);
    this.timeline = new TimelineView({
      seek: (f) => this.seek(f),
      togglePlay: () => this.togglePlay(),
      step: (n) => this.seek(this.frame + n),
      first: () => this.seek(0),
      last: () => this.seek(Number.MAX_SAFE_INTEGER),
      setSpeed: (s) => { this.speed = s; },
      scrubbing: (active) => {
        if (active) { this.resumeAfterScrub = this.playing; this.playing = false; }
        else if (this.resumeAfterScrub) this.play();
      },
    });

    this.annotations = new Annotations({
      store: this.store, client: this.client, entries: () => this.entries, seek: (f) => this.seek(f),
      notify: (message, tone = 'info', action) => this.notices.notify(message, { tone, action, ms: action ? 10000 : undefined }),
      errors: (list) => this.errors.add(list),
      changed: (trialId) => this.channel.changed(['annotations'], [trialId]),
    });
    this.fileInput = h('input', { type: 'file', multiple: true, accept: '.txt,text/plain,.json,.csv,.eaf', class: 'visually-hidden', 'aria-label': 'GraspDB14 files to add', tabindex: -1 });
    this.fileInput.addEventListener('change', () => {
      const files = [...(this.fileInput.files ?? [])];
      this.fileInput.value = '';
      void this.addFiles(files);
    });
    const addButton = h('button', { type: 'button', class: 'primary' }, 'Add trials…');
    addButton.addEventListener('click', () => this.fileInput.click());
    const demoButton = h('button', { type: 'button' }, 'Reload demo');
    demoButton.addEventListener('click', () => void this.loadDemo(true));
    const generateButton = h('button', { type: 'button' }, 'Generate…');
    generateButton.addEventListener('click', () => this.generator.open());
    const helpButton = h('button', { type: 'button', class: 'icon', 'aria-label': 'Keyboard shortcuts (?)', title: 'Keyboard shortcuts (?)' }, '?');
    helpButton.addEventListener('click', () => this.help.toggle());
    const colourSelect = paletteSelect((p) => this.setPalette(p, true));
    this.status = h('span', { class: 'status', 'aria-live': 'polite' }, 'starting…');

    const reset = h('button', { type: 'button', title: 'Reset the camera (R)', 'aria-keyshortcuts': 'R' }, 'Reset view');
    reset.addEventListener('click', () => this.hand?.resetCamera());
    const wristGroup = h('div', { class: 'segmented', role: 'group', 'aria-label': 'Wrist rotations' });
    for (const [mode, label, title] of [['full', 'Full wrist', 'apply wrist flexion and abduction'], ['fixed-root', 'Fixed root', 'skip the wrist rotations']] as const) {
      const b = h('button', { type: 'button', 'aria-pressed': mode === this.wrist ? 'true' : 'false', title }, label);
      b.addEventListener('click', () => void this.setWrist(mode));
      this.wristButtons.set(mode, b);
      wristGroup.append(b);
    }
    this.heatmap = new HeatmapView({
      image: (req, palette) => this.sssmImage(req, palette),
      cell: (i, j) => this.sssmCell(i, j),
      seek: (row, col) => { this.playing = false; this.seek(row); this.setGhost(col); },
    });
    this.panel = new SegPanel({
      change: (p) => void this.setSegParams(p),
      cancel: () => this.cancelSegmentation(),
      retry: () => void this.segmentOpen(),
    }, this.segParams);
    this.hud = h('div', { class: 'hud', 'aria-hidden': 'true' });
    this.viewport = h('section', { class: 'viewport', 'aria-label': '3D hand view' },
      this.hud,
      h('div', { class: 'view-tools' }, reset, wristGroup),
      h('div', { class: 'legend', 'aria-hidden': 'true' }, h('span', { class: 'dot feature' }), 'feature points (th-tip, DIPs)'));

    const dropOverlay = h('div', { class: 'drop-overlay', hidden: true }, h('p', {}, 'Drop GraspDB14 trials, _annot.txt and annotation files (.json, .csv, .eaf) to add them'));
    this.timeline.root.append(this.annotations.root);
    this.views = h('div', { class: 'views' }, this.viewport, this.heatmap.root);
    this.root.replaceChildren(
      h('header', { class: 'top' }, h('h1', {}, 'handseg'), h('span', { class: 'tagline' }, 'hand motion segmentation workbench'),
        h('div', { class: 'actions' }, addButton, this.fileInput, demoButton, generateButton,
          ...libraryFileControls({ store, channel: this.channel, notify: (t, o) => this.notices.notify(t, o), refresh: () => this.refresh() }), colourSelect, helpButton), this.status),
      h('main', { class: 'layout' },
        h('aside', { class: 'side' }, this.library.root, this.panel.root, this.errors.root),
        h('div', { class: 'centre' }, this.pages.bar, this.pages.root)),
      this.notices.root, this.help.root, this.generator.root, dropOverlay);
    this.pages.add({ id: 'workbench', label: 'Workbench', root: h('div', { class: 'workbench' }, this.views, this.timeline.root) });
    this.pages.add(new ComparePage(this.host()));
    this.pages.add(new EvaluatePage(this.host()));
    this.pages.add(new SweepPage(this.host()));
    this.pages.add(new ClusterPage(this.host()));
    this.pages.add(new LivePage(this.host()));
    this.installDrop(dropOverlay);
    new ResizeObserver(() => this.sizeViews()).observe(this.views);
    document.addEventListener('keydown', (e) => this.onKey(e));
    document.addEventListener('keyup', (e) => { if (e.key === ' ' && !isTypingTarget(e.target as HTMLElement | null)) e.preventDefault(); });
  }

  /** Loads the core, the library and (on first start) the demo; then runs the frame loop. */
  async start(): Promise<void> {
    this.client.onRestart = (message, lost) => void this.onWorkerRestart(message, lost);
    this.channel.onChange = (c) => void this.onOtherTab(c);
    const saved = await this.store.setting<SegParams>('segParams');
    if (saved && typeof saved === 'object' && Array.isArray(saved.offsets)) {
      this.segParams = { ...DEFAULT_PARAMS, ...saved };
      this.panel.setParams(this.segParams);
      this.applyWrist(this.segParams.wrist);
    }
    const palette = await this.store.setting<Palette>('palette');
    if (isPalette(palette)) this.setPalette(palette, false);
    const hello = await this.client.request('hello', {});
    this.skeleton = hello.skeleton;
    this.status.textContent = `core ${hello.version}`;
    this.createHand(hello.skeleton);
    requestAnimationFrame((t) => this.tick(t));
    await this.refresh();
    // `?demo=off` starts with an empty library (the end-to-end tests use it to stay fast).
    const demoOff = new URLSearchParams(location.search).get('demo') === 'off';
    if (!demoOff && this.entries.length === 0 && !(await this.store.setting<boolean>('demoSeeded'))) await this.loadDemo(false);
    const last = await this.store.setting<string>('selectedId');
    const first = last && this.entries.some((e) => e.id === last) ? last : this.entries[0]?.id;
    if (first) await this.select(first);
  }

  private createHand(skeleton: Skeleton): void {
    if (!webgl2Available()) {
      this.viewport.append(h('p', { class: 'no-webgl', role: 'note' },
        '3D view unavailable: this browser could not create a WebGL2 context. The library and the timeline still work.'));
      return;
    }
    try {
      this.hand = new HandView(this.viewport, skeleton);
    } catch (e) {
      this.viewport.append(h('p', { class: 'no-webgl', role: 'note' }, `3D view unavailable: ${e instanceof Error ? e.message : String(e)}`));
    }
  }

  /** The worker's readers, for ingest. */
  private readers(): Readers {
    return {
      summarizeTrial: (name, text) => this.client.request('summarizeTrial', { name, text }),
      parseAnnotation: (name, text, nFrames) => this.client.request('parseAnnotation', { name, text, nFrames }),
    };
  }

  private async refresh(): Promise<void> {
    this.entries = await this.store.list();
    this.renderLibrary();
    for (const l of this.libraryListeners) l();
  }

  /** What the other pages may use of the app (see `PageHost`). */
  host(): PageHost {
    return {
      store: this.store,
      client: this.client,
      entries: () => this.entries,
      onLibraryChange: (l) => { this.libraryListeners.push(l); },
      selectedId: () => this.selectedId,
      onSelect: (l) => { this.selectListeners.push(l); },
      open: async (id, show = true) => {
        if (show) this.pages.show('workbench');
        if (id !== this.selectedId) await this.select(id);
      },
      refresh: () => this.refresh(),
      segParams: () => ({ ...this.segParams, offsets: [...this.segParams.offsets] }),
      setSegParams: (p) => { this.panel.setParams(p); void this.setSegParams(p); },
      notify: (message, tone = 'info') => this.notices.notify(message, { tone }),
      filteredEntries: () => queryLibrary(this.entries, this.query),
      seek: (f) => { this.playing = false; this.seek(f); },
      frame: () => this.frame,
      setSegmentColour: (colour) => {
        const bound = colour && ((seg: { startFrame: number; endFrame: number }) => (this.selectedId ? colour(this.selectedId, seg) : null));
        this.timeline.setSegmentFill(bound);
        this.heatmap.setSquareColour(bound);
      },
    };
  }

  private renderLibrary(): void {
    this.library.render(this.entries, this.selectedId);
  }

  /**
   * Reads and adds files (picked, dropped or demo). With `open`, the first trial the batch
   * stored is opened; a replaced open trial is always reopened.
   */
  async addFiles(files: readonly (File | TextFile)[], open = true): Promise<void> {
    if (files.length === 0) return;
    const all: TextFile[] = [];
    const tooBig: string[] = [];
    for (const f of files) {
      if (f instanceof File) {
        if (f.size > MAX_FILE_BYTES) tooBig.push(f.name);
        else all.push({ name: f.name, text: await f.text() });
      } else all.push(f);
    }
    this.errors.add(tooBig.map((file) => ({ file, line: null, message: `larger than ${MAX_FILE_BYTES >> 20} MiB; not read` })));
    // Annotation set files (JSON, CSV, .eaf, `<trial>@<set>_annot.txt`) go to the annotation sets.
    const texts = all.filter((f) => !isSetFile(f.name));
    const setFiles = all.filter((f) => isSetFile(f.name));
    if (setFiles.length) await this.annotations.importFiles(setFiles);
    if (texts.length === 0) return;
    this.status.textContent = `reading ${texts.length} file${texts.length === 1 ? '' : 's'}…`;
    const result = await ingest(texts, this.store, this.readers(), (done, total) => {
      this.status.textContent = `reading ${done} of ${total}…`;
    });
    this.errors.add(result.errors);
    if (result.stored.length) this.channel.changed(['trials', 'sources']);
    await this.refresh();
    const n = result.stored.length, a = result.annotated.length, bad = result.errors.length;
    this.status.textContent = `added ${n} trial${n === 1 ? '' : 's'}${a ? `, ${a} annotation${a === 1 ? '' : 's'}` : ''}${bad ? `, ${bad} not read` : ''}`;
    const reopen = this.selectedId && result.stored.includes(this.selectedId) ? this.selectedId : null;
    const target = reopen ?? (open || !this.selectedId ? result.stored[0] ?? null : null);
    if (target) await this.select(target);
  }

  /**
   * Generates a synthetic database into the library in chunks (so the page stays live and
   * Stop takes effect between chunks); answers how many trials were added.
   */
  private async generate(config: SynthPlanConfig, progress: (done: number, total: number) => void, stopped: () => boolean): Promise<number> {
    const CHUNK = 10;
    let total = Infinity;
    let added = 0;
    for (let start = 0; start < total && !stopped(); start += CHUNK) {
      const r = await this.client.request('generateTrials', { plan: config, start, count: CHUNK });
      total = r.total;
      await this.addFiles(r.files, false);
      added += r.files.length / 2;
      progress(Math.min(start + CHUNK, total), total);
    }
    return added;
  }

  private async loadDemo(explicit: boolean): Promise<void> {
    const files = await demoFiles();
    if (files.length === 0) {
      if (explicit) this.notices.notify('No demo trials in this build (data/demo/ is empty).', { tone: 'warn' });
      return;
    }
    await this.addFiles(files, explicit);
    await this.store.setSetting('demoSeeded', true);
  }

  /** Opens trial `id` for viewing. */
  async select(id: string): Promise<void> {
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
      this.playing = false;
      this.hand?.frameTrial(opened.positionsMm, opened.nJoints);
      this.timeline.setTrial(opened);
      void this.annotations.setTrial(id, opened.nFrames);
      this.setGhost(null);
      this.seek(0);
      this.panel.setFrames(opened.nFrames);
      void this.segmentOpen();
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
    this.playing = false;
    this.segSeq++;
    this.showResult(null, 'no trial');
    this.panel.setStatus({ kind: 'idle', message: 'open a trial to segment it' });
    this.segStatus = 'idle';
    this.timeline.setTrial(null);
    void this.annotations.setTrial(null, 0);
    this.hand?.setFrame(null, 0, 0);
    this.frameDirty = true;
  }

  /** The wrist mode on the buttons, the panel and in the parameters (no recompute). */
  private applyWrist(mode: WristMode): void {
    this.wrist = mode;
    for (const [m, b] of this.wristButtons) b.setAttribute('aria-pressed', m === mode ? 'true' : 'false');
    this.panel.setWrist(mode);
    if (this.segParams.wrist !== mode) {
      this.segParams = { ...this.segParams, wrist: mode };
      void this.store.setSetting('segParams', this.segParams);
    }
  }

  /** One wrist mode for the 3D hand and the segmentation's features (method.md §2). */
  private async setWrist(mode: WristMode): Promise<void> {
    const changed = mode !== this.segParams.wrist;
    this.applyWrist(mode);
    if (changed) void this.segmentOpen();
    if (!this.opened) return;
    const opened = this.opened;
    try {
      const { positionsMm } = await this.client.request('setWristMode', { wrist: mode });
      if (this.opened === opened) {
        opened.positionsMm = positionsMm;
        this.frameDirty = true;
      }
    } catch (e) {
      this.errors.add([toReaderError(opened.name, e)]);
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

  private setGhost(col: number | null): void {
    this.ghost = col;
    this.heatmap.setGhost(col);
    const o = this.opened;
    this.hand?.setGhost(o && col !== null ? o.positionsMm : null, o?.nJoints ?? 0, col);
  }

  /** Sizes the SSSM panel so its matrix area is square and leaves the hand room. */
  private sizeViews(): void {
    const w = this.views.clientWidth, hgt = this.views.clientHeight;
    const chrome = 96; // tools, readout and legend rows
    const side = Math.max(200, Math.min(hgt - chrome, Math.round(w * 0.58)));
    this.views.style.setProperty('--sssm-w', `${side}px`);
  }

  // --- segmentation (issue 3 point 5) ---------------------------------------------------

  /** New parameters from the panel: remember them and segment the open trial. */
  private async setSegParams(p: SegParams): Promise<void> {
    const wristChanged = p.wrist !== this.wrist;
    this.segParams = p;
    void this.store.setSetting('segParams', p);
    if (wristChanged) void this.setWrist(p.wrist);
    void this.segmentOpen();
  }

  /**
   * Segments the open trial with the current parameters in the worker (progress in the
   * panel), unless the result is cached; a result cached here is shown at once while the
   * worker makes sure it holds the SSSM for the images.
   */
  private async segmentOpen(): Promise<void> {
    const o = this.opened;
    if (!o) return;
    const params = this.segParams;
    const key = segmentationKey(o.trialKey, params);
    const seq = ++this.segSeq;
    const known = this.results.get(key);
    if (known) this.showResult(known);
    else if (this.segResult && this.segResult.nFrames === o.nFrames && this.segResult.key.startsWith(`${o.trialKey}|`)) {
      this.timeline.setSegments({ segments: this.segResult.segments, method: this.segResult.method, stale: true });
    } else this.showResult(null, 'computing…');
    this.progressEvents = 0;
    const plan = stagePlan(params.search);
    this.segStatus = 'running';
    if (!known) this.panel.setStatus({ kind: 'running', fraction: 0, label: 'starting' });
    try {
      const res = await this.client.request('segment', { key, paramsJson: coreParamsJson(params) },
        (done, total, stage) => {
          if (seq !== this.segSeq) return;
          this.progressEvents++;
          const st = (stage ?? 'contours') as SegStage;
          this.panel.setStatus({ kind: 'running', fraction: overallProgress(plan, st, done, total), label: STAGE_LABEL[st] ?? st });
        });
      if (seq !== this.segSeq) return;
      if (res.elapsedMs > 0 && !known) this.computed++;
      // A count made earlier (the worker's summary may predate it).
      if (res.populatedFraction === null && known?.populatedFraction != null) res.populatedFraction = known.populatedFraction;
      this.remember(res);
      this.lastDone.set(o.trialKey, params);
      this.showResult(res);
      if (res.populatedFraction === null && o.nFrames <= COUNT_MAX_FRAMES && !this.noCount.has(key)) await this.countPopulated(res, seq);
      else {
        this.segStatus = 'done';
        this.panel.setStatus({ kind: 'done' });
      }
    } catch (e) {
      if (seq !== this.segSeq) return;
      if (e instanceof ComputeError && (e.cancelled || e.crashed)) return; // handled where the worker was replaced
      const message = e instanceof ComputeError ? e.error.message : e instanceof Error ? e.message : String(e);
      this.segStatus = 'error';
      this.panel.setStatus({ kind: 'error', message });
      this.showResult(null, `not segmented: ${message}`);
    }
  }

  private remember(res: SegResult): void {
    this.results.delete(res.key);
    this.results.set(res.key, res);
    while (this.results.size > RESULT_CACHE) this.results.delete(this.results.keys().next().value as string);
  }

  /**
   * Counts the populated cells of a banded result in the worker (O(n²), progress in the
   * panel) while its segments are already shown.
   */
  private async countPopulated(res: SegResult, seq: number): Promise<void> {
    this.segStatus = 'counting';
    this.panel.setStatus({ kind: 'running', fraction: 0, label: STAGE_LABEL.populated });
    this.panel.setResult(res, 'counting…');
    try {
      const { populatedFraction } = await this.client.request('countPopulated', { key: res.key }, (done, total) => {
        if (seq !== this.segSeq) return;
        this.progressEvents++;
        this.panel.setStatus({ kind: 'running', fraction: overallProgress(COUNT_PLAN, 'populated', done, total), label: STAGE_LABEL.populated });
      });
      if (seq !== this.segSeq) return;
      res.populatedFraction = populatedFraction;
      this.remember(res);
      if (this.segResult === res) this.panel.setResult(res);
      this.segStatus = 'done';
      this.panel.setStatus({ kind: 'done' });
    } catch (e) {
      if (seq !== this.segSeq || (e instanceof ComputeError && (e.cancelled || e.crashed))) return;
      this.segStatus = 'done';
      this.panel.setStatus({ kind: 'error', message: `populated fraction not counted: ${e instanceof ComputeError ? e.error.message : String(e)}` });
    }
  }

  /** Shows a segmentation in the heatmap, the timeline and the panel (null: `message` instead). */
  private showResult(res: SegResult | null, message = ''): void {
    this.segResult = res;
    const note = res && res.populatedFraction === null
      ? (res.nFrames > COUNT_MAX_FRAMES ? `not counted (over ${COUNT_MAX_FRAMES.toLocaleString('en-US')} frames)` : this.noCount.has(res.key) ? 'not counted (cancelled)' : 'counting…')
      : '';
    this.panel.setResult(res, note);
    this.annotations.setCuts(res?.cuts ?? []);
    if (!res) {
      this.heatmap.setData(null, message || null);
      this.timeline.setSegments(null, message);
      return;
    }
    this.heatmap.setData({ key: res.key, nFrames: res.nFrames, contours: res.contours, segments: res.segments, radiusMm: res.radiusMm, method: res.method });
    this.timeline.setSegments({ segments: res.segments, method: res.method, stale: false });
  }

  /**
   * Cancel: the worker cannot be interrupted inside a WASM call, so it is replaced; the
   * parameters go back to the last finished ones of this trial, the trial is re-sent to the
   * new worker and that result recomputed there (its summary is still shown meanwhile).
   */
  private cancelSegmentation(): void {
    // A cancelled count is not started again by the recompute below.
    if (this.segStatus === 'counting' && this.segResult) this.noCount.add(this.segResult.key);
    this.segSeq++;
    this.client.cancel();
    this.segStatus = 'cancelled';
    this.panel.setStatus({ kind: 'cancelled' });
    const o = this.opened;
    const prev = o ? this.lastDone.get(o.trialKey) : undefined;
    if (prev) {
      const wristChanged = prev.wrist !== this.wrist;
      this.segParams = prev;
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
      this.frameDirty = true;
      if (segment) await this.segmentOpen();
      else {
        const res = this.segResult;
        this.heatmap.setMessage(res ? 'cancelled — the matrix image needs a recompute (Compute)' : 'cancelled');
      }
    } catch (e) {
      if (!(e instanceof ComputeError && (e.cancelled || e.crashed))) this.errors.add([toReaderError(id, e)]);
    }
  }

  private async sssmImage(req: ImageRequest, palette: Palette) {
    const res = this.segResult;
    if (!res) return null;
    try {
      return await this.client.request('sssmImage', { key: res.key, row0: req.row0, row1: req.row1, col0: req.col0, col1: req.col1, width: req.width, height: req.height, palette });
    } catch (e) {
      // The worker no longer holds it (replaced, or its cache moved on): compute it again.
      if (e instanceof ComputeError && /^not cached/.test(e.error.message) && this.segStatus !== 'running' && this.segResult === res) void this.segmentOpen();
      return null;
    }
  }

  private async sssmCell(i: number, j: number) {
    const res = this.segResult;
    if (!res) return null;
    return this.client.request('sssmCell', { key: res.key, i, j }).catch(() => null);
  }

  seek(frame: number): void {
    const n = this.opened?.nFrames ?? 0;
    this.frame = clampFrame(frame, n);
    this.playTime = this.opened?.timeS[this.frame] ?? 0;
    this.frameDirty = true;
  }

  private play(): void {
    if (!this.opened) return;
    if (this.frame >= this.opened.nFrames - 1) this.seek(0);
    this.playing = true;
    this.lastTick = null;
  }

  private togglePlay(): void {
    if (this.playing) this.playing = false;
    else this.play();
  }

  private run(a: Action): void {
    switch (a.type) {
      case 'toggle-play': this.togglePlay(); break;
      case 'step': this.playing = false; this.seek(this.frame + a.frames); break;
      case 'first': this.seek(0); break;
      case 'last': this.seek(Number.MAX_SAFE_INTEGER); break;
      case 'speed': this.speed = nextSpeed(this.speed, a.dir); break;
      case 'reset-camera': this.hand?.resetCamera(); break;
      case 'help': this.help.toggle(); break;
      case 'escape': if (this.help.isOpen) this.help.toggle(); else if (!this.annotations.escape()) this.setGhost(null); break;
      default: this.annotations.run(a, this.frame);
    }
  }

  private onKey(e: KeyboardEvent): void {
    if (isTypingTarget(e.target as HTMLElement | null) || e.defaultPrevented) return;
    if (this.help.isOpen && e.key !== '?' && e.key !== 'Escape') return;
    if (document.querySelector('dialog.ask[open]')) return; // a prompt of the annotation editor has the keys
    const a = actionFor(e);
    if (!a) return;
    // Enter on a button, link or tab activates it; it is the boundary key elsewhere.
    if (a.type === 'boundary' && isActivatable(e.target as HTMLElement | null)) return;
    // Playback keys belong to the workbench page; help and Escape work everywhere.
    if (this.pages.shownId() !== 'workbench' && a.type !== 'help' && a.type !== 'escape') return;
    e.preventDefault();
    this.run(a);
  }

  private installDrop(overlay: HTMLElement): void {
    let depth = 0;
    const hasFiles = (e: DragEvent) => e.dataTransfer?.types.includes('Files') ?? false;
    window.addEventListener('dragenter', (e) => { if (hasFiles(e)) { depth++; overlay.hidden = false; } });
    window.addEventListener('dragleave', (e) => { if (hasFiles(e) && --depth <= 0) { depth = 0; overlay.hidden = true; } });
    window.addEventListener('dragover', (e) => {
      if (!hasFiles(e)) return;
      e.preventDefault();
      if (e.dataTransfer) e.dataTransfer.dropEffect = 'copy';
    });
    window.addEventListener('drop', (e) => {
      e.preventDefault();
      depth = 0;
      overlay.hidden = true;
      void this.addFiles([...(e.dataTransfer?.files ?? [])]);
    });
  }

  /** Hands the current frame to the 3D view if it changed. */
  private flushFrame(): void {
    if (!this.frameDirty) return;
    this.frameDirty = false;
    const o = this.opened;
    this.hand?.setFrame(o ? o.positionsMm : null, o?.nJoints ?? 0, this.frame);
    const iv = o ? intervalAt(o.intervals, this.frame) : null;
    this.hud.textContent = o ? `${shortName(o.name)} · frame ${this.frame + 1}${iv ? ` · ${displayLabel(iv.label)}` : ''}` : '';
  }

  /** The frame loop: advances playback, then redraws what changed. */
  private tick(now: number): void {
    const o = this.opened;
    if (this.playing && o) {
      if (this.lastTick !== null) this.playTime += ((now - this.lastTick) / 1000) * this.speed;
      this.lastTick = now;
      const end = o.timeS[o.nFrames - 1] ?? 0;
      const f = frameAtTime(o.timeS, this.playTime);
      if (f !== this.frame) { this.frame = f; this.frameDirty = true; }
      if (this.playTime >= end) { this.playing = false; this.seek(o.nFrames - 1); }
    }
    this.flushFrame();
    this.timeline.update(this.frame, this.playing, this.speed);
    this.annotations.update(this.frame);
    this.heatmap.setPlayhead(this.frame);
    this.hand?.renderIfNeeded();
    requestAnimationFrame((t) => this.tick(t));
  }

  /** The hooks the end-to-end tests use. */
  testHooks(): TestHooks {
    return {
      state: () => ({
        selectedId: this.selectedId, frame: this.frame, nFrames: this.opened?.nFrames ?? 0, playing: this.playing,
        speed: this.speed, trials: this.entries.length, workerRestarts: this.client.restarts, ghost: this.ghost,
      }),
      seg: () => ({
        status: this.segStatus, key: this.segResult?.key ?? null, method: this.segResult?.method ?? null,
        segments: this.segResult?.segments ?? [], cuts: this.segResult?.cuts ?? [], populatedFraction: this.segResult?.populatedFraction ?? null,
        progressEvents: this.progressEvents, computed: this.computed, params: this.segParams, cancels: this.client.cancels,
        imagesDrawn: this.heatmap.imagesDrawn,
      }),
      sssmPixels: () => {
        const c = this.heatmap.canvas;
        const ctx = c.getContext('2d');
        const out = { blue: 0, grey: 0, other: 0, total: 0 };
        if (!ctx || c.width === 0) return out;
        const px = ctx.getImageData(0, 0, c.width, c.height).data;
        for (let k = 0; k < px.length; k += 4) {
          const r = px[k] ?? 0, g = px[k + 1] ?? 0, b = px[k + 2] ?? 0, a = px[k + 3] ?? 0;
          if (a < 250) continue;
          out.total++;
          if (b > r + 40 && b > g + 30) out.blue++;
          else if (Math.abs(r - g) < 6 && Math.abs(g - b) < 6) out.grey++;
          else out.other++;
        }
        return out;
      },
      sssmView: () => {
        const v = this.heatmap.currentView;
        return { scale: v.scale, left: v.left, top: v.top, width: v.width, height: v.height, n: v.n };
      },
      seek: (f) => this.seek(f),
      annotations: () => this.annotations.testState(),
      sample: () => {
        this.flushFrame();
        return this.hand?.sample() ?? null;
      },
    };
  }
}
