// The segmentation parameter panel: method, R (with r = R·√N), B, offsets, reprojection and
// its threshold, wrist mode, search; checked as typed (messages beside the field), applied
// after a short pause; a progress bar with Cancel while the worker computes; the result
// (segments, cuts, populated fraction) and the paper §6.2 measures against the set chosen
// under "Score against" (its control is put in by the workbench), as the core computed them.
import { methodPreset, presets } from '../model/presets';
import {
  formatOffsets, formOf, methodChoices, methodOffsets, methodAdaptRadius, methodReprojection, searchRadiusMm, SEARCHES, stackedDim, validateForm,
  type FieldError, type Method, type ParamForm, type Search, type SegParams,
} from '../model/seg-params';
import type { SegResult, SegScores } from '../model/segmentation';
import type { WristMode } from '../model/trial';
import { h } from './dom';

export interface SegPanelActions {
  /** Valid parameters the user asked for. */
  change(params: SegParams): void;
  cancel(): void;
  /** Compute again (after a cancel or an error). */
  retry(): void;
}

/** What the panel's status line shows. */
export type SegStatus =
  | { kind: 'idle'; message: string }
  | { kind: 'running'; fraction: number; label: string }
  | { kind: 'done' }
  | { kind: 'cancelled' }
  | { kind: 'error'; message: string };

const APPLY_DELAY_MS = 450;

/** What the result line's counts mean (docs/method.md, step 6). */
export const SEGMENTS_TITLE = 'Segments: the rests and grasps found (the numbered squares on the SSSM’s diagonal); the gaps between them are transitions.';
export const CUTS_TITLE = 'Cuts: where a segment starts or ends (touching segments share one; the trial’s first and last frame are no cut), '
  + 'as paper §6.2 counts them — a five-phase annotation has 4.';

export class SegPanel {
  readonly root: HTMLElement;
  private readonly method: HTMLSelectElement;
  private readonly search: HTMLSelectElement;
  private readonly wrist: HTMLSelectElement;
  private readonly radius: HTMLInputElement;
  private readonly ignoreband: HTMLInputElement;
  private readonly offsets: HTMLInputElement;
  private readonly reprojection: HTMLInputElement;
  private readonly adaptRadius: HTMLInputElement;
  private readonly threshold: HTMLInputElement;
  private readonly radiusNote: HTMLElement;
  private readonly errorsBox: HTMLElement;
  private readonly progress: HTMLProgressElement;
  private readonly progressLabel: HTMLElement;
  private readonly cancelButton: HTMLButtonElement;
  private readonly retryButton: HTMLButtonElement;
  private readonly statusLine: HTMLElement;
  private readonly resultLine: HTMLElement;
  private readonly measures: HTMLElement;
  private readonly scoreRow: HTMLElement;
  private nFrames = 0;
  private timer = 0;
  private last: string | null = null;

  constructor(private readonly actions: SegPanelActions, initial: SegParams) {
    const select = (label: string, options: readonly { value: string; label: string; title?: string }[], name: string) =>
      h('select', { 'aria-label': label, name }, ...options.map((o) => h('option', { value: o.value, title: o.title ?? null }, o.label)));
    const field = (label: string, control: HTMLElement, unit: string | null = null, extra: Node | null = null, unitTitle: string | null = null) =>
      h('label', { class: 'field' }, h('span', { class: 'name' }, label), control, unit ? h('span', { class: 'unit', title: unitTitle }, unit) : null, extra);
    // Every length is frames at 60 Hz, scaled to the trial's rate (docs/method.md §4).
    const at60 = 'frames at 60 Hz: a trial at another rate uses as many seconds (at 120 Hz twice the frames)';
    this.method = select('Method', methodChoices(), 'method');
    this.search = select('SSSM search', SEARCHES, 'search');
    this.wrist = select('Wrist mode', [{ value: 'full', label: 'full wrist' }, { value: 'fixed-root', label: 'fixed root' }], 'wrist');
    const input = (name: string, title: string, size: number) =>
      h('input', { type: 'text', name, title, size, spellcheck: 'false', autocomplete: 'off', inputmode: name === 'offsets' ? 'text' : 'decimal' });
    const paper = methodPreset('paper');
    this.radius = input('radius', `R in millimetres; the search radius is r = R·√N (paper: 3.5–5.5, ${paper.radiusConstMm})`, 5);
    this.ignoreband = input('ignoreband', `Ignoreband B: contour jumps of at most B frames at 60 Hz are ignored (paper: ${paper.ignorebandFrames})`, 3);
    this.offsets = input('offsets', `Time-stacking offsets in frames at 60 Hz, comma separated (paper: ${formatOffsets(paper.offsets)})`, 14);
    this.threshold = input('threshold', `A merged square must be at least this populated (paper: ${paper.reprojectionThreshold})`, 4);
    this.reprojection = h('input', { type: 'checkbox', name: 'reprojection' });
    const range = presets().defaults.radiusAdaptRange;
    this.adaptRadius = h('input', {
      type: 'checkbox', name: 'adapt-radius',
      title: `R follows how still the trial's hand is (its still spread), ${range ? `within ${range[0]}–${range[1]} × R` : 'around R'}: a calm hand is searched tighter, a restless one wider (docs/method.md §4). Offline only: a live glove runs at R as given.`,
    });
    this.radiusNote = h('span', { class: 'note' });
    this.errorsBox = h('ul', { class: 'field-errors', role: 'alert', hidden: true });

    this.progress = h('progress', { max: 1, value: 0, 'aria-label': 'Segmentation progress' });
    this.progressLabel = h('span', { class: 'progress-label' });
    this.cancelButton = h('button', { type: 'button', class: 'cancel' }, 'Cancel');
    this.cancelButton.addEventListener('click', () => actions.cancel());
    this.retryButton = h('button', { type: 'button' }, 'Compute');
    this.retryButton.addEventListener('click', () => actions.retry());
    this.statusLine = h('div', { class: 'seg-status', 'aria-live': 'polite' });
    this.resultLine = h('p', { class: 'seg-result' });
    this.measures = h('div', { class: 'seg-measures' });
    this.scoreRow = h('div', { class: 'seg-score-row' });

    this.root = h('section', { class: 'seg-panel', 'aria-label': 'Segmentation parameters' },
      h('header', {}, h('h2', {}, 'Segmentation'), this.statusLine),
      h('div', { class: 'fields' },
        field('Method', this.method),
        field('Search', this.search),
        field('Wrist', this.wrist),
        field('R', this.radius, 'mm', this.radiusNote),
        h('label', { class: 'field check' }, this.adaptRadius, h('span', { class: 'name' }, 'R adapted to the trial')),
        field('B', this.ignoreband, 'frames @ 60 Hz', null, at60),
        field('Offsets', this.offsets, 'frames @ 60 Hz', null, at60),
        h('label', { class: 'field check' }, this.reprojection, h('span', { class: 'name' }, 'Reprojection')),
        field('threshold', this.threshold)),
      this.errorsBox, this.resultLine, this.scoreRow, this.measures);

    this.setParams(initial);
    this.method.addEventListener('change', () => {
      // A method brings its own reprojection and offsets (its preset's, from the core).
      this.reprojection.checked = methodReprojection(this.method.value as Method);
      this.adaptRadius.checked = methodAdaptRadius(this.method.value as Method);
      this.offsets.value = formatOffsets(methodOffsets(this.method.value as Method));
      this.apply(0);
    });
    for (const el of [this.search, this.wrist, this.reprojection, this.adaptRadius]) el.addEventListener('change', () => this.apply(0));
    for (const el of [this.radius, this.ignoreband, this.offsets, this.threshold]) {
      el.addEventListener('input', () => this.apply(APPLY_DELAY_MS));
      el.addEventListener('change', () => this.apply(0));
      el.addEventListener('keydown', (e) => { if (e.key === 'Enter') this.apply(0); });
    }
    this.setStatus({ kind: 'idle', message: 'open a trial to segment it' });
  }

  /** Shows `p` in the fields (no change event). */
  setParams(p: SegParams): void {
    const f = formOf(p);
    this.method.value = f.method;
    this.search.value = f.search;
    this.wrist.value = f.wrist;
    this.radius.value = f.radius;
    this.ignoreband.value = f.ignoreband;
    this.offsets.value = f.offsets;
    this.reprojection.checked = f.reprojection;
    this.adaptRadius.checked = f.adaptRadius;
    this.threshold.value = f.threshold;
    this.last = JSON.stringify(p);
    this.check();
  }

  /** The wrist select only (the 3D view's toggle changes it too). */
  setWrist(w: WristMode): void {
    this.wrist.value = w;
  }

  /** The open trial's length (for the checks that depend on it). */
  setFrames(n: number): void {
    this.nFrames = n;
    this.check();
  }

  private form(): ParamForm {
    return {
      method: this.method.value as Method, radius: this.radius.value, ignoreband: this.ignoreband.value, offsets: this.offsets.value,
      reprojection: this.reprojection.checked, threshold: this.threshold.value, wrist: this.wrist.value as WristMode,
      search: this.search.value as Search, adaptRadius: this.adaptRadius.checked,
    };
  }

  /** Validates, marks fields, shows r = R·√N; returns the parameters when valid. */
  private check(): SegParams | null {
    const v = validateForm(this.form(), this.nFrames);
    const errors: FieldError[] = 'errors' in v ? v.errors : [];
    const byField: Record<FieldError['field'], HTMLElement> = {
      radius: this.radius, ignoreband: this.ignoreband, offsets: this.offsets, threshold: this.threshold, search: this.search,
    };
    for (const [f, el] of Object.entries(byField)) {
      const e = errors.find((x) => x.field === f);
      if (e) el.setAttribute('aria-invalid', 'true');
      else el.removeAttribute('aria-invalid');
    }
    this.errorsBox.replaceChildren(...errors.map((e) => h('li', {}, e.message)));
    this.errorsBox.hidden = errors.length === 0;
    this.threshold.disabled = !this.reprojection.checked;
    if ('params' in v) {
      const p = v.params;
      const range = presets().defaults.radiusAdaptRange;
      const r = (f: number) => searchRadiusMm(f * p.radiusConstMm, p.offsets).toFixed(1);
      this.radiusNote.textContent = p.adaptRadius && range
        ? `r = R·√N = ${r(range[0])}–${r(range[1])} mm by the trial (N = ${stackedDim(p.offsets)})`
        : `r = R·√N = ${r(1)} mm (N = ${stackedDim(p.offsets)})`;
      return p;
    }
    return null;
  }

  private apply(delayMs: number): void {
    clearTimeout(this.timer);
    const p = this.check();
    if (!p) return;
    this.timer = window.setTimeout(() => {
      const key = JSON.stringify(p);
      if (key === this.last) return;
      this.last = key;
      this.actions.change(p);
    }, delayMs);
  }

  setStatus(s: SegStatus): void {
    const running = s.kind === 'running';
    const parts: Node[] = [];
    if (running) {
      this.progress.value = s.fraction;
      this.progressLabel.textContent = `${s.label} ${Math.round(s.fraction * 100)} %`;
      parts.push(this.progress, this.progressLabel, this.cancelButton);
    } else if (s.kind === 'idle') {
      parts.push(h('span', { class: 'muted' }, s.message));
    } else if (s.kind === 'cancelled') {
      parts.push(h('span', { class: 'warn' }, 'cancelled'), this.retryButton);
    } else if (s.kind === 'error') {
      parts.push(h('span', { class: 'warn' }, s.message), this.retryButton);
    }
    this.statusLine.replaceChildren(...parts);
    this.root.dataset.status = s.kind;
  }

  /** Puts the "Score against" control above the measures. */
  setScoreChoice(el: HTMLElement): void {
    this.scoreRow.replaceChildren(el);
  }

  /** Shows a finished result (or clears it); `populatedNote` stands in for a populated fraction not known. */
  setResult(r: SegResult | null, populatedNote = 'not counted'): void {
    if (!r) {
      this.resultLine.textContent = '';
      return;
    }
    const n = r.segments.length;
    const pf = r.populatedFraction === null ? `populated fraction ${populatedNote}` : `populated ${(100 * r.populatedFraction).toFixed(1)} %`;
    const ms = r.elapsedMs > 0 ? ` · ${r.elapsedMs < 10 ? r.elapsedMs.toFixed(1) : r.elapsedMs.toFixed(0)} ms` : '';
    const c = r.cuts.length;
    this.resultLine.replaceChildren(
      h('strong', { title: SEGMENTS_TITLE }, `${n} segment${n === 1 ? '' : 's'}`),
      ' · ', h('span', { class: 'cuts', title: CUTS_TITLE }, `${c} cut${c === 1 ? '' : 's'}`), ' · ',
      h('span', { class: 'populated', title: 'share of the SSSM’s cells within the search radius r' }, pf), ' · ',
      h('span', { class: 'radius', title: 'the search radius this segmentation used: r = R·√N, with R adapted to the trial where the panel says so' },
        `R = ${r.radiusConstMm.toFixed(2)} mm, r = ${r.radiusMm.toFixed(1)} mm`), ms);
  }

  /**
   * Shows the paper §6.2 measures of the result against the set `name` (scored by the
   * workbench), or says the open trial has no such set; `hasResult` false clears them.
   */
  setScores(s: SegScores | null, name: string, method: string, hasResult: boolean): void {
    if (!hasResult) {
      this.measures.replaceChildren();
      return;
    }
    if (!s) {
      this.measures.replaceChildren(h('p', { class: 'muted' }, `This trial has no annotation set “${name}” to score against: choose another set above, `
        + 'or add the trial’s _annot.txt (paper §6.2).'));
      return;
    }
    const pm = (m: number, sd: number, d: number) => `${m.toFixed(d)} ± ${sd.toFixed(d)}`;
    this.measures.replaceChildren(h('table', { class: 'measures', 'data-against': name },
      h('caption', {}, `Against “${name}” (paper §6.2), ${method}`),
      h('tbody', {},
        h('tr', {}, h('th', { scope: 'row' }, 'overlap union'), h('td', {}, pm(s.overlapUnionMean, s.overlapUnionStd, 3)),
          h('td', { class: 'muted' }, s.overlapUnion.map((v) => v.toFixed(2)).join(' '))),
        h('tr', {}, h('th', { scope: 'row' }, 'cut localisation'), h('td', {}, `${pm(s.cutLocalisationMean, s.cutLocalisationStd, 2)} frames`),
          h('td', { class: 'muted' }, s.cutLocalisationFrames.map((v) => v.toFixed(0)).join(' '))),
        h('tr', { title: `cuts of the segmentation, and of “${name}” (a five-phase annotation has 4)` }, h('th', { scope: 'row' }, 'number of cuts'),
          h('td', {}, String(s.numberOfCuts)), h('td', { class: 'muted' }, `“${name}” has ${s.referenceNumberOfCuts}`)))));
  }
}
