// Routing between the pages: one tab bar over the centre column (the library stays at the
// left). The workbench page (3D hand, SSSM, timeline) is the first; the comparison,
// evaluation, sweep, clustering and live-capture pages are added after it.
// The page shown is kept in the location hash (`#page=evaluate`) so a reload returns to it.
import type { Page } from '../pages/page';
import { h } from '../view/dom';

/** The tab bar and the page container. */
export class Pages {
  /** The tab bar (role tablist). */
  readonly bar: HTMLElement;
  /** Holds every page's root; only the selected one is visible. */
  readonly root: HTMLElement;
  private readonly pages: Page[] = [];
  private readonly tabs = new Map<string, HTMLButtonElement>();
  private current: Page | null = null;
  /** Called after another page was selected, with its id. */
  onChange: (id: string) => void = () => {};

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
    this.onChange(page.id);
    page.shown?.();
    this.onShow?.(page.id);
  }

  /** Called after another page was shown, with its id. */
  onShow: ((id: string) => void) | null = null;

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
