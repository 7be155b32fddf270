// Small pieces the analysis pages share: a progress line with Cancel, downloads, number
// formatting of mean ± std.
import type { MeanStd } from '../model/analysis';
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
