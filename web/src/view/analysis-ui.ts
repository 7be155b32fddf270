// Small pieces the analysis pages share: a progress line with Cancel, downloads, number
// formatting of mean ± std.
import type { MeanStd } from '../model/analysis';
import { PAIRED_SET, setNames } from '../app/analysis-source';
import type { PageHost } from '../app/pages';
import { h } from './dom';

/** A progress bar, its label and a Cancel button; hidden while idle. */
export class ProgressLine {
  readonly root: HTMLElement;
  private readonly bar: HTMLProgressElement;
  private readonly label: HTMLElement;
  readonly cancelButton: HTMLButtonElement;

  constructor(what: string, cancel: () => void) {
    this.bar = h('progress', { max: 1, value: 0, 'aria-label': `${what} progress` });
    this.label = h('span', { class: 'progress-label' });
    this.cancelButton = h('button', { type: 'button' }, 'Cancel');
    this.cancelButton.addEventListener('click', cancel);
    this.root = h('div', { class: 'progress-line', hidden: true }, this.bar, this.label, this.cancelButton);
  }

  /** Shows `fraction` (0–1) and `text`. */
  set(fraction: number, text: string): void {
    this.root.hidden = false;
    this.bar.value = Math.max(0, Math.min(1, fraction));
    this.label.textContent = `${text} · ${Math.round(this.bar.value * 100)} %`;
  }

  hide(): void {
    this.root.hidden = true;
  }
}

/** Offers `blob` as a download named `name`. */
export function download(name: string, blob: Blob): void {
  const url = URL.createObjectURL(blob);
  const a = h('a', { href: url, download: name, hidden: true });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}

/** `0.838 ± 0.151` with `digits` decimals. */
export function pm(m: MeanStd, digits: number): string {
  return `${m.mean.toFixed(digits)} ± ${m.std.toFixed(digits)}`;
}

/** Fills a set choice with `names` (keeping the chosen one when it is still there). */
function fillSetChoice(select: HTMLSelectElement, names: readonly { name: string; trials: number }[]): void {
  const keep = select.value;
  select.replaceChildren(...names.map((n) => h('option', { value: n.name }, `${n.name} (${n.trials} trial${n.trials === 1 ? '' : 's'})`)));
  if (names.some((n) => n.name === keep)) select.value = keep;
}

/**
 * The annotation set a page scores against (Evaluate, Sweep): a labelled choice of the
 * library's sets with their trial counts, refilled when the page is shown and, while it
 * is, when the library changes.
 */
export class SetChoice {
  readonly select: HTMLSelectElement;
  readonly root: HTMLElement;
  private visible = false;

  constructor(private readonly host: PageHost, id: string) {
    this.select = h('select', { id, 'aria-label': 'Reference annotation set' }, h('option', { value: PAIRED_SET }, PAIRED_SET));
    this.root = h('label', { class: 'field' }, 'against ', this.select);
    host.onLibraryChange(() => { if (this.visible) void this.refresh(); });
  }

  /** The chosen set's name. */
  get value(): string {
    return this.select.value || PAIRED_SET;
  }

  shown(): void {
    this.visible = true;
    void this.refresh();
  }

  hidden(): void {
    this.visible = false;
  }

  private async refresh(): Promise<void> {
    fillSetChoice(this.select, await setNames(this.host));
  }
}
