// The annotation set an analysis page scores against (Evaluate, Sweep), chosen from the
// library's sets.
import { PAIRED_SET, setNames } from './analysis-source';
import type { PageHost } from './page';
import { h } from '../view/dom';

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
