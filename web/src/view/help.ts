// The shortcut overlay (`?`): lists the one key table.
import { HELP_ROWS, type Binding } from '../model/keymap';
import { h, trapFocus } from './dom';

/** Bindings by their group, in table order. */
function groups(rows: readonly Binding[]): [string, Binding[]][] {
  const out = new Map<string, Binding[]>();
  for (const b of rows) {
    const g = b.group ?? 'Playback';
    out.set(g, [...(out.get(g) ?? []), b]);
  }
  return [...out];
}

export class HelpOverlay {
  readonly root: HTMLDialogElement;
  /** Opens the tour (set by the app); the help closes first. */
  tour: (() => void) | null = null;

  constructor() {
    const tourButton = h('button', { type: 'button' }, 'Take the tour');
    tourButton.addEventListener('click', () => { this.root.close(); this.tour?.(); });
    const close = h('button', { type: 'button', class: 'icon', 'aria-label': 'Close help' }, '✕');
    close.addEventListener('click', () => this.root.close());
    this.root = h('dialog', { class: 'help', 'aria-labelledby': 'help-title' },
      h('header', {}, h('h2', { id: 'help-title' }, 'Keyboard shortcuts'), close),
      h('div', { class: 'help-groups' }, ...groups(HELP_ROWS).map(([group, rows]) => h('section', { class: 'help-group' }, h('h3', {}, group),
        h('table', {}, h('tbody', {}, ...rows.map((b) => h('tr', {}, h('th', { scope: 'row' }, h('kbd', {}, b.keys)), h('td', {}, b.description)))))))),
      h('p', { class: 'hint' }, 'Keys are ignored while you type in a field. Drag on the 3D view to orbit, scroll to zoom, right-drag to pan. Drag a boundary of the annotation lane to move it (it snaps to frames and to the automatic cuts; hold Shift for frames only). Drop GraspDB14 files and annotation files (.json, .csv, .eaf) anywhere to add them.'),
      h('p', { class: 'hint' }, 'New here? ', tourButton, ' (also in docs/workbench.md, “A tour”).'));
    this.root.addEventListener('click', (e) => { if (e.target === this.root) this.root.close(); });
    trapFocus(this.root);
  }

  get isOpen(): boolean {
    return this.root.open;
  }

  toggle(): void {
    if (this.root.open) this.root.close();
    else this.root.showModal();
  }
}
