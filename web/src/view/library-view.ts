// The trial list: filter (text + set-up), sortable columns, selection, delete. Renders
// what `queryLibrary` returns; holds no state of its own beyond the DOM.
import { queryLibrary, type LibraryQuery, type SortKey, type TrialEntry } from '../model/library';
import { SETUP_LABEL, SETUPS, type Setup } from '../model/trial';
import { h } from './dom';

/** What the list asks the app to do. */
export interface LibraryActions {
  select(id: string): void;
  remove(id: string): void;
  query(q: LibraryQuery): void;
}

/** The columns, with their share of the table's width (the delete column takes the rest). */
const COLUMNS: { key: SortKey; label: string; title: string; width: number; numeric?: boolean }[] = [
  { key: 'name', label: 'Trial', title: 'file name', width: 20 },
  { key: 'setup', label: 'Set-up', title: 'recording set-up', width: 14 },
  { key: 'subject', label: 'Subj.', title: 'subject', width: 8, numeric: true },
  { key: 'object', label: 'Object', title: 'object', width: 12 },
  { key: 'grasp', label: 'Grasp', title: 'Feix grasp', width: 15 },
  { key: 'frames', label: 'Frames', title: 'frames', width: 11, numeric: true },
  { key: 'duration', label: 'Dur.', title: 'duration, seconds', width: 7, numeric: true },
  { key: 'annotated', label: 'Ann.', title: 'has a reference annotation', width: 7 },
];

/** A short display form of a trial file name (drops `.txt`). */
export function shortName(id: string): string {
  return id.replace(/\.txt$/i, '');
}

/**
 * `name` as text with a line-break opportunity after each `-` and `_`, so a long trial name
 * wraps in its column (trials that share a long prefix stay told apart) instead of being cut.
 */
export function breakable(name: string): (string | HTMLElement)[] {
  const out: (string | HTMLElement)[] = [];
  for (const part of name.split(/(?<=[-_])/)) out.push(part, h('wbr'));
  out.pop();
  return out;
}

export class LibraryView {
  readonly root: HTMLElement;
  private readonly tbody: HTMLTableSectionElement;
  private readonly headers = new Map<SortKey, HTMLTableCellElement>();
  private readonly count: HTMLElement;
  private readonly textInput: HTMLInputElement;
  private readonly setupSelect: HTMLSelectElement;
  private query: LibraryQuery;

  constructor(private readonly actions: LibraryActions, query: LibraryQuery) {
    this.query = query;
    this.textInput = h('input', { type: 'search', placeholder: 'Filter: name, object, grasp, su04…', 'aria-label': 'Filter trials', value: query.text });
    this.textInput.addEventListener('input', () => this.change({ text: this.textInput.value }));
    this.setupSelect = h('select', { 'aria-label': 'Filter by set-up' },
      h('option', { value: 'all' }, 'all set-ups'),
      ...SETUPS.map((s) => h('option', { value: s }, SETUP_LABEL[s])));
    this.setupSelect.value = query.setup;
    this.setupSelect.addEventListener('change', () => this.change({ setup: this.setupSelect.value as Setup | 'all' }));
    this.count = h('span', { class: 'count', 'aria-live': 'polite' });

    const headRow = h('tr');
    for (const c of COLUMNS) {
      const b = h('button', { type: 'button', class: 'sort', title: `Sort by ${c.title}` }, c.label);
      b.addEventListener('click', () => this.change({ sort: c.key, descending: this.query.sort === c.key ? !this.query.descending : false }));
      const th = h('th', { scope: 'col', class: c.numeric ? 'num' : '' }, b);
      this.headers.set(c.key, th);
      headRow.append(th);
    }
    headRow.append(h('th', { scope: 'col' }, h('span', { class: 'visually-hidden' }, 'Actions')));
    this.tbody = h('tbody');
    const cols = h('colgroup', {}, ...COLUMNS.map((c) => h('col', { style: `width: ${c.width}%` })), h('col', {}));
    const table = h('table', { class: 'trials', 'aria-label': 'Trial library' }, cols, h('thead', {}, headRow), this.tbody);
    this.root = h('section', { class: 'library', 'aria-label': 'Trial library' },
      h('div', { class: 'filters' }, this.textInput, this.setupSelect),
      h('div', { class: 'table-wrap' }, table),
      this.count);
  }

  private change(patch: Partial<LibraryQuery>): void {
    this.query = { ...this.query, ...patch };
    this.actions.query(this.query);
  }

  /** Renders `entries` under the current query, marking `selectedId`. */
  render(entries: readonly TrialEntry[], selectedId: string | null): void {
    for (const c of COLUMNS) {
      const th = this.headers.get(c.key);
      if (!th) continue;
      if (c.key === this.query.sort) th.setAttribute('aria-sort', this.query.descending ? 'descending' : 'ascending');
      else th.removeAttribute('aria-sort');
    }
    const shown = queryLibrary(entries, this.query);
    this.tbody.replaceChildren(...shown.map((e) => this.row(e, e.id === selectedId)));
    this.count.textContent = entries.length === 0 ? 'No trials yet: add GraspDB14 files or drop them here.'
      : shown.length === entries.length ? `${entries.length} trial${entries.length === 1 ? '' : 's'}`
        : `${shown.length} of ${entries.length} trials shown`;
  }

  private row(e: TrialEntry, selected: boolean): HTMLTableRowElement {
    const m = e.summary.meta;
    const open = h('button', { type: 'button', class: 'open', title: e.id, 'aria-label': `Open ${e.id}`, 'aria-pressed': selected ? 'true' : 'false' },
      ...breakable(shortName(e.id)));
    open.addEventListener('click', () => this.actions.select(e.id));
    const del = h('button', { type: 'button', class: 'icon delete', 'aria-label': `Delete ${e.id}`, title: 'Delete' }, '✕');
    del.addEventListener('click', () => this.actions.remove(e.id));
    const tr = h('tr', { class: selected ? 'selected' : '', 'data-id': e.id },
      h('td', { class: 'name' }, open),
      e.summary.sourceFormat
        ? h('td', { class: 'source', title: `imported from ${e.summary.sourceFormat}, ${e.summary.rateHz.toFixed(2)} Hz` }, `${e.summary.sourceFormat.replace(' MAT', '')} ${Math.round(e.summary.rateHz)} Hz`)
        : h('td', { title: `${SETUP_LABEL[m.setup]}, GraspDB14, ${e.summary.rateHz.toFixed(2)} Hz` }, SETUP_LABEL[m.setup]),
      h('td', { class: 'num' }, m.subject ?? '–'),
      h('td', { title: m.objectId !== null ? `object ${m.objectId} ${m.objectName ?? ''}` : '' }, m.objectName ?? (m.objectId !== null ? String(m.objectId) : '–')),
      h('td', { class: 'grasp', title: m.graspId !== null ? `Feix grasp ${m.graspId} ${m.graspName ?? ''}` : '' }, m.graspId !== null ? `${m.graspId} ${m.graspName ?? ''}`.trim() : '–'),
      h('td', { class: 'num' }, e.summary.nFrames),
      h('td', { class: 'num', title: `${e.summary.durationS.toFixed(3)} s` }, e.summary.durationS.toFixed(e.summary.durationS < 100 ? 2 : 1)),
      h('td', { class: 'ann', title: e.annotation?.name ?? 'no annotation' }, e.annotation ? 'yes' : 'no'),
      h('td', {}, del));
    tr.addEventListener('dblclick', () => this.actions.select(e.id));
    return tr;
  }
}
