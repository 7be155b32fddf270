// The shortcut overlay (`?`): lists the one key table.
import { KEYMAP } from '../app/keymap';
import { h } from './dom';

export class HelpOverlay {
  readonly root: HTMLDialogElement;

  constructor() {
    const close = h('button', { type: 'button', class: 'icon', 'aria-label': 'Close help' }, '✕');
    close.addEventListener('click', () => this.root.close());
    this.root = h('dialog', { class: 'help', 'aria-labelledby': 'help-title' },
      h('header', {}, h('h2', { id: 'help-title' }, 'Keyboard shortcuts'), close),
      h('table', {}, h('tbody', {}, ...KEYMAP.map((b) => h('tr', {}, h('th', { scope: 'row' }, h('kbd', {}, b.keys)), h('td', {}, b.description))))),
      h('p', { class: 'hint' }, 'Keys are ignored while you type in a field. Drag on the 3D view to orbit, scroll to zoom, right-drag to pan. Drop GraspDB14 files anywhere to add them.'));
    this.root.addEventListener('click', (e) => { if (e.target === this.root) this.root.close(); });
  }

  get isOpen(): boolean {
    return this.root.open;
  }

  toggle(): void {
    if (this.root.open) this.root.close();
    else this.root.showModal();
  }
}
