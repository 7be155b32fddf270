// The "Score against" control: a labelled choice of the library's annotation sets (with
// their trial counts) bound to the one ScoreAgainst choice, so choosing on any page
// (Workbench, Compare, Evaluate, Sweep) changes it on every page.
import { setNames } from './analysis-source';
import type { PageHost } from './page';
import { h } from '../view/dom';

/** Fills a set choice with `names`, choosing `chosen` (listed even when no trial has it). */
export function fillSetChoice(select: HTMLSelectElement, names: readonly { name: string; trials: number }[], chosen: string): void {
  const all = names.some((n) => n.name === chosen) ? names : [{ name: chosen, trials: 0 }, ...names];
  select.replaceChildren(...all.map((n) => h('option', { value: n.name }, `${n.name} (${n.trials} trial${n.trials === 1 ? '' : 's'})`)));
  select.value = chosen;
}

const TITLE = 'The annotation set every page scores against and shows as the reference (Workbench, Compare, Evaluate, Sweep). '
  + '“reference” is the paired _annot.txt, read-only.';

export class SetChoice {
  readonly select: HTMLSelectElement;
  readonly root: HTMLElement;
  private visible = false;
  /** The names and counts last read. */
  private names: readonly { name: string; trials: number }[] = [];

  /** `always`: refilled on every library change, shown or not (the workbench's, which is always on screen). */
  constructor(private readonly host: PageHost, id: string, always = false) {
    this.select = h('select', { id, title: TITLE }, h('option', { value: host.scoreAgainst.value }, host.scoreAgainst.value));
    this.root = h('label', { class: 'field score-against', title: TITLE }, 'Score against ', this.select);
    this.select.addEventListener('change', () => host.scoreAgainst.set(this.select.value));
    host.scoreAgainst.onChange((name) => {
      if (this.visible || always) void this.refresh();
      else fillSetChoice(this.select, this.names, name); // at once; the counts are read again when shown
    });
    host.onLibraryChange(() => { if (this.visible || always) void this.refresh(); });
    if (always) { this.visible = true; void this.refresh(); }
  }

  /** The chosen set's name. */
  get value(): string {
    return this.host.scoreAgainst.value;
  }

  shown(): void {
    this.visible = true;
    void this.refresh();
  }

  hidden(): void {
    this.visible = false;
  }

  /** Re-reads the library's set names. */
  async refresh(): Promise<void> {
    this.names = await setNames(this.host);
    fillSetChoice(this.select, this.names, this.host.scoreAgainst.value);
  }
}
