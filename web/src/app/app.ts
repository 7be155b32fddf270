// Start-up and routing: lays out the page (header, the first-steps hint line, the tab bar,
// the library column beside the page shown), adds the pages to the router (the Workbench
// first, then Compare, Evaluate, Sweep, Clustering and Live, which use the workbench through
// its `PageHost`), applies the saved colour palette and loads the core. The core is loaded
// first ({@link App.create}): its method presets are installed before anything is built, as
// the panel's defaults come from them. Everything a page does lives in `pages/`.
// The library column (library and segmentation panel) belongs to the Workbench: it is open
// there and folded away on the other pages, which use the whole width; the *Library* button
// at the start of the tab bar opens or folds it on any page, remembered per page
// (docs/workbench.md).
import { HINTS_SETTING, PAGE_HINTS, tourSteps } from '../model/first-steps';
import { isPalette, setPalette as applyPalette, type Palette } from '../model/palette';
import { installPresets } from '../model/presets';
import type { Skeleton } from '../model/trial';
import tourMarkdown from '../../../docs/workbench.md?raw';
import type { LibraryStore } from '../store/db';
import { ClusterPage } from '../pages/cluster';
import { ComparePage } from '../pages/compare';
import { EvaluatePage } from '../pages/evaluate';
import { LivePage } from '../pages/live';
import { SweepPage } from '../pages/sweep';
import type { TestHooks } from '../pages/workbench/test-hooks';
import { Workbench } from '../pages/workbench/workbench';
import { h } from '../view/dom';
import { HintBar, TourDialog } from '../view/first-steps';
import { Notices } from '../view/messages';
import { paletteSelect } from '../view/palette-select';
import type { ComputeClient } from '../worker/client';
import { Pages } from './router';

export class App {
  /** The tab bar over the centre column; the workbench page is the first. */
  readonly pages = new Pages();
  private readonly notices = new Notices();
  private readonly workbench: Workbench;
  private readonly layout: HTMLElement;
  private readonly sideToggle: HTMLButtonElement;
  /** Per page: the library column open (true) or folded, as chosen; other pages take `isSideOpen`'s default. */
  private readonly sideOpen = new Map<string, boolean>();
  private readonly tour = new TourDialog(tourSteps(tourMarkdown));
  private readonly hints: HintBar;

  /**
   * Loads the core through the compute worker (its version, skeleton and method presets),
   * installs the presets, then builds the app. Throws when the core cannot be loaded.
   */
  static async create(root: HTMLElement, store: LibraryStore, client: ComputeClient): Promise<App> {
    const core = await client.request('hello', {});
    installPresets(await client.methodPresets());
    return new App(root, store, client, core);
  }

  private constructor(root: HTMLElement, private readonly store: LibraryStore, client: ComputeClient,
    private readonly core: { version: string; skeleton: Skeleton }) {
    const w: Workbench = new Workbench({
      store, client, notices: this.notices,
      show: () => this.pages.show(w.id),
      active: () => this.pages.shownId() === w.id,
    });
    this.workbench = w;
    const colourSelect = paletteSelect((p) => this.setPalette(p, true));
    const side = h('aside', { class: 'side', id: 'library-column', 'aria-label': 'Library and segmentation' }, ...w.side);
    this.sideToggle = h('button', {
      type: 'button', class: 'side-toggle', 'aria-controls': side.id, 'aria-expanded': 'true',
      title: 'Show or hide the library and the segmentation panel',
    }, h('span', { class: 'side-arrow', 'aria-hidden': 'true' }), 'Library');
    this.sideToggle.addEventListener('click', () => {
      const id = this.pages.shownId();
      if (id) this.sideOpen.set(id, !this.isSideOpen(id));
      this.applySide();
    });
    this.hints = new HintBar(PAGE_HINTS, () => this.tour.open(), () => void store.setSetting(HINTS_SETTING, true));
    this.hints.root.hidden = true;
    this.pages.onShow = (id) => this.hints.show(id);
    w.onTour(() => this.tour.open());
    // The hint line above the tab bar, so Tab from the tabs goes on into the page.
    this.layout = h('main', { class: 'layout' },
      this.hints.root,
      h('div', { class: 'tabs-row' }, this.sideToggle, this.pages.bar),
      side,
      h('div', { class: 'centre' }, this.pages.root));
    root.replaceChildren(
      h('header', { class: 'top' }, h('h1', {}, 'handseg'), h('span', { class: 'tagline' }, 'hand motion segmentation workbench'),
        h('div', { class: 'actions' }, ...w.actions, colourSelect, w.helpButton), w.status.root),
      this.layout,
      this.notices.root, ...w.overlays, this.tour.root);
    this.pages.onChange = () => this.applySide();
    this.pages.add(w);
    const host = w.host();
    this.pages.add(new ComparePage(host));
    this.pages.add(new EvaluatePage(host));
    this.pages.add(new SweepPage(host));
    this.pages.add(new ClusterPage(host));
    this.pages.add(new LivePage(host));
  }

  /** Restores the settings, then the workbench's library and last trial. */
  async start(): Promise<void> {
    await this.workbench.restore();
    const palette = await this.store.setting<Palette>('palette');
    this.hints.show(this.pages.shownId() ?? 'workbench');
    this.hints.root.hidden = (await this.store.setting<boolean>(HINTS_SETTING)) === true;
    if (isPalette(palette)) this.setPalette(palette, false);
    await this.workbench.start(this.core);
  }

  /** The hooks the end-to-end tests use (window.__handseg). */
  testHooks(): TestHooks {
    return this.workbench.testHooks();
  }

  /** Whether the library column is open on page `id`: on the Workbench by default, folded elsewhere. */
  private isSideOpen(id: string): boolean {
    return this.sideOpen.get(id) ?? id === this.workbench.id;
  }

  /** Opens or folds the library column for the page shown. */
  private applySide(): void {
    const id = this.pages.shownId();
    const open = id !== null && this.isSideOpen(id);
    this.layout.classList.toggle('side-folded', !open);
    this.sideToggle.setAttribute('aria-expanded', open ? 'true' : 'false');
  }

  /** Applies palette `p` to every view (live); with `save`, remembers it. */
  private setPalette(p: Palette, save: boolean): void {
    applyPalette(p);
    if (save) void this.store.setSetting('palette', p);
  }
}
