// The workbench: wires the library store, the compute worker and the views, owns the
// playback state and the frame loop. Views render what they are given; the worker
// computes; this file decides.
import { demoFiles } from '../demo/demo';
import { DEFAULT_QUERY, type LibraryQuery, type TrialEntry } from '../model/library';
import { displayLabel, intervalAt } from '../model/phases';
import { clampFrame, frameAtTime, nextSpeed } from '../model/timeline-math';
import type { LibraryStore } from '../store/db';
import type { ComputeClient } from '../worker/client';
import type { OpenedTrial, Skeleton, SynthPlanConfig, WristMode } from '../worker/protocol';
import { h } from '../view/dom';
import { HandView, webgl2Available, type HandSample } from '../view/hand3d';
import { GenerateDialog } from '../view/generate-dialog';
import { HelpOverlay } from '../view/help';
import { LibraryView, shortName } from '../view/library-view';
import { ErrorList, Notices } from '../view/messages';
import { TimelineView } from '../view/timeline';
import { ingest, toReaderError, type Readers, type TextFile } from './ingest';
import { actionFor, isTypingTarget, type Action } from './keymap';

/** Files larger than this are refused before reading (the core's reader limit is 64 MiB). */
export const MAX_FILE_BYTES = 64 * 1024 * 1024;

/** What the end-to-end tests may ask the running app (window.__handseg). */
export interface TestHooks {
  state(): { selectedId: string | null; frame: number; nFrames: number; playing: boolean; speed: number; trials: number; workerRestarts: number };
  seek(frame: number): void;
  /** Renders the 3D view and counts its pixels; null without WebGL. */
  sample(): HandSample | null;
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

    this.fileInput = h('input', { type: 'file', multiple: true, accept: '.txt,text/plain', class: 'visually-hidden', 'aria-label': 'GraspDB14 files to add', tabindex: -1 });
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
    this.hud = h('div', { class: 'hud', 'aria-hidden': 'true' });
    this.viewport = h('section', { class: 'viewport', 'aria-label': '3D hand view' },
      this.hud,
      h('div', { class: 'view-tools' }, reset, wristGroup),
      h('div', { class: 'legend', 'aria-hidden': 'true' }, h('span', { class: 'dot feature' }), 'feature points (th-tip, DIPs)'));

    const dropOverlay = h('div', { class: 'drop-overlay', hidden: true }, h('p', {}, 'Drop GraspDB14 trials and _annot.txt files to add them'));
    this.root.replaceChildren(
      h('header', { class: 'top' }, h('h1', {}, 'handseg'), h('span', { class: 'tagline' }, 'hand motion segmentation workbench'),
        h('div', { class: 'actions' }, addButton, this.fileInput, demoButton, generateButton, helpButton), this.status),
      h('main', { class: 'layout' },
        h('aside', { class: 'side' }, this.library.root, this.errors.root),
        h('div', { class: 'centre' }, this.viewport, this.timeline.root)),
      this.notices.root, this.help.root, this.generator.root, dropOverlay);
    this.installDrop(dropOverlay);
    document.addEventListener('keydown', (e) => this.onKey(e));
    document.addEventListener('keyup', (e) => { if (e.key === ' ' && !isTypingTarget(e.target as HTMLElement | null)) e.preventDefault(); });
  }

  /** Loads the core, the library and (on first start) the demo; then runs the frame loop. */
  async start(): Promise<void> {
    this.client.onRestart = (message) => void this.onWorkerRestart(message);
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
    const texts: TextFile[] = [];
    const tooBig: string[] = [];
    for (const f of files) {
      if (f instanceof File) {
        if (f.size > MAX_FILE_BYTES) tooBig.push(f.name);
        else texts.push({ name: f.name, text: await f.text() });
      } else texts.push(f);
    }
    this.errors.add(tooBig.map((file) => ({ file, line: null, message: `larger than ${MAX_FILE_BYTES >> 20} MiB; not read` })));
    this.status.textContent = `reading ${texts.length} file${texts.length === 1 ? '' : 's'}…`;
    const result = await ingest(texts, this.store, this.readers(), (done, total) => {
      this.status.textContent = `reading ${done} of ${total}…`;
    });
    this.errors.add(result.errors);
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
    void this.store.setSetting('selectedId', id);
    try {
      const opened = await this.client.request('openTrial', { name: id, text: source.trialText, annotation: source.annotation, wrist: this.wrist });
      if (this.selectedId !== id) return; // another trial was chosen meanwhile
      this.opened = opened;
      this.playing = false;
      this.hand?.frameTrial(opened.positionsMm, opened.nJoints);
      this.timeline.setTrial(opened);
      this.seek(0);
    } catch (e) {
      this.errors.add([toReaderError(id, e)]);
    }
  }

  private async remove(id: string): Promise<void> {
    const removed = await this.store.delete(id);
    if (this.selectedId === id) this.close();
    await this.refresh();
    if (removed) {
      this.notices.notify(`Deleted ${id}.`, {
        ms: 10000,
        action: { label: 'Undo', run: () => void this.store.put(removed.entry, removed.source).then(() => this.refresh()) },
      });
    }
  }

  private close(): void {
    this.selectedId = null;
    this.opened = null;
    this.playing = false;
    this.timeline.setTrial(null);
    this.hand?.setFrame(null, 0, 0);
    this.frameDirty = true;
  }

  private async setWrist(mode: WristMode): Promise<void> {
    this.wrist = mode;
    for (const [m, b] of this.wristButtons) b.setAttribute('aria-pressed', m === mode ? 'true' : 'false');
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

  private async onWorkerRestart(message: string): Promise<void> {
    this.notices.notify(`The compute worker stopped (${message}) and was restarted.`, { tone: 'warn', ms: 0 });
    if (this.selectedId) await this.select(this.selectedId);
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
      case 'escape': if (this.help.isOpen) this.help.toggle(); break;
    }
  }

  private onKey(e: KeyboardEvent): void {
    if (isTypingTarget(e.target as HTMLElement | null) || e.defaultPrevented) return;
    if (this.help.isOpen && e.key !== '?' && e.key !== 'Escape') return;
    const a = actionFor(e);
    if (!a) return;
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
    this.hand?.renderIfNeeded();
    requestAnimationFrame((t) => this.tick(t));
  }

  /** The hooks the end-to-end tests use. */
  testHooks(): TestHooks {
    return {
      state: () => ({
        selectedId: this.selectedId, frame: this.frame, nFrames: this.opened?.nFrames ?? 0, playing: this.playing,
        speed: this.speed, trials: this.entries.length, workerRestarts: this.client.restarts,
      }),
      seek: (f) => this.seek(f),
      sample: () => {
        this.flushFrame();
        return this.hand?.sample() ?? null;
      },
    };
  }
}
