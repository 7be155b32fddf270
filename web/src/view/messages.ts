// The visible, dismissible list of reader errors, and short notices (with an optional
// action such as Undo) that fade on their own.
import { ExpiringText, STATUS_MS } from '../model/expiring';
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

/** Most notices shown at once; a further one pushes the oldest out. */
export const MAX_NOTICES = 3;

/**
 * Short notices at the bottom-right, newest last, each with its own time and a close button.
 * A notice never hides the ones before it (a worker's crash notice naming what was lost stays
 * when the recovery's notice follows); the same text again replaces its earlier copy. Clicks
 * outside their buttons go through to the page underneath.
 */
export class Notices {
  readonly root: HTMLElement;

  constructor() {
    this.root = h('div', { class: 'notices', role: 'status', 'aria-live': 'polite' });
  }

  /**
   * Shows `text` for `ms` (default 6 s, a warning 15 s; 0 = until closed or pushed out), with
   * an optional action button.
   */
  notify(text: string, opts: { ms?: number; action?: { label: string; run: () => void }; tone?: 'info' | 'warn' } = {}): void {
    const items: (Node | string)[] = [h('span', {}, text)];
    const notice = h('div', { class: `notice ${opts.tone ?? 'info'}` });
    let timer = 0;
    const remove = (): void => { clearTimeout(timer); notice.remove(); };
    if (opts.action) {
      const { label, run } = opts.action;
      const b = h('button', { type: 'button', class: 'link' }, label);
      b.addEventListener('click', () => { remove(); run(); });
      items.push(b);
    }
    const close = h('button', { type: 'button', class: 'notice-close', 'aria-label': 'Close this notice', title: 'Close' }, '✕');
    close.addEventListener('click', remove);
    notice.append(...items, close);
    for (const old of [...this.root.children]) if (old.firstElementChild?.textContent === text) old.remove();
    this.root.append(notice);
    while (this.root.children.length > MAX_NOTICES) this.root.firstElementChild?.remove();
    const ms = opts.ms ?? (opts.tone === 'warn' ? 15000 : 6000);
    if (ms > 0) timer = window.setTimeout(remove, ms);
  }

  /** Removes every notice. */
  clear(): void {
    this.root.replaceChildren();
  }
}

/**
 * The header's status line: one short message (reading progress, what a batch added) that
 * expires back to the idle text (the core's version). It never pushes the header's buttons
 * onto two lines: a message longer than the room left beside them (a narrow window) drops
 * below the header's right end, whole, until it expires (docs/workbench.md).
 */
export class StatusLine {
  readonly root: HTMLElement;
  private readonly text: ExpiringText;
  private idleText: string;

  constructor(initial: string) {
    this.idleText = initial;
    this.root = h('span', { class: 'status', 'aria-live': 'polite' });
    this.text = new ExpiringText({
      show: (t) => this.show(t),
      setTimer: (fn, ms) => window.setTimeout(fn, ms),
      clearTimer: (id) => window.clearTimeout(id),
    }, initial);
    window.addEventListener('resize', () => this.fit());
  }

  private show(text: string): void {
    this.root.textContent = text;
    this.root.title = text;
    this.fit();
    // Measured again once laid out: a message shown while the page is still being built (or
    // before the line is in the document) has no width to measure yet.
    requestAnimationFrame(() => this.fit());
  }

  /** A message (not the idle text) measured in its place in the header: does it fit there? */
  private fit(): void {
    this.root.classList.remove('spill');
    const text = this.root.textContent ?? '';
    if (text !== this.idleText && this.root.scrollWidth > this.root.clientWidth + 1) this.root.classList.add('spill');
  }

  /** The text shown when no message is. */
  idle(text: string): void {
    this.idleText = text;
    this.text.idle(text);
  }

  /** Shows `text` for `ms` (0: until the next message). */
  say(text: string, ms = STATUS_MS): void {
    this.text.say(text, ms);
  }
}
