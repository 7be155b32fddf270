// The pages of the workbench: one tab bar over the centre column (the library stays at the
// left). The workbench page (3D hand, SSSM, timeline) is the first; the comparison,
// evaluation, clustering and live-capture pages register themselves through `add`.
// The page shown is kept in the location hash (`#page=evaluate`) so a reload returns to it.
import type { TrialEntry } from '../model/library';
import type { SegParams } from '../model/seg-params';
import type { LibraryStore } from '../store/db';
import type { ComputeClient } from '../worker/client';
import { h } from '../view/dom';

/** One page: a root element shown in the centre column while its tab is selected. */
export interface Page {
  /** Stable id, used in the location hash (lowercase letters and dashes). */
  readonly id: string;
  /** Tab text. */
  readonly label: string;
  readonly root: HTMLElement;
  /** Called each time the page becomes visible (lazy work starts here). */
  shown?(): void;
  /** Called when another page is selected. */
  hidden?(): void;
}

/** What a page may use of the app: the store, the compute worker, the library, the open trial. */
export interface PageHost {
  readonly store: LibraryStore;
  readonly client: ComputeClient;
  /** The library as last listed (sorted by the store). */
  entries(): readonly TrialEntry[];
  /** Called after every change of the library (add, delete, annotation import). */
  onLibraryChange(listener: () => void): void;
  /** Id of the trial open in the workbench, or null. */
  selectedId(): string | null;
  /** Called after another trial was opened in the workbench. */
  onSelect(listener: (id: string | null) => void): void;
  /** Opens a trial in the workbench; with `show`, switches to the workbench page. */
  open(id: string, show?: boolean): Promise<void>;
  /** Re-reads the library from the store (after a page wrote to it). */
  refresh(): Promise<void>;
  /** The segmentation parameters of the panel (a copy). */
  segParams(): SegParams;
  /** Sets the panel's parameters and re-segments the open trial. */
  setSegParams(p: SegParams): void;
  /** The entries the library's filter shows, in its order. */
  filteredEntries(): readonly TrialEntry[];
  /** Moves the workbench's playhead to `frame` of the open trial (clamped). */
  seek(frame: number): void;
  /** The workbench's playhead frame. */
  frame(): number;
  /** A transient message at the bottom of the page. */
  notify(message: string, tone?: 'info' | 'warn'): void;
  /**
   * Colours the workbench's computed segments (timeline lane, SSSM squares) by `colour`
   * (trial id, segment) → CSS colour or null for the default; null clears it.
   */
  setSegmentColour(colour: SegmentColourOf | null): void;
}

/** A segment's colour on the workbench (e.g. its cluster), or null for the default. */
export type SegmentColourOf = (trialId: string, seg: { startFrame: number; endFrame: number }) => string | null;

/** The tab bar and the page container. */
export class Pages {
  /** The tab bar (role tablist). */
  readonly bar: HTMLElement;
  /** Holds every page's root; only the selected one is visible. */
  readonly root: HTMLElement;
  private readonly pages: Page[] = [];
  private readonly tabs = new Map<string, HTMLButtonElement>();
  private current: Page | null = null;

  constructor() {
    this.bar = h('div', { class: 'page-tabs', role: 'tablist', 'aria-label': 'Pages' });
    this.root = h('div', { class: 'pages' });
    this.bar.addEventListener('keydown', (e) => this.onKey(e));
    window.addEventListener('hashchange', () => this.fromHash());
  }

  /** Adds a page (its tab last); the first page added is shown until another is chosen. */
  add(page: Page): void {
    const tab = h('button', {
      type: 'button', role: 'tab', id: `tab-${page.id}`, 'aria-controls': `page-${page.id}`,
      'aria-selected': 'false', tabindex: -1,
    }, page.label);
    tab.addEventListener('click', () => this.show(page.id));
    page.root.id = `page-${page.id}`;
    page.root.setAttribute('role', 'tabpanel');
    page.root.setAttribute('aria-labelledby', tab.id);
    page.root.classList.add('page');
    page.root.hidden = true;
    this.pages.push(page);
    this.tabs.set(page.id, tab);
    this.bar.append(tab);
    this.root.append(page.root);
    if (!this.current) this.select(page);
    else if (hashPage() === page.id) this.select(page);
  }

  /** Id of the page shown. */
  shownId(): string | null {
    return this.current?.id ?? null;
  }

  /** Shows page `id` (unknown ids are ignored) and records it in the hash. */
  show(id: string): void {
    const page = this.pages.find((p) => p.id === id);
    if (!page) return;
    this.select(page);
    const hash = id === this.pages[0]?.id ? '' : `#page=${id}`;
    if (location.hash !== hash) history.replaceState(null, '', hash || location.pathname + location.search);
  }

  private select(page: Page): void {
    if (this.current === page) return;
    const previous = this.current;
    this.current = page;
    for (const p of this.pages) {
      const on = p === page;
      p.root.hidden = !on;
      const tab = this.tabs.get(p.id);
      tab?.setAttribute('aria-selected', on ? 'true' : 'false');
      if (tab) tab.tabIndex = on ? 0 : -1;
    }
    previous?.hidden?.();
    page.shown?.();
  }

  private fromHash(): void {
    const id = hashPage();
    const page = this.pages.find((p) => p.id === id) ?? this.pages[0];
    if (page) this.select(page);
  }

  /** Arrow keys, Home and End move between tabs (WAI-ARIA tabs pattern, automatic activation). */
  private onKey(e: KeyboardEvent): void {
    const i = this.pages.findIndex((p) => p === this.current);
    if (i < 0) return;
    const n = this.pages.length;
    const to = e.key === 'ArrowRight' ? (i + 1) % n : e.key === 'ArrowLeft' ? (i + n - 1) % n
      : e.key === 'Home' ? 0 : e.key === 'End' ? n - 1 : -1;
    if (to < 0) return;
    e.preventDefault();
    e.stopPropagation();
    const page = this.pages[to];
    if (!page) return;
    this.show(page.id);
    this.tabs.get(page.id)?.focus();
  }
}

/** The page id in the location hash (`#page=ID`), or null. */
function hashPage(): string | null {
  const m = /^#page=([a-z-]+)$/.exec(location.hash);
  return m?.[1] ?? null;
}
