// First start: a short hint above each page (docs/workbench.md, "A tour") with a button to
// the tour, and the tour itself as a dialog; the user can hide the hints (remembered).
import type { TourStep } from '../model/first-steps';
import { h, trapFocus } from './dom';

export class TourDialog {
  readonly root: HTMLDialogElement;

  constructor(steps: readonly TourStep[]) {
    const close = h('button', { type: 'button', class: 'icon', 'aria-label': 'Close the tour' }, '✕');
    close.addEventListener('click', () => this.root.close());
    this.root = h('dialog', { class: 'tour', 'aria-labelledby': 'tour-title' },
      h('header', {}, h('h2', { id: 'tour-title' }, 'A tour of handseg'), close),
      h('ol', { class: 'tour-steps' }, ...steps.map((s) => h('li', {}, s.title ? h('strong', {}, s.title) : null, s.title ? ' ' : null, s.text))),
      h('p', { class: 'hint' }, 'The same steps are in the documentation: docs/workbench.md, “A tour”. Press ? for every key.'));
    this.root.addEventListener('click', (e) => { if (e.target === this.root) this.root.close(); });
    trapFocus(this.root);
  }

  open(): void {
    if (!this.root.open) this.root.showModal();
  }
}

/** The hint line above the pages: the shown page's hint, *Take the tour* and *Hide hints*. */
export class HintBar {
  readonly root: HTMLElement;
  private readonly text: HTMLElement;

  constructor(private readonly hints: Readonly<Record<string, string>>, tour: () => void, hide: () => void) {
    this.text = h('p', {});
    const tourButton = h('button', { type: 'button', class: 'link' }, 'Take the tour');
    tourButton.addEventListener('click', tour);
    const hideButton = h('button', { type: 'button', class: 'icon', 'aria-label': 'Hide the hints (the tour stays in the ? help)', title: 'Hide the hints' }, '✕');
    hideButton.addEventListener('click', () => { this.root.hidden = true; hide(); });
    this.root = h('div', { class: 'page-hint', role: 'note', 'aria-label': 'Hint' }, this.text, tourButton, hideButton);
  }

  /** Shows the hint of page `id`. */
  show(id: string): void {
    this.text.textContent = this.hints[id] ?? '';
    this.root.dataset.page = id;
  }
}
