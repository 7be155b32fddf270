// The visible, dismissible list of reader errors, and short notices (with an optional
// action such as Undo) that fade on their own.
import { formatReaderError, type ReaderError } from '../model/trial';
import { h } from './dom';

export class ErrorList {
  readonly root: HTMLElement;
  private readonly list: HTMLUListElement;
  private errors: ReaderError[] = [];

  constructor() {
    this.list = h('ul');
    const clear = h('button', { type: 'button', class: 'link' }, 'Dismiss all');
    clear.addEventListener('click', () => this.set([]));
    this.root = h('section', { class: 'errors', role: 'alert', 'aria-label': 'Files that could not be read', hidden: true },
      h('header', {}, h('strong', {}, 'Could not read'), clear), this.list);
  }

  /** Adds errors (newest first). */
  add(errors: readonly ReaderError[]): void {
    if (errors.length) this.set([...errors, ...this.errors]);
  }

  /** The errors shown. */
  get items(): readonly ReaderError[] {
    return this.errors;
  }

  private set(errors: ReaderError[]): void {
    this.errors = errors;
    this.list.replaceChildren(...errors.map((e, i) => {
      const dismiss = h('button', { type: 'button', class: 'icon', 'aria-label': `Dismiss error for ${e.file}`, title: 'Dismiss' }, '✕');
      dismiss.addEventListener('click', () => this.set(this.errors.filter((_, k) => k !== i)));
      return h('li', {}, h('code', {}, formatReaderError(e)), dismiss);
    }));
    this.root.hidden = errors.length === 0;
  }
}

/** One line of status at the bottom-right; `notify` replaces the previous one. */
export class Notices {
  readonly root: HTMLElement;
  private timer = 0;

  constructor() {
    this.root = h('div', { class: 'notices', role: 'status', 'aria-live': 'polite' });
  }

  /** Shows `text` for `ms` (0 = until replaced), with an optional action button. */
  notify(text: string, opts: { ms?: number; action?: { label: string; run: () => void }; tone?: 'info' | 'warn' } = {}): void {
    clearTimeout(this.timer);
    const items: (Node | string)[] = [h('span', {}, text)];
    if (opts.action) {
      const { label, run } = opts.action;
      const b = h('button', { type: 'button', class: 'link' }, label);
      b.addEventListener('click', () => { this.clear(); run(); });
      items.push(b);
    }
    this.root.replaceChildren(h('div', { class: `notice ${opts.tone ?? 'info'}` }, ...items));
    const ms = opts.ms ?? 6000;
    if (ms > 0) this.timer = window.setTimeout(() => this.clear(), ms);
  }

  /** Removes the notice. */
  clear(): void {
    clearTimeout(this.timer);
    this.root.replaceChildren();
  }
}
