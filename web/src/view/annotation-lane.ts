// The annotation editor under the timeline: a tool row (set chooser with
// new / rename / duplicate / delete, undo / redo, boundary at the playhead, import, export),
// an editable lane drawing the active set's partition with the automatic cuts and the
// playhead (boundaries drag with snapping; the keys are in the one KEYMAP), and a table
// mirror of the intervals for screen readers and keyboard users. It draws what it is
// given and reports what the user does; the controller (pages/workbench/annotations.ts) decides.
import { boundaries, moveBoundary, snapFrame, type Selection } from '../model/annotation-edit';
import { FORMATS, type AnnotationFormat } from '../model/annotation-io';
import { displayLabel, phaseColour, phaseOf } from '../model/phases';
import { onPaletteChange } from '../model/palette';
import { xOfFrame, xOfFrameEdge } from '../model/timeline-math';
import type { Interval } from '../model/trial';
import { h, trackContext, trapFocus } from './dom';

/** What the editor asks the controller to do. */
export interface LaneActions {
  seek(frame: number): void;
  select(selection: Selection): void;
  /** A boundary drag ended at `frame` (already snapped). */
  moveBoundary(k: number, frame: number): void;
  chooseSet(id: string): void;
  newSet(): void;
  renameSet(): void;
  duplicateSet(): void;
  deleteSet(): void;
  undo(): void;
  redo(): void;
  boundary(): void;
  importFiles(files: File[]): void;
  exportSets(format: AnnotationFormat, scope: 'trial' | 'library'): void;
}

/** What the lane shows. */
export interface LaneState {
  /** Frames of the open trial (0: none open). */
  nFrames: number;
  /** `readOnly`: read from a file; an edit goes to a copy (the controller makes it). */
  sets: readonly { id: string; name: string; readOnly?: boolean }[];
  activeId: string | null;
  intervals: readonly Interval[];
  selection: Selection;
  canUndo: boolean;
  canRedo: boolean;
  /** The label each number key 1–5 sets (shown beside the lane, with its colour). */
  keyLabels?: readonly string[];
}

const LANE_PX = 34;
/** Pointer distance (css px) within which a boundary is grabbed, and cuts snap. */
const GRAB_PX = 6;

export class AnnotationLane {
  readonly root: HTMLElement;
  private readonly canvas: HTMLCanvasElement;
  private readonly lane: HTMLElement;
  private readonly playhead: HTMLElement;
  private readonly setSelect: HTMLSelectElement;
  private readonly buttons: Record<'rename' | 'duplicate' | 'delete' | 'undo' | 'redo' | 'boundary' | 'export', HTMLButtonElement>;
  private readonly formatSelect: HTMLSelectElement;
  private readonly scopeSelect: HTMLSelectElement;
  private readonly fileInput: HTMLInputElement;
  private readonly tableBody: HTMLTableSectionElement;
  private readonly tableCount: HTMLElement;
  /** The polite live region announcing edits. */
  readonly status: HTMLElement;
  private readonly badge: HTMLElement;
  private readonly keysLegend: HTMLElement;
  private readonly notice: HTMLElement;
  private state: LaneState = { nFrames: 0, sets: [], activeId: null, intervals: [], selection: null, canUndo: false, canRedo: false };
  private cuts: readonly number[] = [];
  private frame = -1;
  private drag: { k: number; pointerId: number; frame: number; preview: Interval[] | null } | null = null;

  constructor(private readonly actions: LaneActions) {
    const button = (label: string, text: string, fn: () => void, shortcut?: string) => {
      const b = h('button', { type: 'button', title: shortcut ? `${label} (${shortcut})` : label, 'aria-keyshortcuts': shortcut ?? null }, text);
      if (text !== label) b.setAttribute('aria-label', label);
      b.addEventListener('click', fn);
      return b;
    };
    this.setSelect = h('select', { 'aria-label': 'Annotation set' });
    this.setSelect.addEventListener('change', () => actions.chooseSet(this.setSelect.value));
    const newButton = button('New annotation set…', 'New…', () => actions.newSet());
    this.buttons = {
      rename: button('Rename the annotation set…', 'Rename…', () => actions.renameSet()),
      duplicate: button('Duplicate the annotation set', 'Duplicate', () => actions.duplicateSet()),
      delete: button('Delete the annotation set', 'Delete', () => actions.deleteSet()),
      undo: button('Undo', '↶ Undo', () => actions.undo(), 'Control+Z'),
      redo: button('Redo', '↷ Redo', () => actions.redo(), 'Control+Shift+Z'),
      boundary: button('Boundary at the playhead', '+ Boundary', () => actions.boundary(), 'Enter'),
      export: button('Export annotations', 'Export', () => actions.exportSets(this.formatSelect.value as AnnotationFormat, this.scopeSelect.value as 'trial' | 'library')),
    };
    this.fileInput = h('input', { type: 'file', multiple: true, accept: '.txt,.json,.csv,.eaf', class: 'visually-hidden', 'aria-label': 'Annotation files to import', tabindex: -1 });
    this.fileInput.addEventListener('change', () => {
      const files = [...(this.fileInput.files ?? [])];
      this.fileInput.value = '';
      if (files.length) actions.importFiles(files);
    });
    const importButton = button('Import annotations (_annot.txt, JSON, CSV, .eaf)…', 'Import…', () => this.fileInput.click());
    this.formatSelect = h('select', { 'aria-label': 'Export format' }, ...FORMATS.map((f) => h('option', { value: f.format }, f.label)));
    this.scopeSelect = h('select', { 'aria-label': 'Export what' },
      h('option', { value: 'trial' }, 'this trial'), h('option', { value: 'library' }, 'whole library'));
    this.status = h('span', { class: 'annot-status', role: 'status', 'aria-live': 'polite' });
    this.badge = h('span', { class: 'annot-readonly', hidden: true, title: 'Read from a file: kept as it is. Editing it starts the copy “… (edited)”.' }, 'read-only');
    this.keysLegend = h('p', { class: 'annot-keys swatches', role: 'group', 'aria-label': 'Number keys and the labels they set' });
    this.notice = h('div', { class: 'annot-notice', role: 'status', hidden: true });

    this.canvas = h('canvas', { class: 'annot-canvas', 'aria-hidden': 'true' });
    this.playhead = h('div', { class: 'playhead', hidden: true });
    this.lane = h('div', { class: 'annot-lane', role: 'img', 'aria-label': 'Annotation lane: no trial' }, this.canvas, this.playhead);
    this.tableBody = h('tbody');
    this.tableCount = h('span', {}, '');
    const table = h('table', { class: 'annot-table' },
      h('caption', { class: 'visually-hidden' }, 'Intervals of the annotation set (frames 1-based, inclusive)'),
      h('thead', {}, h('tr', {}, ...['#', 'Label', 'First frame', 'Last frame', 'Frames'].map((c) => h('th', { scope: 'col' }, c)))),
      this.tableBody);
    this.root = h('section', { class: 'annotation', 'aria-label': 'Annotation editor' },
      h('div', { class: 'annot-tools' },
        h('span', { class: 'annot-title', 'aria-hidden': 'true' }, 'Annotation'), this.setSelect, this.badge, newButton, this.buttons.rename, this.buttons.duplicate, this.buttons.delete,
        h('span', { class: 'sep', 'aria-hidden': 'true' }), this.buttons.undo, this.buttons.redo, this.buttons.boundary,
        h('span', { class: 'sep', 'aria-hidden': 'true' }), importButton, this.fileInput, this.formatSelect, this.scopeSelect, this.buttons.export,
        this.status),
      this.notice,
      h('div', { class: 'track-row' }, h('div', { class: 'lane-labels', 'aria-hidden': 'true' }, h('span', { class: 'lane-label annot' }, 'annotation')), this.lane),
      this.keysLegend,
      h('details', { class: 'annot-details' }, h('summary', {}, 'Intervals table ', this.tableCount), table));

    this.lane.addEventListener('pointerdown', (e) => this.onDown(e));
    this.lane.addEventListener('pointermove', (e) => this.onMove(e));
    this.lane.addEventListener('pointerup', (e) => this.onUp(e, true));
    this.lane.addEventListener('pointercancel', (e) => this.onUp(e, false));
    window.addEventListener('keydown', (e) => {
      if (this.drag && e.key === 'Escape') {
        e.preventDefault();
        e.stopImmediatePropagation();
        const { pointerId } = this.drag;
        this.drag = null;
        if (this.lane.hasPointerCapture(pointerId)) this.lane.releasePointerCapture(pointerId);
        this.draw();
      }
    }, true);
    new ResizeObserver(() => this.draw()).observe(this.lane);
    onPaletteChange(() => { this.renderKeys(this.state.keyLabels ?? [], this.state.nFrames > 0); this.draw(); });
  }

  /** Shows `state` (sets, intervals, selection, history). */
  render(state: LaneState): void {
    this.state = state;
    const opts = state.sets.map((s) => h('option', { value: s.id }, s.name));
    if (state.sets.length === 0) opts.unshift(h('option', { value: '' }, state.nFrames ? 'no sets yet' : 'no trial'));
    this.setSelect.replaceChildren(...opts);
    this.setSelect.value = state.activeId ?? '';
    this.setSelect.disabled = state.nFrames === 0;
    const active = state.activeId !== null;
    const readOnly = state.sets.find((s) => s.id === state.activeId)?.readOnly === true;
    this.badge.hidden = !readOnly;
    this.buttons.rename.disabled = !active || readOnly;
    this.buttons.rename.title = readOnly ? 'Read from a file: duplicate it to make a set you can rename' : 'Rename the annotation set…';
    this.renderKeys(state.keyLabels ?? [], state.nFrames > 0);
    this.buttons.duplicate.disabled = !active;
    this.buttons.delete.disabled = !active;
    this.buttons.undo.disabled = !state.canUndo;
    this.buttons.redo.disabled = !state.canRedo;
    this.buttons.boundary.disabled = state.nFrames === 0;
    this.renderTable();
    this.draw();
  }

  /** The automatic segmentation's cut positions (drawn as ticks; boundaries snap to them). */
  setCuts(cuts: readonly number[]): void {
    this.cuts = cuts;
    this.draw();
  }

  /** Moves the playhead (cheap when unchanged). */
  update(frame: number): void {
    if (frame === this.frame) return;
    this.frame = frame;
    const n = this.state.nFrames;
    this.playhead.hidden = n === 0;
    if (n) this.playhead.style.transform = `translateX(${xOfFrame(frame, this.lane.clientWidth, n)}px)`;
  }

  /** Shows `text` above the lane until the user dismisses it (then `dismissed` is called). */
  showNotice(text: string, dismissed: () => void): void {
    const ok = h('button', { type: 'button' }, 'Got it');
    ok.addEventListener('click', () => { this.notice.hidden = true; this.notice.replaceChildren(); dismissed(); });
    this.notice.replaceChildren(h('span', {}, text), ok);
    this.notice.hidden = false;
  }

  /** The key legend: each number key with the colour and the label it sets. */
  private renderKeys(labels: readonly string[], shown: boolean): void {
    this.keysLegend.hidden = !shown || labels.length === 0;
    this.keysLegend.replaceChildren(h('span', { class: 'muted' }, 'Keys:'), ...labels.map((l, k) => {
      const c = phaseColour(phaseOf(l));
      return h('span', { class: 'key-item' }, h('kbd', {}, String(k + 1)), h('span', { class: 'sw', style: `background: ${c.fill}`, 'aria-hidden': 'true' }), displayLabel(l));
    }), h('span', { class: 'muted' }, '· L: any label'));
  }

  /** Says `text` in the live region. */
  announce(text: string): void {
    this.status.textContent = text;
  }

  private renderTable(): void {
    const { intervals, selection } = this.state;
    this.tableCount.textContent = `(${intervals.length})`;
    this.tableBody.replaceChildren(...intervals.map((iv, i) => {
      const selected = selection?.kind === 'segment' && selection.index === i;
      const pick = h('button', { type: 'button', class: 'link', 'aria-pressed': selected ? 'true' : 'false', 'aria-label': `Select segment ${i + 1}: ${displayLabel(iv.label)}` }, displayLabel(iv.label));
      pick.addEventListener('click', () => { this.actions.select({ kind: 'segment', index: i }); this.actions.seek(iv.startFrame); });
      return h('tr', { class: selected ? 'selected' : '' }, h('td', {}, i + 1), h('td', {}, pick), h('td', {}, iv.startFrame + 1), h('td', {}, iv.endFrame), h('td', {}, iv.endFrame - iv.startFrame));
    }));
  }

  private summary(): string {
    const { nFrames, intervals, sets, activeId } = this.state;
    if (!nFrames) return 'Annotation lane: no trial';
    const name = sets.find((s) => s.id === activeId)?.name;
    if (!name) return 'Annotation lane: no annotation set; press Enter or a number key to start one';
    const list = intervals.slice(0, 12).map((iv) => `${displayLabel(iv.label)} ${iv.startFrame + 1}–${iv.endFrame}`).join(', ');
    return `Annotation set ${name}: ${intervals.length} segment${intervals.length === 1 ? '' : 's'}: ${list}${intervals.length > 12 ? ', …' : ''}`;
  }

  private draw(): void {
    const w = this.lane.clientWidth, hgt = LANE_PX;
    this.lane.setAttribute('aria-label', this.summary());
    const ctx = trackContext(this.canvas, w, hgt);
    if (!ctx) return;
    const { nFrames: n, selection } = this.state;
    const intervals = this.drag?.preview ?? this.state.intervals;
    ctx.fillStyle = '#eef1f4';
    ctx.fillRect(0, 0, w, hgt);
    if (!n || intervals.length === 0) {
      ctx.fillStyle = '#5b6672';
      ctx.fillText(n ? 'no annotation set: press Enter for a boundary or 1–5 for a label' : '', 8, hgt / 2);
      return;
    }
    const y0 = 6, y1 = hgt - 2;
    intervals.forEach((iv, i) => {
      const x0 = xOfFrameEdge(iv.startFrame, w, n), x1 = xOfFrameEdge(iv.endFrame, w, n);
      const c = phaseColour(phaseOf(iv.label));
      ctx.fillStyle = c.fill;
      ctx.fillRect(x0, y0, Math.max(1, x1 - x0), y1 - y0);
      if (x1 - x0 > 24) {
        ctx.save();
        ctx.beginPath();
        ctx.rect(x0, y0, x1 - x0 - 3, y1 - y0);
        ctx.clip();
        ctx.fillStyle = c.text;
        ctx.fillText(displayLabel(iv.label), x0 + 5, (y0 + y1) / 2);
        ctx.restore();
      }
      if (selection?.kind === 'segment' && selection.index === i) {
        ctx.strokeStyle = '#0b6bcb';
        ctx.lineWidth = 3;
        ctx.strokeRect(x0 + 1.5, y0 + 1.5, Math.max(1, x1 - x0 - 3), y1 - y0 - 3);
      }
    });
    // Boundaries: dark lines; the selected one thick with a handle.
    boundaries(intervals).forEach((f, j) => {
      const x = xOfFrameEdge(f, w, n), selected = selection?.kind === 'boundary' && selection.index === j + 1;
      ctx.fillStyle = selected ? '#0b6bcb' : '#1f2933';
      ctx.fillRect(x - (selected ? 2 : 1), y0 - (selected ? 6 : 0), selected ? 4 : 2, y1 - y0 + (selected ? 6 : 0));
    });
    // Automatic cuts: slate ticks along the top.
    ctx.fillStyle = '#34495e';
    for (const c of this.cuts) {
      const x = xOfFrameEdge(c, w, n);
      ctx.beginPath();
      ctx.moveTo(x - 4, 0);
      ctx.lineTo(x + 4, 0);
      ctx.lineTo(x, y0);
      ctx.fill();
    }
    this.frame = -1;
  }

  /** Fractional frame position of a pointer (boundary `f` sits at `f / n` of the width). */
  private position(clientX: number): number {
    const r = this.lane.getBoundingClientRect();
    return r.width > 0 ? ((clientX - r.left) / r.width) * this.state.nFrames : 0;
  }

  private boundaryNear(clientX: number): number | null {
    const { nFrames: n, intervals } = this.state;
    const r = this.lane.getBoundingClientRect();
    let best: number | null = null, dist = GRAB_PX + 0.01;
    boundaries(intervals).forEach((f, j) => {
      const d = Math.abs(r.left + xOfFrameEdge(f, r.width, n) - clientX);
      if (d < dist) { dist = d; best = j + 1; }
    });
    return best;
  }

  private snapped(clientX: number, exact: boolean): number {
    const w = this.lane.clientWidth, n = this.state.nFrames;
    return snapFrame(this.position(clientX), exact ? [] : this.cuts, w > 0 ? (GRAB_PX * n) / w : 0);
  }

  private onDown(e: PointerEvent): void {
    if (e.button !== 0 || !this.state.nFrames) return;
    const k = this.boundaryNear(e.clientX);
    if (k !== null) {
      e.preventDefault();
      this.lane.setPointerCapture(e.pointerId);
      this.drag = { k, pointerId: e.pointerId, frame: this.state.intervals[k]?.startFrame ?? 0, preview: null };
      this.actions.select({ kind: 'boundary', index: k });
      return;
    }
    const f = Math.min(this.state.nFrames - 1, Math.max(0, Math.floor(this.position(e.clientX))));
    const i = this.state.intervals.findIndex((iv) => f >= iv.startFrame && f < iv.endFrame);
    if (i >= 0) this.actions.select({ kind: 'segment', index: i });
    this.actions.seek(f);
  }

  private onMove(e: PointerEvent): void {
    const d = this.drag;
    if (!d || d.pointerId !== e.pointerId) {
      if (!this.drag) this.lane.style.cursor = this.state.nFrames && this.boundaryNear(e.clientX) !== null ? 'col-resize' : '';
      return;
    }
    const f = this.snapped(e.clientX, e.shiftKey);
    if (f === d.frame && d.preview) return;
    d.frame = f;
    d.preview = moveBoundary(this.state.intervals, d.k, f) ?? this.state.intervals.slice();
    this.draw();
  }

  private onUp(e: PointerEvent, commit: boolean): void {
    const d = this.drag;
    if (!d || d.pointerId !== e.pointerId) return;
    this.drag = null;
    if (this.lane.hasPointerCapture(e.pointerId)) this.lane.releasePointerCapture(e.pointerId);
    const moved = d.preview?.[d.k]?.startFrame;
    if (commit && moved !== undefined && moved !== this.state.intervals[d.k]?.startFrame) this.actions.moveBoundary(d.k, moved);
    else this.draw();
  }
}

/**
 * A small modal text prompt (`<dialog>`): resolves with the trimmed text, or null when
 * cancelled. `check` returns a problem to show (the dialog stays open) or null.
 */
export function askText(title: string, label: string, value: string, check: (text: string) => string | null = () => null,
  suggestions: readonly string[] = []): Promise<string | null> {
  return new Promise((resolve) => {
    const listId = `ask-list-${Math.random().toString(36).slice(2)}`;
    const input = h('input', { type: 'text', value, 'aria-label': label, list: suggestions.length ? listId : null, autocomplete: 'off' });
    const problem = h('p', { class: 'ask-problem', role: 'alert' });
    const ok = h('button', { type: 'submit', class: 'primary' }, 'OK');
    const cancel = h('button', { type: 'button' }, 'Cancel');
    const form = h('form', { method: 'dialog' },
      h('h2', { id: `${listId}-t` }, title), h('label', {}, label, ' ', input),
      suggestions.length ? h('datalist', { id: listId }, ...suggestions.map((s) => h('option', { value: s }))) : null,
      problem, h('div', { class: 'ask-buttons' }, ok, cancel));
    const dialog = h('dialog', { class: 'ask', 'aria-labelledby': `${listId}-t` }, form);
    let result: string | null = null;
    form.addEventListener('submit', (e) => {
      const text = input.value.trim();
      const bad = text === '' ? 'Enter some text.' : check(text);
      if (bad) { e.preventDefault(); problem.textContent = bad; return; }
      result = text;
    });
    cancel.addEventListener('click', () => dialog.close());
    dialog.addEventListener('close', () => { dialog.remove(); resolve(result); });
    trapFocus(dialog);
    document.body.append(dialog);
    dialog.showModal();
    input.select();
  });
}
